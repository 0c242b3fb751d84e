// Paper §5, layered parameterization: stretch image -> mask -> lens submeshes decomposed on their
// own up to edge curves -> merged with the global curves along the exact lens boundary loops.
#include "semireg/domain/decompose/zoom_lens.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "core/helpers.hpp"
#include "decompose/masked_blur.hpp"
#include "mesh/mesh_graph.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/flat_domain.hpp"
#include "semireg/domain/mesh/topology.hpp"

namespace semireg::domain {
using detail::fmt;
namespace {

double uv_area(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

// Face adjacency of M1 through shared edges (interior edges only).
struct FaceGraph {
  std::vector<std::array<int, 3>> across;  // per face and corner k: face across edge (k, k+1), -1
  explicit FaceGraph(const TriMesh& m) : across(m.faces.size(), {-1, -1, -1}) {
    // The sort-based edge table (a hash map of 3.6M halfedges took 2 s at 1.2M faces).
    const detail::EdgeTable t = detail::build_edge_table(m);
    for (int e = 0; e < t.num_edges(); ++e) {
      if (t.num_faces(e) != 2) continue;
      const int h0 = t.halfedges[t.start[e]], h1 = t.halfedges[t.start[e] + 1];
      across[h0 / 3][h0 % 3] = h1 / 3;
      across[h1 / 3][h1 % 3] = h0 / 3;
    }
  }
};

// Closes the face set: holes (complement components away from the domain boundary) are filled
// and pinched vertices (lens faces forming several fans) get their whole fan, unless that fan
// reaches `near` vertices, in which case the vertex's lens faces are removed. Bounded rounds.
void close_face_set(const TriMesh& m, const FaceGraph& g, const std::vector<char>& near,
                    const std::vector<std::vector<int>>& vertex_faces, std::vector<char>& in) {
  const int nf = m.num_faces();
  for (int round = 0; round < 16; ++round) {
    bool changed = false;
    // Holes: complement components that touch no domain-boundary edge and no near vertex.
    std::vector<int> comp(nf, -1);
    for (int s = 0; s < nf; ++s) {
      if (in[s] || comp[s] >= 0) continue;
      std::vector<int> stack{s}, members;
      comp[s] = s;
      bool outside = false;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        members.push_back(f);
        for (int k = 0; k < 3; ++k) {
          const int o = g.across[f][k];
          if (o < 0)
            outside = true;
          else if (!in[o] && comp[o] < 0) {
            comp[o] = s;
            stack.push_back(o);
          }
          if (near[m.faces[f][k]]) outside = true;
        }
      }
      if (!outside) {
        for (int f : members) in[f] = 1;
        changed = true;
      }
    }
    // Pinches: a vertex with more than two lens-boundary edges around it.
    for (int v = 0; v < m.num_vertices(); ++v) {
      int lens_faces = 0, border_edges = 0;
      for (int f : vertex_faces[v]) {
        if (!in[f]) continue;
        ++lens_faces;
        for (int k = 0; k < 3; ++k) {
          const int a = m.faces[f][k], b = m.faces[f][(k + 1) % 3];
          if (a != v && b != v) continue;
          const int o = g.across[f][k];
          if (o < 0 || !in[o]) ++border_edges;
        }
      }
      if (lens_faces == 0 || border_edges <= 2) continue;
      bool reaches_near = false;
      for (int f : vertex_faces[v])
        for (int u : m.faces[f]) reaches_near |= near[u] != 0;
      for (int f : vertex_faces[v]) in[f] = reaches_near ? 0 : 1;
      changed = true;
    }
    if (!changed) return;
  }
}

constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
int lens_id_of_label(int label, int first, int count) {
  return label >= first && label < first + count ? label - first : -1;
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a),
               d4 = orient(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

class LoopPolygon {
 public:
  explicit LoopPolygon(std::vector<Vec2> p) : poly_(std::move(p)) {
    lo_ = hi_ = poly_.front();
    for (const Vec2& q : poly_) {
      lo_ = lo_.cwiseMin(q);
      hi_ = hi_.cwiseMax(q);
    }
  }
  bool inside(const Vec2& q) const {
    if (q.x() < lo_.x() || q.y() < lo_.y() || q.x() > hi_.x() || q.y() > hi_.y()) return false;
    bool in = false;
    const size_t n = poly_.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2 &a = poly_[i], &b = poly_[j];
      if ((a.y() > q.y()) != (b.y() > q.y())) {
        const double x = a.x() + (q.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        if (x > q.x()) in = !in;
      }
    }
    return in;
  }
  //! The nearest vertex whose segment from q crosses no loop edge (of the 64 nearest; else the
  //! nearest).
  int nearest_visible(const Vec2& q) const {
    const size_t n = poly_.size();
    std::vector<std::pair<double, int>> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = {(poly_[i] - q).squaredNorm(), static_cast<int>(i)};
    const size_t m = std::min<size_t>(64, n);
    std::partial_sort(order.begin(), order.begin() + static_cast<long>(m), order.end());
    for (size_t c = 0; c < m; ++c) {
      const Vec2& v = poly_[order[c].second];
      bool blocked = false;
      for (size_t i = 0; i < n && !blocked; ++i)
        blocked = segments_cross(q, v, poly_[i], poly_[(i + 1) % n]);
      if (!blocked) return order[c].second;
    }
    return order.front().second;
  }

 private:
  std::vector<Vec2> poly_;
  Vec2 lo_, hi_;
};

}  // namespace

void ZoomLensOptions::validate() const {
  if (!(compression == 0.0 || (compression >= 2.0 && compression <= 1e6)))
    throw InvalidOptions("zoom lens: compression = " + fmt(compression) +
                         " (--zoom-lens) must be 0 (off) or in [2, 1e6]");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 20.0))
    throw InvalidOptions("zoom lens: blur_sigma_px = " + fmt(blur_sigma_px) +
                         " must be in [0, 20]");
  if (!(min_area_fraction >= 0.0 && min_area_fraction < 0.5))
    throw InvalidOptions("zoom lens: min_area_fraction = " + fmt(min_area_fraction) +
                         " must be in [0, 0.5)");
  if (max_lenses < 1 || max_lenses > 64)
    throw InvalidOptions("zoom lens: max_lenses = " + std::to_string(max_lenses) +
                         " must be in [1, 64]");
  if (abf_max_faces < 0)
    throw InvalidOptions("zoom lens: abf_max_faces = " + std::to_string(abf_max_faces) +
                         " must be >= 0");
  if (image_size < 8 || image_size > 16384)
    throw InvalidOptions("zoom lens: image_size = " + std::to_string(image_size) +
                         " must be in [8, 16384]");
  if (!(margin_px >= 1.0 && margin_px <= 100.0))
    throw InvalidOptions("zoom lens: margin_px = " + fmt(margin_px) + " must be in [1, 100]");
}

std::string ZoomLensReport::brief() const {
  std::ostringstream s;
  s << lenses.size() << " lens" << (lenses.size() == 1 ? "" : "es") << " (max compression "
    << max_compression << ", " << num_masked_pixels << " masked pixels, " << num_candidates
    << " candidates)";
  for (size_t i = 0; i < lenses.size(); ++i) {
    const ZoomLensInfo& l = lenses[i];
    s << "; lens " << i << ": " << l.num_faces << " faces, " << 100.0 * l.area_fraction
      << " % of the area in " << 100.0 * l.uv_area_fraction << " % of the uv area, "
      << l.num_regions << " regions, " << l.num_lens_curves << " curves";
  }
  s << ", " << seconds << " s";
  return s.str();
}

namespace {

// The stage's steps, one method each: stretch map -> mask -> lens faces -> candidates -> each
// lens decomposed (decompose_flat) -> global curves without the lens pixels -> merge along the
// exact loops. Every step leaves its result in the members the next one reads.
class LensBuilder {
 public:
  LensBuilder(const FlatDomain& domain, const ShapeImage& image, const RegionMap& regions,
              const DecomposeOptions& options)
      : domain_(domain),
        m_(domain.cut.mesh),
        uv_(domain.param.uv),
        image_(image),
        regions_(regions),
        parent_(options),
        options_(options.zoom),
        nf_(m_.num_faces()),
        nv_(m_.num_vertices()) {}

  ZoomLensResult run(ZoomLensReport& rep);

 private:
  // One accepted lens's flat domain and its exact boundary loop.
  struct Built {
    std::vector<int> loop;       // M1 vertices, lens on the left
    std::vector<int> m1_vertex;  // lens vertex -> M1 vertex
    FlatDomain domain;
  };

  bool stretch_map();
  void smooth_and_mask();
  void select_faces();
  void find_candidates();
  void decompose_lenses();
  bool decompose_lens(const std::vector<int>& fs, double area_fraction);
  void global_curves();
  void mark_lens_pixels();
  void assign_lens_regions();
  void loop_polygons();
  int loop_node(int k, int pos);
  void attach_global_curves();
  void add_lens_curves(int k);
  void add_loop_pieces(int k);
  void break_a_loop_piece();
  int lens_id(int region) const { return lens_id_of_label(region, R_, nl_); }
  double area_of(const std::vector<int>& fs) const {
    double a = 0.0;
    for (int f : fs) a += a3_[f];
    return a;
  }
  int pixel_of(const Vec2& q) const {
    const Vec2 p = image_.uv_to_pixel(q);
    const int x = std::clamp(static_cast<int>(std::floor(p.x())), 0, image_.width - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y())), 0, image_.height - 1);
    return image_.index(x, y);
  }

  const FlatDomain& domain_;
  const TriMesh& m_;
  const std::vector<Vec2>& uv_;
  const ShapeImage& image_;
  const RegionMap& regions_;
  const DecomposeOptions& parent_;
  const ZoomLensOptions& options_;
  const int nf_, nv_;
  ZoomLensReport* rep_ = nullptr;
  ZoomLensResult out_;
  // stretch map
  std::vector<double> a3_, auv_, ratio_;
  double total3_ = 0.0, total_uv_ = 0.0;
  std::vector<char> valid_;
  // lens faces and their candidates
  std::vector<char> in_;
  std::unique_ptr<FaceGraph> graph_;
  std::vector<std::vector<int>> components_;
  std::vector<Built> built_;
  // merge
  int R_ = 0, nl_ = 0;
  CurveNetwork net_;  // global curves with the lens pixels as regions of their own
  std::vector<int> lens_region_base_;
  std::vector<LoopPolygon> polygons_;
  std::vector<std::unordered_map<int, int>> loop_index_;  // M1 vertex -> position on loop
  CurveNetwork merged_;
  std::vector<std::map<int, int>> loop_nodes_;  // loop position -> node
};

ZoomLensResult LensBuilder::run(ZoomLensReport& rep) {
  rep_ = &rep;
  if (options_.compression <= 0.0) return std::move(out_);
  if (!stretch_map()) return std::move(out_);
  smooth_and_mask();
  if (rep.num_masked_pixels == 0) return std::move(out_);
  select_faces();
  find_candidates();
  decompose_lenses();
  if (out_.lenses.empty()) {
    // Not a risk: nothing is compressed enough to need a lens (the usual outcome).
    progress("zoom_lens", "no lens qualified (compression " + fmt(options_.compression) +
                              ", min area " + fmt(options_.min_area_fraction) + ")");
    return std::move(out_);
  }
  if (options_.fault == ZoomLensOptions::Fault::merge)
    throw ProcessingError("zoom lens: merge failed (test fault)");
  global_curves();
  assign_lens_regions();
  loop_polygons();
  merged_.nodes = net_.nodes;
  attach_global_curves();
  for (int k = 0; k < nl_; ++k) add_lens_curves(k);
  for (int k = 0; k < nl_; ++k) add_loop_pieces(k);
  if (options_.fault == ZoomLensOptions::Fault::malformed_curve) break_a_loop_piece();
  out_.network = std::move(merged_);
  out_.applied = true;
  return std::move(out_);
}

// Per face, the normalised area ratio uv / 3D and its 3D-area-weighted median; false when the
// map has no area.
bool LensBuilder::stretch_map() {
  a3_.assign(nf_, 0.0);
  auv_.assign(nf_, 0.0);
  ratio_.assign(nf_, 0.0);
  for (int f = 0; f < nf_; ++f) {
    a3_[f] = face_area(m_, f);
    auv_[f] = std::abs(uv_area(uv_[m_.faces[f][0]], uv_[m_.faces[f][1]], uv_[m_.faces[f][2]]));
    total3_ += a3_[f];
    total_uv_ += auv_[f];
  }
  if (!(total3_ > 0.0) || !(total_uv_ > 0.0)) return false;
  for (int f = 0; f < nf_; ++f)
    ratio_[f] = a3_[f] > 0.0 ? (auv_[f] / total_uv_) / (a3_[f] / total3_) : 1.0;
  std::vector<int> order(nf_);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ratio_[a] < ratio_[b]; });
  double acc = 0.0;
  rep_->median_ratio = ratio_[order.back()];
  for (int f : order) {
    acc += a3_[f];
    if (acc >= 0.5 * total3_) {
      rep_->median_ratio = ratio_[f];
      break;
    }
  }
  return rep_->median_ratio > 0.0;
}

// The log compression per pixel, smoothed over the valid pixels, thresholded into the mask.
void LensBuilder::smooth_and_mask() {
  std::vector<float> logc(image_.num_pixels(), 0.f);
  valid_.assign(image_.num_pixels(), 0);
  for (int i = 0; i < image_.num_pixels(); ++i) {
    const int f = image_.face[i];
    if (f < 0) continue;
    valid_[i] = 1;
    // Degenerate uv faces count as very compressed (they are, in the limit).
    const double c = rep_->median_ratio / std::max(ratio_[f], 1e-12);
    logc[i] = static_cast<float>(std::log2(c));
  }
  for (int f = 0; f < nf_; ++f)
    rep_->max_compression =
        std::max(rep_->max_compression, rep_->median_ratio / std::max(ratio_[f], 1e-12));
  out_.log_compression = logc;
  if (options_.blur_sigma_px > 0.0) {
    std::vector<std::array<double, 1>> v(logc.size());
    for (size_t i = 0; i < logc.size(); ++i) v[i] = {logc[i]};
    const double sigma = options_.blur_sigma_px;
    const int radius =
        std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));  // 3 sigma: a wide mask
    const auto blurred = detail::blur_valid(v, valid_, image_.width, image_.height, sigma, radius);
    for (size_t i = 0; i < logc.size(); ++i)
      if (valid_[i]) out_.log_compression[i] = static_cast<float>(blurred[i][0]);
  }
  const float threshold = static_cast<float>(std::log2(options_.compression));
  out_.mask.assign(image_.num_pixels(), 0);
  for (int i = 0; i < image_.num_pixels(); ++i)
    if (valid_[i] && out_.log_compression[i] >= threshold) {
      out_.mask[i] = 1;
      ++rep_->num_masked_pixels;
    }
}

// Mask -> M1 faces: the pixel under the face's uv centroid. Vertices within the margin of the
// domain boundary (pixel distance to the background, 8-neighbour BFS) may not be in a lens.
void LensBuilder::select_faces() {
  std::vector<int> dist(image_.num_pixels(), -1);
  std::vector<int> queue;
  for (int y = 0; y < image_.height; ++y)
    for (int x = 0; x < image_.width; ++x) {
      const int i = image_.index(x, y);
      if (!valid_[i] || x == 0 || y == 0 || x + 1 == image_.width || y + 1 == image_.height) {
        dist[i] = 0;
        queue.push_back(i);
      }
    }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int i = queue[head], x = i % image_.width, y = i / image_.width;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= image_.width || yy >= image_.height) continue;
        const int j = image_.index(xx, yy);
        if (dist[j] >= 0) continue;
        dist[j] = dist[i] + 1;
        queue.push_back(j);
      }
  }
  std::vector<char> near(nv_, 0);
  for (int v = 0; v < nv_; ++v) near[v] = dist[pixel_of(uv_[v])] < options_.margin_px + 1.0;
  for (int b : domain_.cut.boundary) near[b] = 1;
  in_.assign(nf_, 0);
  for (int f = 0; f < nf_; ++f) {
    bool ok = out_.mask[pixel_of((uv_[m_.faces[f][0]] + uv_[m_.faces[f][1]] + uv_[m_.faces[f][2]]) /
                                 3.0)] != 0;
    for (int v : m_.faces[f]) ok &= !near[v];
    in_[f] = ok;
  }
  Timer t_graph;
  graph_ = std::make_unique<FaceGraph>(m_);
  std::vector<std::vector<int>> vertex_faces(nv_);
  for (int f = 0; f < nf_; ++f)
    for (int v : m_.faces[f]) vertex_faces[v].push_back(f);
  const double graph_s = t_graph.seconds();
  Timer t_close;
  close_face_set(m_, *graph_, near, vertex_faces, in_);
  progress("zoom_lens", "mask: " + std::to_string(rep_->num_masked_pixels) +
                            " pixels; face graph " + fmt(graph_s) + " s, closing " +
                            fmt(t_close.seconds()) + " s");
}

// Components of the lens faces, largest 3D area first.
void LensBuilder::find_candidates() {
  std::vector<int> comp(nf_, -1);
  for (int s = 0; s < nf_; ++s) {
    if (!in_[s] || comp[s] >= 0) continue;
    std::vector<int> stack{s}, members;
    comp[s] = static_cast<int>(components_.size());
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int o = graph_->across[f][k];
        if (o >= 0 && in_[o] && comp[o] < 0) {
          comp[o] = comp[s];
          stack.push_back(o);
        }
      }
    }
    std::sort(members.begin(), members.end());
    components_.push_back(std::move(members));
  }
  rep_->num_candidates = static_cast<int>(components_.size());
  std::stable_sort(components_.begin(), components_.end(),
                   [&](const auto& a, const auto& b) { return area_of(a) > area_of(b); });
}

void LensBuilder::decompose_lenses() {
  out_.regions = regions_;
  out_.lens_of_face.assign(nf_, -1);
  for (const auto& fs : components_) {
    if (static_cast<int>(out_.lenses.size()) >= options_.max_lenses) break;
    const double af = area_of(fs) / total3_;
    if (af < options_.min_area_fraction) break;
    decompose_lens(fs, af);
  }
}

// One candidate: its submesh, which must be a disk, flattened and run through decompose_flat
// with the parent's options (its own parameterization method, image size and smallest region,
// no lens of its own). False (and a warning) when it is not used.
bool LensBuilder::decompose_lens(const std::vector<int>& fs, double af) {
  const int index = static_cast<int>(out_.lenses.size());
  ZoomLensResult::Lens lens;
  std::vector<int> m1_vertex;
  std::vector<int> local(nv_, -1);
  for (int f : fs) {
    Face t;
    for (int k = 0; k < 3; ++k) {
      int& l = local[m_.faces[f][k]];
      if (l < 0) {
        l = static_cast<int>(m1_vertex.size());
        m1_vertex.push_back(m_.faces[f][k]);
        lens.mesh.positions.push_back(m_.positions[m_.faces[f][k]]);
      }
      t[k] = l;
    }
    lens.mesh.faces.push_back(t);
    lens.m1_face.push_back(f);
  }
  const Topology topo = analyze_topology(lens.mesh);
  if (topo.num_components != 1 || !topo.is_manifold() || topo.euler_characteristic != 1 ||
      topo.num_boundary_loops != 1) {
    rep_->warnings.push_back(
        coded_warning("zoom.lens-not-disk",
                      "lens candidate of " + std::to_string(fs.size()) +
                          " faces is not a disk (chi " + std::to_string(topo.euler_characteristic) +
                          ", " + std::to_string(topo.num_boundary_loops) +
                          " loops): skipped, that compressed part gets no regions of its own",
                      "See stretch.png (--dump-dir); --augment-cut 4 may spread the compression"));
    return false;
  }
  ZoomLensInfo info;
  info.num_faces = static_cast<int>(fs.size());
  info.area_fraction = af;
  double au = 0.0;
  for (int f : fs) au += auv_[f];
  info.uv_area_fraction = au / total_uv_;
  info.compression =
      info.uv_area_fraction > 0.0 ? af / info.uv_area_fraction * rep_->median_ratio : 0.0;
  DecomposeOptions lo = parent_;
  lo.zoom.compression = 0.0;  // no lens inside a lens
  lo.dump_dir.clear();
  lo.observer = nullptr;
  lo.param.method = options_.param_method == ParamMethod::abf &&
                            static_cast<int>(fs.size()) > options_.abf_max_faces
                        ? options_.large_param_method
                        : options_.param_method;
  lo.image.image_size = std::min(parent_.image.image_size, options_.image_size);
  // The smallest lens region keeps the 3D area of the smallest global region.
  lo.quantize.min_region_area_fraction =
      std::min(0.45, parent_.quantize.min_region_area_fraction / af);
  std::unique_ptr<FlatDomain> flat_domain;
  try {
    CutMesh cut = cut_to_disk(lens.mesh, lo.cut);
    ParameterizeReport prep;
    Parameterization param = parameterize(cut, lo.param, &prep);
    progress("zoom_lens", "lens of " + std::to_string(fs.size()) + " faces: " + prep.brief());
    info.param_brief = prep.brief();
    flat_domain =
        std::make_unique<FlatDomain>(std::move(cut), std::move(param), bbox_diagonal(lens.mesh));
    DecomposeReport lens_rep;
    FlatDecomposition flat = decompose_flat(*flat_domain, lo, lens_rep, nullptr, "zoom_lens");
    lens.image = std::move(flat.image);
    lens.regions = std::move(flat.regions);
    lens.network = std::move(flat.network);
  } catch (const Error& e) {
    rep_->warnings.push_back(coded_warning("zoom.lens-dropped",
                                           "lens of " + std::to_string(fs.size()) +
                                               " faces dropped (" + e.what() +
                                               "): that compressed part gets no regions of its own",
                                           "Compare with --zoom-lens 0"));
    return false;
  }
  info.num_regions = lens.regions.num_regions;
  if (info.num_regions < 2) {
    // One region: the lens has nothing the global image missed; its loop would only add
    // constraints. The faces stay with the global regions.
    // Not a risk: the global regions already describe that part.
    progress("zoom_lens",
             "lens of " + std::to_string(fs.size()) + " faces has one region: not used");
    return false;
  }
  Built b{{}, std::move(m1_vertex), std::move(*flat_domain)};
  for (int v : b.domain.cut.boundary) b.loop.push_back(b.m1_vertex[v]);
  info.num_loop_vertices = static_cast<int>(b.loop.size());
  for (int f : fs) out_.lens_of_face[f] = index;
  rep_->lenses.push_back(info);
  out_.lenses.push_back(std::move(lens));
  built_.push_back(std::move(b));
  return true;
}

// Global curves with the lens pixels as regions of their own (ids R + k).
void LensBuilder::global_curves() {
  nl_ = static_cast<int>(out_.lenses.size());
  R_ = regions_.num_regions;
  mark_lens_pixels();
  out_.regions.num_regions = R_ + nl_;
  net_ = extract_edge_curves(out_.regions, image_, domain_.cut, uv_, parent_.curves,
                             &out_.curves_report);
}

// Conservative: every pixel that a lens face's uv bounding box touches (a sliver face holds no
// pixel centre but the loop runs along it), then grown by one pixel, so the global curves keep
// off the loop except where they end on it.
void LensBuilder::mark_lens_pixels() {
  RegionMap& g = out_.regions;
  for (int f = 0; f < nf_; ++f) {
    if (out_.lens_of_face[f] < 0) continue;
    Vec2 lo = uv_[m_.faces[f][0]], hi = lo;
    for (int v : m_.faces[f]) {
      lo = lo.cwiseMin(uv_[v]);
      hi = hi.cwiseMax(uv_[v]);
    }
    const Vec2 p0 = image_.uv_to_pixel(lo), p1 = image_.uv_to_pixel(hi);
    const int x0 = std::max(0, static_cast<int>(std::floor(p0.x())));
    const int y0 = std::max(0, static_cast<int>(std::floor(p0.y())));
    const int x1 = std::min(image_.width - 1, static_cast<int>(std::floor(p1.x())));
    const int y1 = std::min(image_.height - 1, static_cast<int>(std::floor(p1.y())));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (valid_[image_.index(x, y)]) g.label[image_.index(x, y)] = R_ + out_.lens_of_face[f];
  }
  std::vector<int> next = g.label;
  for (int y = 0; y < image_.height; ++y)
    for (int x = 0; x < image_.width; ++x) {
      const int i = image_.index(x, y);
      if (!valid_[i] || lens_id(g.label[i]) >= 0) continue;
      for (int d = 0; d < 8; ++d) {
        const int xx = x + kDx[d], yy = y + kDy[d];
        if (xx < 0 || yy < 0 || xx >= image_.width || yy >= image_.height) continue;
        const int l = g.label[image_.index(xx, yy)];
        if (lens_id(l) >= 0) {
          next[i] = l;
          break;
        }
      }
    }
  g.label = std::move(next);
}

// Region ids of the lenses' own regions follow the lens ids.
void LensBuilder::assign_lens_regions() {
  RegionMap& g = out_.regions;
  lens_region_base_.assign(nl_, 0);
  int next_region = R_ + nl_;
  for (int k = 0; k < nl_; ++k) {
    lens_region_base_[k] = next_region;
    next_region += out_.lenses[k].regions.num_regions;
  }
  for (int k = 0; k < nl_; ++k)
    for (size_t lf = 0; lf < out_.lenses[k].m1_face.size(); ++lf)
      g.face_region[out_.lenses[k].m1_face[lf]] =
          lens_region_base_[k] + out_.lenses[k].regions.face_region[lf];
  g.num_regions = next_region;
}

void LensBuilder::loop_polygons() {
  loop_index_.assign(nl_, {});
  loop_nodes_.assign(nl_, {});
  for (int k = 0; k < nl_; ++k) {
    std::vector<Vec2> p;
    for (size_t i = 0; i < built_[k].loop.size(); ++i) {
      p.push_back(uv_[built_[k].loop[i]]);
      loop_index_[k][built_[k].loop[i]] = static_cast<int>(i);
    }
    polygons_.emplace_back(std::move(p));
  }
}

// Nodes on the lens loops, shared by the global and the lens curves.
int LensBuilder::loop_node(int k, int pos) {
  auto it = loop_nodes_[k].find(pos);
  if (it != loop_nodes_[k].end()) return it->second;
  CurveNode n;
  n.kind = NodeKind::Junction;
  n.cut_vertex = built_[k].loop[pos];
  n.uv = uv_[n.cut_vertex];
  merged_.nodes.push_back(n);
  const int id = static_cast<int>(merged_.nodes.size()) - 1;
  loop_nodes_[k][pos] = id;
  return id;
}

// The global curves, the lenses' raster outlines left out; curves that ended on a lens are
// trimmed to its loop and end on the nearest visible loop vertex.
void LensBuilder::attach_global_curves() {
  // Global nodes on a lens: the junctions that a lens-region curve ends at.
  std::vector<int> node_lens(net_.nodes.size(), -1);
  for (const EdgeCurve& c : net_.curves) {
    const int k = std::max(lens_id(c.regions[0]), lens_id(c.regions[1]));
    if (k < 0) continue;
    if (c.from >= 0) node_lens[c.from] = k;
    if (c.to >= 0) node_lens[c.to] = k;
  }
  for (const EdgeCurve& c : net_.curves) {
    if (lens_id(c.regions[0]) >= 0 || lens_id(c.regions[1]) >= 0) continue;  // the raster outline
    EdgeCurve e = c;
    bool drop = false;
    int attached = 0;
    for (int end = 0; end < 2 && !drop; ++end) {
      const int node = end == 0 ? e.from : e.to;
      if (node < 0 || node_lens[node] < 0) continue;
      if (e.kind != CurveKind::RegionBoundary || net_.nodes[node].kind != NodeKind::Junction) {
        drop = true;  // cannot happen with the margin; do not guess
        break;
      }
      const int k = node_lens[node];
      if (end == 1) std::reverse(e.uv.begin(), e.uv.end());
      // Trim the points the exact loop leaves inside the lens, then end on its nearest vertex.
      size_t keep = 1;  // index of the first point kept (0 is the node)
      while (keep < e.uv.size() - 1 && polygons_[k].inside(e.uv[keep])) ++keep;
      std::vector<Vec2> pts(e.uv.begin() + static_cast<long>(keep), e.uv.end());
      const int pos = polygons_[k].nearest_visible(e.uv[keep < e.uv.size() - 1 ? keep : 0]);
      const int id = loop_node(k, pos);
      pts.insert(pts.begin(), merged_.nodes[id].uv);
      e.uv = std::move(pts);
      if (end == 1) std::reverse(e.uv.begin(), e.uv.end());
      (end == 0 ? e.from : e.to) = id;
      ++attached;
      ++rep_->lenses[k].num_global_curves_attached;
    }
    if (drop) {
      rep_->warnings.push_back(coded_warning(
          "zoom.curve-dropped",
          "a global curve ending on a lens could not be attached and was dropped: two regions "
          "may merge there",
          "Compare with --zoom-lens 0"));
      continue;
    }
    // A curve may skim a lens between its ends (the raster outline and the loop differ by up to a
    // pixel): its points inside a loop go, so its segments do not cross the loop.
    if (e.kind == CurveKind::RegionBoundary && e.uv.size() > 2) {
      std::vector<Vec2> kept{e.uv.front()};
      for (size_t i = 1; i + 1 < e.uv.size(); ++i) {
        bool inside = false;
        for (const LoopPolygon& poly : polygons_) inside |= poly.inside(e.uv[i]);
        if (!inside) kept.push_back(e.uv[i]);
      }
      kept.push_back(e.uv.back());
      e.uv = std::move(kept);
    }
    if (attached > 0 && (e.uv.size() < 3 || (e.from == e.to && e.uv.size() < 4))) continue;
    merged_.curves.push_back(std::move(e));
  }
}

// Lens k's region curves, mapped into the global uv through their M1 faces.
void LensBuilder::add_lens_curves(int k) {
  const ZoomLensResult::Lens& lens = out_.lenses[k];
  const Built& b = built_[k];
  const InverseMap& lens_inverse = b.domain.inverse;
  auto to_global = [&](const Vec2& p) {
    const SurfacePoint s = lens_inverse.locate(p);
    const Face& t = m_.faces[lens.m1_face[s.face]];
    return Vec2(s.barycentric[0] * uv_[t[0]] + s.barycentric[1] * uv_[t[1]] +
                s.barycentric[2] * uv_[t[2]]);
  };
  std::vector<int> junction(lens.network.nodes.size(), -1);
  auto node_of = [&](int n) {
    if (n < 0) return -1;
    const CurveNode& ln = lens.network.nodes[n];
    if (ln.cut_vertex >= 0) {
      if (ln.cut_vertex >= static_cast<int>(b.m1_vertex.size()))
        throw ProcessingError("zoom lens: a lens node names vertex " +
                              std::to_string(ln.cut_vertex) + " of a " +
                              std::to_string(b.m1_vertex.size()) + "-vertex lens");
      auto it = loop_index_[k].find(b.m1_vertex[static_cast<size_t>(ln.cut_vertex)]);
      if (it == loop_index_[k].end())
        throw ProcessingError("zoom lens: a lens boundary node is not on the lens loop");
      return loop_node(k, it->second);
    }
    if (junction[n] < 0) {
      CurveNode j = ln;
      j.uv = to_global(ln.uv);
      merged_.nodes.push_back(j);
      junction[n] = static_cast<int>(merged_.nodes.size()) - 1;
    }
    return junction[n];
  };
  for (const EdgeCurve& c : lens.network.curves) {
    if (c.kind != CurveKind::RegionBoundary) continue;  // the lens outline: the loop below
    EdgeCurve e;
    e.kind = CurveKind::RegionBoundary;
    e.from = node_of(c.from);
    e.to = node_of(c.to);
    for (int s = 0; s < 2; ++s)
      e.regions[s] = c.regions[s] >= 0 ? lens_region_base_[k] + c.regions[s] : -1;
    for (const Vec2& p : c.uv) e.uv.push_back(to_global(p));
    if (e.from >= 0) e.uv.front() = merged_.nodes[e.from].uv;
    if (e.to >= 0) e.uv.back() = merged_.nodes[e.to].uv;
    if (e.from < 0) e.uv.back() = e.uv.front();  // closed
    // Points mapped from faces along the loop can land a hair outside it (the straight uv
    // segment between two mapped points is not the mapped segment): they go.
    std::vector<Vec2> kept{e.uv.front()};
    for (size_t i = 1; i + 1 < e.uv.size(); ++i)
      if (polygons_[k].inside(e.uv[i])) kept.push_back(e.uv[i]);
    kept.push_back(e.uv.back());
    e.uv = std::move(kept);
    if (e.uv.size() < 2 || (e.from < 0 && e.uv.size() < 4)) continue;
    merged_.curves.push_back(std::move(e));
    ++rep_->lenses[k].num_lens_curves;
  }
}

// Lens k's loop, split at its nodes; all points are M1 vertices. Left: the lens, right: the rest.
void LensBuilder::add_loop_pieces(int k) {
  const RegionMap& g = out_.regions;
  const std::vector<int>& loop = built_[k].loop;
  const int n = static_cast<int>(loop.size());
  // The lens face on the left of each loop edge and the face across it.
  std::unordered_map<std::uint64_t, std::array<int, 2>> loop_sides;
  for (int f : out_.lenses[k].m1_face)
    for (int c = 0; c < 3; ++c) {
      const int o = graph_->across[f][c];
      if (o >= 0 && out_.lens_of_face[o] == k) continue;
      loop_sides[detail::directed_edge_key(m_.faces[f][c], m_.faces[f][(c + 1) % 3])] = {f, o};
    }
  auto sides = [&](int i) {
    const int a = loop[i], b = loop[(i + 1) % n];
    std::array<int, 2> r{-1, -1};
    auto it = loop_sides.find(detail::directed_edge_key(a, b));
    if (it != loop_sides.end()) {
      r[0] = g.face_region[it->second[0]];
      if (it->second[1] >= 0) r[1] = g.face_region[it->second[1]];
    }
    return r;
  };
  auto winner = [](const std::map<int, int>& votes) {
    int best = -1, count = -1;
    for (const auto& [region, c] : votes)
      if (c > count) best = region, count = c;
    return best;
  };
  auto piece = [&](int start, int len, int from, int to) {
    EdgeCurve e;
    e.kind = CurveKind::RegionBoundary;
    e.from = from;
    e.to = to;
    // The regions on each side by a vote over the piece's edges (the edges next to a node can
    // belong to the neighbouring region: the node is a snapped raster junction).
    std::map<int, int> left_votes, right_votes;
    for (int i = 0; i < len; ++i) {
      const std::array<int, 2> r = sides((start + i) % n);
      ++left_votes[r[0]];
      ++right_votes[r[1]];
    }
    e.regions = {winner(left_votes), winner(right_votes)};
    for (int i = 0; i <= len; ++i) {
      const int v = loop[(start + i) % n];
      e.cut_vertices.push_back(v);
      e.uv.push_back(uv_[v]);
    }
    merged_.curves.push_back(std::move(e));
    ++rep_->lenses[k].num_loop_curves;
  };
  if (loop_nodes_[k].empty()) {
    piece(0, n, -1, -1);
    return;
  }
  std::vector<std::pair<int, int>> at(loop_nodes_[k].begin(), loop_nodes_[k].end());
  for (size_t i = 0; i < at.size(); ++i) {
    const auto [p0, n0] = at[i];
    const auto [p1, n1] = at[(i + 1) % at.size()];
    const int len = at.size() == 1 ? n : (p1 - p0 + n) % n;
    piece(p0, len, n0, n1);
  }
}

// ZoomLensOptions::Fault::malformed_curve: the last loop piece keeps its first point only, a
// curve simplify_curves rejects (fewer than 2 points).
void LensBuilder::break_a_loop_piece() {
  for (auto it = merged_.curves.rbegin(); it != merged_.curves.rend(); ++it)
    if (it->kind == CurveKind::RegionBoundary && !it->cut_vertices.empty()) {
      it->uv.resize(1);
      it->cut_vertices.resize(1);
      return;
    }
}

}  // namespace

ZoomLensResult apply_zoom_lens(const FlatDomain& domain, const ShapeImage& image,
                               const RegionMap& regions, const DecomposeOptions& options,
                               ZoomLensReport* report) {
  options.zoom.validate();
  Timer timer;
  const int nf = domain.cut.mesh.num_faces(), nv = domain.cut.mesh.num_vertices();
  if (static_cast<int>(domain.param.uv.size()) != nv ||
      static_cast<int>(regions.face_region.size()) != nf || regions.width != image.width ||
      regions.height != image.height)
    throw InvalidInput("zoom lens: sizes of the cut mesh, uv, image and regions disagree");
  ZoomLensReport rep;
  ZoomLensResult out = LensBuilder(domain, image, regions, options).run(rep);
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return out;
}

}  // namespace semireg::domain
