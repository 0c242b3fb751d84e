// Issue 14 item 2: the stages compute and report what they made through a DecomposeObserver;
// the dump writer is one observer, progress goes to the sink the caller sets (the library never
// prints), and every panel colours a region the same way.
#include "semireg/domain/decompose/decompose_observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/flat_domain.hpp"
#include "semireg/domain/dump/decomposition_dumps.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

namespace semireg::domain {
namespace {

// Records the order of the events and a few sizes.
class Recorder : public DecomposeObserver {
 public:
  std::vector<std::string> events;
  int flat_faces = 0, base_faces = 0, num_regions = 0;
  void flattened(const FlatDomain& d) override {
    events.push_back("flattened");
    flat_faces = d.cut.mesh.num_faces();
  }
  void shape_image(const ShapeImage&) override { events.push_back("shape_image"); }
  void regions(const FlatDomain&, const RegionMap& r) override {
    events.push_back("regions");
    num_regions = r.num_regions;
  }
  void zoom_lens(const ShapeImage&, const ZoomLensResult&) override {
    events.push_back("zoom_lens");
  }
  void curves(const FlatDomain&, const ShapeImage&, const RegionMap&,
              const CurveNetwork&) override {
    events.push_back("curves");
  }
  void triangulation(const PlanarTriangulation&) override { events.push_back("triangulation"); }
  void base_mesh(const BaseMesh& b) override {
    events.push_back("base_mesh");
    base_faces = b.mesh.num_faces();
  }
};

TEST(DecomposeObserver, ToldEveryStageInOrderWithoutChangingTheBase) {
  const TriMesh input = test::icosphere(3);
  DecomposeReport plain_rep;
  const BaseMesh plain = decompose(input, {}, &plain_rep);

  Recorder rec;
  DecomposeOptions o;
  o.observer = &rec;
  DecomposeReport rep;
  const BaseMesh observed = decompose(input, o, &rep);
  const std::vector<std::string> expected{"flattened", "shape_image",   "regions",  "zoom_lens",
                                          "curves",    "triangulation", "base_mesh"};
  EXPECT_EQ(rec.events, expected);
  EXPECT_EQ(rec.flat_faces, input.num_faces());
  EXPECT_EQ(rec.num_regions, rep.quantize.num_regions);
  EXPECT_EQ(rec.base_faces, observed.mesh.num_faces());
  EXPECT_EQ(observed.mesh.faces, plain.mesh.faces);
  EXPECT_EQ(observed.mesh.positions, plain.mesh.positions);
  EXPECT_TRUE(rep.dumped_files.empty());  // an observer is not the dump writer

  // Without the zoom lens its event is not sent.
  Recorder off;
  o.observer = &off;
  o.zoom.compression = 0.0;
  decompose(input, o);
  EXPECT_EQ(std::count(off.events.begin(), off.events.end(), "zoom_lens"), 0);
  EXPECT_EQ(off.events.size(), expected.size() - 1);
}

TEST(DecomposeObserver, DumpWriterWritesWhatTheStagesReport) {
  const TriMesh input = test::icosphere(3);
  test::TempDir dir;
  DumpWriter writer(dir.path("dumps"), input);
  DecomposeOptions o;
  o.observer = &writer;
  decompose(input, o);
  std::vector<std::string> names;
  for (const std::string& f : writer.files()) {
    EXPECT_TRUE(std::filesystem::is_regular_file(f)) << f;
    names.push_back(std::filesystem::path(f).filename().string());
  }
  const std::vector<std::string> expected{"param.png",         "shape.png",     "quantized.png",
                                          "regions.png",       "partition.ply", "stretch.png",
                                          "zoom_mask.png",     "curves.png",    "wireframe.obj",
                                          "triangulation.png", "base.obj"};
  EXPECT_EQ(names, expected);
}

TEST(Progress, TheLibraryNeverPrintsOnlyTheSinkHearsIt) {
  const TriMesh input = test::icosphere(2);
  set_progress_enabled(true);
  set_progress_sink(nullptr);
  testing::internal::CaptureStderr();
  decompose(input);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");

  std::vector<std::string> lines;
  set_progress_sink([&](const std::string& stage, const std::string& message) {
    lines.push_back(stage + ": " + message);
  });
  testing::internal::CaptureStderr();
  decompose(input);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  set_progress_sink(nullptr);
  EXPECT_NE(std::find(lines.begin(), lines.end(), "decompose: cut"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "decompose: base mesh"), lines.end());
}

TEST(DumpPalette, TriangulationTintsRegionsWithTheRegionsPngColours) {
  PlanarTriangulation tri;
  for (const Vec2& p : {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}) {
    SimplifiedVertex v;
    v.uv = p;
    tri.vertices.push_back(v);
  }
  tri.steiner.assign(4, 0);
  tri.triangles = {{0, 1, 2}, {0, 2, 3}};
  tri.triangle_region = {3, 7};
  const RgbImage img = draw_triangulation(tri, 128);
  // Pixels well inside each triangle, away from the (drawn) edges: the dimmed region colour.
  const int w = img.width, h = img.height;
  const struct { int x, y, region; } probes[] = {{3 * w / 4, h / 4, 3}, {w / 4, 3 * h / 4, 7}};
  for (const auto& p : probes) {
    const Color c = region_color(p.region);
    const Rgb got = img.pixel(p.x, p.y);
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(got[k], c[k] * 0.45f) << "region " << p.region;
  }
}

}  // namespace
}  // namespace semireg::domain
