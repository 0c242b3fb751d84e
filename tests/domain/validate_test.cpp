// validate_and_repair on procedural shapes with exact counts, on each repair, on each rejection,
// and on the CGAL meshes issue 2 names (pig.stl, boeing.off, degtri_sliding.off, polygon_mesh.off).
#include "semireg/domain/mesh/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

double signed_volume(const TriMesh& m) {
  double v = 0;
  for (const Face& f : m.faces)
    v += m.positions[f[0]].dot(m.positions[f[1]].cross(m.positions[f[2]])) / 6.0;
  return v;
}

struct Expected {
  int v, e, f, components, boundary_loops, genus;
};

void expect_counts(const TriMesh& input, const Expected& x) {
  ValidationReport r;
  TriMesh out = validate_and_repair(input, "shape", {}, &r);
  EXPECT_EQ(r.topology.num_vertices, x.v);
  EXPECT_EQ(r.topology.num_edges, x.e);
  EXPECT_EQ(r.topology.num_faces, x.f);
  EXPECT_EQ(r.topology.num_components, x.components);
  EXPECT_EQ(r.topology.num_boundary_loops, x.boundary_loops);
  EXPECT_EQ(r.topology.euler_characteristic, x.v - x.e + x.f);
  EXPECT_EQ(r.topology.genus, x.genus);
  EXPECT_TRUE(r.repairs.empty()) << r.brief();
  EXPECT_TRUE(r.warnings.empty()) << r.brief();
  EXPECT_TRUE(r.topology.oriented);
  EXPECT_TRUE(r.topology.is_manifold());
  EXPECT_EQ(out.faces, input.faces);  // nothing to repair: untouched
}

TEST(Validate, ExactCountsOnProceduralShapes) {
  for (int s = 0; s <= 3; ++s) {
    SCOPED_TRACE("icosphere " + std::to_string(s));
    const int p = 1 << (2 * s);
    expect_counts(test::icosphere(s), {10 * p + 2, 30 * p, 20 * p, 1, 0, 0});
  }
  SCOPED_TRACE("torus");
  expect_counts(test::torus(12, 8), {96, 288, 192, 1, 0, 1});
  expect_counts(test::grid(5, 3, {0, 5, 0, 3}), {24, 5 * 4 + 3 * 6 + 15, 30, 1, 1, 0});
  expect_counts(test::box(3), {6 * 9 + 2, 18 * 9, 12 * 9, 1, 0, 0});
  expect_counts(test::box(1, 2.0, 1.0, 0.5), {8, 18, 12, 1, 0, 0});
}

TEST(Validate, ShapesAreOutwardOriented) {
  EXPECT_GT(signed_volume(test::icosphere(2)), 0.0);
  EXPECT_GT(signed_volume(test::torus(10, 6)), 0.0);
  EXPECT_NEAR(signed_volume(test::box(2, 2.0, 3.0, 4.0)), 24.0, 1e-12);
}

TEST(Validate, OrientationMadeConsistentKeepingTheMajority) {
  TriMesh m = test::icosphere(2);
  const std::set<int> flipped = {3, 17, 40, 41, 99, 250};
  for (int f : flipped) std::swap(m.faces[f][1], m.faces[f][2]);
  ValidationReport r;
  TriMesh out = validate_and_repair(m, "flipped", {}, &r);
  EXPECT_EQ(r.num_flipped_faces, static_cast<int>(flipped.size()));
  EXPECT_TRUE(r.topology.oriented);
  EXPECT_EQ(out.faces, test::icosphere(2).faces);
  EXPECT_GT(signed_volume(out), 0.0);
  ASSERT_EQ(r.repairs.size(), 1u);
  EXPECT_NE(r.repairs[0].find("flipped 6 faces"), std::string::npos);

  ValidateOptions keep;
  keep.fix_orientation = false;
  ValidationReport r2;
  TriMesh kept = validate_and_repair(m, "flipped", keep, &r2);
  EXPECT_EQ(kept.faces, m.faces);
  EXPECT_FALSE(r2.topology.oriented);
  EXPECT_FALSE(r2.warnings.empty());
}

TEST(Validate, DuplicateFacesAndIsolatedVerticesRemoved) {
  TriMesh m = test::icosphere(1);
  const TriMesh clean = m;
  m.faces.push_back(m.faces[5]);
  m.faces.push_back({m.faces[7][1], m.faces[7][2], m.faces[7][0]});  // same cycle, rotated
  m.faces.push_back({m.faces[9][0], m.faces[9][2], m.faces[9][1]});  // same triangle, reversed
  m.positions.insert(m.positions.begin(), Vec3(5, 5, 5));            // isolated, shifts indices
  for (Face& f : m.faces)
    for (int& v : f) ++v;
  m.positions.emplace_back(7, 7, 7);
  ValidationReport r;
  TriMesh out = validate_and_repair(m, "dups", {}, &r);
  EXPECT_EQ(r.num_duplicate_faces, 3);
  EXPECT_EQ(r.num_isolated_vertices, 2);
  EXPECT_EQ(out.positions, clean.positions);
  EXPECT_EQ(out.faces, clean.faces);
  EXPECT_EQ(r.repairs.size(), 2u);
}

TEST(Validate, PinchedVertexIsSplit) {
  // Two tetrahedra sharing vertex 0 only.
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
             {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  m.colors.assign(7, {0.5f, 0.25f, 1.0f});
  const Topology before = analyze_topology(m);
  EXPECT_EQ(before.num_nonmanifold_vertices, 1);
  EXPECT_EQ(before.num_components, 1);
  ValidationReport r;
  TriMesh out = validate_and_repair(m, "pinched", {}, &r);
  EXPECT_EQ(r.num_nonmanifold_vertices, 1);
  EXPECT_EQ(r.num_vertices_added_by_split, 1);
  EXPECT_EQ(out.num_vertices(), 8);
  EXPECT_EQ(out.positions[7], Vec3(0, 0, 0));
  ASSERT_EQ(out.colors.size(), 8u);
  EXPECT_EQ(r.topology.num_components, 2);
  EXPECT_EQ(r.num_input_components, 1);
  EXPECT_EQ(r.topology.num_nonmanifold_vertices, 0);
  for (const ComponentTopology& c : r.topology.components) EXPECT_EQ(c.euler_characteristic, 2);
}

TEST(Validate, CoincidentVerticesWeldedAlongASeam) {
  // A grid cut in two halves that store their shared column of vertices twice.
  TriMesh left = test::grid(2, 3, {0, 2, 0, 3}), right = test::grid(2, 3, {0, 2, 0, 3});
  for (Vec3& p : right.positions) p.x() += 2.0;
  TriMesh m = left;
  const int off = m.num_vertices();
  m.positions.insert(m.positions.end(), right.positions.begin(), right.positions.end());
  for (Face f : right.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  ValidationReport r;
  TriMesh out = validate_and_repair(m, "seam", {}, &r);
  EXPECT_EQ(r.num_input_components, 2);
  EXPECT_EQ(r.num_coincident_vertices, 4);
  EXPECT_EQ(out.num_vertices(), 5 * 4);
  EXPECT_EQ(r.topology.num_components, 1);
  EXPECT_EQ(r.topology.num_boundary_loops, 1);
  EXPECT_EQ(r.topology.genus, 0);
}

TEST(Validate, WeldingThatWouldMakeANonManifoldEdgeIsNotDone) {
  // Three separate triangles whose edges coincide in space: welding would give a 3-face edge.
  TriMesh m;
  for (const Vec3& apex : {Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)}) {
    const int b = m.num_vertices();
    m.positions.insert(m.positions.end(), {Vec3(0, 0, 0), Vec3(1, 0, 0), apex});
    m.faces.push_back({b, b + 1, b + 2});
  }
  ValidationReport r;
  TriMesh out = validate_and_repair(m, "fins", {}, &r);
  EXPECT_EQ(out.num_vertices(), 9);
  EXPECT_EQ(r.topology.num_components, 3);
  EXPECT_EQ(r.num_coincident_vertices, 0);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("not welded"), std::string::npos);
}

TEST(Validate, ZeroAreaFacesAreKeptAndReported) {
  // A face with three collinear corners:
  TriMesh d;
  d.positions = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  d.faces = {{0, 2, 3}, {2, 1, 3}, {0, 1, 2}};
  ValidationReport rd;
  TriMesh dout = validate_and_repair(d, "collinear", {}, &rd);
  EXPECT_EQ(rd.num_zero_area_faces, 1);
  EXPECT_EQ(dout.num_faces(), 3);
  ASSERT_EQ(rd.warnings.size(), 1u);
  EXPECT_NE(rd.warnings[0].find("zero-area"), std::string::npos);
}

void expect_rejected(const TriMesh& m, const std::string& needle) {
  ValidationReport r;
  try {
    validate_and_repair(m, "bad.off", {}, &r);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.off: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_EQ("bad.off: " + r.errors[0], msg);
  }
}

TEST(Validate, Rejections) {
  TriMesh m = test::icosphere(0);
  expect_rejected(TriMesh{}, "no vertices and no faces");
  TriMesh pts = m;
  pts.faces.clear();
  expect_rejected(pts, "no faces (12 vertices only");
  TriMesh nan = m;
  nan.positions[4].y() = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(nan, "1 vertices with non-finite coordinates (first: vertex 4");
  TriMesh range = m;
  range.faces[3][1] = 12;
  range.faces[5][0] = -1;
  expect_rejected(range, "2 vertex indices out of range (first: face 3 corner 1 = 12");
  TriMesh rep = m;
  rep.faces[2][2] = rep.faces[2][0];
  expect_rejected(rep, "faces naming a vertex twice (first: face 2");
  TriMesh fin = m;
  fin.positions.emplace_back(3, 3, 3);
  fin.faces.push_back({fin.faces[0][0], fin.faces[0][1], 12});
  expect_rejected(fin, "1 non-manifold edges (first: the edge between vertex");
  TriMesh colors = m;
  colors.colors.resize(3);
  expect_rejected(colors, "3 colours for 12 vertices");

  // A Moebius strip: 6 quads around, the last glued with a half twist.
  TriMesh mob;
  const int n = 6;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i)
    for (int s : {-1, 1}) {
      const double u = 2 * pi * i / n, w = 0.3 * s;
      mob.positions.emplace_back((1 + w * std::cos(u / 2)) * std::cos(u),
                                 (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2));
    }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    const int c = i + 1 < n ? 2 * (i + 1) : 1,
              d = i + 1 < n ? 2 * (i + 1) + 1 : 0;  // twist at the seam
    mob.faces.push_back({a, c, d});
    mob.faces.push_back({a, d, b});
  }
  expect_rejected(mob, "non-orientable");

  // Issue 16 item 13: a mesh whose faces all collapse was "valid" with 0 faces; one of
  // zero-area faces only failed later with messages from the wrong stage and no file name.
  TriMesh collapsing;
  collapsing.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  collapsing.faces = {{0, 1, 2}, {1, 3, 4}};  // each face names two copies of one point
  expect_rejected(collapsing,
                  "all 2 faces collapse to an edge or a point when the coincident vertices are "
                  "welded (first: face 0): no surface");
  TriMesh collinear;
  collinear.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  collinear.faces = {{0, 1, 2}, {1, 3, 2}};
  expect_rejected(
      collinear,
      "all 2 faces have zero area (area <= 1e-14 x bounding-box diagonal^2; first: face 0)");
  TriMesh flat_sphere = m;  // a closed surface squashed onto a plane... still has area
  for (Vec3& p : flat_sphere.positions) p.z() = 0;
  EXPECT_NO_THROW(validate_and_repair(flat_sphere, "flat"));
  TriMesh needles = m;  // ...squashed onto a line it has none
  for (Vec3& p : needles.positions) p = Vec3(p.x(), 1e-16 * p.y(), 1e-16 * p.z());
  expect_rejected(needles, "faces have zero area");

  ValidateOptions bad;
  bad.zero_area_tolerance = -1;
  EXPECT_THROW(validate_and_repair(m, "x", bad), InvalidOptions);
  EXPECT_NO_THROW(ValidateOptions{}.validate());
}

TEST(Validate, ReportJsonAndText) {
  ValidationReport r;
  validate_and_repair(test::torus(8, 5), "torus.off", {}, &r);
  const auto j = nlohmann::json::parse(r.to_json());
  EXPECT_EQ(j["vertices"], 40);
  EXPECT_EQ(j["faces"], 80);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["euler_characteristic"], 0);
  EXPECT_EQ(j["genus"], 1);
  ASSERT_EQ(j["per_component"].size(), 1u);
  EXPECT_EQ(j["per_component"][0]["genus"], 1);
  EXPECT_TRUE(j["repairs"].is_array());
  EXPECT_NE(r.to_text().find("genus"), std::string::npos);
  EXPECT_NE(r.brief().find("torus.off: 40 vertices, 80 faces"), std::string::npos);
}

// ---- the CGAL meshes issue 2 names

TEST(ValidateCatalog, PigStlHas421PinchedVerticesThatAreSplit) {
  ValidationReport r;
  TriMesh m = load_mesh(test::mesh_path("pig.stl"), &r);
  EXPECT_EQ(r.read.format, "stl-binary");
  EXPECT_GT(r.read.num_welded_vertices, 0);
  EXPECT_EQ(r.num_nonmanifold_vertices, 421);
  EXPECT_TRUE(r.topology.is_manifold());
  EXPECT_EQ(analyze_topology(m).num_nonmanifold_vertices, 0);
}

TEST(ValidateCatalog, BoeingHas122ComponentsBeforeWelding) {
  ValidationReport r;
  load_mesh(test::mesh_path("boeing.off"), &r);
  EXPECT_EQ(r.num_input_components, 122);
  EXPECT_GT(r.num_coincident_vertices, 0);
  EXPECT_LT(r.topology.num_components, 122);
  EXPECT_TRUE(r.topology.oriented);
}

TEST(ValidateCatalog, DegtriSlidingKeepsItsZeroAreaFaces) {
  ValidationReport r;
  TriMesh m = load_mesh(test::mesh_path("degtri_sliding.off"), &r);
  EXPECT_EQ(m.num_faces(), r.num_input_faces);
  EXPECT_GT(r.num_zero_area_faces, 0);
  EXPECT_FALSE(r.warnings.empty());
}

TEST(ValidateCatalog, PolygonMeshLoads) {
  ValidationReport r;
  TriMesh m = load_mesh(test::mesh_path("polygon_mesh.off"), &r);
  EXPECT_GT(m.num_faces(), 0);
  EXPECT_TRUE(r.topology.is_manifold());
  EXPECT_TRUE(r.topology.oriented);
}

}  // namespace
}  // namespace semireg::domain
