// The Metro distance: area-uniform samples on each surface, exact closest-point distances to
// the other one (SurfaceQuery), one-sided and symmetric statistics. See compare.hpp.
#include "semireg/domain/query/compare.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/query/surface_query.hpp"

namespace semireg::domain {
namespace {

constexpr long kMaxSamples = 1000000000L;

// splitmix64 finaliser: a counter-based generator, so sample k of face f is the same number
// whatever thread draws it.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

inline double unit_double(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

// Neumaier's compensated sum: the means of ~10^6 terms keep full double accuracy.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    double t = s + x;
    c += std::abs(s) >= std::abs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

std::uint64_t sample_key(std::uint64_t seed, std::uint64_t surface_tag) {
  return mix64(seed ^ mix64(surface_tag + 0x5EED));
}

// Face f gets samples [first[f], first[f+1]) of num_samples: proportional to its area within
// one. Empty if the mesh has no faces, no samples are asked for or the area is not positive.
std::vector<long> plan_samples(const TriMesh& mesh, long num_samples) {
  const int nf = mesh.num_faces();
  if (nf == 0 || num_samples <= 0) return {};
  // Prefix sums of the face areas, in face order (sequential: deterministic).
  std::vector<double> prefix(nf + 1, 0.0);
  for (int f = 0; f < nf; ++f) prefix[f + 1] = prefix[f] + face_area(mesh, f);
  const double total = prefix[nf];
  if (!(total > 0.0) || !std::isfinite(total)) return {};
  std::vector<long> first(nf + 1);
  for (int f = 0; f < nf; ++f)
    first[f] = std::clamp(
        static_cast<long>(std::floor(static_cast<double>(num_samples) * (prefix[f] / total))), 0L,
        num_samples);
  first[nf] = num_samples;
  for (int f = nf - 1; f >= 0; --f) first[f] = std::min(first[f], first[f + 1]);  // monotone
  return first;
}

// Samples [s0, s1) of the plan into *out (resized to s1 - s0). Sample k of face f depends only on
// (key, f, k - first[f]), so any split into ranges gives the same points.
void draw_samples(const TriMesh& mesh, const std::vector<long>& first, std::uint64_t key, long s0,
                  long s1, std::vector<Vec3>* out) {
  out->resize(static_cast<size_t>(s1 - s0));
  // Faces whose sample ranges meet [s0, s1).
  const int f_begin =
      static_cast<int>(std::upper_bound(first.begin(), first.end(), s0) - first.begin()) - 1;
  const int f_end =
      static_cast<int>(std::lower_bound(first.begin(), first.end(), s1) - first.begin());
  tbb::parallel_for(
      tbb::blocked_range<int>(f_begin, f_end, 512), [&](const tbb::blocked_range<int>& r) {
        for (int f = r.begin(); f != r.end(); ++f) {
          const Face& t = mesh.faces[f];
          const Vec3& a = mesh.positions[t[0]];
          const Vec3& b = mesh.positions[t[1]];
          const Vec3& c = mesh.positions[t[2]];
          const std::uint64_t fkey = mix64(key ^ static_cast<std::uint64_t>(f));
          for (long k = std::max(first[f], s0); k < std::min(first[f + 1], s1); ++k) {
            const std::uint64_t h = mix64(fkey + static_cast<std::uint64_t>(k - first[f]));
            // Uniform in the triangle: (1 - sqrt(r1), sqrt(r1)(1 - r2), sqrt(r1) r2).
            const double s = std::sqrt(unit_double(h));
            const double r2 = unit_double(mix64(h));
            (*out)[static_cast<size_t>(k - s0)] =
                (1.0 - s) * a + (s * (1.0 - r2)) * b + (s * r2) * c;
          }
        }
      });
}

long total_samples(const TriMesh& mesh, const CompareOptions& o) {
  long n = static_cast<long>(o.samples_per_face) * mesh.num_faces();
  n = std::max(n, o.min_samples);
  if (n > kMaxSamples)
    throw InvalidOptions("compare: samples_per_face = " + std::to_string(o.samples_per_face) +
                         " on " + std::to_string(mesh.num_faces()) + " faces gives " +
                         std::to_string(n) + " samples, more than the limit of 1e9");
  return n;
}

// The `count` farthest samples, pairwise at least `radius` apart: a sample near a listed one
// that is at least as far is dropped; a farther one replaces every listed one near it.
class FarList {
 public:
  FarList(int count, double radius) : count_(count), radius2_(radius * radius) {}
  void offer(const Vec3& p, double d, int face, int vertex) {
    if (count_ == 0 || (static_cast<int>(list_.size()) == count_ && d <= list_.back().distance))
      return;
    for (const FarPoint& q : list_)
      if (q.distance >= d && (q.point - p).squaredNorm() < radius2_) return;
    list_.erase(
        std::remove_if(list_.begin(), list_.end(),
                       [&](const FarPoint& q) { return (q.point - p).squaredNorm() < radius2_; }),
        list_.end());
    FarPoint n;
    n.point = p;
    n.distance = d;
    n.face = face;
    n.vertex = vertex;
    list_.insert(std::upper_bound(list_.begin(), list_.end(), d,
                                  [](double x, const FarPoint& q) { return x > q.distance; }),
                 n);
    if (static_cast<int>(list_.size()) > count_) list_.pop_back();
  }
  // The list with the closest points on `to` filled in.
  std::vector<FarPoint> take(const SurfaceQuery& to) {
    for (FarPoint& q : list_) {
      const SurfacePoint c = to.closest_point(q.point);
      q.closest = c.position;
      q.closest_face = c.face;
    }
    return std::move(list_);
  }

 private:
  int count_;
  double radius2_;
  std::vector<FarPoint> list_;  // farthest first
};

// Samples are drawn and measured kChunk at a time, in sample order: the memory does not grow
// with --samples (24 + 8 bytes per sample of a chunk), and the sums see the same sequence.
constexpr long kChunk = 1L << 20;

OneSidedDistance one_sided(const TriMesh& from, const SurfaceQuery& to, const CompareOptions& o,
                           std::uint64_t tag) {
  OneSidedDistance r;
  const long n = total_samples(from, o);
  const std::vector<long> first = plan_samples(from, n);
  Sum sum, sum2;
  double max = 0.0;
  FarList far(o.worst, 0.01 * bbox_diagonal(from));
  std::vector<Vec3> chunk;
  for (long s0 = 0; s0 < n && !first.empty(); s0 += kChunk) {
    draw_samples(from, first, sample_key(o.seed, tag), s0, std::min(n, s0 + kChunk), &chunk);
    const std::vector<double> d = to.distances(chunk);
    for (size_t i = 0; i < d.size(); ++i) {
      const double x = d[i];
      if (!std::isfinite(x))
        throw ProcessingError("compare: a sample found no closest point on the other surface");
      sum.add(x);
      sum2.add(x * x);
      max = std::max(max, x);
      const long k = s0 + static_cast<long>(i);
      if (o.worst > 0)
        far.offer(
            chunk[i], x,
            static_cast<int>(std::upper_bound(first.begin(), first.end(), k) - first.begin()) - 1,
            -1);
    }
  }
  r.num_samples = n;
  r.mean = sum.value() / n;
  r.rms = std::sqrt(std::max(0.0, sum2.value() / n));
  if (o.include_vertices) {
    // Only vertices that some face uses (an isolated vertex is not part of the surface), in
    // order of first use by the faces: neighbours follow each other, which speeds the batch up.
    std::vector<char> used(from.positions.size(), 0);
    std::vector<Vec3> verts;
    std::vector<int> ids;
    verts.reserve(from.positions.size());
    for (const Face& f : from.faces)
      for (int v : f)
        if (!used[v]) {
          used[v] = 1;
          verts.push_back(from.positions[v]);
          ids.push_back(v);
        }
    const std::vector<double> d = to.distances(verts);
    for (size_t i = 0; i < d.size(); ++i) {
      if (!std::isfinite(d[i]))
        throw ProcessingError("compare: a vertex found no closest point on the other surface");
      max = std::max(max, d[i]);
      far.offer(verts[i], d[i], -1, ids[i]);
    }
    r.num_vertices = static_cast<long>(verts.size());
  }
  r.max = max;
  r.worst = far.take(to);
  return r;
}

void require_area(const TriMesh& mesh, const char* which) {
  if (!(surface_area(mesh) > 0.0))
    throw InvalidInput(std::string("compare: the ") + which + " mesh has zero surface area");
}

std::string fmt(const char* f, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

void CompareOptions::validate() const {
  if (samples_per_face < 0 || samples_per_face > 10000)
    throw InvalidOptions("compare: samples_per_face = " + std::to_string(samples_per_face) +
                         " must be in [0, 10000]");
  if (worst < 0 || worst > 1000)
    throw InvalidOptions("compare: worst = " + std::to_string(worst) + " must be in [0, 1000]");
  if (min_samples < 1 || min_samples > kMaxSamples)
    throw InvalidOptions("compare: min_samples = " + std::to_string(min_samples) +
                         " must be in [1, 1000000000]");
}

std::vector<Vec3> sample_surface(const TriMesh& mesh, long num_samples, std::uint64_t seed,
                                 std::uint64_t surface_tag) {
  std::vector<Vec3> out;
  const std::vector<long> first = plan_samples(mesh, num_samples);
  if (!first.empty())
    draw_samples(mesh, first, sample_key(seed, surface_tag), 0, num_samples, &out);
  return out;
}

CompareResult compare_meshes(const TriMesh& reference, const SurfaceQuery& reference_query,
                             const TriMesh& test, const CompareOptions& options) {
  options.validate();
  Timer timer;
  if (reference.faces.empty()) throw InvalidInput("compare: the reference mesh has no faces");
  if (test.faces.empty()) throw InvalidInput("compare: the test mesh has no faces");
  SurfaceQuery test_query(test);  // validates indices and coordinates
  require_area(reference, "reference");
  require_area(test, "test");
  total_samples(reference, options);  // fail on too many samples before any work
  total_samples(test, options);

  CompareResult r;
  r.diagonal = bbox_diagonal(reference);
  progress("compare", "sampling the reference, distances to the test");
  r.reference_to_test = one_sided(reference, test_query, options, 0);
  progress("compare", "sampling the test, distances to the reference");
  r.test_to_reference = one_sided(test, reference_query, options, 1);
  r.hausdorff = std::max(r.reference_to_test.max, r.test_to_reference.max);
  r.mean = 0.5 * (r.reference_to_test.mean + r.test_to_reference.mean);
  r.rms = std::sqrt(0.5 * (r.reference_to_test.rms * r.reference_to_test.rms +
                           r.test_to_reference.rms * r.test_to_reference.rms));
  r.psnr =
      r.rms > 0.0 ? 20.0 * std::log10(r.diagonal / r.rms) : std::numeric_limits<double>::infinity();
  r.seconds = timer.seconds();
  return r;
}

CompareResult compare_meshes(const TriMesh& reference, const TriMesh& test,
                             const CompareOptions& options) {
  options.validate();
  Timer timer;
  if (reference.faces.empty()) throw InvalidInput("compare: the reference mesh has no faces");
  SurfaceQuery reference_query(reference);
  CompareResult r = compare_meshes(reference, reference_query, test, options);
  r.seconds = timer.seconds();
  return r;
}

std::string CompareResult::brief() const {
  std::string s = "Hausdorff " + fmt("%.6g (%.4f %%)", hausdorff, percent(hausdorff));
  s += ", RMS " + fmt("%.6g (%.4f %%)", rms, percent(rms));
  s += ", mean " + fmt("%.6g (%.4f %%)", mean, percent(mean));
  s += std::isfinite(psnr) ? fmt(", PSNR %.2f dB", psnr, 0.0) : std::string(", PSNR inf");
  s += ", diagonal " + fmt("%.6g", diagonal, 0.0);
  s += ", " + std::to_string(reference_to_test.num_samples) + " + " +
       std::to_string(test_to_reference.num_samples) + " samples";
  s += fmt(", %.2f s", seconds, 0.0);
  return s;
}

std::string CompareResult::to_json() const {
  auto side = [&](const OneSidedDistance& d) {
    return nlohmann::json{{"mean", d.mean},
                          {"rms", d.rms},
                          {"max", d.max},
                          {"mean_percent", percent(d.mean)},
                          {"rms_percent", percent(d.rms)},
                          {"max_percent", percent(d.max)},
                          {"num_samples", d.num_samples},
                          {"num_vertices", d.num_vertices}};
  };
  auto far = [&](const OneSidedDistance& d) {
    nlohmann::json a = nlohmann::json::array();
    for (const FarPoint& q : d.worst)
      a.push_back({{"point", {q.point.x(), q.point.y(), q.point.z()}},
                   {"distance", q.distance},
                   {"distance_percent", percent(q.distance)},
                   {"closest", {q.closest.x(), q.closest.y(), q.closest.z()}},
                   {"face", q.face},
                   {"vertex", q.vertex},
                   {"closest_face", q.closest_face}});
    return a;
  };
  nlohmann::json j;
  j["reference_to_test"] = side(reference_to_test);
  j["test_to_reference"] = side(test_to_reference);
  if (!reference_to_test.worst.empty() || !test_to_reference.worst.empty()) {
    j["reference_to_test"]["worst"] = far(reference_to_test);
    j["test_to_reference"]["worst"] = far(test_to_reference);
  }
  j["hausdorff"] = hausdorff;
  j["hausdorff_percent"] = percent(hausdorff);
  j["rms"] = rms;
  j["rms_percent"] = percent(rms);
  j["mean"] = mean;
  j["mean_percent"] = percent(mean);
  j["diagonal"] = diagonal;
  j["psnr_db"] = std::isfinite(psnr) ? nlohmann::json(psnr) : nlohmann::json(nullptr);
  j["seconds"] = seconds;
  return j.dump(2);
}

}  // namespace semireg::domain
