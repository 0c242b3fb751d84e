// Stage 2 (paper §3.1): flatten the cut mesh. The fixed-border methods (tutte, mvc, dcm) are
// assembled here and solved with CHOLMOD / SparseLU; LSCM and ARAP go through CGAL's
// Surface_mesh_parameterization. The one CGAL translation unit of the cut/parameterize/
// shape-image stages: everything CGAL (and CHOLMOD) stays in this file behind parameterize.hpp.
#include "semireg/domain/decompose/parameterize.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Barycentric_mapping_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Circular_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_conformal_map_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Square_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/decompose/abf.hpp"

namespace semireg::domain {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using HalfedgeIndex = SurfaceMesh::Halfedge_index;
namespace SMP = CGAL::Surface_mesh_parameterization;

const char* const kMethodNames[] = {"tutte", "mvc", "dcm", "lscm", "arap", "abf"};
constexpr int kNumMethods = sizeof(kMethodNames) / sizeof(kMethodNames[0]);

// Twice the signed area of the uv triangle.
double signed_area2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// A uv triangle is degenerate when its area is negligible against its own size: collinear to
// within rounding (the point location downstream divides by this area).
bool is_degenerate(const Vec2& a, const Vec2& b, const Vec2& c, double area2) {
  const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !(std::abs(area2) > 1e-12 * l2) || l2 == 0.0;
}

// Sander et al. 2001 per-triangle stretch of the map uv -> 3D: the singular values of the
// Jacobian. Returns false for a degenerate uv triangle.
bool triangle_stretch(const Vec3& q1, const Vec3& q2, const Vec3& q3, const Vec2& p1,
                      const Vec2& p2, const Vec2& p3, double* l2, double* linf) {
  const double a2 = signed_area2(p1, p2, p3);
  if (is_degenerate(p1, p2, p3, a2)) return false;
  const Vec3 ss = (q1 * (p2.y() - p3.y()) + q2 * (p3.y() - p1.y()) + q3 * (p1.y() - p2.y())) / a2;
  const Vec3 st = (q1 * (p3.x() - p2.x()) + q2 * (p1.x() - p3.x()) + q3 * (p2.x() - p1.x())) / a2;
  const double a = ss.dot(ss), b = ss.dot(st), c = st.dot(st);
  *l2 = std::sqrt(0.5 * (a + c));
  *linf = std::sqrt(0.5 * ((a + c) + std::sqrt((a - c) * (a - c) + 4.0 * b * b)));
  return true;
}

// Proper or touching intersection of segments ab and cd (orientation tests).
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double v = signed_area2(p, q, r);
    return (v > 0) - (v < 0);
  };
  auto on_segment = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on pq, collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

// The boundary polygon is simple: no two non-adjacent edges meet. Sweep over x intervals.
bool boundary_is_simple(const std::vector<Vec2>& uv, const std::vector<int>& loop) {
  const int n = static_cast<int>(loop.size());
  if (n < 3) return n == 0;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto xmin = [&](int e) { return std::min(uv[loop[e]].x(), uv[loop[(e + 1) % n]].x()); };
  auto xmax = [&](int e) { return std::max(uv[loop[e]].x(), uv[loop[(e + 1) % n]].x()); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return xmin(a) < xmin(b); });
  for (int i = 0; i < n; ++i) {
    const int e = order[i];
    const double xe = xmax(e);
    const Vec2& a = uv[loop[e]];
    const Vec2& b = uv[loop[(e + 1) % n]];
    for (int j = i + 1; j < n && xmin(order[j]) <= xe; ++j) {
      const int g = order[j];
      if (g == (e + 1) % n || e == (g + 1) % n) continue;  // adjacent edges share a vertex
      const Vec2& c = uv[loop[g]];
      const Vec2& d = uv[loop[(g + 1) % n]];
      if (std::max(c.y(), d.y()) < std::min(a.y(), b.y()) ||
          std::max(a.y(), b.y()) < std::min(c.y(), d.y()))
        continue;
      if (segments_intersect(a, b, c, d)) return false;
    }
  }
  return true;
}

template <typename Parameterizer, typename UvMap>
SMP::Error_code run(SurfaceMesh& sm, Parameterizer param, HalfedgeIndex bhd, UvMap uvmap) {
  return SMP::parameterize(sm, param, bhd, uvmap);
}

// Flatten with one method through CGAL's parameterizers; returns the raw (un-normalised) uv per
// cut vertex, or throws. parameterize() uses it for LSCM and ARAP; for the fixed-border methods
// it is the reference of the differential test (detail::flatten_with_cgal).
std::vector<Vec2> flatten_cgal(const CutMesh& cut, ParamMethod method,
                               const ParameterizeOptions& opt) {
  SurfaceMesh sm;
  const TriMesh& m = cut.mesh;
  sm.reserve(m.num_vertices(), m.num_vertices() + m.num_faces(), m.num_faces());
  for (const Vec3& p : m.positions) sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (int f = 0; f < m.num_faces(); ++f) {
    const Face& t = m.faces[f];
    if (sm.add_face(VertexIndex(t[0]), VertexIndex(t[1]), VertexIndex(t[2])) ==
        SurfaceMesh::null_face())
      throw InvalidInput("parameterize: face " + std::to_string(f) +
                         " cannot be added to a manifold halfedge mesh");
  }
  // A border halfedge of M1 with source boundary[0] (border halfedges run against the loop):
  // the square border puts its first corner at boundary[0] (a grid corner for a grid).
  HalfedgeIndex bhd = sm.halfedge(VertexIndex(cut.boundary[0]), VertexIndex(cut.boundary.back()));
  if (bhd == SurfaceMesh::null_halfedge() || !sm.is_border(bhd))
    throw InvalidInput("parameterize: the cut mesh's boundary loop is not a border of M1");
  auto uvmap = sm.add_property_map<VertexIndex, Kernel::Point_2>("v:uv").first;

  using SquareBorder = SMP::Square_border_arc_length_parameterizer_3<SurfaceMesh>;
  using CircleBorder = SMP::Circular_border_arc_length_parameterizer_3<SurfaceMesh>;
  SMP::Error_code err = SMP::OK;
  try {
    switch (method) {
      case ParamMethod::tutte_square:
        err = run(sm, SMP::Barycentric_mapping_parameterizer_3<SurfaceMesh, SquareBorder>(), bhd,
                  uvmap);
        break;
      case ParamMethod::mean_value_circle:
        err = run(sm, SMP::Mean_value_coordinates_parameterizer_3<SurfaceMesh, CircleBorder>(), bhd,
                  uvmap);
        break;
      case ParamMethod::discrete_conformal:
        err = run(sm, SMP::Discrete_conformal_map_parameterizer_3<SurfaceMesh, CircleBorder>(), bhd,
                  uvmap);
        break;
      case ParamMethod::lscm:
        err = run(sm, SMP::LSCM_parameterizer_3<SurfaceMesh>(), bhd, uvmap);
        break;
      case ParamMethod::arap: {
        using Arap = SMP::ARAP_parameterizer_3<SurfaceMesh>;
        err = run(sm,
                  Arap(Arap::Border_parameterizer(), Arap::Solver_traits(), opt.arap_lambda,
                       static_cast<unsigned>(opt.arap_iterations)),
                  bhd, uvmap);
        break;
      }
      case ParamMethod::abf:  // parameterize_abf, not CGAL
        throw InvalidOptions("parameterize: abf has no CGAL parameterizer");
    }
  } catch (const CGAL::Failure_exception& e) {
    throw SolverFailure("parameterize: " + to_string(method) + ": CGAL failure: " + e.what());
  }
  if (err != SMP::OK)
    throw SolverFailure("parameterize: " + to_string(method) + ": " + SMP::get_error_message(err));
  std::vector<Vec2> uv(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    const auto& p = uvmap[VertexIndex(v)];
    uv[v] = Vec2(p.x(), p.y());
    if (!std::isfinite(uv[v].x()) || !std::isfinite(uv[v].y()))
      throw SolverFailure("parameterize: " + to_string(method) + ": non-finite uv at cut vertex " +
                          std::to_string(v));
  }
  return uv;
}

// --- The fixed-border methods (tutte, mvc, dcm): our own assembly and one sparse factorisation.
// CGAL's Fixed_border_parameterizer_3 solves the whole #V x #V system (border rows = identity)
// twice with BiCGSTAB + ILUT, which dominated the decomposition time (issues 3 and 6). Here the
// border goes to the right-hand side; for dcm and tutte the interior block is the Dirichlet
// energy's Hessian with the border fixed, symmetric positive definite, and one CHOLMOD
// factorisation solves u and v; mvc's matrix is not symmetric and gets one SparseLU. The border
// placement and the weights follow CGAL 5.5's headers (Circular_border_parameterizer_3.h,
// Square_border_parameterizer_3.h, Discrete_conformal_map_parameterizer_3.h,
// Mean_value_coordinates_parameterizer_3.h, Barycentric_mapping_parameterizer_3.h), so both
// paths agree to rounding (tests/domain/param_solver_test.cpp).

constexpr double kPi = 3.14159265358979323846;  // CGAL_PI

double distance3(const Vec3& a, const Vec3& b) {  // CGAL's sqrt(v * v), same summation order
  const double x = b.x() - a.x(), y = b.y() - a.y(), z = b.z() - a.z();
  return std::sqrt(x * x + y * y + z * z);
}

// CGAL's border walk: the border halfedge from boundary[0] to boundary.back() and its successors
// around the hole, i.e. the loop reversed starting at boundary[0].
std::vector<int> cgal_border_walk(const std::vector<int>& boundary) {
  std::vector<int> walk{boundary[0]};
  walk.reserve(boundary.size());
  for (size_t i = boundary.size() - 1; i >= 1; --i) walk.push_back(boundary[i]);
  return walk;
}

// The 3D lengths of the border edges walk[e] -> walk[e + 1] and their sum (CGAL's order).
std::vector<double> border_lengths(const TriMesh& m, const std::vector<int>& walk,
                                   const std::string& name, double* total) {
  const int n = static_cast<int>(walk.size());
  std::vector<double> len(n);
  *total = 0.0;
  for (int e = 0; e < n; ++e) {
    len[e] = distance3(m.positions[walk[e]], m.positions[walk[(e + 1) % n]]);
    *total += len[e];
  }
  if (!(*total > 0) || !std::isfinite(*total))
    throw SolverFailure("parameterize: " + name + ": the border has no length");
  return len;
}

// Circular_border_arc_length_parameterizer_3: the circle of radius 1/2 about (1/2, 1/2), walked
// clockwise from angle 0 at arc length proportional to the 3D border edge lengths.
void place_on_circle(const TriMesh& m, const std::vector<int>& walk, std::vector<Vec2>& uv,
                     const std::string& name) {
  const int n = static_cast<int>(walk.size());
  double total = 0.0;
  const std::vector<double> len = border_lengths(m, walk, name, &total);
  const double scale = 2 * kPi / total;
  double at = 0.0;
  for (int e = 0; e < n; ++e) {
    const double angle = at * scale;
    uv[walk[e]] = Vec2(0.5 + 0.5 * std::cos(-angle), 0.5 + 0.5 * std::sin(-angle));
    at += len[e];
  }
}

// Square_border_arc_length_parameterizer_3 without given corners: the unit square walked
// counter-clockwise from (0, 0) = walk[0]; the other corners are the border vertices whose
// arc-length offsets (in [0, 4)) are closest to 1, 2, 3, snapped to them; the vertices between
// two corners are spread by arc length on that side.
void place_on_square(const TriMesh& m, const std::vector<int>& walk, std::vector<Vec2>& uv,
                     const std::string& name) {
  const int n = static_cast<int>(walk.size());
  double total = 0.0;
  const std::vector<double> len = border_lengths(m, walk, name, &total);
  if (n < 4)
    throw SolverFailure("parameterize: " + name + ": the border has fewer than 4 vertices");
  std::vector<double> offset(n);
  double at = 0.0;
  for (int e = 0; e < n; ++e) {
    offset[e] = 4.0 * at / total;
    at += len[e];
  }
  offset[0] = 0;
  std::vector<char> corner(n, 0);
  corner[0] = 1;
  for (double value : {1.0, 2.0, 3.0}) {
    int best = -1;
    double min = std::numeric_limits<double>::max();
    for (int e = 0; e < n; ++e) {
      const double d = std::abs(offset[e] - value);
      if (d < min) {
        best = e;
        min = d;
      }
    }
    offset[best] = value;
    corner[best] = 1;
  }
  int corners_seen = 0;
  for (int e = 0; e < n; ++e) {
    const double o = offset[e];
    switch (corners_seen) {
      case 0:
        uv[walk[e]] = Vec2(o, 0.0);
        break;
      case 1:
        uv[walk[e]] = Vec2(1.0, o - 1.0);
        break;
      case 2:
        uv[walk[e]] = Vec2(3.0 - o, 1.0);
        break;
      default:
        uv[walk[e]] = Vec2(0.0, 4.0 - o);
        break;
    }
    if (corner[(e + 1) % n]) ++corners_seen;
  }
}

// A 3D face whose area is negligible against its size contributes no weight: its cotangents (or
// mean-value half-angle tangents) are rounding noise of unbounded size, and CGAL's own guard
// (a zero cross product) catches exact zeros only.
bool degenerate_3d(const Vec3& a, const Vec3& b, const Vec3& c, double* area2) {
  const Vec3 e1 = b - a, e2 = c - a;
  const double l2 = std::max({e1.squaredNorm(), e2.squaredNorm(), (c - b).squaredNorm()});
  *area2 = e1.cross(e2).norm();
  return !(*area2 > 1e-12 * l2) || !std::isfinite(l2);
}

// Angle between two 3D vectors as CGAL's Weights::internal::angle_3 computes it (each vector
// normalised, the cosine clamped); a zero vector stays zero.
double angle_between(Vec3 v1, Vec3 v2) {
  const double l1 = v1.norm(), l2 = v2.norm();
  if (l1 != 0) v1 /= l1;
  if (l2 != 0) v2 /= l2;
  const double dot = v1.x() * v2.x() + v1.y() * v2.y() + v1.z() * v2.z();
  return std::acos(std::clamp(dot, -1.0, 1.0));
}

}  // namespace

namespace detail {

std::vector<Vec2> flatten_fixed_border(const CutMesh& cut, ParamMethod method) {
  if (!is_fixed_boundary(method))
    throw InvalidOptions("parameterize: " + to_string(method) + " is not a fixed-border method");
  const std::string name = to_string(method);
  const TriMesh& m = cut.mesh;
  const int nv = m.num_vertices();
  if (cut.boundary.size() < 3)
    throw InvalidInput("parameterize: the cut mesh's boundary has fewer than 3 vertices");
  std::vector<Vec2> uv(nv, Vec2::Zero());
  const std::vector<int> walk = cgal_border_walk(cut.boundary);
  if (method == ParamMethod::tutte_square)
    place_on_square(m, walk, uv, name);
  else
    place_on_circle(m, walk, uv, name);

  std::vector<int> index(nv, 0);  // interior unknown of a vertex, -1 on the border
  for (int b : cut.boundary) index[b] = -1;
  int ni = 0;
  for (int v = 0; v < nv; ++v)
    if (index[v] == 0) index[v] = ni++;
  if (ni == 0) return uv;

  using SpMat = Eigen::SparseMatrix<double>;
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> triplets;
  std::vector<double> diag(ni, 0.0);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(ni, 2);
  const bool symmetric = method != ParamMethod::mean_value_circle;
  triplets.reserve((symmetric ? 3 : 6) * static_cast<size_t>(m.num_faces()) + ni);

  // Row i of the system: sum_j w_ij (x_i - x_j) = 0 for every interior vertex i; border x_j are
  // known and move to the right-hand side. Symmetric methods store the lower triangle only.
  auto add_row_term = [&](int i, int j, double w) {  // w_ij into row i (mvc)
    const int ii = index[i], jj = index[j];
    if (ii < 0) return;
    diag[ii] += w;
    if (jj >= 0)
      triplets.emplace_back(ii, jj, -w);
    else
      rhs.row(ii) += w * uv[j].transpose();
  };
  auto add_edge = [&](int a, int b, double w) {  // w_ab = w_ba into rows a and b (dcm, tutte)
    const int ia = index[a], ib = index[b];
    if (ia >= 0) {
      diag[ia] += w;
      if (ib < 0) rhs.row(ia) += w * uv[b].transpose();
    }
    if (ib >= 0) {
      diag[ib] += w;
      if (ia < 0) rhs.row(ib) += w * uv[a].transpose();
    }
    if (ia >= 0 && ib >= 0) triplets.emplace_back(std::max(ia, ib), std::min(ia, ib), -w);
  };

  for (int f = 0; f < m.num_faces(); ++f) {
    const Face& t = m.faces[f];
    switch (method) {
      case ParamMethod::tutte_square:
        // Barycentric_mapping: w_ij = 1 per edge; each interior edge has two faces.
        for (int k = 0; k < 3; ++k) add_edge(t[k], t[(k + 1) % 3], 0.5);
        break;
      case ParamMethod::discrete_conformal: {
        // w_ij = cot(alpha_ij) + cot(beta_ij), the angles opposite edge ij (CGAL's
        // cotangent_weight / 2); the cotangent at corner k goes to the opposite edge.
        const Vec3* p[3] = {&m.positions[t[0]], &m.positions[t[1]], &m.positions[t[2]]};
        double area2 = 0.0;
        if (degenerate_3d(*p[0], *p[1], *p[2], &area2)) break;
        for (int k = 0; k < 3; ++k) {
          const Vec3 v1 = *p[(k + 1) % 3] - *p[k], v2 = *p[(k + 2) % 3] - *p[k];
          const double dot = v1.x() * v2.x() + v1.y() * v2.y() + v1.z() * v2.z();
          add_edge(t[(k + 1) % 3], t[(k + 2) % 3], dot / area2);
        }
        break;
      }
      case ParamMethod::mean_value_circle: {
        // w_ij = (tan(alpha/2) + tan(beta/2)) / |x_j - x_i|, alpha and beta the angles at i of
        // the two faces on edge ij (CGAL's tangent_weight / 2): corner k gives tan(angle_k / 2)
        // to its two edges.
        const Vec3* p[3] = {&m.positions[t[0]], &m.positions[t[1]], &m.positions[t[2]]};
        double area2 = 0.0;
        if (degenerate_3d(*p[0], *p[1], *p[2], &area2)) break;
        for (int k = 0; k < 3; ++k) {
          const int j = (k + 1) % 3, l = (k + 2) % 3;
          const Vec3 vj = *p[j] - *p[k], vl = *p[l] - *p[k];
          const double half_tan = std::tan(angle_between(vj, vl) / 2.0);
          const double lj = distance3(*p[k], *p[j]), ll = distance3(*p[k], *p[l]);
          add_row_term(t[k], t[j], half_tan / lj);
          add_row_term(t[k], t[l], half_tan / ll);
        }
        break;
      }
      default:
        break;
    }
  }
  for (int i = 0; i < ni; ++i) {
    if (!std::isfinite(diag[i]) || !rhs.row(i).allFinite())
      throw SolverFailure("parameterize: " + name + ": non-finite weights");
    triplets.emplace_back(i, i, diag[i]);
  }
  SpMat a(ni, ni);
  a.setFromTriplets(triplets.begin(), triplets.end());
  std::vector<Triplet>().swap(triplets);

  Eigen::MatrixXd x;
  if (symmetric) {
    // CHOLMOD's default ordering (AMD; METIS only when AMD's fill is very poor). Forcing METIS
    // measured slower even at 1.2M faces: 4.4 s to order + 3.8 s to factor vs AMD's 1.0 + 4.7 s.
    Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> llt;
    llt.cholmod().print = 0;  // failures are reported below, not printed by CHOLMOD
    llt.analyzePattern(a);
    if (llt.cholmod().status < CHOLMOD_OK)
      throw SolverFailure("parameterize: " + name + ": CHOLMOD analysis failed (status " +
                          std::to_string(llt.cholmod().status) + ")");
    llt.factorize(a);
    if (llt.info() != Eigen::Success)
      throw SolverFailure("parameterize: " + name +
                          ": CHOLMOD factorisation failed (the interior system is not positive "
                          "definite: degenerate faces?)");
    x = llt.solve(rhs);
    if (llt.info() != Eigen::Success)
      throw SolverFailure("parameterize: " + name + ": CHOLMOD solve failed");
  } else {
    Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(a);
    if (lu.info() != Eigen::Success)
      throw SolverFailure("parameterize: " + name +
                          ": SparseLU factorisation failed: " + lu.lastErrorMessage());
    x = lu.solve(rhs);
    if (lu.info() != Eigen::Success)
      throw SolverFailure("parameterize: " + name + ": SparseLU solve failed");
  }
  for (int v = 0; v < nv; ++v) {
    if (index[v] >= 0) uv[v] = x.row(index[v]).transpose();
    if (!uv[v].allFinite())
      throw SolverFailure("parameterize: " + name + ": non-finite uv at cut vertex " +
                          std::to_string(v));
  }
  return uv;
}

std::vector<Vec2> flatten_with_cgal(const CutMesh& cut, ParamMethod method) {
  if (!is_fixed_boundary(method))
    throw InvalidOptions("parameterize: " + to_string(method) + " is not a fixed-border method");
  return flatten_cgal(cut, method, ParameterizeOptions{});
}

}  // namespace detail

namespace {

// Orient (mirror if the map reverses orientation overall) and normalise to the unit square.
Vec2 orient_and_normalise(const TriMesh& m, std::vector<Vec2>& uv) {
  double total = 0.0;
  for (const Face& t : m.faces) total += signed_area2(uv[t[0]], uv[t[1]], uv[t[2]]);
  if (total < 0)
    for (Vec2& p : uv) p.x() = -p.x();
  Vec2 lo = uv[0], hi = uv[0];
  for (const Vec2& p : uv) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (!(side > 0)) throw SolverFailure("parameterize: all uv coordinates coincide");
  for (Vec2& p : uv) p = (p - lo) / side;
  return (hi - lo) / side;
}

}  // namespace

std::string to_string(ParamMethod method) { return kMethodNames[static_cast<int>(method)]; }

std::vector<std::string> param_method_names() {
  return {std::begin(kMethodNames), std::end(kMethodNames)};
}

ParamMethod parse_param_method(const std::string& name) {
  for (int i = 0; i < kNumMethods; ++i)
    if (name == kMethodNames[i]) return static_cast<ParamMethod>(i);
  throw InvalidOptions("--param: unknown method '" + name +
                       "' (accepted: tutte, mvc, dcm, lscm, arap, abf)");
}

bool is_fixed_boundary(ParamMethod method) {
  return method == ParamMethod::tutte_square || method == ParamMethod::mean_value_circle ||
         method == ParamMethod::discrete_conformal;
}

void ParameterizeOptions::validate() const {
  if (allow_fallback && !(fallback_method == ParamMethod::tutte_square ||
                          fallback_method == ParamMethod::mean_value_circle))
    throw InvalidOptions("parameterize: fallback_method = " + to_string(fallback_method) +
                         ": must be a convex-border method that never flips (tutte or mvc)");
  if (!(arap_lambda >= 0.0) || !std::isfinite(arap_lambda))
    throw InvalidOptions("parameterize: arap_lambda = " + std::to_string(arap_lambda) +
                         ": must be finite and >= 0");
  if (abf_iterations < 1 || abf_iterations > 1000)
    throw InvalidOptions("parameterize: abf_iterations = " + std::to_string(abf_iterations) +
                         ": must be in [1, 1000]");
  if (arap_iterations < 1 || arap_iterations > 1000)
    throw InvalidOptions("parameterize: arap_iterations = " + std::to_string(arap_iterations) +
                         ": must be in [1, 1000]");
}

std::string ParameterizeReport::brief() const {
  std::ostringstream s;
  s << "param " << to_string(method_used);
  if (fell_back)
    s << " (fallback from " << to_string(method_requested) << ": " << num_flipped << " flipped, "
      << num_degenerate << " degenerate)";
  s << ": stretch L2 " << stretch_l2 << ", Linf " << stretch_linf << ", area distortion "
    << area_distortion << ", " << seconds << " s";
  return s.str();
}

Distortion measure_distortion(const TriMesh& mesh, const std::vector<Vec2>& uv,
                              const std::vector<int>& boundary) {
  if (uv.size() != mesh.positions.size())
    throw InvalidInput("measure_distortion: " + std::to_string(uv.size()) + " uv for " +
                       std::to_string(mesh.positions.size()) + " vertices");
  Distortion d;
  const int nf = mesh.num_faces();
  std::vector<double> a3(nf, 0.0), auv(nf, 0.0), l2(nf, 0.0), linf(nf, 0.0);
  std::vector<char> ok(nf, 0);
  double sum3 = 0.0, sumuv = 0.0;
  for (int f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    const double s2 = signed_area2(uv[t[0]], uv[t[1]], uv[t[2]]);
    if (is_degenerate(uv[t[0]], uv[t[1]], uv[t[2]], s2)) {
      ++d.num_degenerate;
      continue;
    }
    if (s2 < 0) ++d.num_flipped;
    ok[f] = triangle_stretch(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]],
                             uv[t[0]], uv[t[1]], uv[t[2]], &l2[f], &linf[f]);
    a3[f] = face_area(mesh, f);
    auv[f] = 0.5 * std::abs(s2);
    if (ok[f]) {
      sum3 += a3[f];
      sumuv += auv[f];
    }
  }
  if (sum3 > 0 && sumuv > 0) {
    // Stretch of uv -> 3D scales with 1/uv-size; sqrt(Auv/A3) makes 1 the isometric optimum.
    const double scale = std::sqrt(sumuv / sum3);
    double acc = 0.0, area_acc = 0.0, maxg = 0.0, w = 0.0;
    for (int f = 0; f < nf; ++f) {
      if (!ok[f] || a3[f] <= 0) continue;
      acc += a3[f] * l2[f] * l2[f];
      maxg = std::max(maxg, linf[f]);
      const double r = (auv[f] / sumuv) / (a3[f] / sum3);
      area_acc += a3[f] * std::max(r, 1.0 / r);
      w += a3[f];
    }
    if (w > 0) {
      d.stretch_l2 = std::sqrt(acc / w) * scale;
      d.stretch_linf = maxg * scale;
      d.area_distortion = area_acc / w;
    }
  }
  d.boundary_simple = boundary_is_simple(uv, boundary);
  return d;
}

std::vector<double> face_stretch(const TriMesh& mesh, const std::vector<Vec2>& uv) {
  const int nf = mesh.num_faces();
  std::vector<double> out(nf, 0.0);
  double sum3 = 0.0, sumuv = 0.0;
  for (int f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    double linf = 0.0;
    if (triangle_stretch(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]], uv[t[0]],
                         uv[t[1]], uv[t[2]], &out[f], &linf)) {
      sum3 += face_area(mesh, f);
      sumuv += 0.5 * std::abs(signed_area2(uv[t[0]], uv[t[1]], uv[t[2]]));
    } else {
      out[f] = 0.0;
    }
  }
  const double scale = (sum3 > 0 && sumuv > 0) ? std::sqrt(sumuv / sum3) : 1.0;
  for (double& s : out) s *= scale;
  return out;
}

Parameterization parameterize(const CutMesh& cut, const ParameterizeOptions& options,
                              ParameterizeReport* report) {
  options.validate();
  const Timer timer;
  const std::string problem = check_cut_mesh(cut);
  if (!problem.empty()) throw InvalidInput("parameterize: the cut mesh is not a disk: " + problem);
  ParameterizeReport rep;
  rep.method_requested = options.method;

  auto attempt = [&](ParamMethod method, Distortion* dist, std::string* failure) {
    std::vector<Vec2> uv;
    try {
      if (method == ParamMethod::abf) {
        AbfOptions abf;
        abf.max_iterations = options.abf_iterations;
        AbfReport abf_rep;
        uv = parameterize_abf(cut, abf, &abf_rep).uv;
        for (const auto& w : abf_rep.warnings) rep.warnings.push_back("abf: " + w);
      } else {
        uv = is_fixed_boundary(method) ? detail::flatten_fixed_border(cut, method)
                                       : flatten_cgal(cut, method, options);
      }
    } catch (const SolverFailure& e) {
      *failure = e.what();
      return uv;
    }
    orient_and_normalise(cut.mesh, uv);
    *dist = measure_distortion(cut.mesh, uv, cut.boundary);
    return uv;
  };

  progress("parameterize",
           to_string(options.method) + " on " + std::to_string(cut.mesh.num_faces()) + " faces");
  Distortion dist;
  std::string failure;
  std::vector<Vec2> uv = attempt(options.method, &dist, &failure);
  ParamMethod used = options.method;
  rep.num_flipped = dist.num_flipped;
  rep.num_degenerate = dist.num_degenerate;
  rep.requested = dist;
  const bool ok = failure.empty() && dist.bijective();
  if (!ok) {
    std::ostringstream why;
    if (!failure.empty())
      why << failure;
    else
      why << to_string(options.method) << " is not bijective: " << dist.num_flipped
          << " flipped and " << dist.num_degenerate << " degenerate faces"
          << (dist.boundary_simple ? "" : ", self-intersecting boundary");
    if (!options.allow_fallback || options.method == options.fallback_method)
      throw SolverFailure("parameterize: " + why.str());
    rep.warnings.push_back(coded_warning(
        "param.fallback", why.str() + "; fell back to " + to_string(options.fallback_method),
        "Usually fine; --param " + to_string(options.fallback_method) + " skips the first try"));
    failure.clear();
    uv = attempt(options.fallback_method, &dist, &failure);
    used = options.fallback_method;
    rep.fell_back = true;
    if (!failure.empty()) throw SolverFailure("parameterize: fallback failed: " + failure);
    if (!dist.bijective())
      throw SolverFailure("parameterize: fallback " + to_string(used) +
                          " is not bijective either (" + std::to_string(dist.num_flipped) +
                          " flipped, " + std::to_string(dist.num_degenerate) +
                          " degenerate faces)");
  }
  Parameterization result;
  result.uv = std::move(uv);
  result.method = used;
  Vec2 hi = Vec2::Zero();
  for (const Vec2& p : result.uv) hi = hi.cwiseMax(p);
  result.extent = hi;
  rep.method_used = used;
  rep.stretch_l2 = dist.stretch_l2;
  rep.stretch_linf = dist.stretch_linf;
  rep.area_distortion = dist.area_distortion;
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return result;
}

}  // namespace semireg::domain
