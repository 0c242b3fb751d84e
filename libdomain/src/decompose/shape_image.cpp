// Stage 3 (paper §3.1): the shape image of p(M1), the inverse map p^-1 with the boundary map pi,
// and the param.png / shape.png dump panels.
#include "semireg/domain/decompose/shape_image.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "core/helpers.hpp"
#include "decompose/uv_cells.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/memory_budget.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain {

namespace {

constexpr double kBaryTolerance = 1e-9;  // point-in-triangle slack, in barycentric units
constexpr double kPi = 3.14159265358979323846;

using detail::cross2;

double point_box_distance2(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return dx * dx + dy * dy;
}

constexpr std::uint64_t kDecompositionBytesPerPixel = 210;

// A uniform grid of cells over a box, each holding a list of item ids (CSR layout).
struct Grid {
  Vec2 lo = Vec2::Zero();
  double cell = 1.0;
  int nx = 1, ny = 1;
  std::vector<int> start;  // nx*ny + 1
  std::vector<int> items;

  void setup(const Vec2& box_lo, const Vec2& box_hi, double num_cells_wanted) {
    lo = box_lo;
    const Vec2 size = (box_hi - box_lo).cwiseMax(Vec2(1e-12, 1e-12));
    const double target = std::clamp(num_cells_wanted, 1.0, 4.0e6);
    cell = std::sqrt(size.x() * size.y() / target);
    cell = std::max({cell, size.x() / 4096.0, size.y() / 4096.0});
    nx = std::max(1, static_cast<int>(std::ceil(size.x() / cell)));
    ny = std::max(1, static_cast<int>(std::ceil(size.y() / cell)));
  }
  int cx(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - lo.x()) / cell)), 0, nx - 1);
  }
  int cy(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - lo.y()) / cell)), 0, ny - 1);
  }
  // Fill from per-item cell spans: cover(id, emit) calls emit(j, i0, i1) for the cells
  // (i0..i1, j) item id overlaps. In item order, so every cell list is sorted: deterministic.
  // `what` names the grid in the memory check before the item lists are allocated.
  template <class Cover>
  void fill(int num_items, const Cover& cover, const char* what) {
    std::vector<std::int64_t> count(static_cast<size_t>(nx) * ny + 1, 0);
    for (int id = 0; id < num_items; ++id)
      cover(id, [&](int j, int i0, int i1) {
        for (int i = i0; i <= i1; ++i) ++count[static_cast<size_t>(j) * nx + i + 1];
      });
    for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
    const std::int64_t total = count.back();
    check_memory(static_cast<std::uint64_t>(total) * 4, what,
                 std::to_string(total) + " cell entries of " + std::to_string(num_items) + " items",
                 "simplify the input or split its largest polygons");
    if (total > std::numeric_limits<int>::max())
      throw ProcessingError(std::string(what) + ": " + std::to_string(total) +
                            " cell entries, more than the grid can index");
    start.assign(count.begin(), count.end());
    items.resize(static_cast<size_t>(total));
    std::vector<int> pos(start.begin(), start.end() - 1);
    for (int id = 0; id < num_items; ++id)
      cover(id, [&](int j, int i0, int i1) {
        for (int i = i0; i <= i1; ++i) items[pos[static_cast<size_t>(j) * nx + i]++] = id;
      });
  }
  // Every cell of the item's box.
  auto box_cover(const std::vector<std::pair<Vec2, Vec2>>& boxes) const {
    return [this, &boxes](int id, const auto& emit) {
      const auto& b = boxes[static_cast<size_t>(id)];
      for (int j = cy(b.first.y()); j <= cy(b.second.y()); ++j)
        emit(j, cx(b.first.x()), cx(b.second.x()));
    };
  }
  template <class Emit>
  void cover_triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Emit& emit) const {
    detail::for_triangle_cells(
        a, b, c, lo, Vec2(cell, cell), ny, [this](double x) { return cx(x); },
        [this](double y) { return cy(y); }, emit);
  }
  Vec2 cell_lo(int i, int j) const { return lo + Vec2(i, j) * cell; }
};

}  // namespace

struct InverseMap::Impl {
  std::vector<Vec2> uv;
  std::vector<Vec3> positions;
  std::vector<Face> faces;
  std::vector<int> boundary;
  std::vector<int> boundary_face;    // per boundary edge: the face holding it
  std::vector<int> boundary_corner;  // ... and the corner k with faces[f][k] = boundary[i]
  Vec2 uv_lo = Vec2::Zero(), uv_hi = Vec2::Ones();
  Grid tri_grid, edge_grid;

  // Barycentrics of p in face f; returns the smallest one.
  double bary(int f, const Vec2& p, Vec3* b) const {
    const Vec2& a = uv[faces[f][0]];
    const Vec2& bb = uv[faces[f][1]];
    const Vec2& c = uv[faces[f][2]];
    const double area = cross2(bb - a, c - a);
    if (!(area > 0)) return -std::numeric_limits<double>::infinity();
    const double w1 = cross2(c - bb, p - bb) / area;  // weight of vertex 0
    const double w2 = cross2(a - c, p - c) / area;    // vertex 1
    const double w3 = 1.0 - w1 - w2;                  // vertex 2
    *b = Vec3(w1, w2, w3);
    return std::min({w1, w2, w3});
  }

  Vec2 closest_on_edge(int e, const Vec2& p, double* t) const {
    const Vec2& a = uv[boundary[e]];
    const Vec2& b = uv[boundary[(e + 1) % boundary.size()]];
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    double s = len2 > 0 ? (p - a).dot(d) / len2 : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    *t = s;
    return a + s * d;
  }
};

InverseMap::InverseMap(const CutMesh& cut, const Parameterization& param) {
  auto impl = std::make_shared<Impl>();
  const TriMesh& m = cut.mesh;
  if (param.uv.size() != m.positions.size())
    throw InvalidInput("shape image: " + std::to_string(param.uv.size()) + " uv for " +
                       std::to_string(m.positions.size()) + " cut vertices");
  if (m.faces.empty() || cut.boundary.size() < 3)
    throw InvalidInput("shape image: the cut mesh has no faces or no boundary loop");
  impl->uv = param.uv;
  impl->positions = m.positions;
  impl->faces = m.faces;
  impl->boundary = cut.boundary;
  impl->uv_lo = impl->uv_hi = param.uv[0];
  for (const Vec2& p : param.uv) {
    impl->uv_lo = impl->uv_lo.cwiseMin(p);
    impl->uv_hi = impl->uv_hi.cwiseMax(p);
  }
  // Triangle grid: about one cell per face.
  impl->tri_grid.setup(impl->uv_lo, impl->uv_hi, static_cast<double>(m.faces.size()));
  const Grid& tg = impl->tri_grid;
  impl->tri_grid.fill(
      m.num_faces(),
      [&](int f, const auto& emit) {
        const Face& t = m.faces[static_cast<size_t>(f)];
        tg.cover_triangle(param.uv[t[0]], param.uv[t[1]], param.uv[t[2]], emit);
      },
      "the shape image's triangle grid");
  // Boundary edges: their faces, and a grid over them for pi.
  const int nb = static_cast<int>(cut.boundary.size());
  std::vector<int> next_of(m.num_vertices(), -1);
  for (int i = 0; i < nb; ++i) next_of[cut.boundary[i]] = i;
  impl->boundary_face.assign(nb, -1);
  impl->boundary_corner.assign(nb, -1);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = next_of[m.faces[f][k]];
      if (i >= 0 && cut.boundary[(i + 1) % nb] == m.faces[f][(k + 1) % 3]) {
        impl->boundary_face[i] = f;
        impl->boundary_corner[i] = k;
      }
    }
  for (int i = 0; i < nb; ++i)
    if (impl->boundary_face[i] < 0)
      throw InvalidInput("shape image: boundary edge " + std::to_string(i) +
                         " is not an edge of a face of M1");
  std::vector<std::pair<Vec2, Vec2>> boxes(static_cast<size_t>(nb));
  for (int i = 0; i < nb; ++i) {
    const Vec2& a = param.uv[cut.boundary[i]];
    const Vec2& b = param.uv[cut.boundary[(i + 1) % nb]];
    boxes[i] = {a.cwiseMin(b), a.cwiseMax(b)};
  }
  // 4 sqrt(nb) cells a side: a few edges per cell along the boundary (a boundary of nb edges
  // crosses about 4 sqrt(nb) * pi cells), while a query far outside still visits few rings.
  const double n_side = std::clamp(4.0 * std::sqrt(static_cast<double>(nb)), 4.0, 1024.0);
  impl->edge_grid.setup(impl->uv_lo, impl->uv_hi, n_side * n_side);
  impl->edge_grid.fill(nb, impl->edge_grid.box_cover(boxes), "the shape image's boundary grid");
  impl_ = std::move(impl);
}

int InverseMap::num_faces() const { return static_cast<int>(impl_->faces.size()); }

bool InverseMap::locate_inside(const Vec2& p, SurfacePoint* out) const {
  const Impl& im = *impl_;
  const Grid& g = im.tri_grid;
  const double slack = 1e-12;
  if (!(p.x() >= im.uv_lo.x() - slack && p.y() >= im.uv_lo.y() - slack &&
        p.x() <= im.uv_hi.x() + slack && p.y() <= im.uv_hi.y() + slack))
    return false;  // also rejects NaN
  const int c = g.cy(p.y()) * g.nx + g.cx(p.x());
  int best = -1;
  double best_min = -kBaryTolerance;
  Vec3 best_b = Vec3::Zero(), b = Vec3::Zero();
  for (int k = g.start[c]; k < g.start[c + 1]; ++k) {
    const int f = g.items[k];
    const double mn = im.bary(f, p, &b);
    if (mn >= best_min) {
      best = f;
      best_min = mn;
      best_b = b;
      if (mn >= 0) break;  // inside (or on an edge): done
    }
  }
  if (best < 0) return false;
  out->face = best;
  out->barycentric = best_b;
  out->position = position(best, best_b);
  out->on_boundary_map = false;
  return true;
}

Vec2 InverseMap::closest_boundary_point(const Vec2& p, int* edge, double* t) const {
  const Impl& im = *impl_;
  const Grid& g = im.edge_grid;
  const int ci = g.cx(p.x()), cj = g.cy(p.y());
  double best_d2 = std::numeric_limits<double>::infinity();
  int best_e = -1;
  double best_t = 0.0;
  Vec2 best_q = Vec2::Zero();
  auto visit = [&](int i, int j) {
    const int c = j * g.nx + i;
    for (int k = g.start[c]; k < g.start[c + 1]; ++k) {
      const int e = g.items[k];
      double s;
      const Vec2 q = im.closest_on_edge(e, p, &s);
      const double d2 = (q - p).squaredNorm();
      if (d2 < best_d2 || (d2 == best_d2 && e < best_e)) {
        best_d2 = d2;
        best_e = e;
        best_t = s;
        best_q = q;
      }
    }
  };
  const Vec2 grid_hi = g.lo + Vec2(g.nx, g.ny) * g.cell;
  for (int r = 0;; ++r) {
    const int i0 = std::max(ci - r, 0), i1 = std::min(ci + r, g.nx - 1);
    const int j0 = std::max(cj - r, 0), j1 = std::min(cj + r, g.ny - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (std::max(std::abs(i - ci), std::abs(j - cj)) == r) visit(i, j);
    // Lower bound on the distance to any cell outside the block [i0, i1] x [j0, j1].
    double bound2 = std::numeric_limits<double>::infinity();
    const Vec2 blo = g.cell_lo(i0, j0), bhi = g.cell_lo(i1 + 1, j1 + 1);
    if (i0 > 0) bound2 = std::min(bound2, point_box_distance2(p, g.lo, Vec2(blo.x(), grid_hi.y())));
    if (i1 < g.nx - 1)
      bound2 = std::min(bound2, point_box_distance2(p, Vec2(bhi.x(), g.lo.y()), grid_hi));
    if (j0 > 0)
      bound2 =
          std::min(bound2, point_box_distance2(p, Vec2(blo.x(), g.lo.y()), Vec2(bhi.x(), blo.y())));
    if (j1 < g.ny - 1)
      bound2 = std::min(bound2,
                        point_box_distance2(p, Vec2(blo.x(), bhi.y()), Vec2(bhi.x(), grid_hi.y())));
    if (best_d2 <= bound2 || !std::isfinite(bound2)) break;
  }
  if (edge) *edge = best_e;
  if (t) *t = best_t;
  return best_q;
}

SurfacePoint InverseMap::locate(const Vec2& uv) const {
  SurfacePoint sp;
  if (locate_inside(uv, &sp)) return sp;
  const Impl& im = *impl_;
  // pi: the closest point of dD, then onto M1 along that boundary edge.
  Vec2 q = uv;
  if (!std::isfinite(q.x()) || !std::isfinite(q.y())) q = im.uv_lo;
  int e = 0;
  double t = 0.0;
  closest_boundary_point(q, &e, &t);
  const int f = im.boundary_face[e], k = im.boundary_corner[e];
  sp.face = f;
  sp.barycentric = Vec3::Zero();
  sp.barycentric[k] = 1.0 - t;
  sp.barycentric[(k + 1) % 3] = t;
  sp.position = position(f, sp.barycentric);
  sp.on_boundary_map = true;
  return sp;
}

SurfacePoint InverseMap::locate_pixel(const ShapeImage& image, int x, int y) const {
  const int idx = image.index(x, y);
  SurfacePoint sp;
  sp.face = image.face[idx];
  const auto& b = image.bary[idx];
  sp.barycentric = Vec3(1.0 - b[0] - b[1], b[0], b[1]);
  sp.position = position(sp.face, sp.barycentric);
  return sp;
}

Vec2 InverseMap::uv_of_vertex(int cut_vertex) const { return impl_->uv[cut_vertex]; }

Vec2 InverseMap::uv_of(const SurfacePoint& point) const {
  const Face& t = impl_->faces[point.face];
  return point.barycentric[0] * impl_->uv[t[0]] + point.barycentric[1] * impl_->uv[t[1]] +
         point.barycentric[2] * impl_->uv[t[2]];
}

Vec3 InverseMap::position(int face, const Vec3& b) const {
  const Face& t = impl_->faces[face];
  return b[0] * impl_->positions[t[0]] + b[1] * impl_->positions[t[1]] +
         b[2] * impl_->positions[t[2]];
}

// --- descriptors

std::vector<Vec3> cut_vertex_normals(const CutMesh& cut) {
  const TriMesh& m = cut.mesh;
  const int ni = std::max(cut.num_input_vertices,
                          cut.input_vertex.empty() ? 0
                                                   : 1 + *std::max_element(cut.input_vertex.begin(),
                                                                           cut.input_vertex.end()));
  std::vector<Vec3> acc(ni, Vec3::Zero());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Face& t = m.faces[f];
    const Vec3 n = face_normal(m, f);
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = m.positions[t[(k + 1) % 3]] - m.positions[t[k]];
      const Vec3 e2 = m.positions[t[(k + 2) % 3]] - m.positions[t[k]];
      const double d = e1.norm() * e2.norm();
      const double angle = d > 0 ? std::acos(std::clamp(e1.dot(e2) / d, -1.0, 1.0)) : 0.0;
      acc[cut.input_vertex[t[k]]] += angle * n;
    }
  }
  std::vector<Vec3> out(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec3& a = acc[cut.input_vertex[v]];
    const double len = a.norm();
    out[v] = len > 0 ? Vec3(a / len) : Vec3(0, 0, 1);
  }
  return out;
}

std::vector<double> cut_vertex_mean_curvature(const CutMesh& cut) {
  const TriMesh& m = cut.mesh;
  int ni = cut.num_input_vertices;
  for (int v : cut.input_vertex) ni = std::max(ni, v + 1);
  std::vector<Vec3> lap(ni, Vec3::Zero());
  std::vector<double> area(ni, 0.0);
  std::vector<char> on_boundary(ni, 0);
  const int nb = cut.num_boundary_edges();
  for (int i = 0; i < nb; ++i)
    if (cut.boundary_seam[i] < 0) {
      const auto e = cut.boundary_edge(i);
      on_boundary[cut.input_vertex[e[0]]] = on_boundary[cut.input_vertex[e[1]]] = 1;
    }
  for (int f = 0; f < m.num_faces(); ++f) {
    const Face& t = m.faces[f];
    const Vec3 p[3] = {m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
    const int iv[3] = {cut.input_vertex[t[0]], cut.input_vertex[t[1]], cut.input_vertex[t[2]]};
    const double a2 = (p[1] - p[0]).cross(p[2] - p[0]).norm();  // twice the area
    if (!(a2 > 0)) continue;
    double cot[3];
    bool obtuse = false;
    int obtuse_at = -1;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      cot[k] = e1.dot(e2) / a2;  // cot of the angle at corner k
      if (e1.dot(e2) < 0) {
        obtuse = true;
        obtuse_at = k;
      }
    }
    for (int k = 0; k < 3; ++k) {
      // edge opposite corner k joins (k+1, k+2)
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const Vec3 d = p[j] - p[i];
      lap[iv[i]] += 0.5 * cot[k] * d;
      lap[iv[j]] -= 0.5 * cot[k] * d;
    }
    // Mixed Voronoi area (Meyer, Desbrun, Schroeder, Barr 2003).
    const double tri_area = 0.5 * a2;
    for (int k = 0; k < 3; ++k) {
      double ak;
      if (!obtuse) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        ak = 0.125 * ((p[i] - p[k]).squaredNorm() * cot[j] + (p[j] - p[k]).squaredNorm() * cot[i]);
      } else {
        ak = obtuse_at == k ? 0.5 * tri_area : 0.25 * tri_area;
      }
      area[iv[k]] += ak;
    }
  }
  // Normals on input vertices (the same angle-weighted normal as the shape image uses).
  const std::vector<Vec3> cut_normals = cut_vertex_normals(cut);
  std::vector<Vec3> normal(ni, Vec3::Zero());
  for (int v = 0; v < m.num_vertices(); ++v) normal[cut.input_vertex[v]] = cut_normals[v];
  std::vector<double> h(ni, 0.0);
  for (int v = 0; v < ni; ++v)
    if (area[v] > 0 && !on_boundary[v]) h[v] = -0.5 * lap[v].dot(normal[v]) / area[v];
  // Real-boundary vertices: the mean of their interior neighbours.
  std::vector<double> sum(ni, 0.0);
  std::vector<int> cnt(ni, 0);
  for (const Face& t : m.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = cut.input_vertex[t[k]], b = cut.input_vertex[t[(k + 1) % 3]];
      if (on_boundary[a] && !on_boundary[b]) sum[a] += h[b], ++cnt[a];
      if (on_boundary[b] && !on_boundary[a]) sum[b] += h[a], ++cnt[b];
    }
  for (int v = 0; v < ni; ++v)
    if (on_boundary[v]) h[v] = cnt[v] > 0 ? sum[v] / cnt[v] : 0.0;
  std::vector<double> out(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    out[v] = h[cut.input_vertex[v]];
    if (!std::isfinite(out[v])) out[v] = 0.0;
  }
  return out;
}

// --- the image

std::string to_string(ShapeDescriptor shape) {
  return shape == ShapeDescriptor::normal ? "normal" : "curvature";
}

ShapeDescriptor parse_shape_descriptor(const std::string& name) {
  if (name == "normal") return ShapeDescriptor::normal;
  if (name == "curvature") return ShapeDescriptor::curvature;
  throw InvalidOptions("--shape: unknown descriptor '" + name + "' (accepted: normal, curvature)");
}

void ShapeImageOptions::validate() const {
  if (image_size < 8 || image_size > 16384)
    throw InvalidOptions("shape image: image_size = " + std::to_string(image_size) +
                         ": must be in [8, 16384]");
  if (!(curvature_percentile > 0.0 && curvature_percentile <= 1.0))
    throw InvalidOptions("shape image: curvature_percentile = " +
                         std::to_string(curvature_percentile) + ": must be in (0, 1]");
}

std::string ShapeImageReport::brief() const {
  std::ostringstream s;
  s << "shape image " << width << "x" << height << ": " << num_foreground << " foreground pixels, "
    << num_faces_hit << " faces hit, " << seconds << " s";
  return s.str();
}

ShapeImage render_shape_image(const CutMesh& cut, const Parameterization& param,
                              const ShapeImageOptions& options, ShapeImageReport* report) {
  options.validate();
  const Timer timer;
  const InverseMap map(cut, param);
  const TriMesh& m = cut.mesh;
  Vec2 hi = param.uv[0];
  for (const Vec2& p : param.uv) hi = hi.cwiseMax(p);
  const double longest = std::max(hi.x(), hi.y());
  if (!(longest > 0)) throw InvalidInput("shape image: the parameterization has no extent");

  ShapeImage img;
  img.uv_min = Vec2::Zero();
  img.uv_per_pixel = longest / options.image_size;
  img.width = std::max(1, static_cast<int>(std::ceil(hi.x() / img.uv_per_pixel - 1e-9)));
  img.height = std::max(1, static_cast<int>(std::ceil(hi.y() / img.uv_per_pixel - 1e-9)));
  const size_t np = static_cast<size_t>(img.width) * img.height;
  // The image itself is 24 B a pixel; the decomposition stages after it (quantization, blur,
  // regions, curves) bring the peak to about 200 B a pixel: measured on bunny00, 512 -> 1024 ->
  // 2048 pixels a side, 79 -> 239 -> 874 MB peak RSS (+203, +202 B per added pixel).
  check_memory(static_cast<std::uint64_t>(np) * kDecompositionBytesPerPixel, "the shape image",
               std::to_string(img.width) + " x " + std::to_string(img.height) +
                   " pixels, about 210 bytes each through the decomposition",
               "lower --image-size");
  img.values.assign(np, {0.f, 0.f, 0.f});
  img.face.assign(np, -1);
  img.bary.assign(np, {0.f, 0.f});

  ShapeImageReport rep;
  std::vector<Vec3> normals;
  std::vector<double> curvature;
  double h_ref = 1.0;
  if (options.shape == ShapeDescriptor::normal) {
    normals = cut_vertex_normals(cut);
  } else {
    curvature = cut_vertex_mean_curvature(cut);
    std::vector<double> mags(curvature.size());
    for (size_t v = 0; v < curvature.size(); ++v) mags[v] = std::abs(curvature[v]);
    const size_t q = std::min(
        mags.size() - 1, static_cast<size_t>(options.curvature_percentile * (mags.size() - 1)));
    std::nth_element(mags.begin(), mags.begin() + q, mags.end());
    h_ref = mags[q];
    if (!(h_ref > 0)) h_ref = 1.0;  // a flat mesh: every t is 0 anyway
    rep.curvature_reference = h_ref;
  }

  tbb::parallel_for(tbb::blocked_range<int>(0, img.height), [&](const tbb::blocked_range<int>&
                                                                    rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < img.width; ++x) {
        SurfacePoint sp;
        if (!map.locate_inside(img.pixel_center(x, y), &sp)) continue;
        const int idx = img.index(x, y);
        img.face[idx] = sp.face;
        img.bary[idx] = {static_cast<float>(sp.barycentric[1]),
                         static_cast<float>(sp.barycentric[2])};
        const Face& t = m.faces[sp.face];
        if (options.shape == ShapeDescriptor::normal) {
          Vec3 n = sp.barycentric[0] * normals[t[0]] + sp.barycentric[1] * normals[t[1]] +
                   sp.barycentric[2] * normals[t[2]];
          const double len = n.norm();
          n = len > 0 ? Vec3(n / len) : face_normal(m, sp.face);
          img.values[idx] = {static_cast<float>(n.x()), static_cast<float>(n.y()),
                             static_cast<float>(n.z())};
        } else {
          const double h = sp.barycentric[0] * curvature[t[0]] +
                           sp.barycentric[1] * curvature[t[1]] +
                           sp.barycentric[2] * curvature[t[2]];
          const double a = 0.5 * kPi * std::tanh(h / h_ref);
          img.values[idx] = {static_cast<float>(std::sin(a)), static_cast<float>(std::cos(a)), 0.f};
        }
      }
  });

  rep.width = img.width;
  rep.height = img.height;
  std::vector<char> hit(m.num_faces(), 0);
  for (size_t i = 0; i < np; ++i)
    if (img.face[i] >= 0) {
      ++rep.num_foreground;
      hit[img.face[i]] = 1;
    }
  rep.num_faces_hit = static_cast<int>(std::count(hit.begin(), hit.end(), 1));
  if (rep.num_foreground == 0)
    rep.warnings.push_back(coded_warning(
        "shape.no-pixel", "shape image: no pixel centre lies in p(M1), so the image holds no shape",
        "Try a larger --image-size"));
  rep.seconds = timer.seconds();
  progress("shape image", rep.brief());
  if (report) *report = rep;
  return img;
}

}  // namespace semireg::domain
