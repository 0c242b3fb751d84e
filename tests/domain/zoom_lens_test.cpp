// Zoom lens (paper §5, issue 5 item 5): a finger on a flat disk, which a circle-border conformal
// map squeezes into a dot, is found on the stretch image, decomposed on its own, and its curves
// join the global ones along the exact lens loop; without compression nothing changes.
#include "semireg/domain/decompose/zoom_lens.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/flat_domain.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

// A surface of revolution with one boundary loop: a flat annulus r in [rf, 1] at z = 0, then a
// finger of radius rf and height h, closed by a cap. The finger is a long tube, so a conformal
// map onto a disk compresses its area by orders of magnitude.
TriMesh finger_disk(int around = 48, double rf = 0.12, double h = 1.2) {
  std::vector<std::array<double, 2>> profile;  // (r, z) from the rim inwards / upwards
  for (int i = 0; i <= 16; ++i) profile.push_back({1.0 - (1.0 - rf) * i / 16.0, 0.0});
  const int tube = static_cast<int>(std::ceil(h / (2.0 * M_PI * rf / around)));
  for (int i = 1; i <= tube; ++i) profile.push_back({rf, h * i / tube});
  for (int i = 1; i < 6; ++i) {
    const double a = 0.5 * M_PI * i / 6.0;
    profile.push_back({rf * std::cos(a), h + rf * std::sin(a)});
  }
  TriMesh m;
  for (const auto& [r, z] : profile)
    for (int j = 0; j < around; ++j) {
      const double t = 2.0 * M_PI * j / around;
      m.positions.emplace_back(r * std::cos(t), r * std::sin(t), z);
    }
  const int rings = static_cast<int>(profile.size());
  m.positions.emplace_back(0.0, 0.0, h + rf);  // the tip
  const int tip = m.num_vertices() - 1;
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < around; ++j) {
      const int a = i * around + j, b = i * around + (j + 1) % around;
      const int c = (i + 1) * around + j, d = (i + 1) * around + (j + 1) % around;
      m.faces.push_back({a, b, d});  // outward (+z on the flat part)
      m.faces.push_back({a, d, c});
    }
  for (int j = 0; j < around; ++j)
    m.faces.push_back({(rings - 1) * around + j, (rings - 1) * around + (j + 1) % around, tip});
  return m;
}

struct Staged {
  CutMesh cut;
  Parameterization param;
  ShapeImage image;
  RegionMap regions;
};

Staged stage(const TriMesh& m) {
  Staged s;
  s.cut = cut_to_disk(m);
  s.param = parameterize(s.cut);
  s.image = render_shape_image(s.cut, s.param);
  s.regions = quantize(s.image, s.cut, s.param.uv);
  return s;
}

ZoomLensResult zoom(const Staged& s, double compression, ZoomLensReport* rep) {
  DecomposeOptions o;
  o.zoom.compression = compression;
  const FlatDomain domain(s.cut, s.param, bbox_diagonal(s.cut.mesh));
  return apply_zoom_lens(domain, s.image, s.regions, o, rep);
}

TEST(ZoomLens, FindsTheSqueezedFingerAndOnlyIt) {
  const TriMesh m = finger_disk();
  const Staged s = stage(m);
  ZoomLensReport rep;
  const ZoomLensResult z = zoom(s, 8.0, &rep);
  ASSERT_TRUE(z.applied) << rep.brief();
  ASSERT_GE(rep.lenses.size(), 1u);
  EXPECT_GT(rep.max_compression, 100.0);
  // Every lens face is on the finger (z > 0), and the lens holds most of the finger's area.
  double finger = 0.0, in_lens = 0.0;
  for (int f = 0; f < s.cut.mesh.num_faces(); ++f) {
    const Face& t = s.cut.mesh.faces[f];
    const double zc = (s.cut.mesh.positions[t[0]].z() + s.cut.mesh.positions[t[1]].z() +
                       s.cut.mesh.positions[t[2]].z()) /
                      3.0;
    if (zc > 1e-9) finger += face_area(s.cut.mesh, f);
    if (z.lens_of_face[f] >= 0) {
      EXPECT_GT(zc, 0.0) << "lens face " << f << " on the flat part";
      in_lens += face_area(s.cut.mesh, f);
    }
  }
  EXPECT_GT(in_lens, 0.5 * finger);
  // The lens is a disk, decomposed into regions of its own.
  const Topology t = analyze_topology(z.lenses[0].mesh);
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.num_boundary_loops, 1);
  EXPECT_GE(z.lenses[0].regions.num_regions, 2);
  EXPECT_GT(rep.lenses[0].num_lens_curves, 0);
}

TEST(ZoomLens, MergedNetworkJoinsAtLoopVerticesAndStaysInsideTheDomain) {
  const Staged s = stage(finger_disk());
  ZoomLensReport rep;
  const ZoomLensResult z = zoom(s, 8.0, &rep);
  ASSERT_TRUE(z.applied);
  const CurveNetwork& net = z.network;
  const int nv = s.cut.mesh.num_vertices();
  int loop_pieces = 0;
  for (const EdgeCurve& c : net.curves) {
    ASSERT_GE(c.uv.size(), 2u);
    for (const Vec2& p : c.uv) ASSERT_TRUE(p.allFinite());
    if (c.from >= 0) {
      EXPECT_LT((c.uv.front() - net.nodes[c.from].uv).norm(), 1e-12);
    }
    if (c.to >= 0) {
      EXPECT_LT((c.uv.back() - net.nodes[c.to].uv).norm(), 1e-12);
    }
    if (c.kind == CurveKind::RegionBoundary && !c.cut_vertices.empty()) {
      // A loop piece: every point is an M1 vertex at its exact uv, not on the domain boundary.
      ++loop_pieces;
      ASSERT_EQ(c.cut_vertices.size(), c.uv.size());
      for (size_t i = 0; i < c.uv.size(); ++i) {
        ASSERT_GE(c.cut_vertices[i], 0);
        ASSERT_LT(c.cut_vertices[i], nv);
        EXPECT_EQ(c.uv[i], s.param.uv[c.cut_vertices[i]]);
      }
      EXPECT_NE(c.regions[0], c.regions[1]);
    }
  }
  EXPECT_EQ(loop_pieces, rep.lenses[0].num_loop_curves);
  EXPECT_GT(loop_pieces, 0);
  // Every lens region appears on some M1 face, and face regions are in range.
  std::set<int> used(z.regions.face_region.begin(), z.regions.face_region.end());
  for (int r : z.regions.face_region) {
    EXPECT_GE(r, 0);
    EXPECT_LT(r, z.regions.num_regions);
  }
  EXPECT_GT(static_cast<int>(used.size()), s.regions.num_regions - 1);
}

// The finger meets the disk at a 90-degree edge, a sharp curve: with sharp curves to follow the
// decomposition uses no lens (docs/decomposition.md, "Sharp features"), so the lens tests run
// with the crease detection off.
DecomposeOptions lens_options() {
  DecomposeOptions o;
  o.creases.enabled = false;
  return o;
}

TEST(ZoomLens, DecompositionWithTheLensPutsMoreBaseVerticesOnTheFinger) {
  const TriMesh m = finger_disk();
  auto on_finger = [](const BaseMesh& b) {
    int n = 0;
    for (const Vec3& p : b.mesh.positions) n += p.z() > 0.01;
    return n;
  };
  DecomposeOptions off = lens_options();
  off.zoom.compression = 0.0;
  DecomposeReport rep_off, rep_on;
  const BaseMesh b_off = decompose(m, off, &rep_off);
  const BaseMesh b_on = decompose(m, lens_options(), &rep_on);
  EXPECT_FALSE(rep_off.zoom_applied);
  ASSERT_TRUE(rep_on.zoom_applied) << rep_on.zoom.brief();
  for (const BaseMesh* b : {&b_off, &b_on}) {
    const Topology t = analyze_topology(b->mesh);
    EXPECT_TRUE(t.is_manifold());
    EXPECT_EQ(t.euler_characteristic, 1);
    EXPECT_EQ(t.num_boundary_loops, 1);
  }
  // Measured: 17 base vertices on the finger against 9, mean distance 0.30 % against 0.43 %.
  EXPECT_GT(on_finger(b_on), on_finger(b_off));
  auto finger_mean_distance = [&](const BaseMesh& b) {
    std::vector<Vec3> pts;
    for (const Vec3& p : m.positions)
      if (p.z() > 0.01) pts.push_back(p);
    const std::vector<double> d = SurfaceQuery(b.mesh).distances(pts);
    double sum = 0.0;
    for (double x : d) sum += x;
    return sum / static_cast<double>(d.size());
  };
  EXPECT_LT(finger_mean_distance(b_on), finger_mean_distance(b_off));
}

// docs/any_topology.md §6, the two fallbacks: no real input provokes them today (none on the
// catalog), so ZoomLensOptions::fault does. Either way the base is the one without the lens, to
// the bit, and the report says so.
void expect_same_base(const BaseMesh& a, const BaseMesh& b) {
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.faces, b.mesh.faces);
  EXPECT_EQ(a.face_region, b.face_region);
  EXPECT_EQ(a.face_uv, b.face_uv);
  EXPECT_EQ(a.input_vertex, b.input_vertex);
}

int count_code(const DecomposeReport& rep, const std::string& code) {
  int n = 0;
  for (const std::string& w : rep.warnings) n += warning_code(w) == code;
  return n;
}

void expect_fallback(ZoomLensOptions::Fault fault, const std::string& cause) {
  const TriMesh m = finger_disk();
  DecomposeOptions off = lens_options();
  off.zoom.compression = 0.0;
  DecomposeReport rep_off, rep_on;
  const BaseMesh b_off = decompose(m, off, &rep_off);
  (void)decompose(m, lens_options(), &rep_on);
  ASSERT_TRUE(rep_on.zoom_applied) << "the finger must get a lens for the fault to matter";
  EXPECT_EQ(count_code(rep_on, "zoom.not-applied"), 0);

  DecomposeOptions faulty = lens_options();
  faulty.zoom.fault = fault;
  DecomposeReport rep;
  BaseMesh b;
  ASSERT_NO_THROW(b = decompose(m, faulty, &rep));
  EXPECT_FALSE(rep.zoom_applied);
  ASSERT_EQ(count_code(rep, "zoom.not-applied"), 1);
  for (const std::string& w : rep.warnings) {
    if (warning_code(w) == "zoom.not-applied") {
      EXPECT_NE(w.find(cause), std::string::npos) << w;
    }
  }
  expect_same_base(b, b_off);
  EXPECT_EQ(b.mesh.num_faces(), rep_off.base.num_faces);
}

TEST(ZoomLens, FailedMergeFallsBackToTheBaseWithoutTheLens) {
  expect_fallback(ZoomLensOptions::Fault::merge, "merge failed");
}

TEST(ZoomLens, MalformedMergedCurveFallsBackToTheBaseWithoutTheLens) {
  // simplify_curves' own check reports the curve; the merged curves fail, not the lens stage.
  expect_fallback(ZoomLensOptions::Fault::malformed_curve, "fewer than 2 points");
}

TEST(ZoomLens, NoCompressionNoLens) {
  const Staged s = stage(test::grid(24, 24, {0, 24, 0, 24}));
  ZoomLensReport rep;
  const ZoomLensResult z = zoom(s, 8.0, &rep);
  EXPECT_FALSE(z.applied);
  EXPECT_TRUE(rep.lenses.empty());
  const ZoomLensResult off = zoom(s, 0.0, &rep);
  EXPECT_FALSE(off.applied);
}

TEST(ZoomLens, OptionsAreValidated) {
  ZoomLensOptions o;
  o.compression = 1.5;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o.compression = 0.0;
  EXPECT_NO_THROW(o.validate());
  o.margin_px = 0.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.max_lenses = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.min_area_fraction = 0.5;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::domain
