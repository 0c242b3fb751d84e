// QEM simplification with OpenMesh's DecimaterT and one custom module that combines the
// quadric cost (with boundary quadrics) and the topology / quality constraints.
#include "semireg/domain/query/simplify.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
// QuadricT needs vector_traits from the mesh headers first.
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/query/creases.hpp"

namespace semireg::domain {
namespace {

struct OmTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<OmTraits>;
using Quadric = OpenMesh::Geometry::QuadricT<double>;
constexpr double kPi = 3.14159265358979323846;

// Cosine of the smallest angle of triangle abc (the largest of the three cosines); 1 when
// degenerate. Comparing cosines avoids acos in the inner loop of the decimater.
double max_cos(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, const OpenMesh::Vec3d& c) {
  OpenMesh::Vec3d ab = b - a, bc = c - b, ca = a - c;
  double lab = ab.sqrnorm(), lbc = bc.sqrnorm(), lca = ca.sqrnorm();
  if (lab <= 0.0 || lbc <= 0.0 || lca <= 0.0) return 1.0;
  double ca_ = -OpenMesh::dot(ab, ca) / std::sqrt(lab * lca);  // angle at a
  double cb_ = -OpenMesh::dot(bc, ab) / std::sqrt(lbc * lab);  // angle at b
  double cc_ = -OpenMesh::dot(ca, bc) / std::sqrt(lca * lbc);  // angle at c
  return std::min(1.0, std::max({ca_, cb_, cc_}));
}

double min_angle(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, const OpenMesh::Vec3d& c) {
  return std::acos(std::clamp(max_cos(a, b, c), -1.0, 1.0));
}

// Cost: quadric error at v1's position. Legality: boundary rules, loop length, normal turn,
// smallest angle, no degenerate face.
class ModSemireg : public OpenMesh::Decimater::ModBaseT<OmMesh> {
 public:
  using Base = OpenMesh::Decimater::ModBaseT<OmMesh>;
  using CollapseInfo = OpenMesh::Decimater::CollapseInfoT<OmMesh>;

  explicit ModSemireg(OmMesh& mesh) : Base(mesh, false), mesh_(mesh) {
    mesh_.add_property(quadrics_);
  }
  ~ModSemireg() override { mesh_.remove_property(quadrics_); }

  const std::string& name() const override {
    static const std::string n("SemiregQuadric");
    return n;
  }

  void set_boundary_weight(double w) { boundary_weight_ = w; }
  void set_min_angle_deg(double d) { max_cos_allowed_ = std::cos(d * kPi / 180.0); }
  void set_max_normal_deviation_deg(double d) { min_cos_ = std::cos(d * kPi / 180.0); }

  void initialize() override {
    for (auto v : mesh_.vertices()) mesh_.property(quadrics_, v).clear();
    for (auto f : mesh_.faces()) {
      auto h = mesh_.halfedge_handle(f);
      auto v0 = mesh_.to_vertex_handle(h);
      auto v1 = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
      auto v2 = mesh_.from_vertex_handle(h);
      const auto &p0 = mesh_.point(v0), &p1 = mesh_.point(v1), &p2 = mesh_.point(v2);
      OpenMesh::Vec3d n = OpenMesh::cross(p1 - p0, p2 - p0);
      double len = n.norm();
      if (len <= 0.0) continue;
      n /= len;
      Quadric q(n[0], n[1], n[2], -OpenMesh::dot(n, p0));
      q *= 0.5 * len;
      mesh_.property(quadrics_, v0) += q;
      mesh_.property(quadrics_, v1) += q;
      mesh_.property(quadrics_, v2) += q;
    }
    if (boundary_weight_ <= 0.0) return;
    // Boundary edges: a plane through the edge, perpendicular to its face.
    for (auto h : mesh_.halfedges()) {
      if (!mesh_.is_boundary(h)) continue;
      auto ho = mesh_.opposite_halfedge_handle(h);
      auto f = mesh_.face_handle(ho);
      auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
      OpenMesh::Vec3d e = mesh_.point(b) - mesh_.point(a);
      OpenMesh::Vec3d n = mesh_.calc_face_normal(f);
      OpenMesh::Vec3d m = OpenMesh::cross(e, n);
      double len = m.norm();
      if (len <= 0.0) continue;
      m /= len;
      Quadric q(m[0], m[1], m[2], -OpenMesh::dot(m, mesh_.point(a)));
      q *= boundary_weight_ * e.sqrnorm();
      mesh_.property(quadrics_, a) += q;
      mesh_.property(quadrics_, b) += q;
    }
  }

  float collapse_priority(const CollapseInfo& ci) override {
    if (!legal(ci)) return float(Base::ILLEGAL_COLLAPSE);
    Quadric q = mesh_.property(quadrics_, ci.v0);
    q += mesh_.property(quadrics_, ci.v1);
    double err = std::max(0.0, q(ci.p1));
    return float(err);
  }

  void postprocess_collapse(const CollapseInfo& ci) override {
    mesh_.property(quadrics_, ci.v1) += mesh_.property(quadrics_, ci.v0);
  }

  //! Crease tags as pairs of vertex indices of the (garbage-collected) mesh; corners fixed.
  void set_creases(const std::vector<CreaseEdge>& creases, const std::vector<int>& corners) {
    crease_at_.assign(mesh_.n_vertices(), {});
    for (const CreaseEdge& c : creases) {
      crease_at_[c.v0].push_back({c.v1, c.sharpness});
      crease_at_[c.v1].push_back({c.v0, c.sharpness});
    }
    fixed_.assign(mesh_.n_vertices(), 0);
    for (int v : corners) fixed_[v] = 1;
  }

  //! The crease edges now, as vertex-index pairs (v0 < v1).
  std::vector<CreaseEdge> creases() const {
    std::vector<CreaseEdge> out;
    for (size_t v = 0; v < crease_at_.size(); ++v)
      for (const auto& [w, s] : crease_at_[v])
        if (static_cast<int>(v) < w) out.push_back({static_cast<int>(v), w, s});
    return out;
  }

  // A crease vertex moves only along its crease: the crease edges of v0 go to v1.
  void preprocess_collapse(const CollapseInfo& ci) override {
    if (crease_at_.empty()) return;
    const int v0 = ci.v0.idx(), v1 = ci.v1.idx();
    auto drop = [&](int at, int w) {
      auto& l = crease_at_[at];
      l.erase(std::remove_if(l.begin(), l.end(), [&](const auto& x) { return x.first == w; }),
              l.end());
    };
    for (const auto& crease : crease_at_[v0]) {
      const int w = crease.first;  // no structured binding: the lambda below captures it
      const auto sharpness = crease.second;
      drop(w, v0);
      if (w == v1) continue;
      const auto& l1 = crease_at_[v1];
      if (std::none_of(l1.begin(), l1.end(), [&](const auto& x) { return x.first == w; })) {
        crease_at_[v1].push_back({w, sharpness});
        crease_at_[w].push_back({v1, sharpness});
      }
    }
    crease_at_[v0].clear();
  }

 private:
  // Never collapse across a crease: a vertex on a crease collapses only along it (when it is
  // inside one crease curve), a corner or a crease end or junction not at all.
  bool crease_legal(const CollapseInfo& ci) const {
    if (crease_at_.empty()) return true;
    const int v0 = ci.v0.idx(), v1 = ci.v1.idx();
    if (fixed_[v0]) return false;
    const auto& l = crease_at_[v0];
    if (l.empty()) return true;
    return l.size() == 2 && (l[0].first == v1 || l[1].first == v1);
  }

  bool legal(const CollapseInfo& ci) {
    if (!crease_legal(ci)) return false;
    const bool b0 = mesh_.is_boundary(ci.v0);
    const bool edge_boundary = mesh_.is_boundary(ci.v0v1) || mesh_.is_boundary(ci.v1v0);
    if (b0) {
      // A boundary vertex moves only along the boundary.
      if (!edge_boundary) return false;
    }
    if (edge_boundary) {
      // Never shrink a boundary loop below 3 edges.
      auto hb = mesh_.is_boundary(ci.v0v1) ? ci.v0v1 : ci.v1v0;
      int len = 1;
      for (auto h = mesh_.next_halfedge_handle(hb); h != hb && len <= 3;
           h = mesh_.next_halfedge_handle(h))
        ++len;
      if (len <= 3) return false;
    }
    // Faces around v0 that survive, with v0 moved to p1: no fold-over, no degenerate face, and
    // no smallest angle below the threshold unless the faces around v0 were already worse.
    double new_cos = -1.0;
    for (auto h : mesh_.voh_range(ci.v0)) {
      auto f = mesh_.face_handle(h);
      if (!f.is_valid() || f == ci.fl || f == ci.fr) continue;
      auto hn = mesh_.next_halfedge_handle(h);
      const auto& pa = mesh_.point(mesh_.to_vertex_handle(h));
      const auto& pb = mesh_.point(mesh_.to_vertex_handle(hn));
      OpenMesh::Vec3d n_old = OpenMesh::cross(pa - ci.p0, pb - ci.p0);
      OpenMesh::Vec3d n_new = OpenMesh::cross(pa - ci.p1, pb - ci.p1);
      double lo = n_old.norm(), ln = n_new.norm();
      if (!(ln > 1e-14 * (pa - pb).sqrnorm())) return false;  // degenerate
      if (lo > 0.0 && OpenMesh::dot(n_old, n_new) < min_cos_ * lo * ln) return false;
      new_cos = std::max(new_cos, max_cos(ci.p1, pa, pb));
    }
    if (new_cos > max_cos_allowed_) {
      double old_cos = -1.0;
      for (auto h : mesh_.voh_range(ci.v0)) {
        if (!mesh_.face_handle(h).is_valid()) continue;
        const auto& pa = mesh_.point(mesh_.to_vertex_handle(h));
        const auto& pb = mesh_.point(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)));
        old_cos = std::max(old_cos, max_cos(ci.p0, pa, pb));
      }
      if (new_cos > old_cos) return false;
    }
    return true;
  }

  OmMesh& mesh_;
  double boundary_weight_ = 0.0;
  double max_cos_allowed_ = 1.0;
  double min_cos_ = 0.0;
  OpenMesh::VPropHandleT<Quadric> quadrics_;
  std::vector<std::vector<std::pair<int, double>>> crease_at_;  // per vertex: crease neighbours
  std::vector<char> fixed_;                                     // per vertex: a corner tag
};

// The input's crease tags in the decimated mesh's vertex numbering (tags on dropped vertices or
// naming no vertex go).
struct CreaseTags {
  std::vector<CreaseEdge> creases;
  std::vector<int> corners;
};

CreaseTags crease_tags(const TriMesh& mesh, const std::vector<int>& now_of) {
  CreaseTags t;
  const int nv = static_cast<int>(now_of.size());
  auto at = [&](int v) { return v >= 0 && v < nv ? now_of[v] : -1; };
  for (const CreaseEdge& c : mesh.creases)
    if (at(c.v0) >= 0 && at(c.v1) >= 0 && at(c.v0) != at(c.v1))
      t.creases.push_back({at(c.v0), at(c.v1), c.sharpness});
  for (const CornerVertex& c : mesh.corners)
    if (at(c.v) >= 0) t.corners.push_back(at(c.v));
  return t;
}

struct OmTopology {
  int euler = 0;
  int loops = 0;
};

OmTopology om_topology(OmMesh& m) {
  OmTopology t;
  int v = 0, e = 0, f = 0;
  for (auto vh : m.vertices()) {
    (void)vh;
    ++v;
  }
  for (auto eh : m.edges()) {
    (void)eh;
    ++e;
  }
  for (auto fh : m.faces()) {
    (void)fh;
    ++f;
  }
  t.euler = v - e + f;
  std::vector<char> visited(m.n_halfedges(), 0);
  for (auto h : m.halfedges()) {
    if (!m.is_boundary(h) || visited[h.idx()]) continue;
    ++t.loops;
    auto g = h;
    do {
      visited[g.idx()] = 1;
      g = m.next_halfedge_handle(g);
    } while (g != h);
  }
  return t;
}

// The input as an OpenMesh mesh, vertex i of the input is vertex i of `om`. OpenMesh prints a
// line per rejected face; the first one is reported here instead.
void build_openmesh(const TriMesh& mesh, OmMesh& om) {
  std::vector<OmMesh::VertexHandle> vh(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    if (!p.allFinite()) {
      throw InvalidInput("simplify: vertex " + std::to_string(i) + " has a non-finite position");
    }
    vh[i] = om.add_vertex(OpenMesh::Vec3d(p.x(), p.y(), p.z()));
  }
  {
    // OpenMesh prints a line per rejected face; we report the first one ourselves.
    omerr().disable();
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const Face& t = mesh.faces[f];
      for (int k = 0; k < 3; ++k) {
        if (t[k] < 0 || t[k] >= mesh.num_vertices())
          throw InvalidInput("simplify: face " + std::to_string(f) +
                             " has an invalid vertex index");
      }
      auto fh = om.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
      if (!fh.is_valid()) {
        omerr().enable();
        throw InvalidInput("simplify: face " + std::to_string(f) +
                           " makes the mesh non-manifold or inconsistently oriented");
      }
    }
    omerr().enable();
  }
}

// Collapses edges down to the target face count (the constraints relaxed step by step when
// the decimater stalls and options.relax_when_stalled), keeps `creases` and `now_of` (input
// vertex -> current index) through the garbage collection, adds the warnings; returns the
// smallest-angle constraint in force at the end.
double collapse_to_target(OmMesh& om, OpenMesh::VPropHandleT<int> original, const CreaseTags& tags,
                          const SimplifyOptions& options, std::vector<int>& now_of,
                          std::vector<CreaseEdge>& creases_now, SimplifyReport& rep) {
  const size_t target = static_cast<size_t>(options.target_faces);
  double angle_now = options.min_angle_deg;
  double max_dev = options.max_normal_deviation_deg;
  if (om.n_faces() <= target) return angle_now;
  OpenMesh::Decimater::DecimaterT<OmMesh> dec(om);
  OpenMesh::Decimater::ModHandleT<ModSemireg> hmod;
  dec.add(hmod);
  dec.module(hmod).set_boundary_weight(options.boundary_weight);
  dec.module(hmod).set_min_angle_deg(angle_now);
  dec.module(hmod).set_max_normal_deviation_deg(max_dev);
  if (!dec.initialize()) throw ProcessingError("simplify: the decimater did not initialise");
  dec.module(hmod).set_creases(tags.creases, tags.corners);
  size_t faces = om.n_faces();
  (void)faces;
  for (;;) {
    rep.num_collapses += static_cast<int>(dec.decimate_to_faces(0, target));
    // n_faces() counts deleted faces until garbage collection; count live ones.
    size_t live = 0;
    for (auto f : om.faces()) {
      (void)f;
      ++live;
    }
    faces = live;
    if (faces <= target || !options.relax_when_stalled) break;
    if (angle_now > 1.0) {
      angle_now *= 0.5;
    } else if (angle_now > 0.0) {
      angle_now = 0.0;
    } else if (max_dev < 90.0) {
      max_dev = 90.0;
    } else if (max_dev < 120.0) {
      max_dev = 120.0;
    } else {
      break;
    }
    ++rep.num_relaxations;
    dec.module(hmod).set_min_angle_deg(angle_now);
    dec.module(hmod).set_max_normal_deviation_deg(max_dev);
  }
  creases_now = dec.module(hmod).creases();
  for (CreaseEdge& c : creases_now) {  // current index -> input index (survives the collection)
    c.v0 = om.property(original, om.vertex_handle(c.v0));
    c.v1 = om.property(original, om.vertex_handle(c.v1));
  }
  om.garbage_collection();
  std::fill(now_of.begin(), now_of.end(), -1);
  for (auto v : om.vertices()) now_of[om.property(original, v)] = v.idx();
  for (CreaseEdge& c : creases_now) c.v0 = now_of[c.v0], c.v1 = now_of[c.v1];
  if (om.n_faces() > target) {
    rep.warnings.push_back(coded_warning(
        "simplify.above-target",
        "simplify: stopped at " + std::to_string(om.n_faces()) + " faces above the target " +
            std::to_string(target) +
            " (no collapse keeps the topology and the constraints): the base is finer than asked",
        "Usually harmless; fewer --levels keep the finest level's size down"));
  }
  if (rep.num_relaxations > 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "simplify: constraints relaxed %d times to reach the target (min angle "
                  "%.2f deg, max normal turn %.0f deg)",
                  rep.num_relaxations, angle_now, max_dev);
    rep.warnings.push_back(coded_warning(
        "simplify.relaxed", buf, "Thin base faces may follow; compare with a larger --base-faces"));
  }
  return angle_now;
}

// The decimated mesh as a TriMesh: crease tags in its indices, the input's tagged corners kept,
// the angle figures of the report.
TriMesh extract_mesh(const OmMesh& om, const TriMesh& mesh, const std::vector<int>& now_of,
                     std::vector<CreaseEdge> creases_now, SimplifyReport& rep) {
  TriMesh out;
  out.positions.reserve(om.n_vertices());
  for (auto v : om.vertices()) {
    const auto& p = om.point(v);
    out.positions.emplace_back(p[0], p[1], p[2]);
  }
  out.faces.reserve(om.n_faces());
  double min_all = 180.0, sum_min = 0.0;
  for (auto f : om.faces()) {
    Face t;
    int k = 0;
    for (auto v : om.fv_range(f)) t[k++] = v.idx();
    out.faces.push_back(t);
    double a = min_angle(om.point(om.vertex_handle(t[0])), om.point(om.vertex_handle(t[1])),
                         om.point(om.vertex_handle(t[2]))) *
               180.0 / kPi;
    min_all = std::min(min_all, a);
    sum_min += a;
  }
  out.creases = std::move(creases_now);
  out.corners = crease_corners(out, out.creases);
  for (const CornerVertex& c : mesh.corners) {  // tagged corners never move, so they survive
    const int v = c.v >= 0 && c.v < static_cast<int>(now_of.size()) ? now_of[c.v] : -1;
    const bool listed = std::any_of(out.corners.begin(), out.corners.end(),
                                    [&](const CornerVertex& x) { return x.v == v; });
    if (v >= 0 && !listed) out.corners.push_back({v, c.sharpness});
  }
  rep.output_faces = out.num_faces();
  rep.output_vertices = out.num_vertices();
  rep.min_angle_deg = out.faces.empty() ? 0.0 : min_all;
  rep.mean_min_angle_deg = out.faces.empty() ? 0.0 : sum_min / out.num_faces();
  return out;
}

}  // namespace

void SimplifyOptions::validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream s;
    s << "simplify: option " << field << " = " << value << " breaks the rule " << rule;
    throw InvalidOptions(s.str());
  };
  if (target_faces < 4) fail("target_faces", target_faces, ">= 4");
  if (!(min_angle_deg >= 0.0 && min_angle_deg < 60.0))
    fail("min_angle_deg", min_angle_deg, "[0, 60)");
  if (!(max_normal_deviation_deg > 0.0 && max_normal_deviation_deg < 180.0))
    fail("max_normal_deviation_deg", max_normal_deviation_deg, "(0, 180)");
  if (!(boundary_weight >= 0.0) || !std::isfinite(boundary_weight))
    fail("boundary_weight", boundary_weight, ">= 0 and finite");
}

std::string SimplifyReport::brief() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "simplify: %d -> %d faces (%d vertices), %d collapses, min angle %.1f deg, "
                "%d relaxations, %.2f s",
                input_faces, output_faces, output_vertices, num_collapses, min_angle_deg,
                num_relaxations, seconds);
  return buf;
}

TriMesh simplify_mesh(const TriMesh& mesh, const SimplifyOptions& options, SimplifyReport* report) {
  Timer timer;
  options.validate();
  if (mesh.faces.empty()) throw InvalidInput("simplify: the mesh has no faces");
  SimplifyReport rep;
  rep.input_faces = mesh.num_faces();
  rep.input_vertices = mesh.num_vertices();

  OmMesh om;
  build_openmesh(mesh, om);
  OpenMesh::VPropHandleT<int> original;  // input vertex index, through garbage collections
  om.add_property(original);
  for (auto v : om.vertices()) om.property(original, v) = v.idx();
  for (auto v : om.vertices())
    if (om.is_isolated(v)) om.delete_vertex(v, false);
  om.garbage_collection();
  std::vector<int> now_of(mesh.positions.size(), -1);  // input vertex -> current index
  for (auto v : om.vertices()) now_of[om.property(original, v)] = v.idx();
  const CreaseTags tags = crease_tags(mesh, now_of);
  std::vector<CreaseEdge> creases_now = tags.creases;  // in current indices

  OmTopology topo_in = om_topology(om);
  rep.euler_characteristic_in = topo_in.euler;
  rep.boundary_loops_in = topo_in.loops;

  const double angle_now =
      collapse_to_target(om, original, tags, options, now_of, creases_now, rep);
  rep.final_min_angle_deg = angle_now;

  OmTopology topo_out = om_topology(om);
  rep.euler_characteristic_out = topo_out.euler;
  rep.boundary_loops_out = topo_out.loops;
  if (topo_out.euler != topo_in.euler || topo_out.loops != topo_in.loops) {
    throw ProcessingError("simplify: topology changed (Euler characteristic " +
                          std::to_string(topo_in.euler) + " -> " + std::to_string(topo_out.euler) +
                          ", boundary loops " + std::to_string(topo_in.loops) + " -> " +
                          std::to_string(topo_out.loops) + ")");
  }

  TriMesh out = extract_mesh(om, mesh, now_of, std::move(creases_now), rep);
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return out;
}

}  // namespace semireg::domain
