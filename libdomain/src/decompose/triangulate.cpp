// Paper §3.5, §3.6: constrained Delaunay triangulation in uv (the one CGAL TU of the
// triangulation stage), Steiner points at approximate maximal-ball centres, quality pass.
#include "semireg/domain/decompose/triangulate.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/helpers.hpp"
#include "decompose/uv_cells.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain {
using detail::cross2;
using detail::point_segment_distance;

void TriangulateOptions::validate() const {
  auto fail = [](const std::string& field, double v, const std::string& rule) {
    std::ostringstream s;
    s << "triangulate: " << field << " = " << v << " " << rule;
    throw InvalidOptions(s.str());
  };
  if (!(steiner_distance_factor > 0.0) || !std::isfinite(steiner_distance_factor))
    fail("steiner_distance_factor", steiner_distance_factor, "must be > 0");
  if (!(steiner_flat_factor >= 0.0) || !std::isfinite(steiner_flat_factor))
    fail("steiner_flat_factor", steiner_flat_factor, "must be >= 0");
  if (max_steiner_per_region < 0)
    fail("max_steiner_per_region", max_steiner_per_region, "must be >= 0");
  if (!(min_angle_deg >= 0.0 && min_angle_deg < 30.0))
    fail("min_angle_deg", min_angle_deg, "must be in [0, 30)");
  if (!(fold_angle_deg > 0.0 && fold_angle_deg <= 180.0))
    fail("fold_angle_deg", fold_angle_deg, "must be in (0, 180]");
  if (max_quality_rounds < 0) fail("max_quality_rounds", max_quality_rounds, "must be >= 0");
  if (!(fidelity_factor >= 0.0) || !std::isfinite(fidelity_factor))
    fail("fidelity_factor", fidelity_factor, "must be >= 0");
  if (max_fidelity_rounds < 0) fail("max_fidelity_rounds", max_fidelity_rounds, "must be >= 0");
  if (!(area_factor == 0.0 || (area_factor > 1.0 && std::isfinite(area_factor))))
    fail("area_factor", area_factor, "must be 0 (off) or > 1");
  if (max_area_rounds < 0) fail("max_area_rounds", max_area_rounds, "must be >= 0");
}

std::string TriangulateReport::brief() const {
  std::ostringstream s;
  s << num_triangles << " triangles, " << num_constraints << " constraints, " << num_steiner
    << " Steiner + " << num_fidelity_steiner << " fidelity + " << num_area_steiner << " area + "
    << num_quality_steiner << " quality points, min angle " << min_angle_deg << " deg, "
    << num_bad_angle_faces << " faces < min angle, " << num_folded_faces << " folded";
  return s.str();
}

double min_triangle_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 p[3] = {a, b, c};
  double best = 180.0;
  for (int i = 0; i < 3; ++i) {
    Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    double nu = u.norm(), nv = v.norm();
    if (nu == 0.0 || nv == 0.0) return 0.0;
    double ang = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
    best = std::min(best, ang);
  }
  return best;
}

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
struct FaceInfo {
  int state = 0;       // 0 unknown, 1 outside, 2 inside
  int component = -1;  // inside faces: component bounded by constraints
  int index = -1;      // inside faces: 0..num_inside-1 (set by mark())
};
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using TDS = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, TDS, CGAL::Exact_predicates_tag>;
using Point = K::Point_2;

// Uniform grid of items (M1 faces or vertices) by their uv bounding boxes.
class UvGrid {
 public:
  UvGrid(const Vec2& lo, const Vec2& hi, int n)
      : lo_(lo), n_(n), cells_(static_cast<size_t>(n) * n) {
    Vec2 ext = (hi - lo).cwiseMax(Vec2(1e-12, 1e-12));
    inv_ = Vec2(n / ext.x(), n / ext.y());
  }
  void add(int item, const Vec2& a, const Vec2& b) {
    for (int y = cy(a.y()); y <= cy(b.y()); ++y)
      for (int x = cx(a.x()); x <= cx(b.x()); ++x)
        cells_[static_cast<size_t>(y) * n_ + x].push_back(item);
  }
  // A triangle in the cells it meets (not its whole box: a fan of long thin faces).
  void add_triangle(int item, const Vec2& a, const Vec2& b, const Vec2& c) {
    detail::for_triangle_cells(
        a, b, c, lo_, Vec2(1.0 / inv_.x(), 1.0 / inv_.y()), n_, [this](double x) { return cx(x); },
        [this](double y) { return cy(y); },
        [&](int y, int x0, int x1) {
          for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * n_ + x].push_back(item);
        });
  }
  const std::vector<int>& at(const Vec2& p) const {
    return cells_[static_cast<size_t>(cy(p.y())) * n_ + cx(p.x())];
  }
  template <class F>
  void for_box(const Vec2& a, const Vec2& b, F&& f) const {
    for (int y = cy(a.y()); y <= cy(b.y()); ++y)
      for (int x = cx(a.x()); x <= cx(b.x()); ++x)
        for (int i : cells_[static_cast<size_t>(y) * n_ + x]) f(i);
  }

 private:
  int cx(double x) const {
    return std::clamp(static_cast<int>((x - lo_.x()) * inv_.x()), 0, n_ - 1);
  }
  int cy(double y) const {
    return std::clamp(static_cast<int>((y - lo_.y()) * inv_.y()), 0, n_ - 1);
  }
  Vec2 lo_, inv_;
  int n_;
  std::vector<std::vector<int>> cells_;
};

bool barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, Vec3* w) {
  double d = cross2(b - a, c - a);
  if (d == 0.0) return false;
  double w1 = cross2(p - a, c - a) / d, w2 = cross2(b - a, p - a) / d;
  *w = Vec3(1.0 - w1 - w2, w1, w2);
  return true;
}

class Builder {
 public:
  Builder(const SimplifiedNetwork& net, const CutMesh& cut, const std::vector<Vec2>& uv,
          const std::vector<int>& face_region, int num_regions)
      : net_(net), cut_(cut), uv_(uv), face_region_(face_region), num_regions_(num_regions) {
    const TriMesh& m = cut.mesh;
    Vec2 lo = uv[0], hi = uv[0];
    for (const Vec2& p : uv) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    int n = std::clamp(static_cast<int>(std::sqrt(m.num_faces() / 2.0)), 4, 512);
    face_grid_ = std::make_unique<UvGrid>(lo, hi, n);
    vertex_grid_ = std::make_unique<UvGrid>(lo, hi, n);
    for (int f = 0; f < m.num_faces(); ++f) {
      const Face& t = m.faces[f];
      face_grid_->add_triangle(f, uv[t[0]], uv[t[1]], uv[t[2]]);
    }
    for (int v = 0; v < m.num_vertices(); ++v) vertex_grid_->add(v, uv[v], uv[v]);
    // Region mean normals (area weighted) and the region of interior M1 vertices.
    region_normal_.assign(std::max(num_regions, 0), Vec3::Zero());
    vertex_region_.assign(m.num_vertices(), -2);
    for (int f = 0; f < m.num_faces(); ++f) {
      int r = face_region[f];
      if (r >= 0 && r < num_regions) region_normal_[r] += face_normal_area(m, f);
      for (int v : m.faces[f]) {
        int& vr = vertex_region_[v];
        vr = (vr == -2) ? r : (vr == r ? vr : -1);
      }
    }
    for (Vec3& nrm : region_normal_) {
      double l = nrm.norm();
      if (l > 0) nrm /= l;
    }
    for (int v : cut.boundary) vertex_region_[v] = -1;
    for (int& vr : vertex_region_)
      if (vr == -2) vr = -1;
    vertices_ = net.vertices;
    steiner_.assign(vertices_.size(), 0);
  }

  void build(TriangulateReport& rep) {
    std::vector<CDT::Vertex_handle> handles(vertices_.size());
    for (size_t i = 0; i < vertices_.size(); ++i) {
      const Vec2& p = vertices_[i].uv;
      size_t before = cdt_.number_of_vertices();
      auto h = cdt_.insert(Point(p.x(), p.y()));
      if (cdt_.number_of_vertices() == before) {
        std::ostringstream s;
        s << "triangulate: simplified vertices " << h->info() << " and " << i
          << " coincide in uv at (" << p.x() << ", " << p.y() << ")";
        throw ProcessingError(s.str());
      }
      h->info() = static_cast<int>(i);
      handles[i] = h;
    }
    std::set<std::pair<int, int>> seen;
    for (const SimplifiedCurve& c : net_.curves)
      for (size_t k = 1; k < c.vertices.size(); ++k) {
        int a = c.vertices[k - 1], b = c.vertices[k];
        if (a == b) continue;
        if (!seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
        cdt_.insert_constraint(handles[a], handles[b]);
        constraints_.push_back({a, b});
      }
    rep.num_constraint_vertices = static_cast<int>(vertices_.size());
    rep.num_constraints = static_cast<int>(constraints_.size());
    if (cdt_.number_of_vertices() != vertices_.size()) {
      std::ostringstream s;
      s << "triangulate: the simplified curves intersect ("
        << cdt_.number_of_vertices() - vertices_.size() << " intersection vertices created)";
      throw ProcessingError(s.str());
    }
    mark();
  }

  // Outside faces by flood fill from the infinite faces across unconstrained edges; then the
  // inside components and their regions.
  void mark() {
    for (auto f = cdt_.all_faces_begin(); f != cdt_.all_faces_end(); ++f) f->info() = FaceInfo{};
    std::deque<CDT::Face_handle> q;
    for (auto f = cdt_.all_faces_begin(); f != cdt_.all_faces_end(); ++f)
      if (cdt_.is_infinite(f)) {
        f->info().state = 1;
        q.push_back(f);
      }
    auto flood = [&](int state, int comp) {
      while (!q.empty()) {
        auto f = q.front();
        q.pop_front();
        for (int i = 0; i < 3; ++i) {
          if (cdt_.is_constrained(CDT::Edge(f, i))) continue;
          auto g = f->neighbor(i);
          if (g->info().state != 0) continue;
          g->info().state = state;
          g->info().component = comp;
          q.push_back(g);
        }
      }
    };
    flood(1, -1);
    num_components_ = 0;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 0) continue;
      f->info().state = 2;
      f->info().component = num_components_;
      q.push_back(f);
      flood(2, num_components_);
      ++num_components_;
    }
    num_inside_ = 0;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
      if (f->info().state == 2) f->info().index = num_inside_++;
    // Region of each component: uv-area-weighted vote of the M1 face region at the centroids.
    std::vector<std::map<int, double>> votes(num_components_);
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      Vec2 a = uvof(f->vertex(0)), b = uvof(f->vertex(1)), c = uvof(f->vertex(2));
      double area = 0.5 * std::abs(cross2(b - a, c - a));
      int r = region_at((a + b + c) / 3.0);
      if (r >= 0) votes[f->info().component][r] += area + 1e-300;
    }
    component_region_.assign(num_components_, -1);
    for (int c = 0; c < num_components_; ++c) {
      double best = -1;
      for (auto [r, w] : votes[c])
        if (w > best) best = w, component_region_[c] = r;
    }
  }

  // 3D distance of M1 vertex v to the plane of the lifted triangulation face over its uv.
  double deviation_from_triangulation(int v) const {
    const Vec2& p = uv_[v];
    auto f = cdt_.locate(Point(p.x(), p.y()));
    if (f == nullptr || cdt_.is_infinite(f)) return std::numeric_limits<double>::infinity();
    const Vec3& a = vertices_[f->vertex(0)->info()].position;
    const Vec3& b = vertices_[f->vertex(1)->info()].position;
    const Vec3& c = vertices_[f->vertex(2)->info()].position;
    Vec3 n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) return std::numeric_limits<double>::infinity();
    return std::abs((cut_.mesh.positions[v] - a).dot(n.normalized()));
  }

  // §3.6: per region, the interior M1 vertex farthest (3D) from the region's simplified
  // boundary and earlier Steiner points, while that distance >= threshold; a candidate that the
  // current triangulation already follows within flat_tolerance (3D distance to the plane of the
  // lifted face over it) is skipped for the next farthest.
  int add_steiner(double threshold, int max_per_region, double flat_tolerance) {
    const TriMesh& m = cut_.mesh;
    std::vector<std::vector<int>> candidates(num_regions_);
    for (int v = 0; v < m.num_vertices(); ++v)
      if (vertex_region_[v] >= 0 && vertex_region_[v] < num_regions_)
        candidates[vertex_region_[v]].push_back(v);
    std::vector<std::vector<std::array<int, 2>>> boundary(num_regions_);
    for (const SimplifiedCurve& c : net_.curves)
      for (size_t k = 1; k < c.vertices.size(); ++k)
        for (int r : {c.region_left, c.region_right})
          if (r >= 0 && r < num_regions_) boundary[r].push_back({c.vertices[k - 1], c.vertices[k]});
    int added = 0;
    std::vector<Vec2> new_points;
    for (int r = 0; r < num_regions_; ++r) {
      auto& cand = candidates[r];
      if (cand.empty() || max_per_region == 0) continue;
      std::vector<double> d(cand.size(), std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < cand.size(); ++i) {
        const Vec3& p = m.positions[cand[i]];
        for (auto [a, b] : boundary[r])
          d[i] = std::min(d[i],
                          point_segment_distance(p, vertices_[a].position, vertices_[b].position));
        // Only vertices whose uv lies in a triangulation component of region r.
        if (component_region_at(uv_[cand[i]]) != r) d[i] = -1.0;
      }
      for (int k = 0; k < max_per_region;) {
        size_t best = std::max_element(d.begin(), d.end()) - d.begin();
        if (!(d[best] >= threshold) || !std::isfinite(d[best])) break;
        int v = cand[best];
        if (flat_tolerance > 0.0 && deviation_from_triangulation(v) < flat_tolerance) {
          d[best] = -1.0;  // the current triangulation already follows the surface here
          continue;
        }
        ++k;
        insert_m1_vertex(v);
        ++added;
        const Vec3& p = m.positions[v];
        for (size_t i = 0; i < cand.size(); ++i)
          d[i] = std::min(d[i], (m.positions[cand[i]] - p).norm());
      }
    }
    if (added) mark();
    return added;
  }

  // Fidelity pass: per inside face, the interior M1 vertex strictly inside it farthest from the
  // plane of the lifted face; inserted when farther than `tolerance`. Returns the number added;
  // *max_dev = the largest deviation found (before insertion).
  int fidelity_round(double tolerance, double* max_dev) {
    std::vector<int> chosen;
    *max_dev = 0.0;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      const Vec2 pa = uvof(f->vertex(0)), pb = uvof(f->vertex(1)), pc = uvof(f->vertex(2));
      const Vec3& a = vertices_[f->vertex(0)->info()].position;
      const Vec3& b = vertices_[f->vertex(1)->info()].position;
      const Vec3& c = vertices_[f->vertex(2)->info()].position;
      Vec3 n = (b - a).cross(c - a);
      if (!(n.norm() > 0.0)) continue;
      n.normalize();
      int best = -1;
      double best_d = 0.0;
      for_each_inner_m1_vertex(pa, pb, pc, [&](int v) {
        const double d = std::abs((cut_.mesh.positions[v] - a).dot(n));
        if (d > best_d) best_d = d, best = v;
      });
      *max_dev = std::max(*max_dev, best_d);
      if (best >= 0 && best_d > tolerance) chosen.push_back(best);
    }
    for (int v : chosen) insert_m1_vertex(v);
    if (!chosen.empty()) mark();
    return static_cast<int>(chosen.size());
  }

  // Area pass (issue 12): the finest level gives every base face the same number of samples,
  // so a base face much larger than the others is where the limit surface is coarsest. Every
  // inside face whose 3D area exceeds `factor` times the mean gets the interior M1 vertex most
  // central in it (largest smallest barycentric weight in uv) as a Steiner point.
  int area_round(double factor) {
    std::vector<std::pair<CDT::Face_handle, double>> faces;
    double total = 0.0;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      const Vec3& a = vertices_[f->vertex(0)->info()].position;
      const Vec3& b = vertices_[f->vertex(1)->info()].position;
      const Vec3& c = vertices_[f->vertex(2)->info()].position;
      const double area = 0.5 * (b - a).cross(c - a).norm();
      faces.emplace_back(f, area);
      total += area;
    }
    if (faces.empty()) return 0;
    const double limit = factor * total / static_cast<double>(faces.size());
    std::vector<int> chosen;
    for (const auto& [f, area] : faces) {
      if (!(area > limit)) continue;
      const Vec2 pa = uvof(f->vertex(0)), pb = uvof(f->vertex(1)), pc = uvof(f->vertex(2));
      int best = -1;
      double best_w = 0.0;
      for_each_inner_m1_vertex(pa, pb, pc, [&](int v) {
        Vec3 w;
        if (barycentric(uv_[v], pa, pb, pc, &w) && w.minCoeff() > best_w)
          best_w = w.minCoeff(), best = v;
      });
      if (best >= 0) chosen.push_back(best);
    }
    for (int v : chosen) insert_m1_vertex(v);
    if (!chosen.empty()) mark();
    return static_cast<int>(chosen.size());
  }

  // Input normal over each inside face's footprint: the area-weighted normal of the M1 faces
  // whose uv centroid falls inside it (or, for faces that hold no centroid, the M1 face under
  // the face's own centroid).
  std::vector<Vec3> footprint_normals() const {
    const TriMesh& m = cut_.mesh;
    std::vector<Vec3> n(num_inside_, Vec3::Zero());
    CDT::Face_handle hint;
    for (int f = 0; f < m.num_faces(); ++f) {
      const Face& t = m.faces[f];
      Vec2 g = (uv_[t[0]] + uv_[t[1]] + uv_[t[2]]) / 3.0;
      auto h = hint == CDT::Face_handle() ? cdt_.locate(Point(g.x(), g.y()))
                                          : cdt_.locate(Point(g.x(), g.y()), hint);
      if (h == CDT::Face_handle() || cdt_.is_infinite(h)) continue;
      hint = h;
      if (h->info().state == 2) n[h->info().index] += face_normal_area(m, f);
    }
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      Vec3& v = n[f->info().index];
      if (v.norm() == 0.0) {
        int mf = m1_face_at((uvof(f->vertex(0)) + uvof(f->vertex(1)) + uvof(f->vertex(2))) / 3.0);
        if (mf >= 0) v = face_normal_area(m, mf);
      }
      double l = v.norm();
      if (l > 0) v /= l;
    }
    return n;
  }

  bool is_folded(CDT::Face_handle f, const std::vector<Vec3>& footprint, double fold_cos) const {
    const Vec3& a = vertices_[f->vertex(0)->info()].position;
    const Vec3& b = vertices_[f->vertex(1)->info()].position;
    const Vec3& c = vertices_[f->vertex(2)->info()].position;
    Vec3 n = (b - a).cross(c - a);
    const Vec3& ref = footprint[f->info().index];
    if (n.norm() == 0.0 || ref.norm() == 0.0) return false;
    return n.normalized().dot(ref) < fold_cos;
  }

  // Quality pass: Steiner points inside folded faces and faces with a small 3D angle. A point is
  // kept only when it repairs its face: the faces the insertion creates (all incident to the new
  // vertex) must not fold and must reach the angle bound (a folded face: min(bound, its own
  // smallest angle)); otherwise it is removed again and the next candidate is tried (interior M1
  // vertices inside the face, farthest from its corners first, up to kQualityTries). The pass is
  // the one tolerance-free step of the triangulation, and without this test it could add points
  // that cannot help: next to a long constrained edge, a face with that edge and the new point
  // stays a sliver or fold however many points go in, and each round added one more (fandisk at
  // epsilon 6 %: 16 points along one simplified curve, more faces than at 4 %). What it cannot
  // repair stays for the base-mesh angle repair (stage 8) and is reported.
  int quality_round(double min_angle, double fold_cos, int* bad_angle, int* folded) {
    constexpr int kQualityTries = 8;
    *bad_angle = 0;
    *folded = 0;
    struct Bad {
      CDT::Vertex_handle v[3];
      int component;
      bool fold;
      double angle;
      std::vector<int> candidates;
    };
    std::vector<Bad> bads;
    const std::vector<Vec3> footprint = footprint_normals();
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      int i0 = f->vertex(0)->info(), i1 = f->vertex(1)->info(), i2 = f->vertex(2)->info();
      const Vec3 &a = vertices_[i0].position, &b = vertices_[i1].position,
                 &c = vertices_[i2].position;
      double ang = min_triangle_angle_deg(a, b, c);
      bool fold = is_folded(f, footprint, fold_cos);
      bool bad = ang < min_angle;
      if (!bad && !fold) continue;
      *bad_angle += bad;
      *folded += fold;
      Bad item{{f->vertex(0), f->vertex(1), f->vertex(2)}, f->info().component, fold, ang, {}};
      item.candidates = inner_m1_vertices_by_distance(uvof(f->vertex(0)), uvof(f->vertex(1)),
                                                      uvof(f->vertex(2)), a, b, c, kQualityTries);
      bads.push_back(std::move(item));
    }
    int added = 0;
    bool changed = false;
    for (const Bad& item : bads) {
      CDT::Face_handle fh;
      if (!cdt_.is_face(item.v[0], item.v[1], item.v[2], fh)) continue;  // changed this round
      const double need = item.fold ? std::min(min_angle, item.angle) : min_angle;
      for (int v : item.candidates) {
        CDT::Vertex_handle h = insert_m1_vertex(v);
        if (h == CDT::Vertex_handle()) continue;
        changed = true;
        bool ok = true;
        auto fc = cdt_.incident_faces(h), done = fc;
        do {
          if (cdt_.is_infinite(fc)) {
            ok = false;
            break;
          }
          fc->info().state = 2;
          fc->info().component = item.component;
          const Vec3& a = vertices_[fc->vertex(0)->info()].position;
          const Vec3& b = vertices_[fc->vertex(1)->info()].position;
          const Vec3& c = vertices_[fc->vertex(2)->info()].position;
          if (min_triangle_angle_deg(a, b, c) < need) {
            ok = false;
            break;
          }
          const Vec3 ref =
              footprint_normal(uvof(fc->vertex(0)), uvof(fc->vertex(1)), uvof(fc->vertex(2)));
          const Vec3 n = (b - a).cross(c - a);
          if (ref.norm() > 0.0 && n.norm() > 0.0 && n.normalized().dot(ref) < fold_cos) {
            ok = false;
            break;
          }
        } while (++fc != done);
        if (ok) {
          ++added;
          break;
        }
        cdt_.remove(h);
        vertices_.pop_back();
        steiner_.pop_back();
      }
    }
    if (changed) mark();
    return added;
  }

  // Input normal over the footprint of uv triangle (pa, pb, pc), as footprint_normals() has it
  // for a face of the triangulation: the area-weighted normal of the M1 faces whose uv centroid
  // lies inside it, else the normal of the M1 face under its centroid; unit or zero.
  Vec3 footprint_normal(const Vec2& pa, const Vec2& pb, const Vec2& pc) const {
    const TriMesh& m = cut_.mesh;
    Vec3 n = Vec3::Zero();
    std::set<int> seen;
    const Vec2 lo = pa.cwiseMin(pb).cwiseMin(pc), hi = pa.cwiseMax(pb).cwiseMax(pc);
    face_grid_->for_box(lo, hi, [&](int f) {
      if (!seen.insert(f).second) return;
      const Face& t = m.faces[f];
      const Vec2 g = (uv_[t[0]] + uv_[t[1]] + uv_[t[2]]) / 3.0;
      Vec3 w;
      if (barycentric(g, pa, pb, pc, &w) && w.minCoeff() >= 0.0) n += face_normal_area(m, f);
    });
    if (n.norm() == 0.0) {
      const int mf = m1_face_at((pa + pb + pc) / 3.0);
      if (mf >= 0) n = face_normal_area(m, mf);
    }
    const double l = n.norm();
    return l > 0.0 ? Vec3(n / l) : n;
  }

  // Up to `limit` interior M1 vertices strictly inside uv triangle (pa, pb, pc), farthest (3D)
  // from its corners first.
  std::vector<int> inner_m1_vertices_by_distance(const Vec2& pa, const Vec2& pb, const Vec2& pc,
                                                 const Vec3& a, const Vec3& b, const Vec3& c,
                                                 int limit) const {
    std::vector<std::pair<double, int>> found;
    for_each_inner_m1_vertex(pa, pb, pc, [&](int v) {
      const Vec3& p = cut_.mesh.positions[v];
      found.push_back({std::min({(p - a).norm(), (p - b).norm(), (p - c).norm()}), v});
    });
    const size_t k = std::min(found.size(), static_cast<size_t>(std::max(limit, 0)));
    std::partial_sort(found.begin(), found.begin() + k, found.end(),
                      [](const auto& x, const auto& y) {
                        return x.first > y.first || (x.first == y.first && x.second < y.second);
                      });
    std::vector<int> out;
    for (size_t i = 0; i < k; ++i) out.push_back(found[i].second);
    return out;
  }

  // Stitch pass (any topology): base_mesh merges the two uv copies of every seam vertex, so an
  // inside face whose corners copy the same input vertex, or a 3D edge (pair of stitched
  // vertices) used by more than two faces (a vertex whose fan reaches both copies of a seam
  // segment, common near the short loops of a genus > 0 cut graph), would give a degenerate or
  // non-manifold base mesh. Such faces get the interior M1 vertex farthest from their corners.
  // Returns the number of points added; *bad = offending faces found.
  int stitch_round(int* bad) {
    *bad = 0;
    auto ident = [&](int i) {
      const int cv = vertices_[i].cut_vertex;
      return cv >= 0 ? cut_.input_vertex[cv] : -2 - i;
    };
    std::map<std::pair<int, int>, std::vector<CDT::Face_handle>> edge_faces;
    // (face, offending identity pair)
    std::vector<std::pair<CDT::Face_handle, std::pair<int, int>>> offending;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      const int id[3] = {ident(f->vertex(0)->info()), ident(f->vertex(1)->info()),
                         ident(f->vertex(2)->info())};
      bool collapsed = false;
      for (int k = 0; k < 3; ++k)
        if (id[k] == id[(k + 1) % 3]) {
          offending.push_back({f, {id[k], id[k]}});
          collapsed = true;
        }
      if (collapsed) continue;
      for (int k = 0; k < 3; ++k) edge_faces[std::minmax(id[k], id[(k + 1) % 3])].push_back(f);
    }
    // Real boundary segments keep one face each (else a hole of the input gets closed).
    std::set<std::pair<int, int>> real_boundary;
    for (const SimplifiedCurve& c : net_.curves)
      if (c.kind == SimplifyCurveKind::DomainBoundary)
        for (size_t k = 1; k < c.vertices.size(); ++k)
          real_boundary.insert(std::minmax(ident(c.vertices[k - 1]), ident(c.vertices[k])));
    for (const auto& [e, fs] : edge_faces)
      if (fs.size() > (real_boundary.count(e) ? 1u : 2u))
        for (CDT::Face_handle f : fs) offending.push_back({f, e});
    *bad = static_cast<int>(offending.size());
    // Prefer an interior M1 vertex inside the face (exact position); else split the offending
    // unconstrained uv edge at its midpoint (position p^-1 of the midpoint).
    std::vector<int> chosen;
    std::set<int> chosen_set;
    std::set<std::pair<int, int>> split_set;
    std::vector<Vec2> splits;
    for (const auto& [f, e] : offending) {
      const Vec3& a = vertices_[f->vertex(0)->info()].position;
      const Vec3& b = vertices_[f->vertex(1)->info()].position;
      const Vec3& c = vertices_[f->vertex(2)->info()].position;
      int v =
          best_inner_m1_vertex(uvof(f->vertex(0)), uvof(f->vertex(1)), uvof(f->vertex(2)), a, b, c);
      if (v >= 0) {
        if (chosen_set.insert(v).second) chosen.push_back(v);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const int i = f->vertex((k + 1) % 3)->info(), j = f->vertex((k + 2) % 3)->info();
        if (std::minmax(ident(i), ident(j)) != std::minmax(e.first, e.second)) continue;
        if (cdt_.is_constrained(CDT::Edge(f, k))) continue;
        if (!split_set.insert(std::minmax(i, j)).second) continue;
        splits.push_back(0.5 * (vertices_[i].uv + vertices_[j].uv));
      }
    }
    for (int v : chosen) insert_m1_vertex(v);
    int added = static_cast<int>(chosen.size());
    for (const Vec2& p : splits) added += insert_uv_point(p);
    if (added > 0) mark();
    return added;
  }

  // A Steiner point at uv p with position p^-1(p) (barycentric on the M1 face under it).
  int insert_uv_point(const Vec2& p) {
    const int f = m1_face_at(p);
    if (f < 0) return 0;
    const Face& t = cut_.mesh.faces[f];
    Vec3 w;
    if (!barycentric(p, uv_[t[0]], uv_[t[1]], uv_[t[2]], &w)) return 0;
    w = w.cwiseMax(0.0);
    w /= w.sum();
    SimplifiedVertex sv;
    sv.uv = p;
    sv.position = w[0] * cut_.mesh.positions[t[0]] + w[1] * cut_.mesh.positions[t[1]] +
                  w[2] * cut_.mesh.positions[t[2]];
    const size_t before = cdt_.number_of_vertices();
    auto h = cdt_.insert(Point(p.x(), p.y()));
    if (cdt_.number_of_vertices() == before) return 0;
    h->info() = static_cast<int>(vertices_.size());
    vertices_.push_back(sv);
    steiner_.push_back(1);
    return 1;
  }

  void stats(double min_angle, double fold_cos, TriangulateReport& rep) const {
    rep.min_angle_deg = 180.0;
    rep.num_bad_angle_faces = rep.num_folded_faces = 0;
    const std::vector<Vec3> footprint = footprint_normals();
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) continue;
      const Vec3& a = vertices_[f->vertex(0)->info()].position;
      const Vec3& b = vertices_[f->vertex(1)->info()].position;
      const Vec3& c = vertices_[f->vertex(2)->info()].position;
      double ang = min_triangle_angle_deg(a, b, c);
      rep.min_angle_deg = std::min(rep.min_angle_deg, ang);
      rep.num_bad_angle_faces += ang < min_angle;
      rep.num_folded_faces += is_folded(f, footprint, fold_cos);
    }
  }

  PlanarTriangulation result(TriangulateReport& rep) const {
    PlanarTriangulation t;
    t.vertices = vertices_;
    t.steiner = steiner_;
    t.constraints = constraints_;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (f->info().state != 2) {
        ++rep.num_removed_outside;
        continue;
      }
      t.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
      t.triangle_region.push_back(component_region_[f->info().component]);
    }
    rep.num_triangles = static_cast<int>(t.triangles.size());
    return t;
  }

 private:
  Vec2 uvof(CDT::Vertex_handle v) const { return Vec2(v->point().x(), v->point().y()); }

  int region_at(const Vec2& p) const {
    int f = m1_face_at(p);
    return f < 0 ? -1 : face_region_[f];
  }

  int m1_face_at(const Vec2& p) const {
    const TriMesh& m = cut_.mesh;
    int best = -1;
    double best_w = -1e300;
    for (int f : face_grid_->at(p)) {
      const Face& t = m.faces[f];
      Vec3 w;
      if (!barycentric(p, uv_[t[0]], uv_[t[1]], uv_[t[2]], &w)) continue;
      double mn = w.minCoeff();
      if (mn > best_w) best_w = mn, best = f;
      if (mn >= 0) break;
    }
    if (best < 0 || best_w < -1e-6) return -1;
    return best;
  }

  int component_region_at(const Vec2& p) const {
    auto f = cdt_.locate(Point(p.x(), p.y()));
    if (f == nullptr || cdt_.is_infinite(f) || f->info().state != 2) return -1;
    return component_region_[f->info().component];
  }

  // Inserts M1 vertex v as a Steiner point; returns its handle, or a null handle when a vertex
  // is already there.
  CDT::Vertex_handle insert_m1_vertex(int v) {
    SimplifiedVertex sv;
    sv.uv = uv_[v];
    sv.position = cut_.mesh.positions[v];
    sv.cut_vertex = v;
    size_t before = cdt_.number_of_vertices();
    auto h = cdt_.insert(Point(sv.uv.x(), sv.uv.y()));
    if (cdt_.number_of_vertices() == before) return CDT::Vertex_handle();  // already a vertex there
    int id = static_cast<int>(vertices_.size());
    vertices_.push_back(sv);
    steiner_.push_back(1);
    h->info() = id;
    return h;
  }

  // The interior M1 vertex strictly inside uv triangle (pa, pb, pc) farthest (3D) from its corners.
  int best_inner_m1_vertex(const Vec2& pa, const Vec2& pb, const Vec2& pc, const Vec3& a,
                           const Vec3& b, const Vec3& c) const {
    int best = -1;
    double best_d = 0.0;
    for_each_inner_m1_vertex(pa, pb, pc, [&](int v) {
      const Vec3& p = cut_.mesh.positions[v];
      double d = std::min({(p - a).norm(), (p - b).norm(), (p - c).norm()});
      if (d > best_d) best_d = d, best = v;
    });
    return best;
  }

  // Calls f(v) for every M1 vertex strictly inside uv triangle (pa, pb, pc) that is not on the
  // domain boundary (the candidates of the Steiner, fidelity and quality passes), in grid order.
  template <typename F>
  void for_each_inner_m1_vertex(const Vec2& pa, const Vec2& pb, const Vec2& pc, F&& f) const {
    const Vec2 lo = pa.cwiseMin(pb).cwiseMin(pc), hi = pa.cwiseMax(pb).cwiseMax(pc);
    vertex_grid_->for_box(lo, hi, [&](int v) {
      if (vertex_region_[v] == -1 && is_boundary(v)) return;
      Vec3 w;
      if (!barycentric(uv_[v], pa, pb, pc, &w) || w.minCoeff() <= 1e-6) return;
      f(v);
    });
  }

  bool is_boundary(int v) const {
    if (boundary_set_.empty())
      for (int b : cut_.boundary) boundary_set_.insert(b);
    return boundary_set_.count(v) > 0;
  }

  const SimplifiedNetwork& net_;
  const CutMesh& cut_;
  const std::vector<Vec2>& uv_;
  const std::vector<int>& face_region_;
  int num_regions_;
  std::unique_ptr<UvGrid> face_grid_, vertex_grid_;
  std::vector<Vec3> region_normal_;
  std::vector<int> vertex_region_;
  std::vector<SimplifiedVertex> vertices_;
  std::vector<char> steiner_;
  std::vector<std::array<int, 2>> constraints_;
  mutable std::set<int> boundary_set_;
  CDT cdt_;
  int num_components_ = 0;
  int num_inside_ = 0;
  std::vector<int> component_region_;
};

}  // namespace

PlanarTriangulation triangulate(const SimplifiedNetwork& network, const CutMesh& cut,
                                const std::vector<Vec2>& uv, const std::vector<int>& face_region,
                                int num_regions, const TriangulateOptions& options,
                                TriangulateReport* report) {
  Timer timer;
  options.validate();
  if (static_cast<int>(uv.size()) != cut.mesh.num_vertices())
    throw InvalidInput("triangulate: " + std::to_string(uv.size()) + " uv coordinates for " +
                       std::to_string(cut.mesh.num_vertices()) + " cut-mesh vertices");
  if (static_cast<int>(face_region.size()) != cut.mesh.num_faces())
    throw InvalidInput("triangulate: face_region has " + std::to_string(face_region.size()) +
                       " entries for " + std::to_string(cut.mesh.num_faces()) + " faces");
  if (network.vertices.size() < 3) throw ProcessingError("triangulate: fewer than 3 vertices");
  for (const SimplifiedCurve& c : network.curves)
    for (int v : c.vertices)
      if (v < 0 || v >= static_cast<int>(network.vertices.size()))
        throw InvalidInput("triangulate: curve " + std::to_string(c.curve) + " has vertex " +
                           std::to_string(v) + " out of range");

  TriangulateReport rep;
  Builder b(network, cut, uv, face_region, num_regions);
  b.build(rep);
  rep.num_steiner =
      b.add_steiner(options.steiner_distance_factor * network.epsilon,
                    options.max_steiner_per_region, options.steiner_flat_factor * network.epsilon);
  if (options.fidelity_factor > 0.0) {
    for (int round = 0; round < options.max_fidelity_rounds; ++round) {
      const int added =
          b.fidelity_round(options.fidelity_factor * network.epsilon, &rep.max_deviation);
      rep.num_fidelity_steiner += added;
      if (added == 0) break;
    }
  }
  if (options.area_factor > 0.0) {
    for (int round = 0; round < options.max_area_rounds; ++round) {
      const int added = b.area_round(options.area_factor);
      rep.num_area_steiner += added;
      if (added == 0) break;
    }
  }
  const double fold_cos = std::cos(options.fold_angle_deg * M_PI / 180.0);
  for (int round = 0; round < options.max_quality_rounds; ++round) {
    int bad = 0, folded = 0;
    int added = b.quality_round(options.min_angle_deg, fold_cos, &bad, &folded);
    rep.num_quality_steiner += added;
    if (added == 0) break;
  }
  for (int round = 0; round < 32; ++round) {
    int bad = 0;
    const int added = b.stitch_round(&bad);
    rep.num_quality_steiner += added;
    if (added == 0) {
      if (bad > 0)
        rep.warnings.push_back(coded_warning(
            "triangulate.seam-stitch",
            std::to_string(bad) + " base faces would be degenerate or non-manifold after seam "
                                  "stitching, so the base may be unusable along the cut",
            "Try a smaller --epsilon (convert: or --domain simplify)"));
      break;
    }
  }
  b.stats(options.min_angle_deg, fold_cos, rep);
  PlanarTriangulation t = b.result(rep);
  if (t.triangles.empty()) throw ProcessingError("triangulate: no triangle inside the domain");
  if (rep.num_bad_angle_faces > 0)
    rep.warnings.push_back(coded_warning(
        "triangulate.small-angles",
        std::to_string(rep.num_bad_angle_faces) + " base faces keep a 3D angle below " +
            std::to_string(options.min_angle_deg) +
            " degrees; such slivers make the first levels uneven and the fit less stable",
        "Try a smaller --epsilon or --steiner-flat 0 (convert: or --domain simplify)"));
  if (rep.num_folded_faces > 0)
    rep.warnings.push_back(coded_warning(
        "triangulate.folded-faces",
        std::to_string(rep.num_folded_faces) +
            " base faces fold against their region normal: the base is creased there and samples "
            "near them may land on the wrong sheet",
        "If the hierarchy's error is high, try a smaller --epsilon or --fidelity 1"));
  rep.seconds = timer.seconds();
  if (report) *report = std::move(rep);
  return t;
}

}  // namespace semireg::domain
