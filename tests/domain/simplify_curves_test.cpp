// Stage 6 (paper §3.4): Douglas-Peucker in 3D, seams, conflict refinement.
#include "semireg/domain/decompose/simplify_curves.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semireg/domain/core/error.hpp"

namespace semireg::domain {
namespace {

constexpr double kDiag = 1.0;  // the tests use the diagonal 1, so epsilon_percent = 100 * eps

double seg_dist(const Vec3& p, const Vec3& a, const Vec3& b) {
  Vec3 d = b - a;
  double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

double polyline_dist(const Vec3& p, const SimplifiedNetwork& net, const SimplifiedCurve& c) {
  double best = 1e300;
  for (size_t k = 1; k < c.vertices.size(); ++k)
    best = std::min(best, seg_dist(p, net.vertices[c.vertices[k - 1]].position,
                                   net.vertices[c.vertices[k]].position));
  return best;
}

bool proper_cross(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& s) {
  auto o = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    double v = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    return (v > 1e-15) - (v < -1e-15);
  };
  return o(p, q, r) * o(p, q, s) < 0 && o(r, s, p) * o(r, s, q) < 0;
}

// A region curve straight in uv along x, with a 3D bump of height h.
CurveToSimplify bump_curve(int n, double h, int from, int to) {
  CurveToSimplify c;
  for (int i = 0; i <= n; ++i) {
    double x = double(i) / n;
    c.uv.emplace_back(x, 0.0);
    c.position.emplace_back(x, 0.0, h * std::sin(M_PI * x));
  }
  c.from_node = from;
  c.to_node = to;
  return c;
}

TEST(SimplifyCurves, KeepsEndpointsAndRespectsEpsilonIn3D) {
  CutMesh cut;
  for (double eps : {0.002, 0.01, 0.05}) {
    SCOPED_TRACE(eps);
    std::vector<CurveToSimplify> curves{bump_curve(200, 0.2, 0, 1)};
    SimplifyCurvesOptions o;
    o.epsilon_percent = 100.0 * eps;
    SimplifyCurvesReport rep;
    SimplifiedNetwork net = simplify_curves(curves, cut, kDiag, o, &rep);
    const SimplifiedCurve& c = net.curves.at(0);
    ASSERT_GE(c.vertices.size(), 3u);  // the bump is in 3D only: a planar DP would keep 2 points
    EXPECT_EQ(net.vertices[c.vertices.front()].uv, curves[0].uv.front());
    EXPECT_EQ(net.vertices[c.vertices.back()].uv, curves[0].uv.back());
    EXPECT_EQ(net.vertices[c.vertices.front()].node, 0);
    EXPECT_EQ(net.vertices[c.vertices.back()].node, 1);
    for (const Vec3& p : curves[0].position) EXPECT_LE(polyline_dist(p, net, c), eps + 1e-12);
    EXPECT_LE(rep.max_error, eps + 1e-12);
    EXPECT_EQ(rep.points_before, 201);
  }
  // Coarser tolerance, fewer points.
  std::vector<CurveToSimplify> curves{bump_curve(200, 0.2, 0, 1)};
  SimplifyCurvesOptions fine, coarse;
  fine.epsilon_percent = 0.2;
  coarse.epsilon_percent = 5.0;
  EXPECT_GT(simplify_curves(curves, cut, kDiag, fine).vertices.size(),
            simplify_curves(curves, cut, kDiag, coarse).vertices.size());
}

TEST(SimplifyCurves, ClosedCurveKeepsThreeCorners) {
  CutMesh cut;
  CurveToSimplify c;
  const int n = 64;
  for (int i = 0; i <= n; ++i) {
    double t = 2 * M_PI * (i % n) / n;
    c.uv.emplace_back(0.5 + 0.1 * std::cos(t), 0.5 + 0.1 * std::sin(t));
    c.position.emplace_back(c.uv.back().x(), c.uv.back().y(), 0.0);
  }
  SimplifyCurvesOptions o;
  o.epsilon_percent = 50.0;  // far larger than the circle
  SimplifiedNetwork net = simplify_curves({c}, cut, kDiag, o);
  const auto& vs = net.curves[0].vertices;
  ASSERT_GE(vs.size(), 4u);
  EXPECT_EQ(vs.front(), vs.back());
  std::set<int> distinct(vs.begin(), vs.end());
  EXPECT_GE(distinct.size(), 3u);
}

// A seam of n input vertices: side 0 along y = 0, side 1 a distorted copy below; both ends shared.
struct SeamFixture {
  CutMesh cut;
  std::vector<CurveToSimplify> curves;
  int n = 41;
  SeamFixture() {
    Seam seam;
    std::vector<Vec2> uv0, uv1;
    for (int i = 0; i < n; ++i) {
      double x = double(i) / (n - 1);
      seam.input_vertices.push_back(i);
      Vec3 p(x, 0.15 * std::sin(3 * M_PI * x), 0.1 * std::cos(2 * M_PI * x));
      cut.mesh.positions.push_back(p);
      cut.input_vertex.push_back(i);
      seam.sides[0].push_back(i);
      uv0.emplace_back(x, 0.0);
      uv1.emplace_back(
          x, -0.3 * std::sin(M_PI * x) - 0.05 * std::sin(7 * M_PI * x) * std::sin(M_PI * x));
    }
    for (int i = 0; i < n; ++i) {
      int v = (i == 0 || i == n - 1) ? i : static_cast<int>(cut.mesh.positions.size());
      if (v != i) {
        cut.mesh.positions.push_back(cut.mesh.positions[i]);
        cut.input_vertex.push_back(i);
      }
      seam.sides[1].push_back(v);
    }
    cut.seams.push_back(seam);
    // Side 0 split at index 13 into two curves; side 1 one curve walked backwards.
    auto piece = [&](int side, int a, int b) {
      CurveToSimplify c;
      c.kind = SimplifyCurveKind::Seam;
      c.seam = 0;
      int step = a < b ? 1 : -1;
      for (int i = a;; i += step) {
        int v = cut.seams[0].sides[side][i];
        c.uv.push_back(side == 0 ? uv0[i] : uv1[i]);
        c.position.push_back(cut.mesh.positions[v]);
        c.cut_vertex.push_back(v);
        if (i == b) break;
      }
      c.from_node = 100 + side * 1000 + a;
      c.to_node = 100 + side * 1000 + b;
      return c;
    };
    curves.push_back(piece(0, 0, 13));
    curves.push_back(piece(0, 13, n - 1));
    curves.push_back(piece(1, n - 1, 0));
  }
};

TEST(SimplifyCurves, BothSeamSidesGiveTheSame3DPolyline) {
  SeamFixture fx;
  for (double pct : {0.5, 2.0, 10.0, 60.0}) {
    SCOPED_TRACE(pct);
    SimplifyCurvesOptions o;
    o.epsilon_percent = pct;
    SimplifiedNetwork net = simplify_curves(fx.curves, fx.cut, kDiag, o);
    std::vector<Vec3> side0, side1;
    for (int c : {0, 1})
      for (size_t k = 0; k < net.curves[c].vertices.size(); ++k) {
        if (c == 1 && k == 0) continue;  // the shared split point
        side0.push_back(net.vertices[net.curves[c].vertices[k]].position);
      }
    for (int v : net.curves[2].vertices) side1.push_back(net.vertices[v].position);
    std::reverse(side1.begin(), side1.end());
    ASSERT_EQ(side0.size(), side1.size());
    for (size_t i = 0; i < side0.size(); ++i) EXPECT_EQ(side0[i], side1[i]);
    // The split point of side 0 is kept on side 1 too, and the seam is not a single segment
    // (its two sides share both ends and would coincide).
    EXPECT_GE(side0.size(), 3u);
    // Every seam vertex is an M1 vertex and both copies carry the same input vertex.
    for (int c : {0, 1, 2})
      for (int v : net.curves[c].vertices) EXPECT_GE(net.vertices[v].cut_vertex, 0);
  }
}

TEST(SimplifyCurves, CrossingShortcutIsRefined) {
  CutMesh cut;
  // A: a bump in uv (up to y = 0.2) that is flat in 3D, so 3D-DP alone keeps only its chord
  // y = 0. B: a straight segment crossing that chord but not A itself.
  CurveToSimplify a;
  const int n = 100;
  for (int i = 0; i <= n; ++i) {
    double x = double(i) / n;
    a.uv.emplace_back(x, 0.2 * std::sin(M_PI * x));
    a.position.emplace_back(x, 0.0, 0.0);
  }
  a.from_node = 0;
  a.to_node = 1;
  CurveToSimplify b;
  b.uv = {Vec2(0.5, 0.1), Vec2(0.5, -0.3)};
  b.position = {Vec3(0.5, 0.1, 1.0), Vec3(0.5, -0.3, 1.0)};
  b.from_node = 2;
  b.to_node = 3;
  SimplifyCurvesOptions o;
  o.epsilon_percent = 1.0;
  for (int order = 0; order < 2; ++order) {
    std::vector<CurveToSimplify> curves =
        order ? std::vector<CurveToSimplify>{b, a} : std::vector<CurveToSimplify>{a, b};
    SimplifyCurvesReport rep;
    SimplifiedNetwork net = simplify_curves(curves, cut, kDiag, o, &rep);
    EXPECT_GT(rep.num_conflict_refinements, 0);
    // No two simplified segments cross.
    std::vector<std::pair<Vec2, Vec2>> segs;
    for (const auto& c : net.curves)
      for (size_t k = 1; k < c.vertices.size(); ++k)
        segs.emplace_back(net.vertices[c.vertices[k - 1]].uv, net.vertices[c.vertices[k]].uv);
    for (size_t i = 0; i < segs.size(); ++i)
      for (size_t j = i + 1; j < segs.size(); ++j)
        EXPECT_FALSE(proper_cross(segs[i].first, segs[i].second, segs[j].first, segs[j].second))
            << "segments " << i << " and " << j;
    EXPECT_GT(net.curves[order ? 1 : 0].vertices.size(), 2u);
  }
}

TEST(SimplifyCurves, TwoCurvesBetweenTheSameNodesDoNotCollapse) {
  CutMesh cut;
  // Two arcs between the same two nodes bound a lens-shaped region; a coarse DP would give both
  // the same chord.
  CurveToSimplify up = bump_curve(50, 0.0, 0, 1), down = bump_curve(50, 0.0, 0, 1);
  for (int i = 0; i <= 50; ++i) {
    up.uv[i].y() = 0.01 * std::sin(M_PI * i / 50.0);
    down.uv[i].y() = -0.01 * std::sin(M_PI * i / 50.0);
    up.position[i] = Vec3(up.uv[i].x(), up.uv[i].y(), 0);
    down.position[i] = Vec3(down.uv[i].x(), down.uv[i].y(), 0);
  }
  SimplifyCurvesOptions o;
  o.epsilon_percent = 10.0;
  SimplifiedNetwork net = simplify_curves({up, down}, cut, kDiag, o);
  EXPECT_GE(net.curves[0].vertices.size() + net.curves[1].vertices.size(), 5u);
}

// A region curve as the curve extraction hands it over: uv points (flat in 3D), node ends.
CurveToSimplify traced(const std::vector<Vec2>& uv, int from, int to) {
  CurveToSimplify c;
  c.uv = uv;
  for (const Vec2& p : uv) c.position.emplace_back(p.x(), p.y(), 0.0);
  c.from_node = from;
  c.to_node = to;
  return c;
}

std::vector<std::pair<Vec2, Vec2>> simplified_segments(const SimplifiedNetwork& net) {
  std::vector<std::pair<Vec2, Vec2>> segs;
  for (const auto& c : net.curves)
    for (size_t k = 1; k < c.vertices.size(); ++k)
      segs.emplace_back(net.vertices[c.vertices[k - 1]].uv, net.vertices[c.vertices[k]].uv);
  return segs;
}

// joint.off's seam (uv of its flat domain, x 1000): three traced curves end at junctions next to
// the seam, and the junctions went to one boundary vertex N = (5.89, 573.79), up to 15 units
// away. The loop (N back to N) encloses a sliver along the seam; the curve leaving N upwards
// started at the loop's top junction, so its straight jump from N crosses the loop's side
// between two traced points: an input crossing that no refinement removes. simplify_curves
// threw there, and joint's crease-aligned decomposition fell back to a base without creases.
TEST(SimplifyCurves, NodeJumpAcrossACurveAtTheSameNodeIsRerouted) {
  const Vec2 n(5.89, 573.79);
  auto pts = [&](std::vector<Vec2> inner, bool from_n, bool to_n) {
    if (from_n) inner.insert(inner.begin(), n);
    if (to_n) inner.push_back(n);
    for (Vec2& p : inner) p /= 1000.0;
    return inner;
  };
  const CurveToSimplify loop = traced(pts({{6.84, 564.45},
                                           {7.81, 565.43},
                                           {7.81, 567.38},
                                           {7.81, 569.34},
                                           {7.81, 571.29},
                                           {7.81, 573.24},
                                           {7.81, 575.20},
                                           {8.79, 576.17},
                                           {9.77, 577.15},
                                           {9.77, 579.10},
                                           {9.77, 581.05},
                                           {9.77, 583.01},
                                           {9.77, 584.96},
                                           {9.77, 586.91}},
                                          true, true),
                                      0, 0);
  const CurveToSimplify up = traced(pts({{10.74, 587.89},
                                         {11.72, 588.87},
                                         {11.72, 590.82},
                                         {11.72, 592.77},
                                         {11.72, 594.73},
                                         {11.72, 596.68},
                                         {14.82, 618.07}},
                                        true, false),
                                    0, 1);
  const CurveToSimplify down =
      traced(pts({{4.88, 552.73}, {5.86, 553.71}, {5.86, 555.66}, {5.86, 559.57}, {5.86, 563.48}},
                 false, true),
             2, 0);
  SimplifyCurvesOptions o;
  o.epsilon_percent = 0.1;
  CutMesh cut;
  for (int order = 0; order < 2; ++order) {
    const std::vector<CurveToSimplify> curves = order
                                                    ? std::vector<CurveToSimplify>{up, loop, down}
                                                    : std::vector<CurveToSimplify>{loop, up, down};
    SimplifyCurvesReport rep;
    SimplifiedNetwork net;
    ASSERT_NO_THROW(net = simplify_curves(curves, cut, kDiag, o, &rep)) << "order " << order;
    EXPECT_GT(rep.num_rerouted_ends + rep.num_collapsed_loops, 0) << "order " << order;
    const auto segs = simplified_segments(net);
    for (size_t i = 0; i < segs.size(); ++i)
      for (size_t j = i + 1; j < segs.size(); ++j)
        EXPECT_FALSE(proper_cross(segs[i].first, segs[i].second, segs[j].first, segs[j].second))
            << "order " << order << ": segments " << i << " and " << j;
    // Every curve keeps its nodes; the one leaving N still reaches its other node.
    for (size_t c = 0; c < curves.size(); ++c) {
      const auto& vs = net.curves[c].vertices;
      ASSERT_GE(vs.size(), 2u);
      EXPECT_LT((net.vertices[vs.front()].uv - curves[c].uv.front()).norm(), 1e-12);
      EXPECT_LT((net.vertices[vs.back()].uv - curves[c].uv.back()).norm(), 1e-12);
    }
  }
}

// Two needles from one node that cross each other (anchor.off's fan apex on the seam: two
// sliver regions whose junctions both went to the apex vertex): no reroute can separate them,
// and the regions they enclose have no area a base face could hold, so they collapse to the node.
TEST(SimplifyCurves, CrossingNeedleLoopsAtANodeCollapse) {
  auto at = [](double x, double y) -> Vec2 { return Vec2(x / 1000.0, y / 1000.0); };
  const Vec2 n = at(127.76, 166.14);
  const CurveToSimplify a =
      traced({n, at(124.02, 177.73), at(123.05, 178.71), at(123.05, 180.66), n}, 0, 0);
  const CurveToSimplify b =
      traced({n, at(122.07, 183.59), at(121.09, 184.57), at(121.09, 186.52), n}, 0, 0);
  const CurveToSimplify c = traced({n, at(140.0, 190.0), at(160.0, 175.0)}, 0, 1);
  SimplifyCurvesOptions o;
  o.epsilon_percent = 0.1;
  CutMesh cut;
  SimplifyCurvesReport rep;
  SimplifiedNetwork net;
  ASSERT_NO_THROW(net = simplify_curves({a, b, c}, cut, kDiag, o, &rep));
  EXPECT_GE(rep.num_collapsed_loops, 1);
  const auto segs = simplified_segments(net);
  for (size_t i = 0; i < segs.size(); ++i)
    for (size_t j = i + 1; j < segs.size(); ++j)
      EXPECT_FALSE(proper_cross(segs[i].first, segs[i].second, segs[j].first, segs[j].second));
  // The curve that is not a loop is untouched: its three points are kept.
  EXPECT_EQ(net.curves[2].vertices.size(), 3u);
}

TEST(SimplifyCurves, RejectsBadInput) {
  CutMesh cut;
  SimplifyCurvesOptions bad;
  bad.epsilon_percent = 0.0;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  CurveToSimplify c;
  c.uv = {Vec2(0, 0)};
  c.position = {Vec3(0, 0, 0)};
  EXPECT_THROW(simplify_curves({c}, cut, kDiag), InvalidInput);
  CurveToSimplify d = bump_curve(10, 0.1, 0, 1);
  d.kind = SimplifyCurveKind::DomainBoundary;  // boundary curves need cut vertices
  EXPECT_THROW(simplify_curves({d}, cut, kDiag), InvalidInput);
}

}  // namespace
}  // namespace semireg::domain
