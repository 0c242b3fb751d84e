// Stage 5 (paper §3.3): marching squares, curve linking, junctions, boundary and seam curves.
#include "semireg/domain/decompose/edge_curves.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "domain/region_fixtures.hpp"
#include "semireg/domain/core/error.hpp"

namespace semireg::test {
namespace {

using domain::CurveKind;
using domain::CurveNetwork;
using domain::EdgeCurve;
using domain::EdgeCurvesOptions;
using domain::EdgeCurvesReport;
using domain::NodeKind;

constexpr double kExact = 1e-12;
constexpr int kSize = 64;  // image pixels across the unit uv square

Vec3 flat(const Vec2& p) { return Vec3(p.x(), p.y(), 0.0); }

double length(const EdgeCurve& c) {
  double l = 0;
  for (size_t i = 0; i + 1 < c.uv.size(); ++i) l += (c.uv[i + 1] - c.uv[i]).norm();
  return l;
}

double signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) a += p[i].x() * p[i + 1].y() - p[i].y() * p[i + 1].x();
  return 0.5 * a;
}

std::vector<const EdgeCurve*> of_kind(const CurveNetwork& net, CurveKind k) {
  std::vector<const EdgeCurve*> out;
  for (const auto& c : net.curves)
    if (c.kind == k) out.push_back(&c);
  return out;
}

// Invariants every network must satisfy.
void check_network(const CurveNetwork& net, const GridDomain& g) {
  std::set<int> boundary(g.cut.boundary.begin(), g.cut.boundary.end());
  for (const auto& n : net.nodes)
    if (n.kind == NodeKind::Boundary) {
      ASSERT_TRUE(boundary.count(n.cut_vertex)) << n.cut_vertex;
      EXPECT_NEAR((n.uv - g.uv[n.cut_vertex]).norm(), 0.0, kExact);
      if (n.twin >= 0) {
        EXPECT_EQ(g.cut.input_vertex[n.cut_vertex],
                  g.cut.input_vertex[net.nodes[n.twin].cut_vertex]);
      }
    }
  for (size_t i = 0; i < net.curves.size(); ++i) {
    const auto& c = net.curves[i];
    SCOPED_TRACE(i);
    ASSERT_GE(c.uv.size(), 2u);
    if (c.from >= 0) {
      EXPECT_NEAR((c.uv.front() - net.nodes[c.from].uv).norm(), 0.0, kExact);
    }
    if (c.to >= 0) {
      EXPECT_NEAR((c.uv.back() - net.nodes[c.to].uv).norm(), 0.0, kExact);
    }
    if (c.from < 0) {
      EXPECT_EQ(c.to, -1);
      EXPECT_TRUE(c.closed());
    }
    if (c.kind == CurveKind::RegionBoundary) {
      EXPECT_TRUE(c.cut_vertices.empty());
      EXPECT_GE(c.regions[0], 0);
      EXPECT_GE(c.regions[1], 0);
      EXPECT_NE(c.regions[0], c.regions[1]);
      for (const Vec2& p : c.uv) {
        EXPECT_GE(p.x(), 0.0);
        EXPECT_LE(p.x(), 1.0);
        EXPECT_GE(p.y(), 0.0);
        EXPECT_LE(p.y(), 1.0);
      }
    } else {
      ASSERT_EQ(c.cut_vertices.size(), c.uv.size());
      for (size_t k = 0; k < c.uv.size(); ++k)
        EXPECT_NEAR((c.uv[k] - g.uv[c.cut_vertices[k]]).norm(), 0.0, kExact);
      EXPECT_EQ(c.regions[1], -1);  // counter-clockwise loop: the domain is on the left
      EXPECT_GE(c.regions[0], 0);
    }
    if (c.kind == CurveKind::Seam) {
      ASSERT_GE(c.twin, 0);
      const auto& t = net.curves[c.twin];
      EXPECT_EQ(t.twin, static_cast<int>(i));
      EXPECT_EQ(t.seam, c.seam);
      EXPECT_EQ(t.seam_side, 1 - c.seam_side);
      std::multiset<int> a, b;
      for (int v : c.cut_vertices) a.insert(g.cut.input_vertex[v]);
      for (int v : t.cut_vertices) b.insert(g.cut.input_vertex[v]);
      EXPECT_EQ(a, b);
    }
  }
}

TEST(EdgeCurves, DefaultsAreValid) {
  EXPECT_NO_THROW(EdgeCurvesOptions{}.validate());
  EdgeCurvesOptions o;
  o.seam_match_px = -1;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.merge_nodes_px = std::nan("");
  EXPECT_THROW(o.validate(), InvalidOptions);
}

// A disk of region 1 inside region 0: one closed curve about as long as the circle, and the
// domain boundary as one closed curve without nodes.
TEST(EdgeCurves, TwoLabelsGiveOneClosedCurveOfThePerimeter) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  const Vec2 c(0.45, 0.55);
  const double radius = 0.25;
  auto r = label_map(g, im, [&](const Vec2& p) { return (p - c).norm() < radius ? 1 : 0; });
  EdgeCurvesReport rep;
  CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv, {}, &rep);
  check_network(net, g);
  auto region = of_kind(net, CurveKind::RegionBoundary);
  ASSERT_EQ(region.size(), 1u);
  const EdgeCurve& circle = *region[0];
  EXPECT_TRUE(circle.closed());
  EXPECT_EQ(circle.from, -1);
  // midpoint polylines only run in 8 directions: they overestimate a smooth curve's length
  // by 0 % (axis-aligned) to 8.2 % (22.5 degrees), about 5.5 % on average around a circle
  const double ratio = length(circle) / (2 * M_PI * radius);
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 1.082);
  EXPECT_NEAR(std::abs(signed_area(circle.uv)), M_PI * radius * radius, 0.03);
  // left is the inside when the loop runs counter-clockwise
  EXPECT_EQ(circle.regions[0], signed_area(circle.uv) > 0 ? 1 : 0);
  EXPECT_EQ(rep.num_junctions, 0);
  EXPECT_EQ(rep.num_closed_curves, 1);
  EXPECT_TRUE(net.nodes.empty());
  auto bnd = of_kind(net, CurveKind::DomainBoundary);
  ASSERT_EQ(bnd.size(), 1u);
  EXPECT_TRUE(bnd[0]->closed());
  EXPECT_EQ(bnd[0]->cut_vertices.size(), g.cut.boundary.size() + 1);
  EXPECT_EQ(bnd[0]->regions[0], 0);
}

// Regions 0 | 1 below, 2 above: one interior junction where three curves meet; their other
// ends are snapped onto boundary vertices; the boundary splits into three pieces.
TEST(EdgeCurves, ThreeLabelsGiveOneJunctionAndThreeCurves) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto r = label_map(g, im, [](const Vec2& p) { return p.y() >= 0.5 ? 2 : (p.x() < 0.5 ? 0 : 1); });
  EdgeCurvesReport rep;
  CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv, {}, &rep);
  check_network(net, g);
  EXPECT_EQ(rep.num_junctions, 1);
  EXPECT_EQ(rep.num_boundary_nodes, 3);
  auto region = of_kind(net, CurveKind::RegionBoundary);
  ASSERT_EQ(region.size(), 3u);
  int junction = -1;
  for (int i = 0; i < static_cast<int>(net.nodes.size()); ++i)
    if (net.nodes[i].kind == NodeKind::Junction) junction = i;
  ASSERT_GE(junction, 0);
  EXPECT_NEAR((net.nodes[junction].uv - Vec2(0.5, 0.5)).norm(), 0.0, kExact);
  std::set<int> far_ends;
  std::set<std::set<int>> pairs;
  for (const EdgeCurve* c : region) {
    EXPECT_TRUE(c->from == junction || c->to == junction);
    far_ends.insert(c->from == junction ? net.nodes[c->to].cut_vertex
                                        : net.nodes[c->from].cut_vertex);
    pairs.insert({c->regions[0], c->regions[1]});
  }
  EXPECT_EQ(far_ends, (std::set<int>{g.vertex(4, 0), g.vertex(0, 4), g.vertex(8, 4)}));
  EXPECT_EQ(pairs, (std::set<std::set<int>>{{0, 1}, {0, 2}, {1, 2}}));
  // the 0|1 curve runs straight down x = 0.5
  for (const EdgeCurve* c : region)
    if (std::set<int>{c->regions[0], c->regions[1]} == std::set<int>{0, 1}) {
      for (const Vec2& p : c->uv) EXPECT_NEAR(p.x(), 0.5, kExact);
    }
  auto bnd = of_kind(net, CurveKind::DomainBoundary);
  ASSERT_EQ(bnd.size(), 3u);
  std::set<int> bnd_regions;
  for (const EdgeCurve* c : bnd) bnd_regions.insert(c->regions[0]);
  EXPECT_EQ(bnd_regions, (std::set<int>{0, 1, 2}));
}

// A region boundary meeting the domain boundary between two boundary vertices ends exactly on
// the nearer vertex.
TEST(EdgeCurves, CurveEndsSnapToBoundaryVertices) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto r = label_map(g, im, [](const Vec2& p) { return p.x() < 0.3 ? 0 : 1; });
  CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv);
  check_network(net, g);
  auto region = of_kind(net, CurveKind::RegionBoundary);
  ASSERT_EQ(region.size(), 1u);
  std::set<int> ends = {net.nodes[region[0]->from].cut_vertex, net.nodes[region[0]->to].cut_vertex};
  EXPECT_EQ(ends, (std::set<int>{g.vertex(2, 0), g.vertex(2, 8)}));  // u = 0.25, nearest to 0.297
  EXPECT_EQ(of_kind(net, CurveKind::DomainBoundary).size(), 2u);
}

// An open cylinder cut along a line (left and right columns are the two seam sides): a curve
// crossing the seam ends on both sides at the same input vertex, and those nodes are twins.
TEST(EdgeCurves, SeamNodesHaveTwins) {
  GridDomain g = make_grid(8, flat, /*cylinder_seam=*/true);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto r = label_map(g, im, [](const Vec2& p) { return p.y() < 0.5 ? 0 : 1; });
  EdgeCurvesReport rep;
  CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv, {}, &rep);
  check_network(net, g);
  auto region = of_kind(net, CurveKind::RegionBoundary);
  ASSERT_EQ(region.size(), 1u);
  const auto& a = net.nodes[region[0]->from];
  const auto& b = net.nodes[region[0]->to];
  EXPECT_EQ(g.cut.input_vertex[a.cut_vertex], g.cut.input_vertex[b.cut_vertex]);
  EXPECT_EQ(net.nodes[a.twin].cut_vertex, b.cut_vertex);
  EXPECT_EQ(net.nodes[b.twin].cut_vertex, a.cut_vertex);
  // 2 curve ends + 4 corners where seam sides meet the real boundary
  EXPECT_EQ(rep.num_boundary_nodes, 6);
  EXPECT_EQ(rep.num_seam_curves, 4);
  EXPECT_EQ(rep.num_boundary_curves, 2);
  for (const auto& n : net.nodes) EXPECT_GE(n.twin, 0);  // every node here lies on the seam
}

// A sloped boundary reaches the two seam sides one vertex apart. With seam matching both ends
// share one seam point; without it each end gets a twin and a one-edge sliver piece appears.
TEST(EdgeCurves, SeamMatchingJoinsNearbyEnds) {
  GridDomain g = make_grid(8, flat, true);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto r = label_map(g, im, [](const Vec2& p) { return p.y() < 0.5 + 0.125 * p.x() ? 0 : 1; });
  for (double match_px : {0.0, 10.0}) {
    SCOPED_TRACE(match_px);
    EdgeCurvesOptions o;
    o.seam_match_px = match_px;
    EdgeCurvesReport rep;
    CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv, o, &rep);
    check_network(net, g);
    auto region = of_kind(net, CurveKind::RegionBoundary);
    ASSERT_EQ(region.size(), 1u);
    int ia = g.cut.input_vertex[net.nodes[region[0]->from].cut_vertex];
    int ib = g.cut.input_vertex[net.nodes[region[0]->to].cut_vertex];
    if (match_px > 0) {
      EXPECT_EQ(ia, ib);
      EXPECT_EQ(rep.num_boundary_nodes, 6);
      EXPECT_EQ(rep.num_seam_curves, 4);
    } else {
      EXPECT_NE(ia, ib);
      EXPECT_EQ(rep.num_boundary_nodes, 8);
      EXPECT_EQ(rep.num_seam_curves, 6);
    }
  }
}

// Two blocks of region 1 touching at one corner: the saddle cell keeps them apart (the smaller
// label, 0, connects), so there are two closed curves and no junction.
TEST(EdgeCurves, SaddlesAreResolvedBySmallerLabel) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto in = [](const Vec2& p, double lo, double hi) {
    return p.x() >= lo && p.x() < hi && p.y() >= lo && p.y() < hi;
  };
  auto r = label_map(g, im, [&](const Vec2& p) {
    return (in(p, 16.0 / kSize, 32.0 / kSize) || in(p, 32.0 / kSize, 48.0 / kSize)) ? 1 : 0;
  });
  EdgeCurvesReport rep;
  CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv, {}, &rep);
  check_network(net, g);
  EXPECT_EQ(rep.num_saddles, 1);
  EXPECT_EQ(rep.num_junctions, 0);
  auto region = of_kind(net, CurveKind::RegionBoundary);
  ASSERT_EQ(region.size(), 2u);
  for (const EdgeCurve* c : region) {
    EXPECT_TRUE(c->closed());
    // four straight sides of 15 px between the pixel-centre rows, four corner cuts of sqrt(1/2)
    EXPECT_NEAR(length(*c), (4 * 15.0 + 4 * std::sqrt(0.5)) / kSize, 1e-9);
  }
}

// Four regions whose vertical split is offset by one pixel between the bottom and the top half:
// two junction cells one pixel apart joined by a one-pixel curve. Node merging makes them one
// junction with four curves; without it there are two junctions and five curves.
TEST(EdgeCurves, MergesNodesAlongTinyCurves) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, kSize, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto r = label_map(g, im, [](const Vec2& p) {
    if (p.y() < 0.5) return p.x() < 0.5 ? 0 : 1;
    return p.x() < 0.5 + 1.0 / kSize ? 2 : 3;
  });
  for (double merge_px : {0.0, 3.0}) {
    SCOPED_TRACE(merge_px);
    EdgeCurvesOptions o;
    o.merge_nodes_px = merge_px;
    EdgeCurvesReport rep;
    CurveNetwork net = domain::extract_edge_curves(r, im, g.cut, g.uv, o, &rep);
    check_network(net, g);
    EXPECT_EQ(rep.num_junctions, merge_px > 0 ? 1 : 2);
    EXPECT_EQ(rep.num_region_curves, merge_px > 0 ? 4 : 5);
    EXPECT_EQ(rep.num_merged_nodes, merge_px > 0 ? 1 : 0);
    for (const auto& n : net.nodes)
      if (n.kind == NodeKind::Junction && merge_px > 0) {
        EXPECT_NEAR((n.uv - Vec2(0.5 + 0.5 / kSize, 0.5)).norm(), 0.0, kExact);
      }
  }
}

TEST(EdgeCurves, RejectsMismatchedInputs) {
  GridDomain g = make_grid(4, flat);
  auto im = rasterize(g, 16, [](const Vec2&) { return Vec3(0, 0, 1); });
  auto r = label_map(g, im, [](const Vec2&) { return 0; });
  r.width += 1;
  EXPECT_THROW(domain::extract_edge_curves(r, im, g.cut, g.uv), InvalidInput);
  r = label_map(g, im, [](const Vec2&) { return 0; });
  std::vector<Vec2> short_uv(g.uv.begin(), g.uv.end() - 1);
  EXPECT_THROW(domain::extract_edge_curves(r, im, g.cut, short_uv), InvalidInput);
}

}  // namespace
}  // namespace semireg::test
