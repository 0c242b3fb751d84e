// Cut graphs for any genus and boundary count (issue 5, item 1): the cut mesh is always a disk.
#include "semireg/domain/decompose/cut_graph.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/mesh/components.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

struct Outcome {
  CutGraphReport report;
  CutMesh cut;
};

// Cuts `mesh` with its cut graph and checks everything the decomposition relies on.
Outcome cut_and_check(const TriMesh& mesh, int genus, int loops, const CutGraphOptions& opt = {}) {
  Outcome o;
  const auto edges = compute_cut_graph(mesh, opt, &o.report);
  EXPECT_EQ(o.report.genus, genus);
  EXPECT_EQ(o.report.num_boundary_loops, loops);
  EXPECT_EQ(o.report.num_loops, 2 * genus);
  EXPECT_EQ(o.report.num_boundary_paths, loops > 1 ? loops - 1 : 0);
  EXPECT_EQ(o.report.num_cut_edges, static_cast<int>(edges.size()));
  if (genus == 0 && loops == 1) {
    EXPECT_TRUE(edges.empty());
  }
  std::set<std::array<int, 2>> unique(edges.begin(), edges.end());
  EXPECT_EQ(unique.size(), edges.size()) << "an edge is listed twice";
  o.cut = cut_along_edges(mesh, edges);
  EXPECT_EQ(check_cut_mesh(o.cut), "");
  const Topology t = analyze_topology(o.cut.mesh);
  EXPECT_EQ(t.num_components, 1);
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.num_boundary_loops, 1);
  EXPECT_TRUE(t.is_manifold());
  // Every cut vertex copies an input vertex at the same place; faces are kept.
  EXPECT_EQ(o.cut.mesh.num_faces(), mesh.num_faces());
  for (int v = 0; v < o.cut.mesh.num_vertices(); ++v)
    EXPECT_EQ(o.cut.mesh.positions[v], mesh.positions[o.cut.input_vertex[v]]);
  return o;
}

TEST(CutGraph, DiskNeedsNoCut) {
  const auto o = cut_and_check(test::grid(6, 6, {0, 6, 0, 6}), 0, 1);
  EXPECT_EQ(o.report.num_cut_edges, 0);
  EXPECT_TRUE(o.cut.seams.empty());
}

TEST(CutGraph, ClosedGenusZeroIsCutAlongOnePath) {
  const auto o = cut_and_check(test::uv_sphere(16, 10), 0, 0);
  EXPECT_GE(o.report.num_cut_edges, 2);
  EXPECT_EQ(o.cut.seams.size(), 1u);
}

TEST(CutGraph, Torus) {
  const auto o = cut_and_check(test::torus(24, 12, 1.0, 0.35), 1, 0);
  // Two loops through one point: the shortest are a meridian (12 edges) and the inner equator.
  EXPECT_LE(o.report.num_cut_edges, 12 + 24);
}

TEST(CutGraph, TorusWithBreadthFirstDualTree) {
  CutGraphOptions opt;
  opt.shortest_loops = false;
  cut_and_check(test::torus(16, 8, 1.0, 0.35), 1, 0, opt);
}

TEST(CutGraph, VoxelTorusDoubleAndTripleTorus) {
  for (int g = 1; g <= 3; ++g) {
    SCOPED_TRACE("genus " + std::to_string(g));
    cut_and_check(test::holed_slab(g), g, 0);
  }
}

TEST(CutGraph, CylinderHasOnePathBetweenItsLoops) {
  const auto o = cut_and_check(test::cylinder(20, 10), 0, 2);
  // The shortest path between the two rims runs straight up: 10 edges.
  EXPECT_EQ(o.report.num_cut_edges, 10);
  EXPECT_NEAR(o.report.cut_length, 2.0, 1e-9);
}

TEST(CutGraph, DiskWithHoles) {
  const auto o = cut_and_check(
      test::grid(12, 12, {0, 12, 0, 12}, 0.0, {{2, 2}, {2, 8}, {8, 5}, {5, 5}}), 0, 5);
  EXPECT_EQ(o.report.num_boundary_paths, 4);
}

TEST(CutGraph, TorusWithHoles) {
  // A torus with two faces' quads removed: genus 1, 2 loops.
  TriMesh t = test::torus(16, 8, 1.0, 0.35);
  TriMesh holed = t;
  holed.faces.clear();
  for (int f = 0; f < t.num_faces(); ++f)
    if (f / 2 != 20 && f / 2 != 77) holed.faces.push_back(t.faces[f]);
  cut_and_check(holed, 1, 2);
}

TEST(CutGraph, RejectsSeveralComponentsAndBadOptions) {
  TriMesh two = merge_components({test::uv_sphere(8, 6), test::uv_sphere(8, 6, Vec3(5, 0, 0))});
  EXPECT_THROW(compute_cut_graph(two), InvalidInput);
  EXPECT_THROW(compute_cut_graph(TriMesh{}), InvalidInput);
  CutGraphOptions bad;
  bad.num_diameter_sweeps = 1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  EXPECT_NO_THROW(CutGraphOptions{}.validate());
}

TEST(CutGraph, IsDeterministic) {
  const TriMesh m = test::holed_slab(2);
  EXPECT_EQ(compute_cut_graph(m), compute_cut_graph(m));
}

// The real meshes of issue 5 (expected genus and loops per component come from
// analyze_topology; the point is that every component cuts to a disk).
class CutGraphRealMeshes : public ::testing::TestWithParam<const char*> {};

TEST_P(CutGraphRealMeshes, EveryComponentCutsToADisk) {
  const TriMesh mesh = load_mesh(test::mesh_path(GetParam()));
  const Topology topo = analyze_topology(mesh);
  const auto comps = split_components(mesh);
  ASSERT_EQ(static_cast<int>(comps.size()), topo.num_components);
  int genus = 0, loops = 0, edges = 0;
  double length = 0.0, seconds = 0.0;
  for (size_t c = 0; c < comps.size(); ++c) {
    SCOPED_TRACE("component " + std::to_string(c));
    const Topology ct = analyze_topology(comps[c].mesh);
    const auto o = cut_and_check(comps[c].mesh, ct.genus, ct.num_boundary_loops);
    genus += o.report.genus;
    loops += o.report.num_boundary_loops;
    edges += o.report.num_cut_edges;
    length += o.report.cut_length / bbox_diagonal(comps[c].mesh);
    seconds += o.report.seconds;
  }
  EXPECT_EQ(genus, topo.genus);
  EXPECT_EQ(loops, topo.num_boundary_loops);
  std::printf(
      "[cut_graph] %-26s F %7d  comps %d  genus %d  loops %3d  cut edges %5d  "
      "length %.3f diag  %.3f s\n",
      GetParam(), mesh.num_faces(), topo.num_components, genus, loops, edges, length, seconds);
}

INSTANTIATE_TEST_SUITE_P(Issue5, CutGraphRealMeshes,
                         ::testing::Values("femur.off", "elephant.off", "knot1.off", "head.off",
                                           "holes.off", "elephant-with-holes.off", "3torus.off",
                                           "double-torus-example.off", "mushroom.off",
                                           "bunny00.off", "knot2.off"));

}  // namespace
}  // namespace semireg::domain
