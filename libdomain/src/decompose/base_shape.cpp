// Issue 12 item 3: better 3D triangle shapes of the lifted base, feature alignment kept: flips by
// 3D angle quality and vertex moves on the input surface (through p^-1 of the flat domain).
#include "semireg/domain/decompose/base_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/helpers.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/triangulate.hpp"

namespace semireg::domain {
using detail::cross2;

void BaseShapeOptions::validate() const {
  if (!(target_angle_deg >= 0.0 && target_angle_deg < 60.0))
    throw InvalidOptions("base_shape: target_angle_deg = " + detail::fmt(target_angle_deg) +
                         " must be in [0, 60)");
  if (!(repair_angle_deg >= 0.0 && repair_angle_deg < 30.0))
    throw InvalidOptions("base_shape: repair_angle_deg = " + detail::fmt(repair_angle_deg) +
                         " must be in [0, 30)");
  if (max_rounds < 1 || max_rounds > 100)
    throw InvalidOptions("base_shape: max_rounds = " + std::to_string(max_rounds) +
                         " must be in [1, 100]");
}

std::array<int, 7> min_angle_histogram(const TriMesh& m) {
  std::array<int, 7> h{};
  for (const Face& f : m.faces) {
    const double a =
        min_triangle_angle_deg(m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]);
    int bin = 0;
    while (bin + 1 < 7 && a >= kAngleBinLower[bin + 1]) ++bin;
    ++h[bin];
  }
  return h;
}

std::string BaseShapeReport::brief() const {
  std::ostringstream s;
  s << "min angle " << min_angle_before << " -> " << min_angle_after << " deg; " << num_flips
    << " flips, " << num_interior_moves << " interior, " << num_curve_moves << " curve vertex and "
    << num_junction_moves << " junction moves, " << num_collapses << " collapses and " << num_snaps
    << " snaps in " << num_rounds << " rounds; faces below 10 deg "
    << histogram_before[0] + histogram_before[1] + histogram_before[2] << " -> "
    << histogram_after[0] + histogram_after[1] + histogram_after[2] << " (at the vertex kinds";
  for (size_t k = 0; k < small_at.size(); ++k)
    s << " " << kVertexKindNames[k] << " " << small_at[k];
  s << ")";
  return s.str();
}

namespace {

using EdgeKey = std::pair<int, int>;
EdgeKey edge_key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

int corner_of(const Face& f, int v) {
  for (int i = 0; i < 3; ++i)
    if (f[i] == v) return i;
  return -1;
}

// Distance from p to the triangle (a, b, c) (Ericson's closest point, Real-Time Collision
// Detection 5.1.5).
double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

// What a vertex may do: interior and curve vertices and junctions move; the rest stay (the
// reason is kept for the report of what limits the smallest angle).
enum class VertexKind { interior, curve, junction, seam, boundary, corner, other };

// One run of improve_base_shape on one base.
class BaseShaper {
 public:
  BaseShaper(BaseMesh& b, const SurfaceOfUv& surface, const CurveNetwork& curves,
             double curve_tolerance, const BaseShapeOptions& o)
      : b_(b), surface_(surface), curves_(curves), tolerance_(curve_tolerance), opt_(o) {
    for (const CreaseEdge& c : b.mesh.creases) creases_.insert(edge_key(c.v0, c.v1));
    corner_.assign(b.mesh.num_vertices(), 0);
    for (const CornerVertex& c : b.mesh.corners)
      if (c.v >= 0 && c.v < b.mesh.num_vertices()) corner_[c.v] = 1;
    for (size_t c = 0; c < curves.curves.size(); ++c) {
      const EdgeCurve& e = curves.curves[c];
      if (e.kind != CurveKind::RegionBoundary) continue;
      for (size_t i = 0; i < e.uv.size(); ++i)
        curve_point_.emplace(std::make_pair(e.uv[i].x(), e.uv[i].y()),
                             std::make_pair(static_cast<int>(c), static_cast<int>(i)));
    }
  }

  void run(BaseShapeReport& rep) {
    for (int round = 0; round < opt_.max_rounds; ++round) {
      int changed = 0;
      if (opt_.flip_edges) {
        build();
        const int n = flip_pass();
        rep.num_flips += n;
        changed += n;
      }
      if (opt_.move_vertices) {
        build();
        int interior = 0, curve = 0, junction = 0;
        move_pass(&interior, &curve, &junction);
        rep.num_interior_moves += interior;
        rep.num_curve_moves += curve;
        rep.num_junction_moves += junction;
        changed += interior + curve + junction;
      }
      if (opt_.repair_angle_deg > 0.0) {
        int collapses = 0, snaps = 0;
        topology_pass(&collapses, &snaps);
        rep.num_collapses += collapses;
        rep.num_snaps += snaps;
        changed += collapses + snaps;
      }
      rep.num_rounds = round + 1;
      if (changed == 0) break;
    }
    count_small_faces(rep);
    drop_unused_vertices();
  }

  // The vertices collapses left without faces go; faces, tags and per-vertex data renumbered.
  void drop_unused_vertices() {
    const int nv = b_.mesh.num_vertices();
    std::vector<int> index(nv, -1);
    for (const Face& t : b_.mesh.faces)
      for (int v : t) index[v] = 0;
    int n = 0;
    for (int v = 0; v < nv; ++v)
      if (index[v] == 0) index[v] = n++;
    if (n == nv) return;
    for (Face& t : b_.mesh.faces)
      for (int& v : t) v = index[v];
    auto keep = [&](auto& values) {
      if (static_cast<int>(values.size()) != nv) return;
      for (int v = 0; v < nv; ++v)
        if (index[v] >= 0) values[index[v]] = values[v];
      values.resize(n);
    };
    keep(b_.mesh.positions);
    keep(b_.mesh.colors);
    keep(b_.input_vertex);
    auto& cr = b_.mesh.creases;
    cr.erase(
        std::remove_if(cr.begin(), cr.end(),
                       [&](const CreaseEdge& c) { return index[c.v0] < 0 || index[c.v1] < 0; }),
        cr.end());
    for (CreaseEdge& c : cr) c.v0 = index[c.v0], c.v1 = index[c.v1];
    auto& co = b_.mesh.corners;
    co.erase(
        std::remove_if(co.begin(), co.end(), [&](const CornerVertex& c) { return index[c.v] < 0; }),
        co.end());
    for (CornerVertex& c : co) c.v = index[c.v];
  }

  // Faces below 10 degrees after the shaping, by the kind of the vertex at their smallest angle.
  void count_small_faces(BaseShapeReport& rep) {
    build();
    rep.small_at = {};
    for (const Face& t : b_.mesh.faces) {
      if (!(min_triangle_angle_deg(xyz(t[0]), xyz(t[1]), xyz(t[2])) < 10.0)) continue;
      int at = 0;
      double smallest = 180.0;
      for (int i = 0; i < 3; ++i) {
        const Vec3 u = xyz(t[(i + 1) % 3]) - xyz(t[i]), w = xyz(t[(i + 2) % 3]) - xyz(t[i]);
        const double a = std::atan2(u.cross(w).norm(), u.dot(w));
        if (a < smallest) smallest = a, at = i;
      }
      ++rep.small_at[static_cast<int>(kind_[t[at]])];
    }
  }

 private:
  const Vec3& xyz(int v) const { return b_.mesh.positions[v]; }
  double face_angle(int f) const {
    const Face& t = b_.mesh.faces[f];
    return min_triangle_angle_deg(xyz(t[0]), xyz(t[1]), xyz(t[2]));
  }
  Vec3 normal(const Face& t) const { return (xyz(t[1]) - xyz(t[0])).cross(xyz(t[2]) - xyz(t[0])); }

  // Adjacency and the vertex kinds of the current base.
  void build() {
    const int nv = b_.mesh.num_vertices();
    vf_.assign(nv, {});
    ef_.clear();
    for (size_t f = 0; f < b_.mesh.faces.size(); ++f) {
      const Face& t = b_.mesh.faces[f];
      for (int i = 0; i < 3; ++i) {
        vf_[t[i]].push_back(static_cast<int>(f));
        ef_[edge_key(t[i], t[(i + 1) % 3])].push_back(static_cast<int>(f));
      }
    }
    classify_vertices();
  }

  bool is_region_edge(const std::vector<int>& faces) const {
    return faces.size() == 2 && b_.face_region[faces[0]] != b_.face_region[faces[1]];
  }

  void classify_vertices() {
    const int nv = b_.mesh.num_vertices();
    kind_.assign(nv, VertexKind::other);
    uv_.assign(nv, Vec2::Zero());
    std::vector<int> region_edges(nv, 0), other_special(nv, 0);
    std::vector<char> single_uv(nv, 1);
    for (int v = 0; v < nv; ++v)
      for (size_t s = 0; s < vf_[v].size(); ++s) {
        const int f = vf_[v][s];
        const Vec2& q = b_.face_uv[f][corner_of(b_.mesh.faces[f], v)];
        if (s == 0) uv_[v] = q;
        if ((q - uv_[v]).norm() > 1e-12) single_uv[v] = 0;
      }
    for (const auto& [e, faces] : ef_) {
      const bool crease = creases_.count(e) > 0;
      if (faces.size() != 2) {  // boundary (or broken): both ends stay
        other_special[e.first] = other_special[e.second] = 1;
      } else if (is_region_edge(faces)) {
        ++region_edges[e.first];
        ++region_edges[e.second];
      } else if (crease) {
        other_special[e.first] = other_special[e.second] = 1;
      }
    }
    for (int v = 0; v < nv; ++v) {
      if (!single_uv[v])
        kind_[v] = VertexKind::seam;
      else if (corner_[v])
        kind_[v] = VertexKind::corner;
      else if (other_special[v])
        kind_[v] = VertexKind::boundary;
      else if (vf_[v].size() < 3)
        kind_[v] = VertexKind::other;
      else if (region_edges[v] == 0)
        kind_[v] = VertexKind::interior;
      else if (region_edges[v] == 2 && inside_a_curve(uv_[v]))
        kind_[v] = VertexKind::curve;
      else
        kind_[v] = VertexKind::junction;
    }
  }

  // Flip edge e (two faces, same region, not a crease, same uv on both sides) when one of its
  // faces is below the target and the flip raises the pair's smallest angle.
  bool try_flip(const EdgeKey& e) {
    auto it = ef_.find(e);
    if (it == ef_.end() || it->second.size() != 2 || is_region_edge(it->second) ||
        creases_.count(e))
      return false;
    const int f = it->second[0], g = it->second[1];
    const double old_min = std::min(face_angle(f), face_angle(g));
    if (!(old_min < opt_.target_angle_deg)) return false;
    const Face t = b_.mesh.faces[f], o = b_.mesh.faces[g];
    int k = -1;  // t = (a, bb, c) with edge (a, bb) at corners k, k+1
    for (int i = 0; i < 3; ++i)
      if (edge_key(t[i], t[(i + 1) % 3]) == e) k = i;
    if (k < 0) return false;
    const int a = t[k], bb = t[(k + 1) % 3], c = t[(k + 2) % 3];
    const int ca = corner_of(o, a), cb = corner_of(o, bb);
    if (ca < 0 || cb < 0 || (cb + 1) % 3 != ca) return false;  // o must be (bb, a, d)
    const int d = o[(ca + 1) % 3];
    if (d == c || ef_.count(edge_key(c, d))) return false;  // edge (c, d) exists already
    const auto& uf = b_.face_uv[f];
    const auto& ug = b_.face_uv[g];
    const Vec2 ua = uf[k], ub = uf[(k + 1) % 3], uc = uf[(k + 2) % 3], ud = ug[(ca + 1) % 3];
    if ((ug[ca] - ua).norm() > 1e-12 || (ug[cb] - ub).norm() > 1e-12) return false;  // a seam
    const Face n1{a, d, c}, n2{bb, c, d};
    const std::array<Vec2, 3> v1{ua, ud, uc}, v2{ub, uc, ud};
    if (!(cross2(v1[1] - v1[0], v1[2] - v1[0]) > 0.0) ||
        !(cross2(v2[1] - v2[0], v2[2] - v2[0]) > 0.0))
      return false;
    const double new_min = std::min(min_triangle_angle_deg(xyz(n1[0]), xyz(n1[1]), xyz(n1[2])),
                                    min_triangle_angle_deg(xyz(n2[0]), xyz(n2[1]), xyz(n2[2])));
    if (!(new_min > old_min + 1e-9)) return false;
    // No fold: both new faces on the side of the old pair's mean normal, within 60 degrees.
    const Vec3 ref = normal(t).normalized() + normal(o).normalized();
    for (const Face& n : {n1, n2}) {
      const Vec3 nn = normal(n);
      if (!(nn.dot(ref) > 0.5 * nn.norm() * ref.norm())) return false;
    }
    b_.mesh.faces[f] = n1;
    b_.face_uv[f] = v1;
    b_.mesh.faces[g] = n2;
    b_.face_uv[g] = v2;
    // Keep the adjacency current for the rest of the pass.
    ef_.erase(it);
    auto replace = [&](const EdgeKey& k2, int from, int to) {
      for (int& x : ef_[k2])
        if (x == from) x = to;
    };
    replace(edge_key(bb, d), g, g);
    replace(edge_key(a, d), g, f);
    replace(edge_key(bb, c), f, g);
    ef_[edge_key(c, d)] = {f, g};
    return true;
  }

  int flip_pass() {
    std::vector<EdgeKey> edges;
    for (const auto& [e, faces] : ef_)
      if (faces.size() == 2) edges.push_back(e);
    int flips = 0;
    for (const EdgeKey& e : edges) flips += try_flip(e);
    return flips;
  }

  // The smallest angle of v's star with v at (uv, p); -1 if a parametric triangle would turn
  // non-positive or a 3D normal would turn by more than 60 degrees.
  // Faces skip0 and skip1 (going away) are left out.
  double star_min_with(int v, const Vec2& uv, const Vec3& p, int skip0 = -1, int skip1 = -1) const {
    double m = 180.0;
    for (int f : vf_[v]) {
      if (f == skip0 || f == skip1) continue;
      const Face& t = b_.mesh.faces[f];
      const int c = corner_of(t, v);
      std::array<Vec2, 3> q = b_.face_uv[f];
      q[c] = uv;
      if (!(cross2(q[1] - q[0], q[2] - q[0]) > 0.0)) return -1.0;
      std::array<Vec3, 3> x{xyz(t[0]), xyz(t[1]), xyz(t[2])};
      const Vec3 n_old = (x[1] - x[0]).cross(x[2] - x[0]);
      x[c] = p;
      const Vec3 n_new = (x[1] - x[0]).cross(x[2] - x[0]);
      if (!(n_new.dot(n_old) > 0.5 * n_new.norm() * n_old.norm())) return -1.0;
      m = std::min(m, min_triangle_angle_deg(x[0], x[1], x[2]));
    }
    return m;
  }

  double star_min(int v) const {
    double m = 180.0;
    for (int f : vf_[v]) m = std::min(m, face_angle(f));
    return m;
  }

  void move_to(int v, const Vec2& uv, const Vec3& p) {
    for (int f : vf_[v]) b_.face_uv[f][corner_of(b_.mesh.faces[f], v)] = uv;
    b_.mesh.positions[v] = p;
    uv_[v] = uv;
    b_.input_vertex[v] = -1;
  }

  // The uv where the equilateral apex over each opposite edge lies (per face, through the face's
  // own affine uv map), averaged: the uv target of an interior vertex.
  Vec2 equilateral_target(int v) const {
    Vec2 sum = Vec2::Zero();
    int n = 0;
    for (int f : vf_[v]) {
      const Face& t = b_.mesh.faces[f];
      const int c = corner_of(t, v);
      const int a = t[(c + 1) % 3], bb = t[(c + 2) % 3];
      const Vec3 pa = xyz(a), pb = xyz(bb), pv = xyz(v);
      const Vec3 n3 = (pa - pv).cross(pb - pv);
      if (!(n3.norm() > 0.0)) continue;
      const Vec3 ab = pb - pa;
      const Vec3 out = n3.cross(ab).normalized();  // in the plane, towards v's side
      const Vec3 apex = 0.5 * (pa + pb) + (0.5 * std::sqrt(3.0) * ab.norm()) * out;
      // Barycentrics of apex w.r.t. (pv, pa, pb) in their plane.
      Eigen::Matrix<double, 3, 2> m;
      m.col(0) = pa - pv;
      m.col(1) = pb - pv;
      const Eigen::Vector2d w = m.colPivHouseholderQr().solve(apex - pv);
      const auto& q = b_.face_uv[f];
      sum += q[c] + w.x() * (q[(c + 1) % 3] - q[c]) + w.y() * (q[(c + 2) % 3] - q[c]);
      ++n;
    }
    return n > 0 ? Vec2(sum / n) : uv_[v];
  }

  bool move_interior(int v) {
    const double old_min = star_min(v);
    if (!(old_min < opt_.target_angle_deg)) return false;
    Vec2 centroid = Vec2::Zero();
    int n = 0;
    for (int f : vf_[v]) {
      const Face& t = b_.mesh.faces[f];
      centroid += b_.face_uv[f][(corner_of(t, v) + 1) % 3];
      ++n;
    }
    centroid /= n;
    const Vec2 here = uv_[v];
    double best = old_min + 1e-9;
    Vec2 best_uv = here;
    Vec3 best_p = xyz(v);
    for (const Vec2& target : {equilateral_target(v), centroid})
      for (double s : {1.0, 0.5, 0.25}) {
        const Vec2 uv = here + s * (target - here);
        const Vec3 p = surface_(uv);
        const double m = star_min_with(v, uv, p);
        if (m > best) best = m, best_uv = uv, best_p = p;
      }
    if (best_uv == here) return false;
    move_to(v, best_uv, best_p);
    return true;
  }

  // The base neighbours of v along region-curve edges (exactly two for a curve vertex).
  std::vector<int> curve_neighbours(int v) const {
    std::vector<int> out;
    for (int w : neighbours(v)) {
      auto it = ef_.find(edge_key(v, w));
      if (it != ef_.end() && is_region_edge(it->second)) out.push_back(w);
    }
    return out;
  }

  const std::pair<int, int>* curve_point(const Vec2& uv) const {
    auto it = curve_point_.find({uv.x(), uv.y()});
    return it == curve_point_.end() ? nullptr : &it->second;
  }

  // uv is a point of an edge curve other than its two ends (a curve vertex, not a node).
  bool inside_a_curve(const Vec2& uv) const {
    const auto* p = curve_point(uv);
    return p && p->second > 0 &&
           p->second + 1 < static_cast<int>(curves_.curves[p->first].uv.size());
  }

  // Index of uv on curve c: a point of it, or its end node (whose uv the simplification pinned
  // to the node's cut vertex, near the curve's end); -1 if neither.
  int index_on(const EdgeCurve& curve, int c, const Vec2& uv) const {
    const auto* p = curve_point(uv);
    if (p && p->first == c) return p->second;
    const double near = 0.02;  // uv units: a few pixels of the shape image
    const double d0 = (curve.uv.front() - uv).norm(), d1 = (curve.uv.back() - uv).norm();
    if (std::min(d0, d1) > near) return -1;
    return d0 <= d1 ? 0 : static_cast<int>(curve.uv.size()) - 1;
  }

  // Slide a curve vertex to another point of its edge curve between its two base neighbours on
  // it; the curve points in between must stay within the curve tolerance of the new polyline.
  bool move_on_curve(int v) {
    const double old_min = star_min(v);
    if (!(old_min < opt_.target_angle_deg)) return false;
    const std::vector<int> nb = curve_neighbours(v);
    if (nb.size() != 2) return false;
    const auto* cv = curve_point(uv_[v]);
    if (!cv) return false;
    const EdgeCurve& curve = curves_.curves[cv->first];
    const int i = cv->second;
    const int ia0 = index_on(curve, cv->first, uv_[nb[0]]);
    const int ib0 = index_on(curve, cv->first, uv_[nb[1]]);
    if (ia0 < 0 || ib0 < 0) return false;
    const int ia = std::min(ia0, ib0), ib = std::max(ia0, ib0);
    if (!(ia < i && i < ib) || ib - ia < 3) return false;  // closed curves wrapping: left alone
    std::vector<Vec3> pts(ib - ia + 1);
    for (int j = ia; j <= ib; ++j) pts[j - ia] = surface_(curve.uv[j]);
    pts.front() = xyz(ia0 == ia ? nb[0] : nb[1]);  // the neighbours themselves (a pinned end)
    pts.back() = xyz(ia0 == ia ? nb[1] : nb[0]);
    double best = old_min + 1e-9;
    int best_j = -1;
    const int step = std::max(1, (ib - ia) / 48);
    for (int j = ia + 1; j < ib; j += step) {
      if (j == i) continue;
      const double m = star_min_with(v, curve.uv[j], pts[j - ia]);
      if (!(m > best)) continue;
      bool close = true;
      for (int k = ia; k <= ib && close; ++k)
        close = (k <= j ? detail::point_segment_distance(pts[k - ia], pts.front(), pts[j - ia])
                        : detail::point_segment_distance(pts[k - ia], pts[j - ia], pts.back())) <=
                tolerance_;
      if (close) best = m, best_j = j;
    }
    if (best_j < 0) return false;
    move_to(v, curve.uv[best_j], pts[best_j - ia]);
    return true;
  }

  // The edge curve the region-curve edge (v, w) was simplified from: its index and the indices
  // of v's and w's ends on it (with from_node, v must be one of the curve's ends). Where several
  // curves run between them (two curves between the same nodes), the closest to the edge.
  struct Span {
    int curve = -1, from = -1, to = -1;
  };
  Span curve_span(int v, int w, bool from_node) const {
    Span out;
    double best = -1.0;
    for (size_t c = 0; c < curves_.curves.size(); ++c) {
      const EdgeCurve& curve = curves_.curves[c];
      if (curve.kind != CurveKind::RegionBoundary || curve.uv.size() < 2) continue;
      const int iv = index_on(curve, static_cast<int>(c), uv_[v]);
      const int iw = index_on(curve, static_cast<int>(c), uv_[w]);
      const int last = static_cast<int>(curve.uv.size()) - 1;
      if (iv < 0 || iw < 0 || iv == iw || (from_node && iv != 0 && iv != last)) continue;
      double dev = 0.0;
      const int step = iw > iv ? 1 : -1;
      for (int k = iv + step; k != iw; k += step)
        dev = std::max(dev, detail::point_segment_distance(surface_(curve.uv[k]), xyz(v), xyz(w)));
      if (best < 0.0 || dev < best) best = dev, out = {static_cast<int>(c), iv, iw};
    }
    return out;
  }

  // The 3D points of span s from v's end to w's, with the base's own positions at the two ends.
  std::vector<Vec3> span_points(const Span& s, int v, int w) const {
    const EdgeCurve& curve = curves_.curves[s.curve];
    std::vector<Vec3> pts;
    const int step = s.to > s.from ? 1 : -1;
    for (int k = s.from; k != s.to + step; k += step) pts.push_back(surface_(curve.uv[k]));
    pts.front() = xyz(v);
    pts.back() = xyz(w);
    return pts;
  }

  // span_points of the curve from the node v to w; false if no curve runs between them.
  bool curve_path(int v, int w, std::vector<Vec3>* path) const {
    const Span s = curve_span(v, w, true);
    if (s.curve < 0) return false;
    *path = span_points(s, v, w);
    return true;
  }

  // Move a junction (or another node of the region curves) in the flat domain, like an interior
  // vertex, while every edge curve it ends stays within the curve tolerance of its new base edge
  // (the node's own old position included: it moves by at most about the tolerance).
  bool move_junction(int v) {
    const double old_min = star_min(v);
    if (!(old_min < opt_.target_angle_deg)) return false;
    const std::vector<int> nb = curve_neighbours(v);
    if (nb.empty()) return false;
    std::vector<std::vector<Vec3>> paths(nb.size());
    for (size_t k = 0; k < nb.size(); ++k)
      if (!curve_path(v, nb[k], &paths[k])) return false;
    Vec2 centroid = Vec2::Zero();
    for (int f : vf_[v])
      centroid += b_.face_uv[f][(corner_of(b_.mesh.faces[f], v) + 1) % 3] / double(vf_[v].size());
    const Vec2 here = uv_[v];
    double best = old_min + 1e-9;
    Vec2 best_uv = here;
    Vec3 best_p = xyz(v);
    for (const Vec2& target : {equilateral_target(v), centroid})
      for (double s : {1.0, 0.5, 0.25, 0.125}) {
        const Vec2 uv = here + s * (target - here);
        const Vec3 p = surface_(uv);
        const double m = star_min_with(v, uv, p);
        if (!(m > best)) continue;
        bool close = true;
        for (size_t k = 0; k < nb.size() && close; ++k)
          for (const Vec3& q : paths[k])
            if (!(detail::point_segment_distance(q, p, xyz(nb[k])) <= tolerance_)) close = false;
        if (close) best = m, best_uv = uv, best_p = p;
      }
    if (best_uv == here) return false;
    move_to(v, best_uv, best_p);
    return true;
  }

  std::set<int> neighbours(int v) const {
    std::set<int> nb;
    for (int f : vf_[v])
      for (int w : b_.mesh.faces[f])
        if (w != v) nb.insert(w);
    return nb;
  }

  int third_vertex(int f, int a, int bb) const {
    for (int x : b_.mesh.faces[f])
      if (x != a && x != bb) return x;
    return -1;
  }

  bool region_edge(int v, int w) const {
    auto it = ef_.find(edge_key(v, w));
    return it != ef_.end() && is_region_edge(it->second);
  }

  // Whether the region curves at w, re-anchored at u by the collapse of (w, u) along one of
  // them, stay within the curve tolerance of their new base edges. A junction: every curve it
  // ends (the collapsed one within the tolerance of u); a curve vertex: its curve from u to
  // its other curve neighbour, through w.
  bool curves_follow_collapse(int w, int u) const {
    const std::vector<int> cw = curve_neighbours(w);
    const Vec3& pu = xyz(u);
    if (kind_[w] == VertexKind::curve) {
      if (cw.size() != 2) return false;
      const int other = cw[0] == u ? cw[1] : cw[0];
      const Span sp = curve_span(u, other, false);
      const auto* here = curve_point(uv_[w]);
      if (sp.curve < 0 || !here || here->first != sp.curve) return false;
      if (!(std::min(sp.from, sp.to) < here->second && here->second < std::max(sp.from, sp.to)))
        return false;
      for (const Vec3& q : span_points(sp, u, other))
        if (!(detail::point_segment_distance(q, pu, xyz(other)) <= tolerance_)) return false;
      return true;
    }
    for (int x : cw) {
      std::vector<Vec3> path;
      if (!curve_path(w, x, &path)) return false;
      for (const Vec3& q : path)
        if (!((x == u ? (q - pu).norm() : detail::point_segment_distance(q, pu, xyz(x))) <=
              tolerance_))
          return false;
    }
    return true;
  }

  // Collapse of the edge (w, u) into u: w goes, u stays where it is, the edge's two faces go.
  // w is an interior vertex (any edge), or a curve vertex or (with move_junctions: it moves a
  // junction) a junction collapsing along one of its region curves (a short curve edge: the
  // needle between two junctions). Returns the
  // smallest angle of the faces that change, or -1 if the collapse is not allowed: w's uv
  // triangles stay counter-clockwise in u's chart, no normal turns by more than 60 degrees, the
  // link condition holds, no region loses its last face, and no two region curves merge.
  double collapse_gain(int w, int u, double better_than) const {
    const VertexKind kw = kind_[w];
    if (kw != VertexKind::interior && kw != VertexKind::curve && kw != VertexKind::junction)
      return -1.0;
    auto it = ef_.find(edge_key(w, u));
    if (it == ef_.end() || it->second.size() != 2 || creases_.count(edge_key(w, u))) return -1.0;
    const int f0 = it->second[0], f1 = it->second[1];
    const bool along_curve = is_region_edge(it->second);
    if (kw != VertexKind::interior && !along_curve) return -1.0;
    if (kw == VertexKind::junction && !opt_.move_junctions) return -1.0;  // a junction move
    const std::array<int, 2> x{third_vertex(f0, w, u), third_vertex(f1, w, u)};
    std::set<int> common;
    const std::set<int> nu = neighbours(u);
    for (int y : neighbours(w))
      if (nu.count(y)) common.insert(y);
    if (common != std::set<int>{x[0], x[1]}) return -1.0;
    for (int y : x)
      if (region_edge(w, y) && region_edge(u, y)) return -1.0;
    for (int f : {f0, f1}) {
      int left = 0;
      for (size_t g = 0; g < b_.face_region.size(); ++g)
        left += b_.face_region[g] == b_.face_region[f] && static_cast<int>(g) != f0 &&
                static_cast<int>(g) != f1;
      if (left == 0) return -1.0;
    }
    if (kw != VertexKind::interior && !curves_follow_collapse(w, u)) return -1.0;
    const Vec2 uvu = b_.face_uv[f0][corner_of(b_.mesh.faces[f0], u)];
    const double m = star_min_with(w, uvu, xyz(u), f0, f1);
    if (!(m > better_than) ||
        !(star_deviation(w, uvu, xyz(u), f0, f1, w) <= allowed_deviation(w, -1)))
      return -1.0;
    return m;
  }

  // How far the 3D triangle x is from the input under its uv triangle q: the largest distance
  // of the input points under seven points of q (through p^-1) to x.
  double deviation(const std::array<Vec2, 3>& q, const std::array<Vec3, 3>& x) const {
    static constexpr std::array<std::array<double, 3>, 7> kSamples{{{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                                                    {0.5, 0.5, 0.0},
                                                                    {0.0, 0.5, 0.5},
                                                                    {0.5, 0.0, 0.5},
                                                                    {2.0 / 3, 1.0 / 6, 1.0 / 6},
                                                                    {1.0 / 6, 2.0 / 3, 1.0 / 6},
                                                                    {1.0 / 6, 1.0 / 6, 2.0 / 3}}};
    double d = 0.0;
    for (const auto& l : kSamples)
      d = std::max(d, triangle_distance(surface_(l[0] * q[0] + l[1] * q[1] + l[2] * q[2]), x[0],
                                        x[1], x[2]));
    return d;
  }

  // deviation of v's star with v at (uv, p), faces skip0 and skip1 left out; with w >= 0 also
  // the distance of w's point to that star (w goes in a collapse into v's position: a vertex the
  // fidelity pass put where the input bends stays).
  double star_deviation(int v, const Vec2& uv, const Vec3& p, int skip0, int skip1, int w) const {
    double to_w = std::numeric_limits<double>::infinity(), d = 0.0;
    for (int f : vf_[v]) {
      if (f == skip0 || f == skip1) continue;
      const int c = corner_of(b_.mesh.faces[f], v);
      std::array<Vec3, 3> x{xyz(b_.mesh.faces[f][0]), xyz(b_.mesh.faces[f][1]),
                            xyz(b_.mesh.faces[f][2])};
      std::array<Vec2, 3> q = b_.face_uv[f];
      x[c] = p;
      q[c] = uv;
      if (w >= 0) to_w = std::min(to_w, triangle_distance(xyz(w), x[0], x[1], x[2]));
      d = std::max(d, deviation(q, x));
    }
    return w < 0 ? d : std::max(d, to_w);
  }

  // The deviation a change may leave: the curve tolerance, or what was there before.
  double allowed_deviation(int v, int also) const {
    double d = star_deviation(v, uv_[v], xyz(v), -1, -1, -1);
    if (also >= 0) {
      const Face& t = b_.mesh.faces[also];
      d = std::max(d, deviation(b_.face_uv[also], {xyz(t[0]), xyz(t[1]), xyz(t[2])}));
    }
    return std::max(tolerance_, d);
  }

  void apply_collapse(int w, int u) {
    const std::vector<int>& fs = ef_.at(edge_key(w, u));
    const int f0 = std::max(fs[0], fs[1]), f1 = std::min(fs[0], fs[1]);
    const Vec2 uvu = b_.face_uv[f0][corner_of(b_.mesh.faces[f0], u)];
    for (int f : vf_[w]) {
      if (f == f0 || f == f1) continue;
      const int c = corner_of(b_.mesh.faces[f], w);
      b_.mesh.faces[f][c] = u;
      b_.face_uv[f][c] = uvu;
    }
    for (int f : {f0, f1}) {  // f0 > f1: erase the later one first
      b_.mesh.faces.erase(b_.mesh.faces.begin() + f);
      b_.face_uv.erase(b_.face_uv.begin() + f);
      b_.face_region.erase(b_.face_region.begin() + f);
      if (b_.face_component.size() > static_cast<size_t>(f))
        b_.face_component.erase(b_.face_component.begin() + f);
    }
    b_.input_vertex[w] = -1;  // no face uses w any more (dropped by the compaction)
  }

  // A planned snap of the apex c of cap f onto the region curve of its edge (a, bb): f goes,
  // the face g = (bb, a, d) on the other side becomes (bb, c, d) and (c, a, d).
  struct Snap {
    int f = -1, g = -1, c = -1, a = -1, bb = -1, d = -1;
    Vec2 uv = Vec2::Zero();
    Vec3 p = Vec3::Zero();
    std::array<Vec2, 3> uv1{}, uv2{};
    double gain = -1.0;  //!< smallest angle of the faces that change; -1: not allowed
  };

  // The cap f whose edge (a, b) opposite its largest angle is a region-curve edge and whose apex
  // c is an interior vertex: c moves onto that curve (to the curve point between a and b that
  // gives the best angles, through p^-1, so exactly on the input), the edge (a, b) is split at
  // c and c becomes a curve vertex. Both halves of the curve stay within the curve tolerance of
  // their new edges, the new uv triangles are counter-clockwise, no normal turns by more than
  // 60 degrees, and the smallest angle of what changes rises.
  Snap plan_snap(int f) const {
    Snap s;
    const Face& t = b_.mesh.faces[f];
    int k = 0;
    double largest = -1.0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = xyz(t[(i + 1) % 3]) - xyz(t[i]), w = xyz(t[(i + 2) % 3]) - xyz(t[i]);
      const double ang = std::atan2(u.cross(w).norm(), u.dot(w));
      if (ang > largest) largest = ang, k = i;
    }
    s.f = f, s.c = t[k], s.a = t[(k + 1) % 3], s.bb = t[(k + 2) % 3];
    auto it = ef_.find(edge_key(s.a, s.bb));
    if (kind_[s.c] != VertexKind::interior || it == ef_.end() || !is_region_edge(it->second) ||
        creases_.count(edge_key(s.a, s.bb)))
      return s;
    s.g = it->second[0] == f ? it->second[1] : it->second[0];
    const Face& o = b_.mesh.faces[s.g];
    const int ca = corner_of(o, s.a), cb = corner_of(o, s.bb);
    if (ca < 0 || cb < 0 || (cb + 1) % 3 != ca) return s;  // o must be (bb, a, d)
    s.d = o[(ca + 1) % 3];
    if (neighbours(s.c).count(s.d)) return s;
    const auto& ug = b_.face_uv[s.g];
    if ((ug[ca] - b_.face_uv[f][(k + 1) % 3]).norm() > 1e-12 ||
        (ug[cb] - b_.face_uv[f][(k + 2) % 3]).norm() > 1e-12)
      return s;  // a seam
    const Span sp = curve_span(s.a, s.bb, false);
    if (sp.curve < 0 || std::abs(sp.to - sp.from) < 2) return s;
    const std::vector<Vec3> pts = span_points(sp, s.a, s.bb);
    const EdgeCurve& curve = curves_.curves[sp.curve];
    const Vec3 ref = normal(o).normalized();
    double best = std::min(star_min(s.c), face_angle(s.g)) + 1e-9, allowed = -1.0;
    const int n = static_cast<int>(pts.size()) - 1;
    const int step = sp.to > sp.from ? 1 : -1;
    for (int j = 1; j < n; j += std::max(1, n / 48)) {
      const Vec2& uv = curve.uv[sp.from + step * j];
      const Vec3& p = pts[j];
      double m = star_min_with(s.c, uv, p, f);
      if (!(m > best)) continue;
      const std::array<Vec2, 3> q1{ug[cb], uv, ug[(ca + 1) % 3]}, q2{uv, ug[ca], ug[(ca + 1) % 3]};
      for (const auto& q : {q1, q2})
        if (!(cross2(q[1] - q[0], q[2] - q[0]) > 0.0)) m = -1.0;
      for (const auto& x : {std::array<Vec3, 3>{xyz(s.bb), p, xyz(s.d)},
                            std::array<Vec3, 3>{p, xyz(s.a), xyz(s.d)}}) {
        const Vec3 nn = (x[1] - x[0]).cross(x[2] - x[0]);
        if (!(nn.dot(ref) > 0.5 * nn.norm())) m = -1.0;
        m = std::min(m, min_triangle_angle_deg(x[0], x[1], x[2]));
      }
      for (int q = 0; q <= n && m > best; ++q)
        if (!((q <= j ? detail::point_segment_distance(pts[q], pts[0], p)
                      : detail::point_segment_distance(pts[q], p, pts[n])) <= tolerance_))
          m = -1.0;
      if (!(m > best)) continue;
      if (allowed < 0.0) allowed = allowed_deviation(s.c, s.g);
      if (!(std::max({star_deviation(s.c, uv, p, f, -1, -1),
                      deviation(q1, {xyz(s.bb), p, xyz(s.d)}),
                      deviation(q2, {p, xyz(s.a), xyz(s.d)})}) <= allowed))
        continue;
      best = m, s.gain = m, s.uv = uv, s.p = p, s.uv1 = q1, s.uv2 = q2;
    }
    return s;
  }

  void apply_snap(const Snap& s) {
    for (int f : vf_[s.c])
      if (f != s.f) b_.face_uv[f][corner_of(b_.mesh.faces[f], s.c)] = s.uv;
    b_.mesh.positions[s.c] = s.p;
    b_.input_vertex[s.c] = -1;
    b_.mesh.faces[s.f] = {s.bb, s.c, s.d};
    b_.face_uv[s.f] = s.uv1;
    b_.face_region[s.f] = b_.face_region[s.g];
    if (b_.face_component.size() == b_.face_region.size())
      b_.face_component[s.f] = b_.face_component[s.g];
    b_.mesh.faces[s.g] = {s.c, s.a, s.d};
    b_.face_uv[s.g] = s.uv2;
  }

  // Collapses and snaps on the faces below repair_angle_deg, smallest first, one at a time
  // (the adjacency is rebuilt after each); per face the operation with the best result.
  void topology_pass(int* collapses, int* snaps) {
    for (int guard = 0; guard < 4 * b_.mesh.num_faces(); ++guard) {
      build();
      std::vector<std::pair<double, int>> small;
      for (int f = 0; f < b_.mesh.num_faces(); ++f)
        if (face_angle(f) < opt_.repair_angle_deg) small.emplace_back(face_angle(f), f);
      std::sort(small.begin(), small.end());
      bool done = false;
      for (const auto& [angle, f] : small) {
        const Snap snap = plan_snap(f);
        double best = std::max(snap.gain, angle + 1e-9);
        int w = -1, u = -1;
        const Face& t = b_.mesh.faces[f];
        for (int i = 0; i < 3; ++i)
          for (int dir = 0; dir < 2; ++dir) {
            const int from = t[i], to = t[(i + 1 + dir) % 3];
            const double m = collapse_gain(from, to, best);
            if (m > best) best = m, w = from, u = to;
          }
        if (w >= 0) {
          apply_collapse(w, u);
          ++*collapses;
        } else if (snap.gain > angle) {
          apply_snap(snap);
          ++*snaps;
        } else {
          continue;
        }
        done = true;
        break;
      }
      if (!done) break;
    }
  }

  void move_pass(int* interior, int* curve, int* junction) {
    for (int v = 0; v < b_.mesh.num_vertices(); ++v) {
      if (kind_[v] == VertexKind::interior && move_interior(v)) ++*interior;
      if (kind_[v] == VertexKind::curve && move_on_curve(v)) ++*curve;
      if (kind_[v] == VertexKind::junction && opt_.move_junctions && move_junction(v)) ++*junction;
    }
  }

  BaseMesh& b_;
  const SurfaceOfUv& surface_;
  const CurveNetwork& curves_;
  double tolerance_;
  const BaseShapeOptions& opt_;
  std::set<EdgeKey> creases_;
  std::vector<char> corner_;
  std::map<std::pair<double, double>, std::pair<int, int>> curve_point_;  // uv -> (curve, index)
  std::vector<std::vector<int>> vf_;
  std::map<EdgeKey, std::vector<int>> ef_;
  std::vector<VertexKind> kind_;
  std::vector<Vec2> uv_;
};

double smallest_angle(const TriMesh& m) {
  double a = 180.0;
  for (const Face& f : m.faces)
    a = std::min(a,
                 min_triangle_angle_deg(m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]));
  return a;
}

}  // namespace

void improve_base_shape(BaseMesh& base, const SurfaceOfUv& surface, const CurveNetwork& curves,
                        double curve_tolerance, const BaseShapeOptions& options,
                        BaseShapeReport* report) {
  Timer timer;
  options.validate();
  BaseShapeReport rep;
  rep.min_angle_before = smallest_angle(base.mesh);
  rep.histogram_before = min_angle_histogram(base.mesh);
  if (options.target_angle_deg > 0.0 && base.face_uv.size() == base.mesh.faces.size() &&
      base.face_region.size() == base.mesh.faces.size() &&
      base.input_vertex.size() == base.mesh.positions.size()) {
    BaseShaper shaper(base, surface, curves, curve_tolerance, options);
    shaper.run(rep);
  }
  rep.min_angle_after = smallest_angle(base.mesh);
  rep.histogram_after = min_angle_histogram(base.mesh);
  rep.seconds = timer.seconds();
  if (report) *report = std::move(rep);
}

}  // namespace semireg::domain
