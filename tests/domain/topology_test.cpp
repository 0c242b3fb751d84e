// analyze_topology on procedural shapes: exact counts, per-component split, boundary loops,
// non-manifold edges and vertices, orientation.
#include "semireg/domain/mesh/topology.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/mesh_graph.hpp"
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

// build_edge_table's counting sort (detail::sorted_edge_keys) gives what the full sort of the
// (edge key, halfedge) pairs gave: on an icosphere with its faces reversed and rotated, on a fan
// whose apex has 41 edges (the per-vertex sort), with skipped faces, and with an index out of
// range (the full sort's fallback).
TEST(EdgeTable, KeysAreTheFullSort) {
  auto full_sort = [](const TriMesh& m, const std::vector<char>& skip) {
    std::vector<std::pair<std::uint64_t, int>> keys;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      if (!skip.empty() && skip[f]) continue;
      for (int k = 0; k < 3; ++k) {
        std::uint64_t a = static_cast<std::uint32_t>(m.faces[f][k]),
                      b = static_cast<std::uint32_t>(m.faces[f][(k + 1) % 3]);
        if (a > b) std::swap(a, b);
        keys.emplace_back(a << 32 | b, static_cast<int>(3 * f + k));
      }
    }
    std::sort(keys.begin(), keys.end());
    return keys;
  };
  TriMesh ico = test::icosphere(3);
  std::reverse(ico.faces.begin(), ico.faces.end());
  for (std::size_t f = 0; f < ico.faces.size(); f += 3)
    std::rotate(ico.faces[f].begin(), ico.faces[f].begin() + 1, ico.faces[f].end());
  TriMesh fan;
  fan.positions.push_back(Vec3(0, 0, 1));
  const int n = 41;
  for (int i = 0; i < n; ++i)
    fan.positions.push_back(Vec3(std::cos(0.15 * i), std::sin(0.15 * i), 0));
  for (int i = 0; i < n; ++i) fan.faces.push_back({0, 1 + (i * 7) % n, 1 + (i * 7 + 1) % n});
  std::vector<char> skip(ico.faces.size(), 0);
  for (std::size_t f = 0; f < skip.size(); f += 5) skip[f] = 1;
  TriMesh bad = fan;
  bad.faces.push_back({0, 1, n + 5});
  for (const auto& [m, s] :
       {std::make_pair(ico, std::vector<char>()), std::make_pair(ico, skip),
        std::make_pair(fan, std::vector<char>()), std::make_pair(bad, std::vector<char>())}) {
    const auto keys = detail::sorted_edge_keys(m, s);
    EXPECT_EQ(keys, full_sort(m, s));
    EXPECT_EQ(keys.size(),
              3 * (m.faces.size() - static_cast<std::size_t>(std::count(s.begin(), s.end(), 1))));
  }
  const detail::EdgeTable t = detail::build_edge_table(fan);
  EXPECT_EQ(t.num_edges(), 2 * n);
  EXPECT_EQ(t.num_faces(0), 2);  // the apex's first edge: two faces of the closed fan
}

}  // namespace
}  // namespace semireg::domain
