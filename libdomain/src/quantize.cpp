// Paper §3.2: Gaussian smoothing + K-means colour quantization of the shape image, then the
// region cleanup of docs/method-notes.md ("Regions"): connected components, joined across
// seams, small components (by 3D area) merged into their most similar neighbour.
#include "semireg/domain/quantize.hpp"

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

#include "masked_blur.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/warning.hpp"

namespace semireg::domain {
namespace {

constexpr double kTinyUvArea = 1e-300;  // uv faces with less area carry no pixel weight

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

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

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a > b) std::swap(a, b);
    parent[b] = a;  // smaller index is the root: deterministic
  }
};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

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
  const std::vector<std::array<double, 3>> blurred = detail::blur_valid(values, valid, w, h, sigma_px, detail::oiio_gaussian_radius(sigma_px));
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
    if (image.face[i] >= 0 && pixel_label[i] >= 0) pairs.emplace_back(image.face[i], pixel_label[i]);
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
  std::vector<Vec3> d = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),
                         Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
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
    throw InvalidOptions("quantize: blur_sigma_px = " + fmt(blur_sigma_px) +
                         " must be in [0, 20]");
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

RegionMap quantize(const ShapeImage& image, const CutMesh& cut, const std::vector<Vec2>& uv,
                   const QuantizeOptions& options, QuantizeReport* report) {
  Timer timer;
  options.validate();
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
  std::vector<int> valid;  // valid pixel indices in scan order
  for (size_t i = 0; i < n; ++i) {
    int f = image.face[i];
    if (f >= nf) throw InvalidInput("quantize: pixel " + std::to_string(i) + " has face " +
                                    std::to_string(f) + " of " + std::to_string(nf));
    if (f >= 0) valid.push_back(static_cast<int>(i));
  }
  if (valid.empty()) throw InvalidInput("quantize: the shape image has no valid pixel");
  QuantizeReport rep;
  rep.num_valid_pixels = static_cast<int>(valid.size());

  // --- 3D area of every pixel: area3D(f) / areaUV(f) * pixel area
  std::vector<double> jac(nf, 0.0);
  for (int f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    Vec2 e1 = uv[t[1]] - uv[t[0]], e2 = uv[t[2]] - uv[t[0]];
    double a_uv = 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
    if (a_uv > kTinyUvArea) jac[f] = face_area(mesh, f) / a_uv;
  }
  const double pixel_area = image.uv_per_pixel * image.uv_per_pixel;
  std::vector<double> area(n, 0.0);
  double total_area = 0.0;
  for (int i : valid) {
    area[i] = jac[image.face[i]] * pixel_area;
    total_area += area[i];
  }
  rep.total_area_3d = total_area;

  // --- smoothing
  progress("quantize", "smoothing " + std::to_string(w) + "x" + std::to_string(h));
  std::vector<Vec3> smooth = smooth_normals(image, options.blur_sigma_px);
  progress("quantize", "smoothed in " + fmt(timer.seconds()) + " s");
  std::vector<Vec3> points(valid.size());
  for (size_t k = 0; k < valid.size(); ++k) points[k] = smooth[valid[k]];

  // --- K-means (paper: assign, update, until no pixel changes)
  const int kc = options.num_clusters;
  std::vector<Vec3> centers =
      kc == 14 ? cube_directions() : kmeanspp_seeds(points, kc, options.seed);
  std::vector<int> assign(points.size(), -1);
  const int np = static_cast<int>(points.size());
  // Lloyd iterations, with the pixels that provably keep their centre skipped (exactly the
  // same assignments as the brute-force Voronoi partition of every iteration). A full search
  // gives the distances d1 <= d2 <= d3 to the nearest centre a, the second nearest s and the
  // third nearest. Since then the distance to a has grown by at most up[a], the one to s shrunk
  // by at most up[s], every other one by at most ex[a, s] (up[c]: summed moves of centre c;
  // ex[a, s]: summed largest move among the centres other than a and s, per iteration). So
  // while d2 - d1 > up[a] + up[s] and d3 - d1 > up[a] + ex[a, s] (both since the search) a is
  // still strictly nearest and the pixel is not searched: the gates g2, g3 hold these margins
  // plus the counters at the search, compared with the running counters e2, e3 of its (a, s).
  // Unlike Hamerly's bounds, a pixel whose gate opens is searched in full, which re-tightens
  // all its margins (loosened bounds otherwise keep late iterations visiting most pixels).
  const double inf = std::numeric_limits<double>::infinity();
  const int kk = kc * kc;
  std::vector<double> g2(np, -inf), g3(np, -inf);
  std::vector<int> pair(np, 0);  // a * kc + s of the last search
  std::vector<double> moved(kc, 0.0), up(kc, 0.0), ex(kk, 0.0);
  std::vector<double> e2(kk, 0.0), e3(kk, 0.0);  // up[a] + up[s], up[a] + ex[a, s]
  // Slack against rounding in the margins (distances are O(1): points are unit normals).
  constexpr double kGateSlack = 1e-10;
  constexpr long kParallelPixels = 32768;  // fewer pixels to check: scan in this thread
  const int block = 4096;
  const int nblocks = (np + block - 1) / block;
  const int gate = 16;  // pixels per gate block (divides block)
  const int ngates = (np + gate - 1) / gate;
  // Coarse gates: every margin above shrinks by at most the sum of the two largest moves per
  // iteration; drift sums that, wake[i] is a pixel's remaining margin plus drift at its last
  // check, gate_wake the minimum over a gate block: a gate block above drift is not read.
  std::vector<double> wake(np, -inf), gate_wake(ngates, -inf);
  double drift = 0.0;
  struct Change {
    int pixel, from, to;
  };
  std::vector<std::vector<Change>> changes(nblocks);
  std::vector<Vec3> sum(kc, Vec3::Zero());
  std::vector<int> count(kc, 0);
  for (rep.iterations = 0; rep.iterations < options.max_iterations;) {
    ++rep.iterations;
    auto scan = [&](int b) {
      changes[b].clear();
      const int gend = std::min(ngates, (b + 1) * (block / gate));
      for (int gb = b * (block / gate); gb < gend; ++gb) {
        if (gate_wake[gb] > drift) continue;  // no pixel of the gate block can need a search
        double next_wake = inf;
        const int end = std::min(np, (gb + 1) * gate);
        for (int i = gb * gate; i < end; ++i) {
          if (wake[i] > drift) {
            next_wake = std::min(next_wake, wake[i]);
            continue;
          }
          const int p = pair[i];
          if (g2[i] > e2[p] && g3[i] > e3[p]) {  // still strictly nearest
            wake[i] = std::min(g2[i] - e2[p], g3[i] - e3[p]) + drift;
            next_wake = std::min(next_wake, wake[i]);
            continue;
          }
          int best = 0, second = 0;
          double d1 = (points[i] - centers[0]).squaredNorm(), d2 = inf, d3 = inf;
          for (int c = 1; c < kc; ++c) {
            double d = (points[i] - centers[c]).squaredNorm();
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
            changes[b].push_back({i, assign[i], best});
            assign[i] = best;
          }
          const int q = best * kc + second;
          pair[i] = q;
          const double r1 = std::sqrt(d1);
          g2[i] = std::sqrt(d2) - r1 + e2[q] - kGateSlack;
          g3[i] = std::sqrt(d3) - r1 + e3[q] - kGateSlack;
          wake[i] = std::min(g2[i] - e2[q], g3[i] - e3[q]) + drift;
          next_wake = std::min(next_wake, wake[i]);
        }
        gate_wake[gb] = next_wake;
      }
    };
    // Late iterations read a few gate blocks: waking the worker threads would cost more (and
    // on a loaded machine much more) than the scan. Same result either way.
    const long awake = std::count_if(gate_wake.begin(), gate_wake.end(),
                                     [&](double wk) { return !(wk > drift); });
    if (awake * gate < kParallelPixels)
      for (int b = 0; b < nblocks; ++b) scan(b);
    else
      tbb::parallel_for(0, nblocks, scan);
    size_t changed = 0;
    for (const auto& ch : changes) changed += ch.size();
    if (changed == 0) {
      rep.converged = true;
      break;
    }
    // cluster sums updated by the moved pixels only, in pixel order (deterministic)
    for (const auto& ch : changes)
      for (const Change& c : ch) {
        if (c.from >= 0) {
          sum[c.from] -= points[c.pixel];
          --count[c.from];
        }
        sum[c.to] += points[c.pixel];
        ++count[c.to];
      }
    int top[3] = {-1, -1, -1};  // the three largest moves, largest first
    for (int c = 0; c < kc; ++c) {
      Vec3 next = count[c] > 0 ? Vec3(sum[c] / count[c]) : centers[c];  // empty: keep
      moved[c] = (next - centers[c]).norm();
      centers[c] = next;
      up[c] += moved[c];
      for (int t = 0, c2 = c; t < 3 && c2 >= 0; ++t)
        if (top[t] < 0 || moved[c2] > moved[top[t]]) std::swap(c2, top[t]);
    }
    for (int a = 0; a < kc; ++a)
      for (int s = 0; s < kc; ++s) {
        const int q = a * kc + s;
        for (int t : top)
          if (t >= 0 && t != a && t != s) {
            ex[q] += moved[t];
            break;
          }
        e2[q] = up[a] + up[s];
        e3[q] = up[a] + ex[q];
      }
    drift += (top[0] >= 0 ? moved[top[0]] : 0.0) + (top[1] >= 0 ? moved[top[1]] : 0.0);
  }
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
  rep.num_clusters_used =
      static_cast<int>(std::count_if(count.begin(), count.end(), [](int c) { return c > 0; }));

  RegionMap out;
  out.width = w;
  out.height = h;
  out.cluster.assign(n, -1);
  for (int k = 0; k < np; ++k) out.cluster[valid[k]] = assign[k];
  out.cluster_centers = centers;

  // --- M1 face adjacency and the face on each boundary edge (for seams)
  std::unordered_map<std::uint64_t, std::array<int, 2>> edge_faces;
  edge_faces.reserve(static_cast<size_t>(nf) * 2);
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      auto key = edge_key(mesh.faces[f][e], mesh.faces[f][(e + 1) % 3]);
      auto it = edge_faces.find(key);
      if (it == edge_faces.end())
        edge_faces.emplace(key, std::array<int, 2>{f, -1});
      else if (it->second[1] < 0)
        it->second[1] = f;
    }
  std::vector<std::vector<int>> face_neighbours(nf);
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      const auto& fs = edge_faces[edge_key(mesh.faces[f][e], mesh.faces[f][(e + 1) % 3])];
      int g = fs[0] == f ? fs[1] : fs[0];
      if (g >= 0) face_neighbours[f].push_back(g);
    }
  // Pairs of faces facing each other across a seam (same input edge, two sides).
  std::vector<std::array<int, 2>> seam_face_pairs;
  for (const Seam& s : cut.seams) {
    const auto& a = s.sides[0];
    const auto& b = s.sides[1];
    for (size_t j = 0; j + 1 < std::min(a.size(), b.size()); ++j) {
      auto ia = edge_faces.find(edge_key(a[j], a[j + 1]));
      auto ib = edge_faces.find(edge_key(b[j], b[j + 1]));
      if (ia == edge_faces.end() || ib == edge_faces.end()) continue;
      seam_face_pairs.push_back({ia->second[0], ib->second[0]});
    }
  }

  // --- connected components of equal cluster (4-connected), joined across seams
  UnionFind uf(static_cast<int>(n));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int i = image.index(x, y);
      int c = out.cluster[i];
      if (c < 0) continue;
      if (x + 1 < w && out.cluster[i + 1] == c) uf.unite(i, i + 1);
      if (y + 1 < h && out.cluster[i + w] == c) uf.unite(i, i + w);
    }
  std::vector<int> comp(n, -1);
  int num_comp = 0;
  {
    std::vector<int> root_id(n, -1);
    for (int i : valid) {
      int r = uf.find(i);
      if (root_id[r] < 0) root_id[r] = num_comp++;
      comp[i] = root_id[r];
    }
  }
  std::vector<int> comp_cluster(num_comp, -1);
  for (int i : valid) comp_cluster[comp[i]] = out.cluster[i];
  UnionFind cuf(num_comp);
  std::vector<std::array<int, 2>> seam_comp_pairs;
  if (!seam_face_pairs.empty()) {
    std::vector<int> face_comp = face_majority(image, comp, mesh, face_neighbours);
    for (const auto& p : seam_face_pairs) {
      int a = face_comp[p[0]], b = face_comp[p[1]];
      if (a < 0 || b < 0 || a == b) continue;
      if (comp_cluster[a] == comp_cluster[b])
        cuf.unite(a, b);
      else
        seam_comp_pairs.push_back({a, b});
    }
  }
  // Renumber the seam-joined components.
  std::vector<int> group(num_comp, -1);
  int num_groups = 0;
  for (int c = 0; c < num_comp; ++c) {
    int r = cuf.find(c);
    if (group[r] < 0) group[r] = num_groups++;
    group[c] = group[r];
  }
  rep.num_components_before_merge = num_groups;

  // --- per group: area, area-weighted normal sum (input normals), largest part's cluster
  std::vector<double> g_area(num_groups, 0.0);
  std::vector<Vec3> g_nsum(num_groups, Vec3::Zero());
  std::vector<double> comp_area(num_comp, 0.0);
  for (int i : valid) {
    int g = group[comp[i]];
    g_area[g] += area[i];
    comp_area[comp[i]] += area[i];
    const auto& v = image.values[i];
    g_nsum[g] += area[i] * Vec3(v[0], v[1], v[2]);
  }
  std::vector<int> g_cluster(num_groups, -1);
  {
    std::vector<double> best(num_groups, -1.0);
    for (int c = 0; c < num_comp; ++c) {
      int g = group[c];
      if (comp_area[c] > best[g]) {
        best[g] = comp_area[c];
        g_cluster[g] = comp_cluster[c];
      }
    }
  }
  // adjacency between groups (4-neighbour pixels, and across seams)
  std::vector<std::map<int, int>> adj(num_groups);
  auto link = [&](int a, int b) {
    if (a == b) return;
    ++adj[a][b];
    ++adj[b][a];
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int i = image.index(x, y);
      if (comp[i] < 0) continue;
      if (x + 1 < w && comp[i + 1] >= 0) link(group[comp[i]], group[comp[i + 1]]);
      if (y + 1 < h && comp[i + w] >= 0) link(group[comp[i]], group[comp[i + w]]);
    }
  for (const auto& p : seam_comp_pairs) link(group[p[0]], group[p[1]]);

  // --- merge small groups, smallest first, into the neighbour with the closest mean normal
  const double min_area = options.min_region_area_fraction * total_area;
  std::vector<int> merged_into(num_groups, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int g = 0; g < num_groups; ++g)
    if (g_area[g] < min_area) queue.push({g_area[g], g});
  int num_isolated_small = 0;
  while (!queue.empty()) {
    auto [a_area, g] = queue.top();
    queue.pop();
    if (merged_into[g] >= 0 || a_area != g_area[g] || g_area[g] >= min_area) continue;
    if (adj[g].empty()) {
      ++num_isolated_small;
      continue;
    }
    Vec3 ng = g_nsum[g].norm() > 0 ? Vec3(g_nsum[g].normalized()) : Vec3::Zero();
    int best = -1;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (const auto& [o, cnt] : adj[g]) {
      (void)cnt;
      Vec3 no = g_nsum[o].norm() > 0 ? Vec3(g_nsum[o].normalized()) : Vec3::Zero();
      double d = ng.dot(no);
      if (d > best_dot) {  // map order: ties keep the smaller id
        best_dot = d;
        best = o;
      }
    }
    merged_into[g] = best;
    g_area[best] += g_area[g];
    g_nsum[best] += g_nsum[g];
    for (const auto& [o, cnt] : adj[g]) {
      adj[o].erase(g);
      if (o != best) {
        adj[o][best] += cnt;
        adj[best][o] += cnt;
      }
    }
    adj[g].clear();
    if (g_area[best] < min_area) queue.push({g_area[best], best});
  }
  if (num_isolated_small > 0)
    rep.warnings.push_back(
        coded_warning("quantize.small-isolated-regions",
                      "quantize: " + std::to_string(num_isolated_small) +
                          " region(s) below the minimum area have no neighbour and were kept as "
                          "tiny base patches",
                      "Check regions.png (--dump-dir); fewer --clusters give larger regions"));
  auto final_group = [&](int g) {
    while (merged_into[g] >= 0) g = merged_into[g];
    return g;
  };

  // --- final labels in scan order of the first pixel
  std::vector<int> region_of_group(num_groups, -1);
  out.label.assign(n, -1);
  int num_regions = 0;
  std::vector<int> region_root;
  for (int i : valid) {
    int g = final_group(group[comp[i]]);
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
    double len = g_nsum[g].norm();
    out.mean_normal[r] = len > 0 ? Vec3(g_nsum[g] / len) : Vec3::Zero();
    out.area_3d[r] = g_area[g];
    out.region_cluster[r] = g_cluster[g];
  }
  out.face_region = face_majority(image, out.label, mesh, face_neighbours);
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
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  progress("quantize", rep.brief());
  return out;
}

}  // namespace semireg::domain
