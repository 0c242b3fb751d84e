// Connected components (issue 5, item 4): split, maps back to the input, merge.
#include "semireg/domain/mesh/components.hpp"

#include <gtest/gtest.h>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

// Every component face is the input face it maps to, through vertex_map.
void expect_maps_consistent(const TriMesh& mesh, const std::vector<Component>& comps) {
  int faces = 0;
  std::vector<int> seen_face(mesh.num_faces(), 0);
  for (const Component& c : comps) {
    ASSERT_EQ(c.vertex_map.size(), c.mesh.positions.size());
    ASSERT_EQ(c.face_map.size(), c.mesh.faces.size());
    for (size_t v = 0; v < c.vertex_map.size(); ++v)
      EXPECT_EQ(c.mesh.positions[v], mesh.positions[c.vertex_map[v]]);
    for (size_t f = 0; f < c.face_map.size(); ++f) {
      ++seen_face[c.face_map[f]];
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(c.vertex_map[c.mesh.faces[f][k]], mesh.faces[c.face_map[f]][k]);
    }
    faces += c.mesh.num_faces();
    EXPECT_EQ(analyze_topology(c.mesh).num_components, 1);
  }
  EXPECT_EQ(faces, mesh.num_faces());
  for (int n : seen_face) EXPECT_EQ(n, 1);
}

TEST(Components, TwoSpheresSplitAndMergeBack) {
  const TriMesh a = test::uv_sphere(10, 6), b = test::uv_sphere(8, 5, Vec3(3, 0, 0), 0.5);
  const TriMesh both = merge_components({a, b});
  EXPECT_EQ(both.num_vertices(), a.num_vertices() + b.num_vertices());
  EXPECT_EQ(both.num_faces(), a.num_faces() + b.num_faces());
  const auto comps = split_components(both);
  ASSERT_EQ(comps.size(), 2u);
  expect_maps_consistent(both, comps);
  // Components keep the input order: the first is a, the second b, unchanged.
  EXPECT_EQ(comps[0].mesh.faces, a.faces);
  EXPECT_EQ(comps[1].mesh.faces, b.faces);
  EXPECT_EQ(comps[1].mesh.positions, b.positions);
  const TriMesh again = merge_components({comps[0].mesh, comps[1].mesh});
  EXPECT_EQ(again.faces, both.faces);
  EXPECT_EQ(again.positions, both.positions);
}

TEST(Components, InterleavedFacesAndUnreferencedVertices) {
  TriMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(9, 9, 9),
                 Vec3(5, 0, 0), Vec3(6, 0, 0), Vec3(5, 1, 0), Vec3(1, 1, 0)};
  m.faces = {{4, 5, 6}, {0, 1, 2}, {1, 7, 2}};
  m.colors.assign(8, Color{0.5f, 0.25f, 1.0f});
  const auto comps = split_components(m);
  ASSERT_EQ(comps.size(), 2u);
  EXPECT_EQ(comps[0].face_map, (std::vector<int>{0}));
  EXPECT_EQ(comps[1].face_map, (std::vector<int>{1, 2}));
  EXPECT_EQ(comps[1].vertex_map, (std::vector<int>{0, 1, 2, 7}));  // vertex 3 is in none
  EXPECT_EQ(comps[1].mesh.colors.size(), 4u);
  expect_maps_consistent(m, comps);
}

TEST(Components, ColoursAreDroppedUnlessAllHaveThem) {
  TriMesh a = test::uv_sphere(6, 4), b = test::uv_sphere(6, 4, Vec3(3, 0, 0));
  a.colors.assign(a.num_vertices(), Color{1, 0, 0});
  EXPECT_FALSE(merge_components({a, b}).has_colors());
  b.colors.assign(b.num_vertices(), Color{0, 1, 0});
  EXPECT_TRUE(merge_components({a, b}).has_colors());
}

TEST(Components, RejectsOutOfRangeIndices) {
  TriMesh bad;
  bad.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  bad.faces = {{0, 1, 2}};
  EXPECT_THROW(split_components(bad), InvalidInput);
  EXPECT_THROW(merge_components({bad}), InvalidInput);
}

TEST(Components, RealMultiComponentMeshes) {
  for (const char* name : {"knot2.off", "blobby_3cc.off", "mushroom.off"}) {
    SCOPED_TRACE(name);
    const TriMesh mesh = load_mesh(test::mesh_path(name));
    const Topology topo = analyze_topology(mesh);
    const auto comps = split_components(mesh);
    EXPECT_EQ(static_cast<int>(comps.size()), topo.num_components);
    expect_maps_consistent(mesh, comps);
    int genus = 0, loops = 0;
    for (const Component& c : comps) {
      const Topology t = analyze_topology(c.mesh);
      genus += t.genus;
      loops += t.num_boundary_loops;
    }
    EXPECT_EQ(genus, topo.genus);
    EXPECT_EQ(loops, topo.num_boundary_loops);
  }
  EXPECT_EQ(split_components(load_mesh(test::mesh_path("knot2.off"))).size(), 2u);
  EXPECT_EQ(split_components(load_mesh(test::mesh_path("blobby_3cc.off"))).size(), 3u);
}

}  // namespace
}  // namespace semireg::domain
