// `semireg decompose` as a user runs it: exit codes 0/2/3/4, the dump folder, the JSON report.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "support/paths.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

namespace fs = std::filesystem;

ToolRun decompose(const TempDir& dir, const std::string& args) {
  return run_tool(dir, "-q decompose " + args);
}

std::string mushroom() { return shell_quote(mesh_path("mushroom.off")); }

TEST(DecomposeTool, WritesTheBaseTheDumpsAndAReport) {
  TempDir dir;
  const std::string base = dir.path("base.obj"), dump = dir.path("dump"),
                    report = dir.path("r.json");
  const ToolRun r =
      decompose(dir, mushroom() + " -o " + shell_quote(base) + " --clusters 6 --dump-dir " +
                         shell_quote(dump) + " --report " + shell_quote(report));
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(base));
  const domain::TriMesh b = domain::read_mesh(base);
  const domain::Topology t = domain::analyze_topology(b);
  const domain::Topology in =
      domain::analyze_topology(domain::read_mesh(mesh_path("mushroom.off")));
  EXPECT_TRUE(t.is_manifold());
  EXPECT_EQ(t.euler_characteristic, in.euler_characteristic);
  EXPECT_EQ(t.num_boundary_loops, in.num_boundary_loops);
  for (const char* name :
       {"param.png", "shape.png", "quantized.png", "regions.png", "curves.png", "triangulation.png",
        "base.obj", "wireframe.obj", "partition.ply", "stretch.png", "zoom_mask.png"}) {
    const fs::path p = fs::path(dump) / name;
    EXPECT_TRUE(fs::exists(p)) << name;
    if (fs::exists(p)) {
      EXPECT_GT(fs::file_size(p), 0u) << name;
    }
  }
  const nlohmann::json j =
      nlohmann::json::parse(slurp(report));  // throws (fails) if it does not parse
  EXPECT_EQ(j.at("base").at("num_faces").get<int>(), b.num_faces());
  EXPECT_EQ(j.at("options").at("clusters").get<int>(), 6);
  for (const char* stage : {"cut", "parameterize", "shape_image", "quantize", "edge_curves",
                            "simplify_curves", "triangulate", "base_mesh", "zoom_lens"})
    EXPECT_GE(j.at("stages").at(stage).at("seconds").get<double>(), 0.0) << stage;
  // The nine panels of Figure 5 plus the zoom lens's stretch map and mask (mushroom has no lens).
  EXPECT_EQ(j.at("dumped_files").size(), 11u);
}

TEST(DecomposeTool, BadOptionsExitTwo) {
  TempDir dir;
  const std::string out = " -o " + shell_quote(dir.path("b.obj"));
  EXPECT_EQ(decompose(dir, mushroom() + out + " --clusters 0").code, 2);
  EXPECT_EQ(decompose(dir, mushroom() + out + " --epsilon -1").code, 2);
  EXPECT_EQ(decompose(dir, mushroom() + out + " --param nonsense").code, 2);
  EXPECT_EQ(decompose(dir, mushroom() + out + " --zoom-lens 1.5").code, 2);  // 0 or >= 2
  EXPECT_EQ(decompose(dir, mushroom()).code, 2);                             // no -o
  EXPECT_FALSE(fs::exists(dir.path("b.obj")));
}

TEST(DecomposeTool, BadInputExitsThreeWithoutOutput) {
  TempDir dir;
  const std::string out = dir.path("b.obj");
  ToolRun r = decompose(dir, shell_quote(dir.path("missing.off")) + " -o " + shell_quote(out));
  EXPECT_EQ(r.code, 3) << r.err;
  r = decompose(dir, shell_quote(dir.write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n")) + " -o " +
                         shell_quote(out));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("bad.off"), std::string::npos) << r.err;  // the message names the file
  EXPECT_FALSE(fs::exists(out));
}

TEST(DecomposeTool, UnwritableOutputsAreUsageErrorsBeforeTheRun) {
  // Output paths are checked before the decomposition (issue 16 item 5): exit 2, nothing written.
  TempDir dir;
  // The dump folder cannot be created (a file is in the way).
  const std::string in_the_way = dir.write("file", "x");
  const std::string out = dir.path("b.obj");
  ToolRun r = decompose(
      dir, mushroom() + " -o " + shell_quote(out) + " --dump-dir " + shell_quote(in_the_way));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--dump-dir"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // The output folder does not exist.
  r = decompose(dir, mushroom() + " -o " + shell_quote(dir.path("no/such/dir/b.obj")));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("semireg: error: -o", 0), 0u) << r.err;
}

}  // namespace
}  // namespace semireg::test
