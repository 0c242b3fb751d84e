// `semireg export` as a user runs it (docs/export.md): the level meshes it writes, the format
// and level options, and the output rules every command follows (docs/cli.md, "Output files").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

namespace fs = std::filesystem;

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Export {
  TempDir dir;
  std::string smr = dir.path("in.smr");
  Export() {
    domain::TriMesh base = test::torus(6, 5, 2.0, 0.7);
    auto r = std::make_shared<const multires::LoopRefiner>(base, multires::LoopOptions{3});
    Eigen::MatrixX3d finest = r->refine_to(0, 2, test::positions(base));
    for (Eigen::Index i = 0; i < finest.rows(); ++i)
      finest(i, 2) += 0.02 * std::sin(1.7 * double(i));
    const multires::Hierarchy h = multires::build_hierarchy_from_samples(r, base, finest);
    multires::write_hierarchy(h, smr);
  }
  ToolRun run(const std::string& args) {
    return run_tool(dir, "export " + shell_quote(smr) + " " + args);
  }
};

TEST(ExportTool, obj_and_ply_are_the_level_meshes_semireg_levels_writes) {
  Export e;
  for (const std::string fmt : {"obj", "ply"}) {
    // export writes no vertex normals; levels does by default (--no-normals leaves them out).
    ASSERT_EQ(run_tool(e.dir, "levels " + shell_quote(e.smr) + " --no-normals --format " + fmt +
                                  " -o " + shell_quote(e.dir.path("lv")))
                  .code,
              0);
    const std::string out = e.dir.path("l1." + fmt);
    const ToolRun r = e.run("-o " + shell_quote(out) + " --level 1");  // format from -o
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(bytes(out), bytes(e.dir.path("lv/level_1." + fmt))) << fmt;
    const std::string fin = e.dir.path("fin." + fmt);
    ASSERT_EQ(e.run("-o " + shell_quote(fin) + " --format " + fmt).code, 0);
    EXPECT_EQ(bytes(fin), bytes(e.dir.path("lv/level_2." + fmt))) << fmt;  // default: finest
    // The mesh writers pick the format by the extension: --force-name is refused, not ignored.
    EXPECT_EQ(
        e.run("-o " + shell_quote(e.dir.path("fin.x")) + " --format " + fmt + " --force-name").code,
        2);
  }
}

TEST(ExportTool, usda_all_levels_names_every_level_variant) {
  Export e;
  const std::string out = e.dir.path("h.usda");
  const ToolRun r = e.run("-o " + shell_quote(out) + " --all-levels");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string t = bytes(out);
  // --force-name: the same text under a name without .usda.
  ASSERT_EQ(e.run("-o " + shell_quote(e.dir.path("h.txt")) + " --all-levels --force-name").code, 0);
  EXPECT_EQ(bytes(e.dir.path("h.txt")), t);
  for (int j = 0; j < 3; ++j)
    EXPECT_NE(t.find("\"level_" + std::to_string(j) + "\" {"), std::string::npos) << j;
  EXPECT_NE(t.find("subdivisionScheme = \"loop\""), std::string::npos);
}

TEST(ExportTool, bad_options_and_inputs_fail_before_writing_anything) {
  Export e;
  const std::string out = e.dir.path("h.usda");
  EXPECT_EQ(e.run("-o " + shell_quote(e.dir.path("h.obj")) + " --all-levels").code, 2);
  EXPECT_EQ(e.run("-o " + shell_quote(out) + " --level 3").code, 2);
  EXPECT_EQ(e.run("-o " + shell_quote(out) + " --level 1 --all-levels").code, 2);
  EXPECT_EQ(e.run("-o " + shell_quote(e.dir.path("h.usd"))).code, 2);  // extension rule
  EXPECT_EQ(e.run("-o " + shell_quote(e.dir.path("h.obj")) + " --format usda").code, 2);
  const std::string before = bytes(e.smr);
  EXPECT_EQ(e.run("-o " + shell_quote(e.smr) + " --force-name").code, 2);  // the input itself
  EXPECT_EQ(bytes(e.smr), before);
  const std::string junk = e.dir.write("junk.smr", "not a hierarchy");
  const ToolRun r = run_tool(e.dir, "export " + shell_quote(junk) + " -o " + shell_quote(out));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("junk.smr"), std::string::npos) << r.err;
  for (const auto& f : fs::directory_iterator(e.dir.dir()))
    EXPECT_EQ(f.path().extension() == ".usda" || f.path().extension() == ".obj", false) << f.path();
}

}  // namespace
}  // namespace semireg::test
