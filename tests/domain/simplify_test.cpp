// QEM simplification: target counts, topology kept, boundaries collapse along themselves,
// no flipped faces, quality guard.
#include "semireg/domain/query/simplify.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "support/paths.hpp"

namespace semireg::domain {
namespace {

// Flip test: every input face is assigned to the closest simplified face (from its centroid);
// a simplified face is flipped if it points against the area-weighted mean normal of the input
// faces assigned to it. (Comparing with the input normal at a single closest point gives false
// alarms on thin parts such as the bunny's ears, where that point can be on the other side.)
constexpr double kFlipCos = 0.0;

TriMesh load(const std::string& name) { return load_mesh(test::mesh_path(name)); }

int count_flipped(const TriMesh& input, const TriMesh& simplified) {
  SurfaceQuery query(simplified);
  std::vector<Vec3> region_normal(simplified.faces.size(), Vec3::Zero());
  for (int f = 0; f < input.num_faces(); ++f) {
    const Face& t = input.faces[f];
    Vec3 c = (input.positions[t[0]] + input.positions[t[1]] + input.positions[t[2]]) / 3.0;
    region_normal[query.closest_point(c).face] += face_normal_area(input, f);
  }
  int flipped = 0;
  for (int f = 0; f < simplified.num_faces(); ++f)
    if (face_normal(simplified, f).dot(region_normal[f]) < kFlipCos * region_normal[f].norm())
      ++flipped;
  return flipped;
}

TEST(Simplify, DefaultsAreValid) { EXPECT_NO_THROW(SimplifyOptions{}.validate()); }

TEST(Simplify, BadOptionsNameTheField) {
  SimplifyOptions o;
  o.target_faces = 2;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("target_faces"), std::string::npos);
  }
  o = {};
  o.min_angle_deg = 70;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

TEST(Simplify, BunnyReachesTarget) {
  TriMesh in = load("bunny00.off");
  SimplifyOptions o;
  o.target_faces = 262;
  SimplifyReport rep;
  TriMesh out = simplify_mesh(in, o, &rep);
  EXPECT_LE(out.num_faces(), 262);
  EXPECT_GE(out.num_faces(), 260);
  Topology ti = analyze_topology(in), to = analyze_topology(out);
  EXPECT_EQ(to.euler_characteristic, ti.euler_characteristic);
  EXPECT_EQ(to.num_boundary_loops, ti.num_boundary_loops);
  EXPECT_EQ(to.num_components, ti.num_components);
  EXPECT_TRUE(to.is_manifold());
  EXPECT_TRUE(to.oriented);
  EXPECT_EQ(count_flipped(in, out), 0);
  EXPECT_GT(rep.min_angle_deg,
            5.0);  // quality guard (default threshold 15, worse only if input was)
  EXPECT_EQ(rep.output_faces, out.num_faces());
}

TEST(Simplify, MushroomReachesTargetKeepingItsBoundary) {
  TriMesh in = load("mushroom.off");
  Topology ti = analyze_topology(in);
  ASSERT_EQ(ti.num_boundary_loops, 1);
  SimplifyOptions o;
  o.target_faces = 262;
  SimplifyReport rep;
  TriMesh out = simplify_mesh(in, o, &rep);
  EXPECT_LE(out.num_faces(), 262);
  EXPECT_GE(out.num_faces(), 260);
  Topology to = analyze_topology(out);
  EXPECT_EQ(to.euler_characteristic, ti.euler_characteristic);
  EXPECT_EQ(to.num_boundary_loops, 1);
  EXPECT_TRUE(to.is_manifold());
  EXPECT_EQ(count_flipped(in, out), 0);
}

// Forbidding every collapse at a boundary vertex stalls mushroom.off at a flat disc of 62
// faces; collapsing along the boundary goes below that.
TEST(Simplify, MushroomSmallTarget) {
  TriMesh in = load("mushroom.off");
  SimplifyOptions o;
  o.target_faces = 40;
  TriMesh out = simplify_mesh(in, o);
  EXPECT_LE(out.num_faces(), 40);
  EXPECT_LT(out.num_faces(), 62);
  EXPECT_EQ(count_flipped(in, out), 0);
  Topology to = analyze_topology(out);
  EXPECT_EQ(to.num_boundary_loops, 1);
  EXPECT_EQ(to.euler_characteristic, 1);
}

TEST(Simplify, SeveralBoundaryLoopsAndGenusKept) {
  // head.off has 3 boundary loops.
  TriMesh in = load("head.off");
  Topology ti = analyze_topology(in);
  SimplifyOptions o;
  o.target_faces = 60;
  TriMesh out = simplify_mesh(in, o);
  Topology to = analyze_topology(out);
  EXPECT_EQ(to.num_boundary_loops, ti.num_boundary_loops);
  EXPECT_EQ(to.euler_characteristic, ti.euler_characteristic);
  EXPECT_TRUE(to.is_manifold());
  // Every boundary loop keeps at least 3 edges: a manifold loop count equal to the input's
  // with a valid mesh is enough, but check the loops directly too.
  std::map<std::pair<int, int>, int> edges;
  for (const Face& t : out.faces)
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  int boundary_edges = 0;
  for (auto& [e, n] : edges) boundary_edges += n == 1;
  EXPECT_GE(boundary_edges, 3 * ti.num_boundary_loops);
}

TEST(Simplify, TorusKeepsGenus) {
  TriMesh in = load("eight.off");
  Topology ti = analyze_topology(in);
  SimplifyOptions o;
  o.target_faces = 100;
  SimplifyReport rep;
  TriMesh out = simplify_mesh(in, o, &rep);
  Topology to = analyze_topology(out);
  EXPECT_EQ(to.euler_characteristic, ti.euler_characteristic);
  EXPECT_EQ(rep.euler_characteristic_out, rep.euler_characteristic_in);
  EXPECT_TRUE(to.is_manifold());
}

TEST(Simplify, EmptyMeshIsRejected) {
  TriMesh empty;
  EXPECT_THROW(simplify_mesh(empty), InvalidInput);
}

TEST(Simplify, BelowTargetIsUnchanged) {
  TriMesh in = load("tetrahedron.off");
  SimplifyReport rep;
  TriMesh out = simplify_mesh(in, {}, &rep);
  EXPECT_EQ(out.num_faces(), in.num_faces());
  EXPECT_EQ(rep.num_collapses, 0);
}

}  // namespace
}  // namespace semireg::domain
