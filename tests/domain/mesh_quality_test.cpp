// measure_mesh_quality on small procedural shapes: exact fold, zero-area, coincident-vertex,
// self-intersection and opposing-normal counts.
#include "semireg/domain/query/mesh_quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

// Two triangles on the edge 0-1 whose normals turn by `deg` degrees.
TriMesh hinge(double deg) {
  const double t = deg * M_PI / 180.0;
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -std::cos(t), -std::sin(t)}};
  m.faces = {{0, 1, 2}, {1, 0, 3}};
  return m;
}

TEST(MeshQuality, SphereIsClean) {
  const TriMesh s = test::icosphere(2);
  const MeshQuality q = measure_mesh_quality(s);
  EXPECT_EQ(q.num_faces, 320);
  EXPECT_EQ(q.interior_edges, 480);
  EXPECT_EQ(q.boundary_edges, 0);
  EXPECT_EQ(q.folds_90, 0);
  EXPECT_EQ(q.faces_touching_fold, 0);
  EXPECT_EQ(q.zero_area_faces, 0);
  EXPECT_EQ(q.coincident_vertices, 0);
  EXPECT_EQ(q.self_intersecting_pairs, 0);
  EXPECT_EQ(q.faces_opposing_reference, -1);
  EXPECT_TRUE(q.warnings.empty());
}

TEST(MeshQuality, HingeAnglesAreBinned) {
  struct Case {
    double deg;
    int f90, f120, f150;
  };
  for (const Case& c :
       {Case{30, 0, 0, 0}, Case{100, 1, 0, 0}, Case{130, 1, 1, 0}, Case{170, 1, 1, 1}}) {
    const MeshQuality q = measure_mesh_quality(hinge(c.deg));
    EXPECT_EQ(q.interior_edges, 1) << c.deg;
    EXPECT_EQ(q.boundary_edges, 4) << c.deg;
    EXPECT_EQ(q.folds_90, c.f90) << c.deg;
    EXPECT_EQ(q.folds_120, c.f120) << c.deg;
    EXPECT_EQ(q.folds_150, c.f150) << c.deg;
    EXPECT_EQ(q.faces_touching_fold, c.f120 ? 2 : 0) << c.deg;
    EXPECT_DOUBLE_EQ(q.fold_percent(), 100.0 * c.f120) << c.deg;
    EXPECT_EQ(q.self_intersecting_pairs, 0) << c.deg;
  }
  // Folded flat: the second wing lies on the first, at the same positions.
  TriMesh folded = hinge(180);
  folded.positions[3] = folded.positions[2];  // exactly, not up to sin(pi)
  const MeshQuality flat = measure_mesh_quality(folded);
  EXPECT_EQ(flat.folds_150, 1);
  EXPECT_EQ(flat.coincident_vertices, 1);
  EXPECT_EQ(flat.self_intersecting_pairs, 1);
}

TEST(MeshQuality, DegenerateAndCoincident) {
  TriMesh m;
  // A crack: two triangles on the same two positions, six distinct vertices.
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 0}, {0, -1, 0}};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  // A needle: collinear corners.
  m.positions.push_back({0, 0, 3});
  m.positions.push_back({1, 0, 3});
  m.positions.push_back({2, 0, 3});
  m.faces.push_back({6, 7, 8});
  const MeshQuality q = measure_mesh_quality(m);
  EXPECT_EQ(q.interior_edges, 0);
  EXPECT_EQ(q.boundary_edges, 9);
  EXPECT_EQ(q.coincident_vertices, 2);
  EXPECT_EQ(q.zero_area_faces, 1);
  EXPECT_EQ(q.folds_90, 0);
}

TEST(MeshQuality, CrossingTriangles) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {3, 3, 0}};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_EQ(measure_mesh_quality(m).self_intersecting_pairs, 1);
  MeshQualityOptions o;
  o.self_intersection_max_faces = 1;
  const MeshQuality skipped = measure_mesh_quality(m, o);
  EXPECT_EQ(skipped.self_intersecting_pairs, -1);
  ASSERT_EQ(skipped.warnings.size(), 1u);
}

TEST(MeshQuality, FindSelfIntersectionsNamesTheFaces) {
  // Three separate triangles; the last crosses the first, the middle one is far from both.
  TriMesh m;
  m.positions = {{0, 0, 0},    {2, 0, 0},      {0, 2, 0},     {10, 10, 10}, {11, 10, 10},
                 {10, 11, 10}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {3, 3, 0}};
  m.faces = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  std::vector<std::pair<int, int>> pairs{{7, 7}};  // cleared first
  ASSERT_TRUE(find_self_intersections(m, &pairs));
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(std::min(pairs[0].first, pairs[0].second), 0);
  EXPECT_EQ(std::max(pairs[0].first, pairs[0].second), 2);
  EXPECT_EQ(static_cast<long>(pairs.size()), measure_mesh_quality(m).self_intersecting_pairs);
  // Not an oriented polygon mesh (the same edge twice in one direction): false, no pairs.
  m.faces.push_back({0, 1, 8});
  EXPECT_FALSE(find_self_intersections(m, &pairs));
  EXPECT_TRUE(pairs.empty());
  m.faces.back()[2] = 99;
  EXPECT_THROW(find_self_intersections(m, &pairs), InvalidInput);
}

TEST(MeshQuality, FlippedFacesOpposeTheReference) {
  TriMesh s = test::icosphere(1);
  std::vector<Vec3> outward;
  for (const Face& f : s.faces)
    outward.push_back(s.positions[f[0]] + s.positions[f[1]] + s.positions[f[2]]);
  EXPECT_EQ(measure_mesh_quality(s, {}, &outward).faces_opposing_reference, 0);
  // Flip three faces that share no vertex: each turns by ~180 degrees against its 3 neighbours.
  std::set<int> used;
  int flipped = 0;
  for (Face& f : s.faces) {
    if (flipped == 3) break;
    if (used.count(f[0]) || used.count(f[1]) || used.count(f[2])) continue;
    used.insert(f.begin(), f.end());
    std::swap(f[1], f[2]);
    ++flipped;
  }
  const MeshQuality q = measure_mesh_quality(s, {}, &outward);
  EXPECT_EQ(q.faces_opposing_reference, 3);
  EXPECT_EQ(q.folds_150, 9);
  EXPECT_EQ(q.faces_touching_fold, 12);
  EXPECT_EQ(q.self_intersecting_pairs, -1);  // not an oriented polygon mesh
  EXPECT_EQ(q.warnings.size(), 1u);
}

TEST(MeshQuality, BadArguments) {
  const TriMesh s = test::icosphere(0);
  std::vector<Vec3> few(3, Vec3(0, 0, 1));
  EXPECT_THROW(measure_mesh_quality(s, {}, &few), InvalidInput);
  MeshQualityOptions o;
  o.zero_area_relative = -1;
  EXPECT_THROW(measure_mesh_quality(s, o), InvalidOptions);
  TriMesh bad = s;
  bad.faces[0][1] = 99;
  EXPECT_THROW(measure_mesh_quality(bad), InvalidInput);
}

}  // namespace
}  // namespace semireg::domain
