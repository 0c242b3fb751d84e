// Sharp features (issue 12): detection, spurs, tags, patches; the decomposition's base follows
// every sharp curve with crease edges; QEM keeps the creases as chains of base edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/creases.hpp"
#include "semireg/domain/query/simplify.hpp"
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

TEST(CreaseDetection, cube_has_twelve_sharp_edges_six_patches_and_eight_corners) {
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

TEST(CreaseDetection, none_finds_nothing_and_a_flat_angle_finds_nothing) {
  const TriMesh cube = load("cube.off");
  CreaseOptions off;
  off.enabled = false;
  EXPECT_TRUE(find_sharp_features(cube, off).empty());
  CreaseOptions wide;
  wide.angle_deg = 95.0;  // the cube's edges turn by 90 degrees
  EXPECT_TRUE(find_sharp_features(cube, wide).empty());
}

TEST(CreaseDetection, input_tags_count_with_their_sharpness_and_bad_tags_are_reported) {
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

TEST(CreaseDetection, options_are_validated) {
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

// crease_coverage counts a sharp edge only when its ends and midpoint lie on a base crease: the
// cube tagged with its own edges covers all 12; without one tag that edge's midpoint is off every
// other crease (its ends are still on the neighbours), so 11 of 12 and one curve not followed.
TEST(CreaseDetection, crease_coverage_counts_the_sharp_edges_on_base_creases) {
  const TriMesh cube = load("cube.off");
  const SharpFeatures sharp = find_sharp_features(cube);
  TriMesh base = with_crease_tags(cube, sharp);
  const double tol = 1e-9 * bbox_diagonal(cube);
  CreaseCoverage all = crease_coverage(cube, sharp, base, tol);
  EXPECT_EQ(all.num_edges, 12);
  EXPECT_EQ(all.num_covered, 12);
  EXPECT_EQ(all.min_curve_share, 1.0);
  EXPECT_EQ(all.num_uncovered_curves, 0);
  base.creases.pop_back();
  const CreaseCoverage less = crease_coverage(cube, sharp, base, tol);
  EXPECT_EQ(less.num_covered, 11);
  EXPECT_EQ(less.min_curve_share, 0.0);
  EXPECT_EQ(less.num_uncovered_curves, 1);
  base.creases.clear();
  EXPECT_EQ(crease_coverage(cube, sharp, base, tol).num_covered, 0);
  EXPECT_THROW(crease_coverage(cube, sharp, base, -1.0), InvalidOptions);
}

// Smooth scans find no sharp curve at the default angle, so their decomposition takes exactly
// today's path (no patch split, no snapping: the base is unchanged).
TEST(CreaseDetection, smooth_scans_have_no_sharp_curve_at_the_default_angle) {
  for (const char* name : {"bunny00.off", "mushroom.off"}) {
    SCOPED_TRACE(name);
    CreaseReport rep;
    EXPECT_TRUE(find_sharp_features(load(name), {}, &rep).empty()) << rep.brief();
  }
}

// The share of sharp input edges (midpoint and both ends) within `tol` of a crease edge of
// `base`.
double share_on_creases(const TriMesh& input, const SharpFeatures& sharp, const TriMesh& base,
                        double tol) {
  int on = 0;
  for (const CreaseEdge& e : sharp.edges) {
    SharpFeatures one;
    one.edges = {e};
    on += worst_sharp_edge_distance(input, one, base) <= tol;
  }
  return sharp.edges.empty() ? 1.0 : static_cast<double>(on) / sharp.edges.size();
}

struct Decomposed {
  TriMesh input;
  SharpFeatures sharp;
  BaseMesh base;
  DecomposeReport report;
  double epsilon = 0.0;  // the curve tolerance in world units
};

Decomposed decompose_with_creases(const std::string& name) {
  Decomposed d;
  d.input = load(name);
  d.sharp = find_sharp_features(d.input);
  DecomposeOptions o;
  d.base = decompose(d.input, o, &d.report);
  d.epsilon = o.simplify.epsilon_percent / 100.0 * bbox_diagonal(d.input);
  return d;
}

void expect_tags_are_base_edges(const BaseMesh& base) {
  std::set<std::pair<int, int>> edges;
  for (const Face& f : base.mesh.faces)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
  for (const CreaseEdge& c : base.mesh.creases) EXPECT_TRUE(edges.count(std::minmax(c.v0, c.v1)));
}

// Every sharp input edge lies on a crease edge of the decomposition's base, within 1.5 epsilon:
// base crease edges are chords between vertices on the sharp curve, simplified within epsilon
// of the traced region curve, which itself runs within a few pixels of the sharp curve.
constexpr double kChordTolerance = 1.5;
TEST(CreaseDetection, decomposition_base_follows_every_sharp_edge) {
  for (const char* name : {"cube.off", "fandisk-box.off", "pinion.off", "fandisk.off"}) {
    SCOPED_TRACE(name);
    const Decomposed d = decompose_with_creases(name);
    SCOPED_TRACE(d.report.creases.brief());
    ASSERT_FALSE(d.sharp.empty());
    EXPECT_LE(worst_sharp_edge_distance(d.input, d.sharp, d.base.mesh),
              kChordTolerance * d.epsilon);
    EXPECT_EQ(d.report.creases.num_unaligned_edges, 0);
    expect_tags_are_base_edges(d.base);
  }
}

// Where the alignment is partial today (measured; docs/decomposition.md): part, fandisk and joint
// follow most of their separating sharp edges (85 edges of fandisk's dangling curves are no tags
// at all). Stray pixel pieces of a patch merge across its curve and the base's angle repair keeps
// the curves, so joint's split regions no longer fail in the curve simplification (no fallback).
TEST(CreaseDetection, decomposition_partial_alignment_is_measured_and_reported) {
  {
    // Measured 96.3 % (main before the kept curves: 90.1 %).
    const Decomposed d = decompose_with_creases("part.off");
    SCOPED_TRACE(d.report.creases.brief());
    EXPECT_GE(share_on_creases(d.input, d.sharp, d.base.mesh, kChordTolerance * d.epsilon), 0.95);
    expect_tags_are_base_edges(d.base);
  }
  {
    // Every one since the snaps' folded face is flipped away (91.7 % when it undid the snaps of
    // base vertices 6 and 7: face (40, 7, 6) turned over; before the kept curves 76.8 %).
    const Decomposed d = decompose_with_creases("fandisk.off");
    SCOPED_TRACE(d.report.creases.brief());
    const double share =
        share_on_creases(d.input, d.sharp, d.base.mesh, kChordTolerance * d.epsilon);
    EXPECT_EQ(share, 1.0);
    EXPECT_GE(d.report.creases.num_snap_flips, 1);
    // The report's measure is the same count (crease_coverage on the final base).
    EXPECT_EQ(d.report.creases.num_covered_edges,
              static_cast<int>(std::lround(share * d.sharp.edges.size())));
    EXPECT_GT(d.report.creases.num_dangling_edges, 0);
    expect_tags_are_base_edges(d.base);
    // Input vertex 1450, where a dangling 90-degree curve leaves two kept curves that meet at a
    // right angle: a dangling junction, and the base vertex there is a corner (without it the
    // limit folded beside it: Metro Hausdorff 0.239 %).
    const auto& dj = d.sharp.dangling_junctions;
    EXPECT_TRUE(std::binary_search(dj.begin(), dj.end(), 1450));
    const Vec3& kink = d.input.positions[1450];
    EXPECT_TRUE(std::any_of(d.base.mesh.corners.begin(), d.base.mesh.corners.end(),
                            [&](const CornerVertex& c) {
                              return (d.base.mesh.positions[c.v] - kink).norm() <=
                                     kChordTolerance * d.epsilon;
                            }))
        << "no base corner at input vertex 1450";
    // No crease runs across the flat strip on the x-max face any more: every crease edge's
    // midpoint lies within the chord tolerance of the sharp curve (main: 1.75 eps, edge 4-12).
    for (const CreaseEdge& c : d.base.mesh.creases) {
      const Vec3 mid = 0.5 * (d.base.mesh.positions[c.v0] + d.base.mesh.positions[c.v1]);
      double best = std::numeric_limits<double>::infinity();
      for (const CreaseEdge& e : d.sharp.edges)
        best = std::min(
            best, point_segment_distance(mid, d.input.positions[e.v0], d.input.positions[e.v1]));
      EXPECT_LE(best, kChordTolerance * d.epsilon) << c.v0 << "-" << c.v1;
    }
  }
  {
    // Measured 94.7 % (before: the fallback, no tags).
    const Decomposed d = decompose_with_creases("joint.off");
    SCOPED_TRACE(d.report.creases.brief());
    for (const std::string& w : d.report.warnings)
      EXPECT_EQ(w.find("creases.not-aligned"), w.npos) << w;
    EXPECT_GE(share_on_creases(d.input, d.sharp, d.base.mesh, kChordTolerance * d.epsilon), 0.9);
    expect_tags_are_base_edges(d.base);
  }
}

// QEM never collapses across a crease: the simplified fandisk keeps every sharp curve as a chain
// of crease edges whose vertices are input vertices on the curve, its dangling (fading) curves
// too when asked (what `--domain simplify` asks: they end in darts, not corners).
TEST(CreaseDetection, simplification_keeps_the_sharp_curves) {
  const TriMesh input = load("fandisk.off");
  CreaseReport plain_rep, kept_rep;
  const SharpFeatures plain = find_sharp_features(input, {}, &plain_rep);
  CreaseOptions keep;
  keep.keep_dangling = true;
  const SharpFeatures sharp = find_sharp_features(input, keep, &kept_rep);
  EXPECT_GT(kept_rep.num_dangling_edges, 0);
  EXPECT_EQ(kept_rep.num_dangling_edges, plain_rep.num_dangling_edges);
  EXPECT_EQ(sharp.edges.size(), plain.edges.size() + size_t(kept_rep.num_dangling_edges));
  EXPECT_EQ(kept_rep.num_patches, plain_rep.num_patches);  // they separate nothing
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
