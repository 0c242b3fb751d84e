// Stage 8 (paper §3.5): lifting, seam stitching, cleaning and topology checks.
#include "semireg/domain/decompose/base_mesh.hpp"

#include <gtest/gtest.h>

#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

// The planar triangulation whose triangles are exactly the faces of M1 (every vertex a cut vertex).
PlanarTriangulation triangulation_of(const CutMesh& cut) {
  PlanarTriangulation t;
  for (int v = 0; v < cut.mesh.num_vertices(); ++v) {
    SimplifiedVertex sv;
    sv.position = cut.mesh.positions[v];
    sv.cut_vertex = v;
    sv.uv = Vec2(v, 0.5 * v);
    t.vertices.push_back(sv);
    t.steiner.push_back(0);
  }
  t.triangles = cut.mesh.faces;
  t.triangle_region.assign(t.triangles.size(), 0);
  return t;
}

TEST(BaseMesh, StitchesSeamCopiesBackIntoTheInput) {
  TriMesh input = test::octahedron();
  CutMesh cut = cut_along_edges(input, {{4, 0}, {0, 5}});  // a two-edge seam over vertex 0
  ASSERT_GT(cut.mesh.num_vertices(), input.num_vertices());
  BaseMeshReport rep;
  BaseMesh base = build_base_mesh(triangulation_of(cut), cut, input, {}, &rep);
  EXPECT_EQ(base.mesh.num_vertices(), input.num_vertices());
  EXPECT_EQ(base.mesh.num_faces(), input.num_faces());
  EXPECT_EQ(rep.num_stitched, cut.mesh.num_vertices() - input.num_vertices());
  Topology t = analyze_topology(base.mesh);
  EXPECT_TRUE(t.is_manifold());
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.euler_characteristic, 2);
  EXPECT_EQ(t.num_boundary_loops, 0);
  ASSERT_EQ(base.face_uv.size(), base.mesh.faces.size());
  ASSERT_EQ(base.face_region.size(), base.mesh.faces.size());
  for (int v = 0; v < base.mesh.num_vertices(); ++v)
    EXPECT_EQ(base.mesh.positions[v], input.positions[base.input_vertex[v]]);  // exact positions
}

TEST(BaseMesh, TopologyFailuresAreProcessingErrors) {
  TriMesh input = test::octahedron();
  CutMesh cut = cut_along_edges(input, {{4, 0}, {0, 5}});
  // A lost face: a boundary appears on a closed input.
  PlanarTriangulation holed = triangulation_of(cut);
  holed.triangles.pop_back();
  holed.triangle_region.pop_back();
  EXPECT_THROW(build_base_mesh(holed, cut, input), ProcessingError);
  // Inconsistent orientation.
  PlanarTriangulation flipped = triangulation_of(cut);
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_THROW(build_base_mesh(flipped, cut, input), ProcessingError);
  // Everything flipped: consistent, but the signed volume changes sign.
  PlanarTriangulation inverted = triangulation_of(cut);
  for (Face& f : inverted.triangles) std::swap(f[1], f[2]);
  EXPECT_THROW(build_base_mesh(inverted, cut, input), ProcessingError);
  // Degenerate faces are dropped (and then the topology check catches the hole).
  PlanarTriangulation degenerate = triangulation_of(cut);
  degenerate.triangles.push_back({0, 0, 1});
  degenerate.triangle_region.push_back(0);
  BaseMeshReport rep;
  BaseMesh b = build_base_mesh(degenerate, cut, input, {}, &rep);
  EXPECT_EQ(rep.num_degenerate_removed, 1);
  EXPECT_EQ(b.mesh.num_faces(), input.num_faces());
}

// A unit square fanned around two vertices 0.001 apart: four needles with angles far below 2
// degrees. The repair collapses the short edge (no vertex moves) and the base passes its checks.
TEST(BaseMesh, SmallAnglesAreRepairedWithoutMovingVertices) {
  TriMesh input;
  input.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0),     Vec3(1, 1, 0),
                     Vec3(0, 1, 0), Vec3(0.5, 0.5, 0), Vec3(0.501, 0.5, 0)};
  input.faces = {{0, 1, 5}, {1, 2, 5}, {2, 3, 4}, {3, 0, 4}, {0, 5, 4}, {5, 2, 4}};
  CutMesh cut = cut_along_edges(input, {});  // one boundary loop: no seam
  ASSERT_EQ(cut.mesh.num_vertices(), input.num_vertices());
  PlanarTriangulation t;
  for (int v = 0; v < cut.mesh.num_vertices(); ++v) {
    SimplifiedVertex sv;
    sv.position = cut.mesh.positions[v];
    sv.cut_vertex = v;
    sv.uv = Vec2(sv.position.x(), sv.position.y());
    t.vertices.push_back(sv);
    t.steiner.push_back(0);
  }
  t.triangles = cut.mesh.faces;
  t.triangle_region.assign(t.triangles.size(), 0);

  BaseMeshOptions off;
  off.min_angle_deg = 0.0;
  BaseMeshReport rep_off;
  BaseMesh kept = build_base_mesh(t, cut, input, off, &rep_off);
  EXPECT_EQ(kept.mesh.num_faces(), 6);
  EXPECT_EQ(rep_off.num_angle_repairs, 0);
  EXPECT_LT(rep_off.min_angle_deg, 1.0);

  BaseMeshReport rep;
  BaseMesh base = build_base_mesh(t, cut, input, {}, &rep);
  EXPECT_GE(rep.num_angle_repairs, 1);
  EXPECT_GE(rep.min_angle_deg, 2.0);
  EXPECT_EQ(base.mesh.num_faces(), 4);
  Topology topo = analyze_topology(base.mesh);
  EXPECT_TRUE(topo.is_manifold());
  EXPECT_TRUE(topo.oriented);
  EXPECT_EQ(topo.euler_characteristic, 1);
  EXPECT_EQ(topo.num_boundary_loops, 1);
  ASSERT_EQ(base.face_uv.size(), base.mesh.faces.size());
  for (size_t f = 0; f < base.mesh.faces.size(); ++f) {
    const auto& uv = base.face_uv[f];
    EXPECT_GT((uv[1] - uv[0]).x() * (uv[2] - uv[0]).y() - (uv[1] - uv[0]).y() * (uv[2] - uv[0]).x(),
              0.0);
    for (int k = 0; k < 3; ++k)  // each corner's uv is its vertex's uv (flat input: uv = xy)
      EXPECT_EQ(uv[k], Vec2(base.mesh.positions[base.mesh.faces[f][k]].x(),
                            base.mesh.positions[base.mesh.faces[f][k]].y()));
  }
  for (int v = 0; v < base.mesh.num_vertices(); ++v)
    EXPECT_EQ(base.mesh.positions[v], input.positions[base.input_vertex[v]]);
}

// When no operation can lift a bad angle, the result is a ProcessingError, not a bad mesh.
TEST(BaseMesh, UnrepairableSmallAngleIsAProcessingError) {
  // A single sliver triangle: nothing to collapse into or flip with.
  TriMesh input;
  input.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.001, 0)};
  input.faces = {{0, 1, 2}};
  CutMesh cut = cut_along_edges(input, {});
  PlanarTriangulation t;
  for (int v = 0; v < 3; ++v) {
    SimplifiedVertex sv;
    sv.position = input.positions[v];
    sv.cut_vertex = v;
    sv.uv = Vec2(sv.position.x(), sv.position.y());
    t.vertices.push_back(sv);
    t.steiner.push_back(0);
  }
  t.triangles = input.faces;
  t.triangle_region = {0};
  EXPECT_THROW(build_base_mesh(t, cut, input), ProcessingError);
  BaseMeshOptions off;
  off.min_angle_deg = 0.0;
  EXPECT_NO_THROW(build_base_mesh(t, cut, input, off));
}

// anchor.off's split regions leave a needle (0.84 deg) whose short edge (0.6 % of the diagonal,
// on a flat face) joins points of two sharp curves running close together: no collapse along one
// curve, flip or removal lifts it, so on main the repair gave up keeping the curves
// (`creases.curves-repaired`, 445 of 527 sharp edges on a base crease). Merging the two curve
// points keeps every curve: no such warning, and more sharp edges covered (measured 457).
TEST(BaseMesh, CloseSharpCurvesMergeInsteadOfGivingUpTheCurves) {
  const TriMesh input = load_mesh(test::mesh_path("anchor.off"));
  DecomposeReport report;
  const BaseMesh base = decompose(input, DecomposeOptions{}, &report);
  for (const std::string& w : report.warnings) {
    EXPECT_EQ(w.find("creases.curves-repaired"), w.npos) << w;
    EXPECT_EQ(w.find("creases.not-aligned"), w.npos) << w;
  }
  EXPECT_GE(report.base.min_angle_deg, 2.0);
  EXPECT_GE(report.creases.num_covered_edges, 450);
  EXPECT_EQ(analyze_topology(base.mesh).euler_characteristic,
            analyze_topology(input).euler_characteristic);
}

}  // namespace
}  // namespace semireg::domain
