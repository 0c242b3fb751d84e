// Paper §3.2: Gaussian smoothing + K-means colour quantization of the shape image, then the
// region cleanup of docs/method-notes.md ("Regions"): connected components, joined across
// seams, small components (by 3D area) merged into their most similar neighbour.
#include "semireg/domain/decompose/quantize.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "core/helpers.hpp"
#include "decompose/masked_blur.hpp"
#include "mesh/mesh_graph.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain {
using detail::fmt;
using detail::UnionFind;  // smaller index is the root: deterministic
namespace {

constexpr double kTinyUvArea = 1e-300;  // uv faces with less area carry no pixel weight

//! SplitMix64: portable, so the k-means++ seeding is the same on every standard library.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

//! Blur the normals over valid pixels only: convolve (mask * n, mask) with a Gaussian and
//! divide by the blurred mask, so the background does not bleed in; then renormalise.
//! The kernel is OpenImageIO's "gaussian" (masked_blur.hpp; done here so that a run does not load
//! OpenImageIO, see png_plugin.cpp).
std::vector<Vec3> smooth_normals(const ShapeImage& image, double sigma_px) {
  const int w = image.width, h = image.height;
  const int n = w * h;
  std::vector<Vec3> out(n, Vec3::Zero());
  if (sigma_px <= 0.0) {
    for (int i = 0; i < n; ++i)
      if (image.face[i] >= 0) {
        const auto& v = image.values[i];
        Vec3 p(v[0], v[1], v[2]);
        double len = p.norm();
        out[i] = len > 0.0 ? Vec3(p / len) : Vec3::Zero();
      }
    return out;
  }
  std::vector<std::array<double, 3>> values(n);
  std::vector<char> valid(n, 0);
  for (int i = 0; i < n; ++i) {
    values[i] = {image.values[i][0], image.values[i][1], image.values[i][2]};
    valid[i] = image.face[i] >= 0;
  }
  const std::vector<std::array<double, 3>> blurred =
      detail::blur_valid(values, valid, w, h, sigma_px, detail::oiio_gaussian_radius(sigma_px));
  for (int i = 0; i < n; ++i) {
    if (image.face[i] < 0) continue;
    const Vec3 p(blurred[i][0], blurred[i][1], blurred[i][2]);
    double len = p.norm();
    if (len > 1e-12) {
      out[i] = p / len;
    } else {  // blur cancelled the normals out (opposite sheets): keep the raw value
      const auto& v = image.values[i];
      Vec3 rv(v[0], v[1], v[2]);
      double rl = rv.norm();
      out[i] = rl > 0.0 ? Vec3(rv / rl) : Vec3::UnitZ();
    }
  }
  return out;
}

std::vector<Vec3> kmeanspp_seeds(const std::vector<Vec3>& points, int k, std::uint64_t seed) {
  SplitMix64 rng{seed};
  const int n = static_cast<int>(points.size());
  std::vector<Vec3> centers;
  centers.push_back(points[static_cast<int>(rng.uniform() * n) % n]);
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  while (static_cast<int>(centers.size()) < k) {
    const Vec3& c = centers.back();
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], (points[i] - c).squaredNorm());
      total += d2[i];
    }
    if (total <= 0.0) {  // fewer distinct points than k: the rest stay duplicates (empty)
      centers.push_back(c);
      continue;
    }
    double r = rng.uniform() * total;
    int pick = n - 1;
    for (int i = 0; i < n; ++i) {
      r -= d2[i];
      if (r < 0.0) {
        pick = i;
        break;
      }
    }
    centers.push_back(points[pick]);
  }
  return centers;
}

//! Per M1 face: the majority of `pixel_label` over its pixel centres (ties: smaller label);
//! faces without pixels take the label of the nearest labelled face, breadth-first over edge
//! adjacency (in face order: deterministic). -1 only if no face has a pixel.
std::vector<int> face_majority(const ShapeImage& image, const std::vector<int>& pixel_label,
                               const TriMesh& mesh,
                               const std::vector<std::vector<int>>& face_neighbours) {
  const int nf = mesh.num_faces();
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(pixel_label.size());
  for (size_t i = 0; i < pixel_label.size(); ++i)
    if (image.face[i] >= 0 && pixel_label[i] >= 0)
      pairs.emplace_back(image.face[i], pixel_label[i]);
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> result(nf, -1);
  for (size_t i = 0; i < pairs.size();) {
    size_t j = i;
    int best = -1, best_count = 0;
    while (j < pairs.size() && pairs[j].first == pairs[i].first) {
      size_t k = j;
      while (k < pairs.size() && pairs[k] == pairs[j]) ++k;
      int count = static_cast<int>(k - j);
      if (count > best_count) {  // labels ascend within a face: ties keep the smaller
        best_count = count;
        best = pairs[j].second;
      }
      j = k;
    }
    result[pairs[i].first] = best;
    i = j;
  }
  std::queue<int> queue;
  for (int f = 0; f < nf; ++f)
    if (result[f] >= 0) queue.push(f);
  while (!queue.empty()) {
    int f = queue.front();
    queue.pop();
    for (int g : face_neighbours[f])
      if (result[g] < 0) {
        result[g] = result[f];
        queue.push(g);
      }
  }
  return result;
}

}  // namespace

std::vector<Vec3> cube_directions() {
  std::vector<Vec3> d = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                         Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) d.push_back(Vec3(sx, sy, sz).normalized());
  return d;
}

void QuantizeOptions::validate() const {
  if (num_clusters < 1 || num_clusters > 64)
    throw InvalidOptions("quantize: num_clusters = " + std::to_string(num_clusters) +
                         " must be in [1, 64]");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 20.0))
    throw InvalidOptions("quantize: blur_sigma_px = " + fmt(blur_sigma_px) + " must be in [0, 20]");
  if (max_iterations < 1)
    throw InvalidOptions("quantize: max_iterations = " + std::to_string(max_iterations) +
                         " must be >= 1");
  if (!(min_region_area_fraction >= 0.0 && min_region_area_fraction < 0.5))
    throw InvalidOptions("quantize: min_region_area_fraction = " + fmt(min_region_area_fraction) +
                         " must be in [0, 0.5)");
}

std::string QuantizeReport::brief() const {
  std::ostringstream s;
  s << "quantize: " << num_clusters_used << " clusters used, " << iterations << " iterations"
    << (converged ? "" : " (not converged)") << ", " << num_components_before_merge
    << " components -> " << num_regions << " regions, " << seconds << " s";
  return s.str();
}

namespace {

// --- the steps of quantize(), each on typed data

// The valid pixels (scan order) and each one's 3D area: area3D(f) / areaUV(f) * pixel area.
struct PixelSet {
  std::vector<int> valid;
  std::vector<double> area;  // #pixels, 0 on background
  double total_area = 0.0;
};

PixelSet check_and_weigh_pixels(const ShapeImage& image, const CutMesh& cut,
                                const std::vector<Vec2>& uv) {
  const int w = image.width, h = image.height;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(std::max(h, 0));
  if (w <= 0 || h <= 0) throw InvalidInput("quantize: empty shape image");
  if (image.values.size() != n || image.face.size() != n)
    throw InvalidInput("quantize: shape image buffers have " + std::to_string(image.values.size()) +
                       " values / " + std::to_string(image.face.size()) + " face ids for " +
                       std::to_string(n) + " pixels");
  const TriMesh& mesh = cut.mesh;
  if (uv.size() != mesh.positions.size())
    throw InvalidInput("quantize: " + std::to_string(uv.size()) + " uv for " +
                       std::to_string(mesh.positions.size()) + " cut-mesh vertices");
  const int nf = mesh.num_faces();
  PixelSet px;
  for (size_t i = 0; i < n; ++i) {
    int f = image.face[i];
    if (f >= nf)
      throw InvalidInput("quantize: pixel " + std::to_string(i) + " has face " + std::to_string(f) +
                         " of " + std::to_string(nf));
    if (f >= 0) px.valid.push_back(static_cast<int>(i));
  }
  if (px.valid.empty()) throw InvalidInput("quantize: the shape image has no valid pixel");
  std::vector<double> jac(nf, 0.0);
  for (int f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    Vec2 e1 = uv[t[1]] - uv[t[0]], e2 = uv[t[2]] - uv[t[0]];
    double a_uv = 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
    if (a_uv > kTinyUvArea) jac[f] = face_area(mesh, f) / a_uv;
  }
  const double pixel_area = image.uv_per_pixel * image.uv_per_pixel;
  px.area.assign(n, 0.0);
  for (int i : px.valid) {
    px.area[i] = jac[image.face[i]] * pixel_area;
    px.total_area += px.area[i];
  }
  return px;
}

// K-means (paper: assign, update, until no pixel changes) as Lloyd iterations, with the pixels
// that provably keep their centre skipped (exactly the same assignments as the brute-force
// Voronoi partition of every iteration). A full search gives the distances d1 <= d2 <= d3 to the
// nearest centre a, the second nearest s and the third nearest. Since then the distance to a has
// grown by at most up[a], the one to s shrunk by at most up[s], every other one by at most
// ex[a, s] (up[c]: summed moves of centre c; ex[a, s]: summed largest move among the centres
// other than a and s, per iteration). So while d2 - d1 > up[a] + up[s] and
// d3 - d1 > up[a] + ex[a, s] (both since the search) a is still strictly nearest and the pixel
// is not searched: the gates g2, g3 hold these margins plus the counters at the search, compared
// with the running counters e2, e3 of its (a, s). Unlike Hamerly's bounds, a pixel whose gate
// opens is searched in full, which re-tightens all its margins (loosened bounds otherwise keep
// late iterations visiting most pixels).
class GatedKMeans {
  // Declared first: the public results below are sized from them.
  const std::vector<Vec3>& points_;
  const int kc_, np_;

 public:
  GatedKMeans(const std::vector<Vec3>& points, std::vector<Vec3> initial)
      : points_(points),
        kc_(static_cast<int>(initial.size())),
        np_(static_cast<int>(points.size())),
        centers(std::move(initial)),
        assign(points.size(), -1),
        count(kc_, 0) {
    const int kk = kc_ * kc_;
    g2_.assign(np_, -kInf);
    g3_.assign(np_, -kInf);
    pair_.assign(np_, 0);
    moved_.assign(kc_, 0.0);
    up_.assign(kc_, 0.0);
    ex_.assign(kk, 0.0);
    e2_.assign(kk, 0.0);
    e3_.assign(kk, 0.0);
    nblocks_ = (np_ + kBlock - 1) / kBlock;
    ngates_ = (np_ + kGate - 1) / kGate;
    wake_.assign(np_, -kInf);
    gate_wake_.assign(ngates_, -kInf);
    changes_.resize(nblocks_);
    sum_.assign(kc_, Vec3::Zero());
  }

  //! Up to max_iterations; the number run and whether the last one changed nothing.
  void run(int max_iterations, int* iterations, bool* converged) {
    for (*iterations = 0; *iterations < max_iterations;) {
      ++*iterations;
      assign_pixels();
      size_t changed = 0;
      for (const auto& ch : changes_) changed += ch.size();
      if (changed == 0) {
        *converged = true;
        return;
      }
      update_centers();
    }
  }

  std::vector<Vec3> centers;
  std::vector<int> assign;  // per point
  std::vector<int> count;   // per centre

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  // Slack against rounding in the margins (distances are O(1): points are unit normals).
  static constexpr double kGateSlack = 1e-10;
  static constexpr long kParallelPixels = 32768;  // fewer pixels to check: scan in this thread
  static constexpr int kBlock = 4096;
  static constexpr int kGate = 16;  // pixels per gate block (divides kBlock)
  struct Change {
    int pixel, from, to;
  };

  void assign_pixels() {
    // Late iterations read a few gate blocks: waking the worker threads would cost more (and
    // on a loaded machine much more) than the scan. Same result either way.
    const long awake = std::count_if(gate_wake_.begin(), gate_wake_.end(),
                                     [&](double wk) { return !(wk > drift_); });
    if (awake * kGate < kParallelPixels)
      for (int b = 0; b < nblocks_; ++b) scan(b);
    else
      tbb::parallel_for(0, nblocks_, [&](int b) { scan(b); });
  }

  // Coarse gates: every margin shrinks by at most the sum of the two largest moves per
  // iteration; drift sums that, wake[i] is a pixel's remaining margin plus drift at its last
  // check, gate_wake the minimum over a gate block: a gate block above drift is not read.
  void scan(int b) {
    changes_[b].clear();
    const int gend = std::min(ngates_, (b + 1) * (kBlock / kGate));
    for (int gb = b * (kBlock / kGate); gb < gend; ++gb) {
      if (gate_wake_[gb] > drift_) continue;  // no pixel of the gate block can need a search
      double next_wake = kInf;
      const int end = std::min(np_, (gb + 1) * kGate);
      for (int i = gb * kGate; i < end; ++i) {
        if (wake_[i] > drift_) {
          next_wake = std::min(next_wake, wake_[i]);
          continue;
        }
        const int p = pair_[i];
        if (g2_[i] > e2_[p] && g3_[i] > e3_[p]) {  // still strictly nearest
          wake_[i] = std::min(g2_[i] - e2_[p], g3_[i] - e3_[p]) + drift_;
          next_wake = std::min(next_wake, wake_[i]);
          continue;
        }
        search(b, i);
        next_wake = std::min(next_wake, wake_[i]);
      }
      gate_wake_[gb] = next_wake;
    }
  }

  // The full search of pixel i: nearest, second and third nearest centre; its gates re-tightened.
  void search(int b, int i) {
    int best = 0, second = 0;
    double d1 = (points_[i] - centers[0]).squaredNorm(), d2 = kInf, d3 = kInf;
    for (int c = 1; c < kc_; ++c) {
      double d = (points_[i] - centers[c]).squaredNorm();
      if (d < d1) {
        d3 = d2;
        d2 = d1;
        second = best;
        d1 = d;
        best = c;
      } else if (d < d2) {
        d3 = d2;
        d2 = d;
        second = c;
      } else if (d < d3) {
        d3 = d;
      }
    }
    if (assign[i] != best) {
      changes_[b].push_back({i, assign[i], best});
      assign[i] = best;
    }
    const int q = best * kc_ + second;
    pair_[i] = q;
    const double r1 = std::sqrt(d1);
    g2_[i] = std::sqrt(d2) - r1 + e2_[q] - kGateSlack;
    g3_[i] = std::sqrt(d3) - r1 + e3_[q] - kGateSlack;
    wake_[i] = std::min(g2_[i] - e2_[q], g3_[i] - e3_[q]) + drift_;
  }

  void update_centers() {
    // cluster sums updated by the moved pixels only, in pixel order (deterministic)
    for (const auto& ch : changes_)
      for (const Change& c : ch) {
        if (c.from >= 0) {
          sum_[c.from] -= points_[c.pixel];
          --count[c.from];
        }
        sum_[c.to] += points_[c.pixel];
        ++count[c.to];
      }
    int top[3] = {-1, -1, -1};  // the three largest moves, largest first
    for (int c = 0; c < kc_; ++c) {
      Vec3 next = count[c] > 0 ? Vec3(sum_[c] / count[c]) : centers[c];  // empty: keep
      moved_[c] = (next - centers[c]).norm();
      centers[c] = next;
      up_[c] += moved_[c];
      for (int t = 0, c2 = c; t < 3 && c2 >= 0; ++t)
        if (top[t] < 0 || moved_[c2] > moved_[top[t]]) std::swap(c2, top[t]);
    }
    for (int a = 0; a < kc_; ++a)
      for (int s = 0; s < kc_; ++s) {
        const int q = a * kc_ + s;
        for (int t : top)
          if (t >= 0 && t != a && t != s) {
            ex_[q] += moved_[t];
            break;
          }
        e2_[q] = up_[a] + up_[s];
        e3_[q] = up_[a] + ex_[q];
      }
    drift_ += (top[0] >= 0 ? moved_[top[0]] : 0.0) + (top[1] >= 0 ? moved_[top[1]] : 0.0);
  }

  std::vector<double> g2_, g3_;
  std::vector<int> pair_;  // a * kc + s of the last search
  std::vector<double> moved_, up_, ex_;
  std::vector<double> e2_, e3_;  // up[a] + up[s], up[a] + ex[a, s]
  int nblocks_ = 0, ngates_ = 0;
  std::vector<double> wake_, gate_wake_;
  double drift_ = 0.0;
  std::vector<std::vector<Change>> changes_;
  std::vector<Vec3> sum_;
};

// M1 face adjacency, and the pairs of faces facing each other across a seam (same input edge,
// two sides).
struct FaceAdjacency {
  std::vector<std::vector<int>> neighbours;
  std::vector<std::array<int, 2>> seam_pairs;
};

FaceAdjacency face_adjacency(const CutMesh& cut) {
  const TriMesh& mesh = cut.mesh;
  const int nf = mesh.num_faces();
  std::unordered_map<std::uint64_t, std::array<int, 2>> edge_faces;
  edge_faces.reserve(static_cast<size_t>(nf) * 2);
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      auto key = detail::undirected_edge_key(mesh.faces[f][e], mesh.faces[f][(e + 1) % 3]);
      auto it = edge_faces.find(key);
      if (it == edge_faces.end())
        edge_faces.emplace(key, std::array<int, 2>{f, -1});
      else if (it->second[1] < 0)
        it->second[1] = f;
    }
  FaceAdjacency adj;
  adj.neighbours.resize(nf);
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      const auto& fs =
          edge_faces[detail::undirected_edge_key(mesh.faces[f][e], mesh.faces[f][(e + 1) % 3])];
      int g = fs[0] == f ? fs[1] : fs[0];
      if (g >= 0) adj.neighbours[f].push_back(g);
    }
  for (const Seam& s : cut.seams) {
    const auto& a = s.sides[0];
    const auto& b = s.sides[1];
    for (size_t j = 0; j + 1 < std::min(a.size(), b.size()); ++j) {
      auto ia = edge_faces.find(detail::undirected_edge_key(a[j], a[j + 1]));
      auto ib = edge_faces.find(detail::undirected_edge_key(b[j], b[j + 1]));
      if (ia == edge_faces.end() || ib == edge_faces.end()) continue;
      adj.seam_pairs.push_back({ia->second[0], ib->second[0]});
    }
  }
  return adj;
}

// Connected components of equal cluster (4-connected pixels), joined across seams into groups.
struct PixelGroups {
  std::vector<int> comp;          // #pixels component, -1 on background
  std::vector<int> comp_cluster;  // per component
  std::vector<int> group;         // per component: its seam-joined group
  int num_groups = 0;
  std::vector<std::array<int, 2>>
      seam_comp_pairs;  // components of different clusters across a seam
};

PixelGroups pixel_groups(const ShapeImage& image, const std::vector<int>& cluster,
                         const std::vector<int>& valid, const TriMesh& mesh,
                         const FaceAdjacency& fa) {
  const int w = image.width, h = image.height;
  const size_t n = cluster.size();
  UnionFind uf(static_cast<int>(n));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int i = image.index(x, y);
      int c = cluster[i];
      if (c < 0) continue;
      if (x + 1 < w && cluster[i + 1] == c) uf.unite(i, i + 1);
      if (y + 1 < h && cluster[i + w] == c) uf.unite(i, i + w);
    }
  PixelGroups pg;
  pg.comp.assign(n, -1);
  int num_comp = 0;
  std::vector<int> root_id(n, -1);
  for (int i : valid) {
    int r = uf.find(i);
    if (root_id[r] < 0) root_id[r] = num_comp++;
    pg.comp[i] = root_id[r];
  }
  pg.comp_cluster.assign(num_comp, -1);
  for (int i : valid) pg.comp_cluster[pg.comp[i]] = cluster[i];
  UnionFind cuf(num_comp);
  if (!fa.seam_pairs.empty()) {
    std::vector<int> face_comp = face_majority(image, pg.comp, mesh, fa.neighbours);
    for (const auto& p : fa.seam_pairs) {
      int a = face_comp[p[0]], b = face_comp[p[1]];
      if (a < 0 || b < 0 || a == b) continue;
      if (pg.comp_cluster[a] == pg.comp_cluster[b])
        cuf.unite(a, b);
      else
        pg.seam_comp_pairs.push_back({a, b});
    }
  }
  // Renumber the seam-joined components.
  pg.group.assign(num_comp, -1);
  for (int c = 0; c < num_comp; ++c) {
    int r = cuf.find(c);
    if (pg.group[r] < 0) pg.group[r] = pg.num_groups++;
    pg.group[c] = pg.group[r];
  }
  return pg;
}

// Per group: 3D area, area-weighted normal sum (input normals), the largest part's cluster, and
// the adjacency between groups (4-neighbour pixels, and across seams).
struct GroupGraph {
  std::vector<double> area;
  std::vector<Vec3> nsum;
  std::vector<int> cluster;
  std::vector<std::map<int, int>> adj;  // neighbour group -> shared pixel edges
};

GroupGraph group_graph(const ShapeImage& image, const PixelSet& px, const PixelGroups& pg) {
  const int w = image.width, h = image.height, ng = pg.num_groups;
  const int num_comp = static_cast<int>(pg.comp_cluster.size());
  GroupGraph gg;
  gg.area.assign(ng, 0.0);
  gg.nsum.assign(ng, Vec3::Zero());
  std::vector<double> comp_area(num_comp, 0.0);
  for (int i : px.valid) {
    int g = pg.group[pg.comp[i]];
    gg.area[g] += px.area[i];
    comp_area[pg.comp[i]] += px.area[i];
    const auto& v = image.values[i];
    gg.nsum[g] += px.area[i] * Vec3(v[0], v[1], v[2]);
  }
  gg.cluster.assign(ng, -1);
  std::vector<double> best(ng, -1.0);
  for (int c = 0; c < num_comp; ++c) {
    int g = pg.group[c];
    if (comp_area[c] > best[g]) {
      best[g] = comp_area[c];
      gg.cluster[g] = pg.comp_cluster[c];
    }
  }
  gg.adj.resize(ng);
  auto link = [&](int a, int b) {
    if (a == b) return;
    ++gg.adj[a][b];
    ++gg.adj[b][a];
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int i = image.index(x, y);
      if (pg.comp[i] < 0) continue;
      if (x + 1 < w && pg.comp[i + 1] >= 0) link(pg.group[pg.comp[i]], pg.group[pg.comp[i + 1]]);
      if (y + 1 < h && pg.comp[i + w] >= 0) link(pg.group[pg.comp[i]], pg.group[pg.comp[i + w]]);
    }
  for (const auto& p : pg.seam_comp_pairs) link(pg.group[p[0]], pg.group[p[1]]);
  return gg;
}

// Small groups, smallest first, merged into the neighbour with the closest mean normal:
// per group the group it went into (-1: kept). Counts the small groups without a neighbour.
std::vector<int> merge_small_groups(GroupGraph& gg, double min_area, int* num_isolated_small) {
  const int ng = static_cast<int>(gg.area.size());
  std::vector<int> merged_into(ng, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int g = 0; g < ng; ++g)
    if (gg.area[g] < min_area) queue.push({gg.area[g], g});
  *num_isolated_small = 0;
  auto& adj = gg.adj;
  while (!queue.empty()) {
    auto [a_area, g] = queue.top();
    queue.pop();
    if (merged_into[g] >= 0 || a_area != gg.area[g] || gg.area[g] >= min_area) continue;
    if (adj[g].empty()) {
      ++*num_isolated_small;
      continue;
    }
    Vec3 n_g = gg.nsum[g].norm() > 0 ? Vec3(gg.nsum[g].normalized()) : Vec3::Zero();
    int best = -1;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (const auto& [o, cnt] : adj[g]) {
      (void)cnt;
      Vec3 no = gg.nsum[o].norm() > 0 ? Vec3(gg.nsum[o].normalized()) : Vec3::Zero();
      double d = n_g.dot(no);
      if (d > best_dot) {  // map order: ties keep the smaller id
        best_dot = d;
        best = o;
      }
    }
    merged_into[g] = best;
    gg.area[best] += gg.area[g];
    gg.nsum[best] += gg.nsum[g];
    for (const auto& [o, cnt] : adj[g]) {
      adj[o].erase(g);
      if (o != best) {
        adj[o][best] += cnt;
        adj[best][o] += cnt;
      }
    }
    adj[g].clear();
    if (gg.area[best] < min_area) queue.push({gg.area[best], best});
  }
  return merged_into;
}

// Final labels in scan order of the first pixel, the regions' normals, areas and clusters, and
// the face regions.
void label_regions(const ShapeImage& image, const TriMesh& mesh, const PixelSet& px,
                   const PixelGroups& pg, const GroupGraph& gg, const std::vector<int>& merged_into,
                   const FaceAdjacency& fa, RegionMap& out, QuantizeReport& rep) {
  auto final_group = [&](int g) {
    while (merged_into[g] >= 0) g = merged_into[g];
    return g;
  };
  std::vector<int> region_of_group(pg.num_groups, -1);
  out.label.assign(pg.comp.size(), -1);
  int num_regions = 0;
  std::vector<int> region_root;
  for (int i : px.valid) {
    int g = final_group(pg.group[pg.comp[i]]);
    if (region_of_group[g] < 0) {
      region_of_group[g] = num_regions++;
      region_root.push_back(g);
    }
    out.label[i] = region_of_group[g];
  }
  out.num_regions = num_regions;
  out.mean_normal.resize(num_regions);
  out.area_3d.resize(num_regions);
  out.region_cluster.resize(num_regions);
  for (int r = 0; r < num_regions; ++r) {
    int g = region_root[r];
    double len = gg.nsum[g].norm();
    out.mean_normal[r] = len > 0 ? Vec3(gg.nsum[g] / len) : Vec3::Zero();
    out.area_3d[r] = gg.area[g];
    out.region_cluster[r] = gg.cluster[g];
  }
  const int nf = mesh.num_faces();
  out.face_region = face_majority(image, out.label, mesh, fa.neighbours);
  for (int f = 0; f < nf; ++f)
    if (out.face_region[f] < 0) {  // a face component with no pixel at all
      rep.warnings.push_back(
          coded_warning("quantize.no-pixel",
                        "quantize: face " + std::to_string(f) +
                            " (and its connected part of M1) received no pixel and was put in "
                            "region 0: that part "
                            "is too small in the shape image to get regions of its own",
                        "Try a larger --image-size"));
      for (int g = f; g < nf; ++g)
        if (out.face_region[g] < 0) out.face_region[g] = 0;
      break;
    }
  rep.num_regions = num_regions;
}

}  // namespace

RegionMap quantize(const ShapeImage& image, const CutMesh& cut, const std::vector<Vec2>& uv,
                   const QuantizeOptions& options, QuantizeReport* report) {
  Timer timer;
  options.validate();
  const PixelSet px = check_and_weigh_pixels(image, cut, uv);
  QuantizeReport rep;
  rep.num_valid_pixels = static_cast<int>(px.valid.size());
  rep.total_area_3d = px.total_area;

  progress("quantize",
           "smoothing " + std::to_string(image.width) + "x" + std::to_string(image.height));
  const std::vector<Vec3> smooth = smooth_normals(image, options.blur_sigma_px);
  progress("quantize", "smoothed in " + fmt(timer.seconds()) + " s");
  std::vector<Vec3> points(px.valid.size());
  for (size_t k = 0; k < px.valid.size(); ++k) points[k] = smooth[px.valid[k]];

  const int kc = options.num_clusters;
  GatedKMeans kmeans(points,
                     kc == 14 ? cube_directions() : kmeanspp_seeds(points, kc, options.seed));
  kmeans.run(options.max_iterations, &rep.iterations, &rep.converged);
  if (!rep.converged) {
    // the last iteration moved pixels: one more assignment pass was not run, but `assign` is
    // the Voronoi partition of the centres before the last update — consistent with them.
    rep.warnings.push_back(coded_warning(
        "quantize.kmeans-cap",
        "quantize: K-means stopped at the cap of " + std::to_string(options.max_iterations) +
            " iterations before converging: the regions may be less compact than they could be",
        "Usually harmless; if regions.png (--dump-dir) looks ragged, try fewer --clusters"));
  }
  progress("quantize", "K-means: " + std::to_string(rep.iterations) + " iterations, " +
                           fmt(timer.seconds()) + " s");
  rep.num_clusters_used = static_cast<int>(
      std::count_if(kmeans.count.begin(), kmeans.count.end(), [](int c) { return c > 0; }));

  RegionMap out;
  out.width = image.width;
  out.height = image.height;
  out.cluster.assign(px.area.size(), -1);
  for (size_t k = 0; k < px.valid.size(); ++k) out.cluster[px.valid[k]] = kmeans.assign[k];
  out.cluster_centers = kmeans.centers;

  const FaceAdjacency fa = face_adjacency(cut);
  const PixelGroups pg = pixel_groups(image, out.cluster, px.valid, cut.mesh, fa);
  rep.num_components_before_merge = pg.num_groups;
  GroupGraph gg = group_graph(image, px, pg);
  int num_isolated_small = 0;
  const std::vector<int> merged_into =
      merge_small_groups(gg, options.min_region_area_fraction * px.total_area, &num_isolated_small);
  if (num_isolated_small > 0)
    rep.warnings.push_back(
        coded_warning("quantize.small-isolated-regions",
                      "quantize: " + std::to_string(num_isolated_small) +
                          " region(s) below the minimum area have no neighbour and were kept as "
                          "tiny base patches",
                      "Check regions.png (--dump-dir); fewer --clusters give larger regions"));
  label_regions(image, cut.mesh, px, pg, gg, merged_into, fa, out, rep);
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  progress("quantize", rep.brief());
  return out;
}

}  // namespace semireg::domain
