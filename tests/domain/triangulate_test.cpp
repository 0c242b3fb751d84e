// Stage 7 (paper §3.5, §3.6): constrained Delaunay in uv, outside removed, Steiner points.
#include "semireg/domain/decompose/triangulate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/simplify_curves.hpp"
#include "semireg/domain/dump/decomposition_dumps.hpp"

namespace semireg::domain {
namespace {

// A flat n x n grid on [0,1]^2 as M1 (a disk, uv = xy, z = 0), regions: x < 0.5 -> 0, else 1.
// Curves: the boundary loop split at the two nodes where the region curve x = 0.5 meets it.
struct GridFixture {
  CutMesh cut;
  std::vector<Vec2> uv;
  std::vector<int> face_region;
  std::vector<CurveToSimplify> curves;
  int n = 20;
  int id(int i, int j) const { return j * (n + 1) + i; }
  explicit GridFixture(double bump = 0.0) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        Vec2 p(double(i) / n, double(j) / n);
        uv.push_back(p);
        cut.mesh.positions.emplace_back(p.x(), p.y(),
                                        bump * std::sin(M_PI * p.x()) * std::sin(M_PI * p.y()));
        cut.input_vertex.push_back(id(i, j));
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        int r = i < n / 2 ? 0 : 1;
        cut.mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        cut.mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        face_region.push_back(r);
        face_region.push_back(r);
        cut.input_face.push_back(static_cast<int>(cut.input_face.size()));
        cut.input_face.push_back(static_cast<int>(cut.input_face.size()));
      }
    // Boundary loop, counter-clockwise, starting at (n/2, 0).
    std::vector<int> loop;
    for (int i = n / 2; i < n; ++i) loop.push_back(id(i, 0));
    for (int j = 0; j < n; ++j) loop.push_back(id(n, j));
    for (int i = n; i > 0; --i) loop.push_back(id(i, n));
    for (int j = n; j > 0; --j) loop.push_back(id(0, j));
    for (int i = 0; i < n / 2; ++i) loop.push_back(id(i, 0));
    cut.boundary = loop;
    cut.boundary_seam.assign(loop.size(), -1);
    // Boundary curve 1: bottom-middle -> top-middle (right part), region 1 on the left.
    auto boundary_curve = [&](size_t from, size_t to, int region) {
      CurveToSimplify c;
      c.kind = SimplifyCurveKind::DomainBoundary;
      for (size_t k = from;; k = (k + 1) % loop.size()) {
        c.uv.push_back(uv[loop[k]]);
        c.position.push_back(cut.mesh.positions[loop[k]]);
        c.cut_vertex.push_back(loop[k]);
        if (k == to) break;
      }
      c.from_node = c.cut_vertex.front() == id(n / 2, 0) ? 0 : 1;
      c.to_node = 1 - c.from_node;
      c.region_left = region;
      return c;
    };
    size_t top = 0;
    for (size_t k = 0; k < loop.size(); ++k)
      if (loop[k] == id(n / 2, n)) top = k;
    curves.push_back(boundary_curve(0, top, 1));
    curves.push_back(boundary_curve(top, 0, 0));
    CurveToSimplify mid;
    for (int j = 0; j <= n; ++j) {
      mid.uv.push_back(uv[id(n / 2, j)]);
      mid.position.push_back(cut.mesh.positions[id(n / 2, j)]);
      mid.cut_vertex.push_back(j == 0 || j == n ? id(n / 2, j) : -1);
    }
    mid.from_node = 0;
    mid.to_node = 1;
    mid.region_left = 0;
    mid.region_right = 1;
    curves.push_back(mid);
  }
};

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

TEST(Triangulate, ContainsEveryConstraintAndNothingOutside) {
  GridFixture fx(0.3);
  SimplifyCurvesOptions so;
  so.epsilon_percent = 2.0;
  SimplifiedNetwork net = simplify_curves(fx.curves, fx.cut, std::sqrt(2.0), so);
  TriangulateReport rep;
  PlanarTriangulation t = triangulate(net, fx.cut, fx.uv, fx.face_region, 2, {}, &rep);
  ASSERT_FALSE(t.triangles.empty());
  EXPECT_FALSE(t.constraints.empty());
  std::set<std::pair<int, int>> edges;
  double area = 0.0;
  for (size_t f = 0; f < t.triangles.size(); ++f) {
    const Face& tr = t.triangles[f];
    Vec2 a = t.vertices[tr[0]].uv, b = t.vertices[tr[1]].uv, c = t.vertices[tr[2]].uv;
    EXPECT_GT(cross2(b - a, c - a), 0.0);  // counter-clockwise = oriented like M1
    area += 0.5 * cross2(b - a, c - a);
    Vec2 g = (a + b + c) / 3.0;
    EXPECT_TRUE(g.x() > 0 && g.x() < 1 && g.y() > 0 && g.y() < 1);  // inside the domain
    EXPECT_EQ(t.triangle_region[f], g.x() < 0.5 ? 0 : 1);
    for (int i = 0; i < 3; ++i)
      edges.insert({std::min(tr[i], tr[(i + 1) % 3]), std::max(tr[i], tr[(i + 1) % 3])});
  }
  EXPECT_NEAR(area, 1.0, 1e-12);  // the whole square, nothing outside it
  for (const SimplifiedCurve& c : net.curves)
    for (size_t k = 1; k < c.vertices.size(); ++k)
      EXPECT_TRUE(edges.count(
          {std::min(c.vertices[k - 1], c.vertices[k]), std::max(c.vertices[k - 1], c.vertices[k])}))
          << "constraint " << c.vertices[k - 1] << "-" << c.vertices[k] << " missing";
}

TEST(Triangulate, SteinerPointsAtMaximalBallCentres) {
  GridFixture fx(0.0);
  SimplifyCurvesOptions so;
  so.epsilon_percent = 1.0;
  SimplifiedNetwork net = simplify_curves(fx.curves, fx.cut, std::sqrt(2.0), so);
  TriangulateOptions none, some;
  none.max_steiner_per_region = 0;
  some.steiner_distance_factor = 0.2 / net.epsilon;  // stop below 3D distance 0.2
  some.steiner_flat_factor = 0.0;                    // the paper's maximal-ball rule alone
  TriangulateReport r0, r1;
  PlanarTriangulation t0 = triangulate(net, fx.cut, fx.uv, fx.face_region, 2, none, &r0);
  PlanarTriangulation t1 = triangulate(net, fx.cut, fx.uv, fx.face_region, 2, some, &r1);
  EXPECT_EQ(r0.num_steiner, 0);
  // Each half is 0.5 x 1 (3D = uv here). Every Steiner point is an interior M1 vertex at least
  // 0.2 from its half's boundary and from the other Steiner points, at least one per half, and
  // no interior vertex is left that is 0.2 away from both (the insertion ran to the threshold).
  auto boundary_distance = [](const Vec2& p) {
    double x0 = p.x() < 0.5 ? 0.0 : 0.5;
    return std::min({p.x() - x0, x0 + 0.5 - p.x(), p.y(), 1.0 - p.y()});
  };
  std::vector<Vec2> st;
  for (size_t v = 0; v < t1.vertices.size(); ++v) {
    if (!t1.steiner[v]) continue;
    EXPECT_GE(t1.vertices[v].cut_vertex, 0);  // Steiner points are M1 vertices
    EXPECT_GE(boundary_distance(t1.vertices[v].uv), 0.2 - 1e-12);
    for (const Vec2& q : st) EXPECT_GE((q - t1.vertices[v].uv).norm(), 0.2 - 1e-12);
    st.push_back(t1.vertices[v].uv);
  }
  EXPECT_EQ(static_cast<int>(st.size()), r1.num_steiner);
  int left = 0, right = 0;
  for (const Vec2& q : st) (q.x() < 0.5 ? left : right)++;
  EXPECT_GE(left, 1);
  EXPECT_GE(right, 1);
  for (const Vec2& p : fx.uv) {
    if (std::abs(p.x() - 0.5) < 1e-12) continue;  // on the region curve
    double d = boundary_distance(p);
    for (const Vec2& q : st)
      if ((q.x() < 0.5) == (p.x() < 0.5)) d = std::min(d, (q - p).norm());
    EXPECT_LT(d, 0.2 + 1e-12) << p.transpose();
  }
  EXPECT_GT(t1.triangles.size(), t0.triangles.size());
  const std::string png = ::testing::TempDir() + "triangulation_test.png";
  write_triangulation_png(png, t1, 256);
  EXPECT_TRUE(std::filesystem::exists(png));
}

TEST(Triangulate, RejectsMismatchedSizes) {
  GridFixture fx;
  SimplifiedNetwork net = simplify_curves(fx.curves, fx.cut, std::sqrt(2.0));
  std::vector<int> short_regions(3, 0);
  EXPECT_THROW(triangulate(net, fx.cut, fx.uv, short_regions, 2), InvalidInput);
  TriangulateOptions bad;
  bad.min_angle_deg = 45;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

TEST(Triangulate, MinAngle) {
  EXPECT_NEAR(min_triangle_angle_deg(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3) / 2, 0)),
              60.0, 1e-9);
  EXPECT_EQ(min_triangle_angle_deg(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0)), 0.0);
}

// The flatness skip: a flat region needs no Steiner point (the triangulation already lies on
// it); a curved one still gets them.
TEST(Triangulate, FlatRegionsGetNoSteinerPointsCurvedOnesDo) {
  SimplifyCurvesOptions so;
  so.epsilon_percent = 1.0;
  TriangulateOptions o;
  o.steiner_distance_factor = 0.2 / (0.01 * std::sqrt(2.0));
  ASSERT_GT(o.steiner_flat_factor, 0.0);  // on by default
  GridFixture flat(0.0), bumpy(0.3);
  SimplifiedNetwork nf = simplify_curves(flat.curves, flat.cut, std::sqrt(2.0), so);
  SimplifiedNetwork nb = simplify_curves(bumpy.curves, bumpy.cut, std::sqrt(2.0), so);
  TriangulateReport rf, rb;
  triangulate(nf, flat.cut, flat.uv, flat.face_region, 2, o, &rf);
  triangulate(nb, bumpy.cut, bumpy.uv, bumpy.face_region, 2, o, &rb);
  EXPECT_EQ(rf.num_steiner, 0);
  EXPECT_GE(rb.num_steiner, 2);  // at least one per half
  TriangulateOptions bad;
  bad.steiner_flat_factor = -1.0;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::domain
