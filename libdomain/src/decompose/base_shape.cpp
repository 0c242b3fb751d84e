// Issue 12 item 3: better 3D triangle shapes of the lifted base, feature alignment kept: flips by
// 3D angle quality and vertex moves on the input surface (through p^-1 of the flat domain).
#include "semireg/domain/decompose/base_shape.hpp"

#include <algorithm>
#include <cmath>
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
    << num_junction_moves << " junction moves in " << num_rounds << " rounds; faces below 10 deg "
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
      rep.num_rounds = round + 1;
      if (changed == 0) break;
    }
    count_small_faces(rep);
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
  double star_min_with(int v, const Vec2& uv, const Vec3& p) const {
    double m = 180.0;
    for (int f : vf_[v]) {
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
    std::set<int> nb;
    for (int f : vf_[v])
      for (int w : b_.mesh.faces[f])
        if (w != v) nb.insert(w);
    std::vector<int> out;
    for (int w : nb) {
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

  static double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    return (p - (a + t * ab)).norm();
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
        close = (k <= j ? segment_distance(pts[k - ia], pts.front(), pts[j - ia])
                        : segment_distance(pts[k - ia], pts[j - ia], pts.back())) <= tolerance_;
      if (close) best = m, best_j = j;
    }
    if (best_j < 0) return false;
    move_to(v, curve.uv[best_j], pts[best_j - ia]);
    return true;
  }

  // The 3D points of the edge curve the region-curve edge (v, w) was simplified from, from v's
  // end to w's, with the base's own positions at the two ends; false if no curve runs between
  // them. Where several curves do (two curves between the same nodes), the closest to the edge.
  bool curve_path(int v, int w, std::vector<Vec3>* path) const {
    double best = -1.0;
    for (size_t c = 0; c < curves_.curves.size(); ++c) {
      const EdgeCurve& curve = curves_.curves[c];
      if (curve.kind != CurveKind::RegionBoundary || curve.uv.size() < 2) continue;
      const int iv = index_on(curve, static_cast<int>(c), uv_[v]);
      const int iw = index_on(curve, static_cast<int>(c), uv_[w]);
      const int last = static_cast<int>(curve.uv.size()) - 1;
      if (iv < 0 || iw < 0 || iv == iw || (iv != 0 && iv != last)) continue;
      std::vector<Vec3> pts;
      const int step = iw > iv ? 1 : -1;
      for (int k = iv; k != iw + step; k += step) pts.push_back(surface_(curve.uv[k]));
      pts.front() = xyz(v);
      pts.back() = xyz(w);
      double dev = 0.0;
      for (const Vec3& q : pts) dev = std::max(dev, segment_distance(q, xyz(v), xyz(w)));
      if (best < 0.0 || dev < best) best = dev, *path = std::move(pts);
    }
    return best >= 0.0;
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
            if (!(segment_distance(q, p, xyz(nb[k])) <= tolerance_)) close = false;
        if (close) best = m, best_uv = uv, best_p = p;
      }
    if (best_uv == here) return false;
    move_to(v, best_uv, best_p);
    return true;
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
