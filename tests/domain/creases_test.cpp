// Sharp features (issue 12): detection, spurs, tags, patches; the decomposition's base follows
// every sharp curve with crease edges; QEM keeps the creases as chains of base edges.
#include "semireg/domain/creases.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

#include "semireg/domain/decompose.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/simplify.hpp"
#include "semireg/domain/topology.hpp"
#include "semireg/domain/validate.hpp"
#include "support/paths.hpp"

namespace semireg::domain {
namespace {

TriMesh load(const std::string& name) { return load_mesh(test::mesh_path(name)); }

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The largest distance of a sharp input edge (its midpoint and both ends) to the closest crease
// edge of `base`: 0 when every sharp edge lies on a base crease.
double worst_sharp_edge_distance(const TriMesh& input, const SharpFeatures& sharp,
                                 const TriMesh& base) {
  double worst = 0.0;
  for (const CreaseEdge& e : sharp.edges) {
    const Vec3& a = input.positions[e.v0];
    const Vec3& b = input.positions[e.v1];
    for (const Vec3& p : {a, b, Vec3(0.5 * (a + b))}) {
      double best = std::numeric_limits<double>::infinity();
      for (const CreaseEdge& c : base.creases)
        best =
            std::min(best, point_segment_distance(p, base.positions[c.v0], base.positions[c.v1]));
      worst = std::max(worst, best);
    }
  }
  return worst;
}

TEST(Creases, cube_has_twelve_sharp_edges_six_patches_and_eight_corners) {
  const TriMesh cube = load("cube.off");
  CreaseReport rep;
  const SharpFeatures sharp = find_sharp_features(cube, {}, &rep);
  EXPECT_EQ(rep.num_sharp_edges, 12);
  EXPECT_EQ(rep.num_curves, 12);  // every edge runs between two degree-3 corners
  EXPECT_EQ(rep.num_patches, 6);
  const TriMesh tagged = with_crease_tags(cube, sharp);
  EXPECT_EQ(tagged.creases.size(), 12u);
  EXPECT_EQ(tagged.corners.size(), 8u);
  for (const CreaseEdge& c : tagged.creases) EXPECT_EQ(c.sharpness, kInfiniteSharpness);
}

TEST(Creases, none_finds_nothing_and_a_flat_angle_finds_nothing) {
  const TriMesh cube = load("cube.off");
  CreaseOptions off;
  off.enabled = false;
  EXPECT_TRUE(find_sharp_features(cube, off).empty());
  CreaseOptions wide;
  wide.angle_deg = 95.0;  // the cube's edges turn by 90 degrees
  EXPECT_TRUE(find_sharp_features(cube, wide).empty());
}

TEST(Creases, input_tags_count_with_their_sharpness_and_bad_tags_are_reported) {
  TriMesh cube = load("cube.off");
  const Face& f = cube.faces[0];
  cube.creases.push_back({f[0], f[1], 2.5});  // an edge of the mesh, possibly a flat diagonal
  cube.creases.push_back({0, 0, 1.0});        // no edge
  CreaseOptions only_tags;
  only_tags.angle_deg = 180.0;
  CreaseReport rep;
  const SharpFeatures sharp = find_sharp_features(cube, only_tags, &rep);
  ASSERT_EQ(sharp.edges.size(), 1u);
  EXPECT_EQ(sharp.edges[0].sharpness, 2.5);
  EXPECT_EQ(rep.num_tagged_edges, 1);
  EXPECT_EQ(rep.num_ignored_tags, 1);
  EXPECT_FALSE(rep.warnings.empty());
}

TEST(Creases, options_are_validated) {
  CreaseOptions o;
  o.angle_deg = 0.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o.angle_deg = 200.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.min_spur_percent = -1.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_THROW(parse_creases_mode("maybe"), InvalidOptions);
  EXPECT_TRUE(parse_creases_mode("auto"));
  EXPECT_FALSE(parse_creases_mode("none"));
}

// Smooth scans find no sharp curve at the default angle, so their decomposition takes exactly
// today's path (no patch split, no snapping: the base is unchanged).
TEST(Creases, smooth_scans_have_no_sharp_curve_at_the_default_angle) {
  for (const char* name : {"bunny00.off", "mushroom.off"}) {
    SCOPED_TRACE(name);
    CreaseReport rep;
    EXPECT_TRUE(find_sharp_features(load(name), {}, &rep).empty()) << rep.brief();
  }
}

// Every sharp input edge lies on a crease edge of the decomposition's base (within the curve
// tolerance epsilon: base crease edges are chords of the sharp curve between vertices on it).
TEST(Creases, decomposition_base_follows_every_sharp_edge) {
  for (const char* name :
       {"cube.off", "fandisk-box.off", "part.off", "joint.off", "pinion.off", "fandisk.off"}) {
    SCOPED_TRACE(name);
    const TriMesh input = load(name);
    const SharpFeatures sharp = find_sharp_features(input);
    ASSERT_FALSE(sharp.empty());
    DecomposeOptions o;
    DecomposeReport rep;
    const BaseMesh base = decompose(input, o, &rep);
    SCOPED_TRACE(rep.creases.brief());
    const double eps = o.simplify.epsilon_percent / 100.0 * bbox_diagonal(input);
    EXPECT_LE(worst_sharp_edge_distance(input, sharp, base.mesh), eps);
    EXPECT_EQ(rep.creases.num_unaligned_edges, 0);
    // Tags are edges of the base.
    std::set<std::pair<int, int>> edges;
    for (const Face& f : base.mesh.faces)
      for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
    for (const CreaseEdge& c : base.mesh.creases) EXPECT_TRUE(edges.count(std::minmax(c.v0, c.v1)));
  }
}

// QEM never collapses across a crease: the simplified fandisk keeps every sharp curve as a chain
// of crease edges whose vertices are input vertices on the curve.
TEST(Creases, simplification_keeps_the_sharp_curves) {
  const TriMesh input = load("fandisk.off");
  const SharpFeatures sharp = find_sharp_features(input);
  ASSERT_FALSE(sharp.empty());
  SimplifyOptions so;
  so.target_faces = 800;
  SimplifyReport srep;
  const TriMesh out = simplify_mesh(with_crease_tags(input, sharp), so, &srep);
  ASSERT_FALSE(out.creases.empty());
  std::set<std::array<double, 3>> on_curve;
  for (const CreaseEdge& e : sharp.edges)
    for (int v : {e.v0, e.v1})
      on_curve.insert({input.positions[v].x(), input.positions[v].y(), input.positions[v].z()});
  for (const CreaseEdge& c : out.creases)
    for (int v : {c.v0, c.v1})
      EXPECT_TRUE(
          on_curve.count({out.positions[v].x(), out.positions[v].y(), out.positions[v].z()}));
  EXPECT_LE(worst_sharp_edge_distance(input, sharp, out), 0.01 * bbox_diagonal(input));
  const Topology t = analyze_topology(out);
  EXPECT_EQ(t.euler_characteristic, analyze_topology(input).euler_characteristic);
}

}  // namespace
}  // namespace semireg::domain
