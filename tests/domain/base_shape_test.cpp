// Issue 12: the base's 3D shapes (flips, on-surface moves) and the base size control (epsilon
// searched for --base-faces).
#include "semireg/domain/decompose/base_shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "support/paths.hpp"

namespace semireg::domain {
namespace {

double smallest_angle(const TriMesh& m) {
  double a = 180.0;
  for (const Face& f : m.faces)
    a = std::min(a,
                 min_triangle_angle_deg(m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]));
  return a;
}

// A flat 4 x 4 grid of the unit square (uv = xy), two regions (x < 0.5 and x > 0.5), with the
// interior vertex (0.25, 0.25) pushed next to (0.25, 0.5): slivers far below 20 degrees.
struct Grid {
  BaseMesh base;
  int pushed = -1;
};

Grid grid() {
  Grid g;
  const int n = 4;
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) g.base.mesh.positions.emplace_back(i / 4.0, j / 4.0, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int region = i < 2 ? 0 : 1;
      g.base.mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.base.mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      g.base.face_region.push_back(region);
      g.base.face_region.push_back(region);
    }
  g.pushed = id(1, 1);
  g.base.mesh.positions[g.pushed] = Vec3(0.24, 0.49, 0.0);  // near (0.25, 0.5): slivers
  for (const Face& f : g.base.mesh.faces) {
    std::array<Vec2, 3> uv;
    for (int k = 0; k < 3; ++k) uv[k] = g.base.mesh.positions[f[k]].head<2>();
    g.base.face_uv.push_back(uv);
  }
  g.base.input_vertex.assign(g.base.mesh.num_vertices(), 7);
  return g;
}

std::set<std::pair<int, int>> region_edges(const BaseMesh& b) {
  std::map<std::pair<int, int>, std::vector<int>> ef;
  for (int f = 0; f < b.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = b.mesh.faces[f][k], c = b.mesh.faces[f][(k + 1) % 3];
      ef[{std::min(a, c), std::max(a, c)}].push_back(f);
    }
  std::set<std::pair<int, int>> out;
  for (const auto& [e, fs] : ef)
    if (fs.size() == 2 && b.face_region[fs[0]] != b.face_region[fs[1]]) out.insert(e);
  return out;
}

void expect_positive_uv(const BaseMesh& b) {
  ASSERT_EQ(b.face_uv.size(), b.mesh.faces.size());
  for (const auto& t : b.face_uv)
    EXPECT_GT((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x(), 0.0);
}

int clockwise_uv(const BaseMesh& b) {
  int n = 0;
  for (const auto& t : b.face_uv)
    n += !((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x() > 0.0);
  return n;
}

const SurfaceOfUv plane = [](const Vec2& uv) { return Vec3(uv.x(), uv.y(), 0.0); };

TEST(BaseShape, RepairsSliversOfAFlatGridAndKeepsTheRegionCurve) {
  Grid g = grid();
  const double before = smallest_angle(g.base.mesh);
  ASSERT_LT(before, 5.0);
  const auto curve_before = region_edges(g.base);
  BaseShapeReport rep;
  improve_base_shape(g.base, plane, CurveNetwork{}, 0.01, {}, &rep);
  EXPECT_DOUBLE_EQ(rep.min_angle_before, before);
  EXPECT_GE(rep.min_angle_after, 20.0) << rep.brief();
  EXPECT_DOUBLE_EQ(rep.min_angle_after, smallest_angle(g.base.mesh));
  EXPECT_GT(rep.num_interior_moves, 0);
  EXPECT_EQ(region_edges(g.base), curve_before);  // x = 0.5 is never flipped away
  expect_positive_uv(g.base);
  // Every corner's uv maps to its vertex (the surface of the plane: position = uv).
  for (int f = 0; f < g.base.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(
          (g.base.mesh.positions[g.base.mesh.faces[f][k]].head<2>() - g.base.face_uv[f][k]).norm(),
          1e-15);
  EXPECT_EQ(g.base.input_vertex[g.pushed], -1);  // it moved off its input vertex
  const Topology t = analyze_topology(g.base.mesh);
  EXPECT_TRUE(t.is_manifold());
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.num_faces, 32);
}

TEST(BaseShape, CreaseEdgesAndCornersStay) {
  Grid g = grid();
  // The pushed vertex is a corner: it may not move; its edges are creases: they may not flip.
  g.base.mesh.corners.push_back({g.pushed});
  for (const Face& f : g.base.mesh.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] == g.pushed) g.base.mesh.creases.push_back({f[k], f[(k + 1) % 3]});
  const Vec3 p = g.base.mesh.positions[g.pushed];
  const auto faces = g.base.mesh.faces;
  BaseShapeReport rep;
  improve_base_shape(g.base, plane, CurveNetwork{}, 0.01, {}, &rep);
  EXPECT_EQ(g.base.mesh.positions[g.pushed], p);
  for (const CreaseEdge& c : g.base.mesh.creases) {
    bool found = false;
    for (const Face& f : g.base.mesh.faces)
      for (int k = 0; k < 3; ++k)
        found |=
            (f[k] == c.v0 && f[(k + 1) % 3] == c.v1) || (f[k] == c.v1 && f[(k + 1) % 3] == c.v0);
    EXPECT_TRUE(found) << c.v0 << "-" << c.v1;
  }
}

// Three regions meeting at the junction J = (0.5, 0.5) of the grid: region 0 (x < 0.5), 1
// (x > 0.5, y < 0.5) and 2 (x > 0.5, y > 0.5), with their edge curves (dense uv polylines along
// x = 0.5 and y = 0.5). The vertex (0.25, 0.5) of region 0 is pushed next to J and pinned (a
// corner, like J's curve neighbours): only J can open the slivers at it, and only within the
// curve tolerance.
struct Junction {
  BaseMesh base;
  CurveNetwork curves;
  int junction = -1;
  int pinned = -1;
};

Junction junction_grid() {
  Junction j;
  Grid g = grid();
  j.base = g.base;
  const int n = 4;
  auto id = [&](int x, int y) { return y * (n + 1) + x; };
  j.base.mesh.positions[g.pushed] = Vec3(0.25, 0.25, 0.0);  // the grid's own sliver undone
  j.junction = id(2, 2);
  j.pinned = id(1, 2);
  j.base.mesh.positions[j.pinned] = Vec3(0.46, 0.5, 0.0);
  for (int f = 0; f < j.base.mesh.num_faces(); ++f) {
    const Face& t = j.base.mesh.faces[f];
    for (int k = 0; k < 3; ++k) j.base.face_uv[f][k] = j.base.mesh.positions[t[k]].head<2>();
    const Vec2 c = (j.base.face_uv[f][0] + j.base.face_uv[f][1] + j.base.face_uv[f][2]) / 3.0;
    j.base.face_region[f] = c.x() < 0.5 ? 0 : (c.y() < 0.5 ? 1 : 2);
  }
  // The pinned vertex and J's three curve neighbours are corners (they stay).
  for (int v : {j.pinned, id(2, 1), id(2, 3), id(3, 2)}) j.base.mesh.corners.push_back({v});
  auto line = [&](const Vec2& a, const Vec2& b) {
    EdgeCurve c;
    for (int k = 0; k <= 64; ++k) c.uv.push_back(a + (b - a) * (k / 64.0));
    c.from = 0;  // nodes are not looked at, only that the ends are nodes
    c.to = 1;
    j.curves.curves.push_back(c);
  };
  line({0.5, 0.5}, {0.5, 0.0});
  line({0.5, 0.5}, {0.5, 1.0});
  line({0.5, 0.5}, {1.0, 0.5});
  return j;
}

TEST(BaseShape, JunctionsMoveWithinTheCurveTolerance) {
  for (const double tolerance : {0.0, 0.01, 0.04}) {
    Junction j = junction_grid();
    const double before = smallest_angle(j.base.mesh);
    ASSERT_LT(before, 10.0);
    const auto curve_before = region_edges(j.base);
    BaseShapeOptions o;
    o.max_rounds = 1;  // one round, no flips: the junction's own move is what is measured
    o.flip_edges = false;
    o.move_junctions = true;  // opt-in (base_shape.hpp)
    BaseShapeReport rep;
    improve_base_shape(j.base, plane, j.curves, tolerance, o, &rep);
    const Vec3 p = j.base.mesh.positions[j.junction];
    EXPECT_EQ(j.base.mesh.positions[j.pinned], Vec3(0.46, 0.5, 0.0));
    EXPECT_EQ(region_edges(j.base), curve_before) << tolerance;
    expect_positive_uv(j.base);
    if (tolerance == 0.0) {  // J may not leave its curves at all
      EXPECT_EQ(rep.num_junction_moves, 0);
      EXPECT_EQ(p, Vec3(0.5, 0.5, 0.0));
      continue;
    }
    EXPECT_EQ(rep.num_junction_moves, 1) << rep.brief();
    EXPECT_GT(rep.min_angle_after, before + 1.0) << rep.brief();
    // Each curve's points stay within the tolerance of the base edge from J to its other end.
    const Vec3 ends[3] = {{0.5, 0.25, 0.0}, {0.5, 0.75, 0.0}, {0.75, 0.5, 0.0}};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k <= 32; ++k) {  // J to the neighbour a quarter away
        const Vec2 q2 = j.curves.curves[c].uv[k];
        const Vec3 q(q2.x(), q2.y(), 0.0);
        const Vec3 d = ends[c] - p;
        const double t = std::clamp((q - p).dot(d) / d.squaredNorm(), 0.0, 1.0);
        EXPECT_LE((q - (p + t * d)).norm(), tolerance + 1e-12) << c << " " << k;
      }
  }
}

TEST(BaseShape, OptionsAreChecked) {
  BaseShapeOptions o;
  o.target_angle_deg = 60.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.max_rounds = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.repair_angle_deg = 30.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_NO_THROW(BaseShapeOptions{}.validate());
}

const TriMesh& mushroom() {
  static const TriMesh m = load_mesh(test::mesh_path("mushroom.off"));
  return m;
}

// On a real decomposition: shaping raises the smallest angle, keeps every region-curve edge and
// the faces per region, and every moved vertex lies on the input.
TEST(BaseShape, MushroomDecompositionKeepsItsRegionCurvesOnTheInput) {
  DecomposeOptions off;
  off.shape.target_angle_deg = 0.0;
  DecomposeReport rep_off, rep_on;
  const BaseMesh b0 = decompose(mushroom(), off, &rep_off);
  DecomposeOptions on;
  on.shape.move_junctions = true;  // opt-in (base_shape.hpp); mushroom's smallest is a junction
  const BaseMesh b1 = decompose(mushroom(), on, &rep_on);
  EXPECT_EQ(b1.mesh.num_faces(), b0.mesh.num_faces());
  EXPECT_EQ(b1.mesh.num_vertices(), b0.mesh.num_vertices());
  EXPECT_EQ(rep_on.shape.min_angle_before, rep_off.base.min_angle_deg);
  // Fewer faces below 10 degrees, the smallest angle higher (mushroom's smallest sits at a
  // junction: 2.1 degrees before, 5.8 after the junction moves; docs/decomposition.md).
  const auto& hb = rep_on.shape.histogram_before;
  const auto& ha = rep_on.shape.histogram_after;
  EXPECT_LT(ha[0] + ha[1] + ha[2], hb[0] + hb[1] + hb[2]) << rep_on.shape.brief();
  EXPECT_GT(rep_on.base.min_angle_deg, rep_off.base.min_angle_deg + 1.0) << rep_on.shape.brief();
  EXPECT_GT(rep_on.shape.num_junction_moves, 0);
  EXPECT_DOUBLE_EQ(rep_on.base.min_angle_deg, smallest_angle(b1.mesh));
  // Curve vertices slide but curve edges keep their ends' identities.
  EXPECT_EQ(region_edges(b1), region_edges(b0));
  std::map<int, int> per_region0, per_region1;
  for (int r : b0.face_region) ++per_region0[r];
  for (int r : b1.face_region) ++per_region1[r];
  EXPECT_EQ(per_region1, per_region0);
  expect_positive_uv(b1);
  const SurfaceQuery q(mushroom());
  const double diag = bbox_diagonal(mushroom());
  int moved = 0;
  for (int v = 0; v < b1.mesh.num_vertices(); ++v) {
    if (b1.mesh.positions[v] == b0.mesh.positions[v]) continue;
    ++moved;
    EXPECT_LT((q.closest_point(b1.mesh.positions[v]).position - b1.mesh.positions[v]).norm(),
              1e-9 * diag);
  }
  EXPECT_GT(moved, 0);
  const Topology t = analyze_topology(b1.mesh);
  EXPECT_TRUE(t.is_manifold());
  EXPECT_EQ(t.euler_characteristic, analyze_topology(mushroom()).euler_characteristic);
}

// The repair (collapses and snaps below 10 degrees, `--shape-repair 10`) on fandisk's base as
// convert builds it (fidelity 1): fewer faces below 10 degrees and a smallest angle no lower than
// the flips and moves alone, every vertex still on the input, every crease tag an edge, the
// topology and the regions kept, faces - 2 per collapse.
TEST(BaseShape, FandiskRepairCollapsesOnTheInput) {
  const TriMesh fandisk = load_mesh(test::mesh_path("fandisk.off"));
  DecomposeOptions off, on;
  off.shape.repair_angle_deg = 0.0;
  on.shape.repair_angle_deg = 10.0;  // opt-in (base_shape.hpp)
  off.triangulate.fidelity_factor = on.triangulate.fidelity_factor = 1.0;
  DecomposeReport rep_off, rep_on;
  const BaseMesh b0 = decompose(fandisk, off, &rep_off);
  const BaseMesh b1 = decompose(fandisk, on, &rep_on);
  EXPECT_EQ(rep_off.shape.num_collapses + rep_off.shape.num_snaps, 0);
  EXPECT_GT(rep_on.shape.num_collapses, 0) << rep_on.shape.brief();
  EXPECT_EQ(b1.mesh.num_faces(), b0.mesh.num_faces() - 2 * rep_on.shape.num_collapses);
  EXPECT_EQ(rep_on.base.num_faces, b1.mesh.num_faces());
  EXPECT_EQ(b1.input_vertex.size(), b1.mesh.positions.size());
  const auto& ha = rep_on.shape.histogram_after;
  const auto& h0 = rep_off.shape.histogram_after;
  EXPECT_LE(ha[0] + ha[1] + ha[2], h0[0] + h0[1] + h0[2]) << rep_on.shape.brief();
  EXPECT_GE(rep_on.base.min_angle_deg, rep_off.base.min_angle_deg) << rep_on.shape.brief();
  ASSERT_FALSE(b1.mesh.creases.empty());
  std::set<std::pair<int, int>> edges;
  for (const Face& f : b1.mesh.faces)
    for (int k = 0; k < 3; ++k)
      edges.insert({std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
  for (const CreaseEdge& c : b1.mesh.creases)
    EXPECT_TRUE(edges.count({std::min(c.v0, c.v1), std::max(c.v0, c.v1)})) << c.v0 << "-" << c.v1;
  EXPECT_EQ(b1.mesh.creases.size(), b0.mesh.creases.size());
  std::set<int> regions0(b0.face_region.begin(), b0.face_region.end());
  std::set<int> regions1(b1.face_region.begin(), b1.face_region.end());
  EXPECT_EQ(regions1, regions0);
  // fandisk's base already has 2 clockwise uv triangles (the crease alignment's): no more.
  EXPECT_LE(clockwise_uv(b1), clockwise_uv(b0));
  const SurfaceQuery q(fandisk);
  const double diag = bbox_diagonal(fandisk);
  for (int v = 0; v < b1.mesh.num_vertices(); ++v)
    EXPECT_LT((q.closest_point(b1.mesh.positions[v]).position - b1.mesh.positions[v]).norm(),
              1e-9 * diag);
  const Topology t = analyze_topology(b1.mesh);
  EXPECT_TRUE(t.is_manifold());
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.euler_characteristic, analyze_topology(fandisk).euler_characteristic);
  EXPECT_EQ(t.num_boundary_loops, analyze_topology(fandisk).num_boundary_loops);
}

// The grid with its curve x = 0.5 (dense polyline) and the interior vertex (0.25, 0.5) pushed
// next to the curve edge (0.5, 0.5)-(0.5, 0.75): a cap. Without flips and moves only the repair
// can open it: a collapse of the apex, or a snap onto the curve.
TEST(BaseShape, RepairOpensACapOverARegionCurve) {
  for (const bool repair : {false, true}) {
    Grid g = grid();
    const int n = 4;
    auto id = [&](int x, int y) { return y * (n + 1) + x; };
    g.base.mesh.positions[g.pushed] = Vec3(0.25, 0.25, 0.0);
    const int apex = id(1, 2);
    g.base.mesh.positions[apex] = Vec3(0.485, 0.6, 0.0);
    for (int f = 0; f < g.base.mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k)
        g.base.face_uv[f][k] = g.base.mesh.positions[g.base.mesh.faces[f][k]].head<2>();
    CurveNetwork curves;
    EdgeCurve c;
    for (int k = 0; k <= 64; ++k) c.uv.emplace_back(0.5, k / 64.0);
    c.from = 0;
    c.to = 1;
    curves.curves.push_back(c);
    const double before = smallest_angle(g.base.mesh);
    ASSERT_LT(before, 10.0);
    BaseShapeOptions o;
    o.flip_edges = false;
    o.move_vertices = false;
    o.repair_angle_deg = repair ? 10.0 : 0.0;
    BaseShapeReport rep;
    improve_base_shape(g.base, plane, curves, 0.01, o, &rep);
    if (!repair) {
      EXPECT_DOUBLE_EQ(rep.min_angle_after, before);
      continue;
    }
    EXPECT_GE(rep.num_collapses + rep.num_snaps, 1) << rep.brief();
    EXPECT_GE(rep.min_angle_after, 10.0) << rep.brief();
    EXPECT_DOUBLE_EQ(rep.min_angle_after, smallest_angle(g.base.mesh));
    expect_positive_uv(g.base);
    // The region curve x = 0.5 is still made of base edges, from y = 0 to y = 1.
    double length = 0.0;
    for (const auto& [a, b] : region_edges(g.base)) {
      EXPECT_DOUBLE_EQ(g.base.mesh.positions[a].x(), 0.5);
      EXPECT_DOUBLE_EQ(g.base.mesh.positions[b].x(), 0.5);
      length += (g.base.mesh.positions[a] - g.base.mesh.positions[b]).norm();
    }
    EXPECT_NEAR(length, 1.0, 1e-12);
    for (int f = 0; f < g.base.mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k)
        EXPECT_LT((g.base.mesh.positions[g.base.mesh.faces[f][k]].head<2>() - g.base.face_uv[f][k])
                      .norm(),
                  1e-15);
    const Topology t = analyze_topology(g.base.mesh);
    EXPECT_TRUE(t.is_manifold());
    EXPECT_TRUE(t.oriented);
    EXPECT_EQ(t.euler_characteristic, 1);
    EXPECT_EQ(g.base.input_vertex.size(), g.base.mesh.positions.size());
  }
}

double largest_area_over_mean(const TriMesh& m) {
  double total = 0.0, largest = 0.0;
  for (const Face& f : m.faces) {
    const double a =
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
    total += a;
    largest = std::max(largest, a);
  }
  return largest * m.num_faces() / total;
}

// The area pass (TriangulateOptions::area_factor, --steiner-area) splits the largest faces.
TEST(BaseShape, AreaPassSplitsTheLargestFaces) {
  DecomposeOptions on;
  on.triangulate.area_factor = 3.0;
  DecomposeReport rep_off, rep_on;
  const BaseMesh b0 = decompose(mushroom(), DecomposeOptions{}, &rep_off);
  const BaseMesh b1 = decompose(mushroom(), on, &rep_on);
  EXPECT_EQ(rep_off.triangulate.num_area_steiner, 0);
  EXPECT_GT(rep_on.triangulate.num_area_steiner, 0) << rep_on.triangulate.brief();
  EXPECT_GT(b1.mesh.num_faces(), b0.mesh.num_faces());
  EXPECT_LT(largest_area_over_mean(b1.mesh), largest_area_over_mean(b0.mesh));
  TriangulateOptions bad;
  bad.area_factor = 0.5;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

TEST(BaseSize, EpsilonIsSearchedForTheRequestedFaces) {
  for (int target : {80, 300}) {
    DecomposeOptions o;
    o.base_faces = target;
    DecomposeReport rep;
    const BaseMesh b = decompose(mushroom(), o, &rep);
    EXPECT_LE(std::abs(b.mesh.num_faces() - target), 0.1 * target) << rep.brief();
    EXPECT_EQ(rep.base_faces_target, target);
    ASSERT_FALSE(rep.size_tries.empty());
    EXPECT_LE(static_cast<int>(rep.size_tries.size()), o.base_faces_max_tries);
    bool used = false;
    for (const BaseSizeTry& t : rep.size_tries)
      used |= t.epsilon_percent == rep.epsilon_used && t.base_faces == b.mesh.num_faces();
    EXPECT_TRUE(used) << "the reported epsilon is one of the tries";
    EXPECT_EQ(rep.base.num_faces, b.mesh.num_faces());
  }
}

TEST(BaseSize, UnreachableTargetsSayTheRange) {
  for (int target : {20000, 4}) {
    DecomposeOptions o;
    o.base_faces = target;
    o.base_faces_min_epsilon = 0.5;  // mushroom: 476 faces there (docs/decomposition.md), fast
    try {
      decompose(mushroom(), o);
      ADD_FAILURE() << target << " faces should be out of reach";
    } catch (const ProcessingError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("out of reach"), std::string::npos) << m;
      EXPECT_NE(m.find("between"), std::string::npos) << m;
      EXPECT_NE(m.find("epsilon"), std::string::npos) << m;
    }
  }
}

TEST(BaseSize, OptionsAreChecked) {
  DecomposeOptions o;
  o.base_faces = 2;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o.base_faces = 100;
  o.base_faces_tolerance = 0.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o.base_faces_tolerance = 0.1;
  o.base_faces_min_epsilon = 30.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::domain
