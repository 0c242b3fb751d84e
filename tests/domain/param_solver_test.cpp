// The fixed-border solves of stage 2 (issues 3 and 6): our assembly + CHOLMOD / SparseLU against
// CGAL's Fixed_border_parameterizer_3 on the same disks, plus invariants that hold whatever the
// solver: every interior vertex is the weighted average of its neighbours (weights recomputed
// here from angles, independently of parameterize.cpp), border on the circle / square by arc
// length.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "param_fixtures.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

constexpr double kVsCgalTol = 1e-8;     // raw uv (the unit circle / square) against CGAL's
constexpr double kHarmonicTol = 1e-10;  // residual / (sum of |weights| * uv scale)
constexpr double kBorderTol = 1e-13;

const ParamMethod kFixed[] = {ParamMethod::tutte_square, ParamMethod::mean_value_circle,
                              ParamMethod::discrete_conformal};

// A curved, irregular disk: a jittered grid lifted onto a bump (cotangents of all signs).
TriMesh bumpy_disk(int n) {
  TriMesh m = test::grid(n, n);
  for (int v = 0; v < m.num_vertices(); ++v) {
    Vec3& p = m.positions[v];
    const int i = v % (n + 1), j = v / (n + 1);
    if (i > 0 && i < n && j > 0 && j < n) {  // deterministic jitter of interior vertices
      p.x() += 0.35 / n * std::sin(12.9898 * v);
      p.y() += 0.35 / n * std::cos(78.233 * v);
    }
    p.z() = 0.4 * std::exp(-8.0 * ((p.x() - 0.4) * (p.x() - 0.4) + (p.y() - 0.6) * (p.y() - 0.6)));
  }
  return m;
}

double angle_at(const Vec3& q, const Vec3& a, const Vec3& b) {  // angle at q in (q, a, b)
  const Vec3 u = a - q, w = b - q;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

// w[i][j] of the method, recomputed from the face angles (atan2, not CGAL's formulas).
std::vector<std::map<int, double>> weights(const TriMesh& m, ParamMethod method) {
  std::vector<std::map<int, double>> w(m.num_vertices());
  for (const Face& t : m.faces)
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3], l = t[(k + 2) % 3];
      const Vec3 &pi = m.positions[i], &pj = m.positions[j], &pl = m.positions[l];
      switch (method) {
        case ParamMethod::tutte_square:  // 1 per edge, two faces per interior edge
          w[i][j] += 0.5;
          w[i][l] += 0.5;
          break;
        case ParamMethod::discrete_conformal: {  // cot of the angle at l goes to edge ij
          const double cot_l = 1.0 / std::tan(angle_at(pl, pi, pj));
          w[i][j] += cot_l;
          w[j][i] += cot_l;
          break;
        }
        case ParamMethod::mean_value_circle: {
          const double t_half = std::tan(0.5 * angle_at(pi, pj, pl));
          w[i][j] += t_half / (pj - pi).norm();
          w[i][l] += t_half / (pl - pi).norm();
          break;
        }
        default:
          break;
      }
    }
  return w;
}

double max_harmonic_residual(const CutMesh& cut, const std::vector<Vec2>& uv, ParamMethod method) {
  std::vector<char> border(cut.mesh.num_vertices(), 0);
  for (int b : cut.boundary) border[b] = 1;
  const auto w = weights(cut.mesh, method);
  double worst = 0.0;
  for (int i = 0; i < cut.mesh.num_vertices(); ++i) {
    if (border[i]) continue;
    Vec2 r = Vec2::Zero();
    double scale = 0.0;
    for (const auto& [j, wij] : w[i]) {
      r += wij * (uv[j] - uv[i]);
      scale += std::abs(wij);
    }
    worst = std::max(worst, r.norm() / scale);
  }
  return worst;
}

// The border by arc length: walking the loop backwards from boundary[0] (CGAL's border
// halfedge direction), the parameter advances by the 3D edge length.
void expect_border_by_arc_length(const CutMesh& cut, const std::vector<Vec2>& uv,
                                 ParamMethod method) {
  const auto& b = cut.boundary;
  const int n = static_cast<int>(b.size());
  double total = 0.0;
  for (int e = 0; e < n; ++e)
    total += (cut.mesh.positions[b[(e + 1) % n]] - cut.mesh.positions[b[e]]).norm();
  if (method != ParamMethod::tutte_square) {
    double at = 0.0;
    for (int e = 0; e < n; ++e) {
      const int v = b[(n - e) % n], next = b[(n - e - 1 + n) % n];
      const double angle = -2.0 * M_PI * at / total;  // clockwise from (1, 1/2)
      EXPECT_NEAR(uv[v].x(), 0.5 + 0.5 * std::cos(angle), kBorderTol) << "border vertex " << v;
      EXPECT_NEAR(uv[v].y(), 0.5 + 0.5 * std::sin(angle), kBorderTol) << "border vertex " << v;
      at += (cut.mesh.positions[next] - cut.mesh.positions[v]).norm();
    }
    return;
  }
  // Square: on the unit square's perimeter, (0, 0) at boundary[0], perimeter position
  // non-decreasing along the walk, the four corners taken.
  auto perimeter = [](const Vec2& p) {
    if (std::abs(p.y()) < kBorderTol && p.x() < 1.0 - kBorderTol) return p.x();
    if (std::abs(p.x() - 1.0) < kBorderTol && p.y() < 1.0 - kBorderTol) return 1.0 + p.y();
    if (std::abs(p.y() - 1.0) < kBorderTol && p.x() > kBorderTol) return 3.0 - p.x();
    if (std::abs(p.x()) < kBorderTol) return 4.0 - p.y();
    return -1.0;
  };
  EXPECT_NEAR((uv[b[0]] - Vec2(0, 0)).norm(), 0.0, kBorderTol);
  double last = 0.0;
  int corners = 0;
  for (int e = 0; e < n; ++e) {
    const Vec2& p = uv[b[(n - e) % n]];
    const double s = e == 0 ? 0.0 : perimeter(p);
    ASSERT_GE(s, last - kBorderTol) << "border walk step " << e << " at (" << p.transpose() << ")";
    last = s;
    corners += std::abs(s - std::round(s)) < kBorderTol;
  }
  EXPECT_EQ(corners, 4);
}

void check_against_cgal(const std::string& what, const CutMesh& cut) {
  for (ParamMethod method : kFixed) {
    SCOPED_TRACE(what + " " + to_string(method));
    const std::vector<Vec2> ours = detail::flatten_fixed_border(cut, method);
    const std::vector<Vec2> cgal = detail::flatten_with_cgal(cut, method);
    ASSERT_EQ(ours.size(), cgal.size());
    double worst = 0.0;
    int worst_v = -1;
    for (size_t v = 0; v < ours.size(); ++v) {
      ASSERT_TRUE(ours[v].allFinite()) << "vertex " << v;
      const double d = (ours[v] - cgal[v]).norm();
      if (d > worst) {
        worst = d;
        worst_v = static_cast<int>(v);
      }
    }
    EXPECT_LT(worst, kVsCgalTol) << "worst at cut vertex " << worst_v;
    EXPECT_LT(max_harmonic_residual(cut, ours, method), kHarmonicTol);
    expect_border_by_arc_length(cut, ours, method);
    // parameterize() takes this path: the normalised map is bijective on a convex border.
    ParameterizeOptions o;
    o.method = method;
    o.allow_fallback = false;
    ParameterizeReport r;
    const Parameterization p = parameterize(cut, o, &r);
    EXPECT_EQ(r.num_flipped, 0);
    EXPECT_EQ(r.num_degenerate, 0);
  }
}

TEST(ParamSolver, matches_cgal_on_a_procedural_bumpy_disk) {
  check_against_cgal("bumpy disk", cut_to_disk(bumpy_disk(14)));
}

TEST(ParamSolver, matches_cgal_on_catalog_disks) {
  check_against_cgal("nefertiti", cut_to_disk(test::read_off_mesh("nefertiti.off")));
  check_against_cgal("mushroom (cut)", cut_to_disk(test::read_off_mesh("mushroom.off")));
}

// A zero-area face (an interior vertex moved onto the segment of two neighbours): no NaN; the
// face carries no weight and the rest stays harmonic, or the solve reports a SolverFailure.
TEST(ParamSolver, zero_area_face_gives_no_nan) {
  TriMesh m = test::grid(6, 6);
  const int n = 6;
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  // Vertex (3, 3) onto the segment (2, 2)-(3, 2): face {(2,2), (3,2), (3,3)} has zero area.
  m.positions[id(3, 3)] = Vec3(2.5 / n, 2.0 / n, 0.0);
  const CutMesh cut = cut_to_disk(m);
  int zero_area = 0;  // the case under test is really in the cut mesh
  for (const Face& f : cut.mesh.faces)
    zero_area += (cut.mesh.positions[f[1]] - cut.mesh.positions[f[0]])
                     .cross(cut.mesh.positions[f[2]] - cut.mesh.positions[f[0]])
                     .norm() < 1e-15;
  ASSERT_EQ(zero_area, 1);
  int solved = 0;
  for (ParamMethod method : kFixed) {
    SCOPED_TRACE(to_string(method));
    std::vector<Vec2> uv;
    try {
      uv = detail::flatten_fixed_border(cut, method);
    } catch (const SolverFailure& e) {
      std::printf("%s: SolverFailure: %s\n", to_string(method).c_str(), e.what());
      continue;  // reported, not a NaN
    }
    ++solved;
    ASSERT_EQ(uv.size(), static_cast<size_t>(cut.mesh.num_vertices()));
    for (const Vec2& p : uv) ASSERT_TRUE(p.allFinite());
  }
  std::printf("zero-area face: %d of 3 fixed-border methods solved\n", solved);
  // A method may report a SolverFailure instead, but then this test checks no NaN for it; today
  // all three solve (finite uv despite the zero cotangent weights), and that is what is asserted.
  EXPECT_EQ(solved, 3);
}

TEST(ParamSolver, rejects_free_border_methods) {
  const CutMesh cut = cut_to_disk(test::grid(3, 3));
  EXPECT_THROW(detail::flatten_fixed_border(cut, ParamMethod::lscm), InvalidOptions);
  EXPECT_THROW(detail::flatten_with_cgal(cut, ParamMethod::abf), InvalidOptions);
}

}  // namespace
}  // namespace semireg::domain
