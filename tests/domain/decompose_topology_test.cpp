// Issue 5: decompose() on any 2-manifold — genus > 0, several boundary loops, several
// components (each decomposed on its own, tiny ones used as is), merged base with the input's
// topology, the merged p^-1 and the per-face component records.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/mesh/components.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/compare.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

void expect_same_topology(const TriMesh& input, const BaseMesh& base) {
  const Topology in = analyze_topology(input), out = analyze_topology(base.mesh);
  EXPECT_TRUE(out.is_manifold());
  EXPECT_TRUE(out.oriented);
  EXPECT_EQ(out.num_components, in.num_components);
  EXPECT_EQ(out.euler_characteristic, in.euler_characteristic);
  EXPECT_EQ(out.num_boundary_loops, in.num_boundary_loops);
  ASSERT_EQ(base.face_component.size(), base.mesh.faces.size());
  ASSERT_EQ(base.face_uv.size(), base.mesh.faces.size());
  ASSERT_EQ(base.face_region.size(), base.mesh.faces.size());
  ASSERT_EQ(base.input_vertex.size(), base.mesh.positions.size());
  for (size_t v = 0; v < base.input_vertex.size(); ++v) {
    if (base.input_vertex[v] >= 0) {
      EXPECT_EQ(base.mesh.positions[v], input.positions[base.input_vertex[v]]);
    }
  }
}

// Every base face's parametric triangle maps back (p^-1) into the input component it came from.
void expect_inverse_in_component(const TriMesh& input, const BaseMesh& base,
                                 const InverseParameterization& inverse) {
  const std::vector<Component> comps = split_components(input);
  std::vector<int> comp_of_face(input.num_faces(), -1);
  for (size_t c = 0; c < comps.size(); ++c)
    for (int f : comps[c].face_map) comp_of_face[f] = static_cast<int>(c);
  for (int f = 0; f < base.mesh.num_faces(); f += 7) {
    const auto& t = base.face_uv[f];
    const Vec2 centroid = (t[0] + t[1] + t[2]) / 3.0;
    EXPECT_EQ(uv_component(centroid), base.face_component[f]);
    const SurfacePoint p = inverse(centroid);
    ASSERT_GE(p.face, 0);
    ASSERT_LT(p.face, input.num_faces());
    EXPECT_EQ(comp_of_face[p.face], base.face_component[f]) << "base face " << f;
  }
}

TriMesh load(const std::string& name) { return load_mesh(test::mesh_path(name)); }

TEST(DecomposeTopology, genus_one_knot) {
  const TriMesh input = load("knot1.off");
  DecomposeReport rep;
  InverseParameterization inverse;
  const BaseMesh base = decompose(input, {}, &rep, &inverse);
  expect_same_topology(input, base);
  expect_inverse_in_component(input, base, inverse);
  EXPECT_EQ(rep.cut.genus, 1);
  EXPECT_LT(base.mesh.num_faces(), input.num_faces() / 4);
}

// femur (genus 2): without the fidelity pass one long base face spans the concavity between the
// condyles and the base is 23 % of the diagonal from the input (Metro Hausdorff); with it, < 8 %.
TEST(DecomposeTopology, fidelity_pass_keeps_a_genus_two_base_close) {
  const TriMesh input = load("femur.off");
  CompareOptions co;
  co.min_samples = 20000;
  DecomposeOptions o;
  DecomposeReport rep;
  const BaseMesh base = decompose(input, o, &rep);
  expect_same_topology(input, base);
  EXPECT_GT(rep.triangulate.num_fidelity_steiner, 0);
  EXPECT_LT(rep.triangulate.max_deviation, o.triangulate.fidelity_factor *
                                               o.simplify.epsilon_percent / 100 *
                                               bbox_diagonal(input) * 1.0001);
  const double with = compare_meshes(input, base.mesh, co).hausdorff / bbox_diagonal(input);
  EXPECT_LT(with, 0.08);
  o.triangulate.fidelity_factor = 0.0;
  const BaseMesh without = decompose(input, o);
  EXPECT_GT(compare_meshes(input, without.mesh, co).hausdorff / bbox_diagonal(input), with);
}

TEST(DecomposeTopology, three_boundary_loops) {
  const TriMesh input = load("head.off");
  DecomposeReport rep;
  const BaseMesh base = decompose(input, {}, &rep);
  expect_same_topology(input, base);
  EXPECT_EQ(rep.cut.num_boundary_loops, 3);
}

TEST(DecomposeTopology, several_components_are_merged) {
  const TriMesh input = load("knot2.off");  // two linked tori
  DecomposeReport rep;
  InverseParameterization inverse;
  const BaseMesh base = decompose(input, {}, &rep, &inverse);
  expect_same_topology(input, base);
  expect_inverse_in_component(input, base, inverse);
  EXPECT_EQ(rep.num_components, 2);
  EXPECT_EQ(rep.num_components_as_is, 0);
  EXPECT_EQ(std::set<int>(base.face_component.begin(), base.face_component.end()).size(), 2u);
  // Regions are renumbered: no region id is shared by the two components.
  std::set<std::pair<int, int>> region_comp;
  std::set<int> regions;
  for (int f = 0; f < base.mesh.num_faces(); ++f) {
    region_comp.insert({base.face_region[f], base.face_component[f]});
    regions.insert(base.face_region[f]);
  }
  EXPECT_EQ(region_comp.size(), regions.size());
}

TEST(DecomposeTopology, tiny_component_is_used_as_is) {
  // A torus (decomposed) next to an 80-face icosphere (below min_component_faces).
  TriMesh input = test::torus(48, 24);
  const TriMesh small = test::icosphere(1, 0.5);
  const int off = input.num_vertices();
  for (const Vec3& p : small.positions) input.positions.push_back(p + Vec3(6, 0, 0));
  for (const Face& f : small.faces) input.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  DecomposeReport rep;
  InverseParameterization inverse;
  DecomposeOptions o;
  o.min_component_faces = 100;
  const BaseMesh base = decompose(input, o, &rep, &inverse);
  expect_same_topology(input, base);
  expect_inverse_in_component(input, base, inverse);
  EXPECT_EQ(rep.num_components, 2);
  EXPECT_EQ(rep.num_components_as_is, 1);
  int small_faces = 0;
  for (int c : base.face_component) small_faces += c == 1;
  EXPECT_EQ(small_faces, small.num_faces());
}

TEST(DecomposeTopology, decomposition_on_a_simplified_copy) {
  const TriMesh input = load("knot1.off");  // 6400 faces, genus 1
  DecomposeOptions o;
  o.decompose_faces = 1500;
  DecomposeReport rep;
  InverseParameterization inverse;
  const BaseMesh base = decompose(input, o, &rep, &inverse);
  expect_same_topology(input, base);
  expect_inverse_in_component(input, base, inverse);
  EXPECT_GT(rep.decompose_copy_faces, 0);
  EXPECT_LE(rep.decompose_copy_faces, 1500);
  EXPECT_EQ(rep.cut.num_input_faces, rep.decompose_copy_faces);  // the pipeline ran on the copy
  // p^-1 lands on the full input: the returned point lies on its input face.
  const auto& t = base.face_uv[0];
  const SurfacePoint p = inverse((t[0] + t[1] + t[2]) / 3.0);
  const Face& f = input.faces[p.face];
  const Vec3 q = p.barycentric[0] * input.positions[f[0]] +
                 p.barycentric[1] * input.positions[f[1]] +
                 p.barycentric[2] * input.positions[f[2]];
  EXPECT_LT((q - p.position).norm(), 1e-9);
}

TEST(DecomposeTopology, cut_augmentation_never_raises_the_stretch) {
  const TriMesh input = load("mushroom.off");
  DecomposeOptions o;
  o.augment_cut_iterations = 4;
  DecomposeReport rep;
  const BaseMesh base = decompose(input, o, &rep);
  expect_same_topology(input, base);
  EXPECT_LE(rep.param.stretch_l2, rep.stretch_before_augmentation);
  EXPECT_LE(rep.num_cut_augmentations, 4);
  if (rep.num_cut_augmentations > 0) {
    EXPECT_LT(rep.param.stretch_l2, rep.stretch_before_augmentation);
  }
}

TEST(DecomposeTopology, bad_min_component_faces_is_rejected) {
  DecomposeOptions o;
  o.min_component_faces = -1;
  EXPECT_THROW(o.validate(), InvalidOptions);
  DecomposeOptions o2;
  o2.decompose_faces = 50;
  EXPECT_THROW(o2.validate(), InvalidOptions);
  DecomposeOptions o3;
  o3.augment_cut_iterations = 33;
  EXPECT_THROW(o3.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::domain
