// analyze_topology on procedural shapes: exact counts, per-component split, boundary loops,
// non-manifold edges and vertices, orientation.
#include "semireg/domain/mesh/topology.hpp"

#include <gtest/gtest.h>

#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

TriMesh disjoint_union(const TriMesh& a, const TriMesh& b, const Vec3& shift) {
  TriMesh m = a;
  const int off = m.num_vertices();
  for (const Vec3& p : b.positions) m.positions.push_back(p + shift);
  for (Face f : b.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  return m;
}

TEST(Topology, ClosedShapes) {
  const Topology s = analyze_topology(test::icosphere(3));
  EXPECT_EQ(s.num_vertices, 642);
  EXPECT_EQ(s.num_edges, 1920);
  EXPECT_EQ(s.num_faces, 1280);
  EXPECT_EQ(s.num_components, 1);
  EXPECT_EQ(s.num_boundary_loops, 0);
  EXPECT_EQ(s.num_boundary_edges, 0);
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.genus, 0);
  EXPECT_TRUE(s.oriented);
  EXPECT_TRUE(s.is_manifold());

  const Topology t = analyze_topology(test::torus(7, 5));
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.num_edges, 105);
}

TEST(Topology, ComponentsAreCountedSeparately) {
  const TriMesh m = disjoint_union(test::torus(6, 4), test::icosphere(1), Vec3(10, 0, 0));
  const TriMesh m2 = disjoint_union(m, test::grid(3, 2, {0, 3, 0, 2}), Vec3(0, 10, 0));
  const Topology t = analyze_topology(m2);
  ASSERT_EQ(t.num_components, 3);
  EXPECT_EQ(t.components[0].num_vertices, 24);
  EXPECT_EQ(t.components[0].genus, 1);
  EXPECT_EQ(t.components[0].euler_characteristic, 0);
  EXPECT_EQ(t.components[1].num_faces, 80);
  EXPECT_EQ(t.components[1].euler_characteristic, 2);
  EXPECT_EQ(t.components[2].num_boundary_loops, 1);
  EXPECT_EQ(t.components[2].euler_characteristic, 1);
  EXPECT_EQ(t.num_boundary_loops, 1);
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.euler_characteristic, 0 + 2 + 1);
}

TEST(Topology, AnnulusHasTwoBoundaryLoops) {
  // A 4x4 grid with the middle 2x2 squares removed.
  TriMesh g = test::grid(4, 4, {0, 4, 0, 4});
  TriMesh a = g;
  a.faces.clear();
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    const int sq = static_cast<int>(f) / 2, i = sq % 4, j = sq / 4;
    if (i >= 1 && i <= 2 && j >= 1 && j <= 2) continue;
    a.faces.push_back(g.faces[f]);
  }
  const Topology t = analyze_topology(a);
  EXPECT_EQ(t.num_components, 1);
  EXPECT_EQ(t.num_boundary_loops, 2);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.num_vertices, 24);  // the middle vertex is no longer referenced
}

TEST(Topology, NonManifoldAndOrientation) {
  TriMesh m = test::icosphere(0);
  std::swap(m.faces[0][1], m.faces[0][2]);
  EXPECT_FALSE(analyze_topology(m).oriented);

  TriMesh fin = test::icosphere(0);
  fin.positions.emplace_back(5, 5, 5);
  fin.faces.push_back({fin.faces[0][0], fin.faces[0][1], 12});
  const Topology tf = analyze_topology(fin);
  EXPECT_EQ(tf.num_nonmanifold_edges, 1);
  EXPECT_FALSE(tf.is_manifold());

  // Two grids touching at one corner: one pinched vertex, one component (vertex-connected).
  TriMesh a = test::grid(1, 1), b = test::grid(1, 1);
  TriMesh bow = a;
  for (const Vec3& p : b.positions) bow.positions.push_back(p + Vec3(1, 1, 0));
  for (Face f : b.faces) {
    for (int& v : f) v = v == 0 ? 3 : v + 4;  // b's corner 0 is a's corner 3 = (1, 1)
    bow.faces.push_back(f);
  }
  const Topology tb = analyze_topology(bow);
  EXPECT_EQ(tb.num_nonmanifold_vertices, 1);
  EXPECT_EQ(tb.num_components, 1);
  EXPECT_EQ(tb.num_boundary_loops, 2);  // cycle rank of the figure-eight boundary
  EXPECT_EQ(tb.num_vertices, 7);
}

TEST(Topology, OutOfRangeFacesAreSkipped) {
  TriMesh m = test::icosphere(0);
  m.faces.push_back({0, 1, 99});
  const Topology t = analyze_topology(m);
  EXPECT_EQ(t.num_faces, 20);
  EXPECT_EQ(t.euler_characteristic, 2);
}

}  // namespace
}  // namespace semireg::domain
