// Creases through the tool (issue 12): `convert --tag-base-creases` on cube.off, then `levels`
// (OBJ `t crease` / `t corner`, PLY edge and corner elements, read back) and `export --format obj`;
// an OBJ with a bad tag is exit 3 naming the line.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "semireg/domain/io/mesh_io.hpp"
#include "support/paths.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

int count_lines(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

TEST(CreasesTool, levels_and_export_write_every_levels_inherited_tags) {
  TempDir dir;
  const std::string smr = dir.path("c.smr");
  ToolRun r =
      run_tool(dir, "convert " + shell_quote(mesh_path("cube.off")) + " -o " + shell_quote(smr) +
                        " --levels 3 --domain simplify --tag-base-creases 40");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("base creases: 12 crease edges, 8 corners"), std::string::npos) << r.err;
  r = run_tool(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("obj")));
  ASSERT_EQ(r.code, 0) << r.err;
  for (int j = 0; j < 3; ++j) {
    const std::string obj = slurp(dir.path("obj/level_" + std::to_string(j) + ".obj"));
    EXPECT_EQ(count_lines(obj, "t crease 2/1 "), 12 << j) << "level " << j;
    EXPECT_EQ(count_lines(obj, "t corner 1/1 "), 8) << "level " << j;
    // Our own reader takes the tags back (every crease an edge of the level).
    const domain::TriMesh m =
        domain::read_mesh(dir.path("obj/level_" + std::to_string(j) + ".obj"));
    EXPECT_EQ(int(m.creases.size()), 12 << j);
  }
  r = run_tool(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("ply")) +
                        " --format ply --level 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir.path("ply/level_2.ply")).find("element edge 48\nproperty int vertex1\n"),
            std::string::npos);
  // ... and reads back with its creases and corners (the PLY reader takes both elements).
  const domain::TriMesh ply = domain::read_mesh(dir.path("ply/level_2.ply"));
  const domain::TriMesh obj2 = domain::read_mesh(dir.path("obj/level_2.obj"));
  ASSERT_EQ(ply.creases.size(), 48u);
  ASSERT_EQ(ply.corners.size(), 8u);
  for (size_t i = 0; i < ply.creases.size(); ++i) {
    EXPECT_EQ(ply.creases[i].v0, obj2.creases[i].v0);
    EXPECT_EQ(ply.creases[i].v1, obj2.creases[i].v1);
    EXPECT_EQ(ply.creases[i].sharpness, obj2.creases[i].sharpness);
  }
  r = run_tool(dir, "export " + shell_quote(smr) + " -o " + shell_quote(dir.path("e.obj")) +
                        " --format obj --level 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_lines(slurp(dir.path("e.obj")), "t crease 2/1 "), 24);
  r = run_tool(
      dir, "export " + shell_quote(smr) + " -o " + shell_quote(dir.path("e.usda")) + " --level 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("12 crease edges, 8 corners"), std::string::npos) << r.err;
  const std::string usda = slurp(dir.path("e.usda"));
  EXPECT_NE(usda.find("int[] creaseLengths = [2, 2, 2, 2, 2, 2, 2, 2,"), std::string::npos);
  EXPECT_NE(usda.find("float[] cornerSharpnesses = [10, 10, 10, 10, 10, 10, 10, 10]"),
            std::string::npos);
}

TEST(CreasesTool, an_obj_tag_that_is_not_an_edge_is_exit_3_naming_the_line) {
  TempDir dir;
  const std::string obj = dir.write("bad.obj",
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n"
                                    "t crease 2/1 0 1 10\nt crease 2/1 0 0 10\n");
  const ToolRun r = run_tool(dir, "info " + shell_quote(obj));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("'t crease' tag (line 10): (0, 0) is not an edge of the mesh"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace semireg::test
