// `semireg info` as a user runs it: exit codes, one-line error messages, JSON that parses.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "support/paths.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

ToolRun run(const TempDir& dir, const std::string& args) { return run_tool(dir, args); }

void expect_invalid_input(const TempDir& dir, const std::string& file) {
  SCOPED_TRACE(file);
  const ToolRun r = run(dir, "info " + shell_quote(file));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("semireg: error: " + file + ": ", 0), 0u) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "exactly one line: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(InfoTool, BadInputsExitThreeWithOneLine) {
  TempDir dir;
  expect_invalid_input(dir, dir.path("missing.off"));
  std::filesystem::create_directories(dir.path("folder.off"));
  expect_invalid_input(dir, dir.path("folder.off"));
  expect_invalid_input(dir, dir.write("empty.off", ""));
  std::mt19937 rng(7);
  std::string bytes(4096, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  for (const char* ext : {".off", ".obj", ".ply", ".stl"})
    expect_invalid_input(dir, dir.write(std::string("random") + ext, bytes));
  expect_invalid_input(dir, dir.write("truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"));
  expect_invalid_input(dir, dir.write("lying.off", "OFF\n1000000000 1 0\n0 0 0\n"));
  expect_invalid_input(dir, dir.write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"));
  expect_invalid_input(dir, dir.write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"));
  expect_invalid_input(dir,
                       dir.write("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"));
  expect_invalid_input(dir,
                       dir.write("repeated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"));
  expect_invalid_input(
      dir,
      dir.write("fin.off",
                "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"));
  expect_invalid_input(dir, dir.write("mesh.xyz", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  expect_invalid_input(dir, dir.write("short.stl", std::string(84, '\0') + "xx"));
  // Issue 16 item 13: faces that all collapse when welded (was "valid": true with 0 faces), and
  // zero-area faces only (failed later, in compare or the fit, without the file name).
  expect_invalid_input(
      dir,
      dir.write("collapsed.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 0 0\n1 0 0\n3 0 1 2\n3 1 3 0\n"));
  expect_invalid_input(
      dir,
      dir.write("collinear.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 3 2\n"));
}

// Issue 16 item 11: more faces than the OFF header announces is a warning, with --strict exit 3.
TEST(InfoTool, StrictRejectsContentAfterTheAnnouncedFaces) {
  TempDir dir;
  const std::string file = dir.write(
      "short.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const ToolRun loose = run(dir, "info " + shell_quote(file));
  EXPECT_EQ(loose.code, 0) << loose.err;
  EXPECT_NE(
      loose.out.find("1 more line after the 3 faces the OFF header announces (first: line 10)"),
      std::string::npos)
      << loose.out;
  const ToolRun strict = run(dir, "info --strict " + shell_quote(file));
  EXPECT_EQ(strict.code, 3) << strict.err;
  EXPECT_EQ(strict.err.rfind("semireg: error: " + file + ": 1 more line after the 3 faces", 0), 0u)
      << strict.err;
}

TEST(InfoTool, UsageErrorsExitTwo) {
  TempDir dir;
  EXPECT_EQ(run(dir, "info").code, 2);
  EXPECT_EQ(run(dir, "info --no-such-flag " + shell_quote(mesh_path("mushroom.off"))).code, 2);
  EXPECT_EQ(run(dir, "no-such-command").code, 2);
  EXPECT_EQ(run(dir, "").code, 2);
  EXPECT_EQ(run(dir, "info --help").code, 0);
}

TEST(InfoTool, JsonParsesAndCountsAreRight) {
  TempDir dir;
  const ToolRun r = run(dir, "info --json " + shell_quote(mesh_path("mushroom.off")));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 2337);
  EXPECT_EQ(j["faces"], 4608);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["euler_characteristic"], 1);
  EXPECT_EQ(j["genus"], 0);
  ASSERT_EQ(j["per_component"].size(), 1u);
  EXPECT_TRUE(j["repairs"].is_array());
  EXPECT_EQ(j["valid"], true);

  const ToolRun pig = run(dir, "info --json " + shell_quote(mesh_path("pig.stl")));
  ASSERT_EQ(pig.code, 0) << pig.err;
  const auto jp = nlohmann::json::parse(pig.out);
  EXPECT_EQ(jp["checks"]["nonmanifold_vertices"], 421);
  ASSERT_FALSE(jp["repairs"].empty());

  const ToolRun text = run(dir, "info " + shell_quote(mesh_path("torus_quad.off")));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("genus"), std::string::npos);
}

}  // namespace
}  // namespace semireg::test

namespace semireg::test {
namespace {

// The fold statistics of domain::measure_mesh_quality, as the convert report measures levels.
TEST(InfoTool, ReportsFoldStatistics) {
  TempDir dir;
  const ToolRun r = run_tool(dir, "info --json " + shell_quote(mesh_path("fandisk.off")));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json q = nlohmann::json::parse(r.out).at("quality");
  EXPECT_EQ(q.at("interior_edges").get<int>(), 19419);
  EXPECT_EQ(q.at("folds").at("over_90").get<int>(), 209);  // fandisk's sharp CAD edges
  EXPECT_EQ(q.at("folds").at("over_120").get<int>(), 0);
  EXPECT_EQ(q.at("zero_area_faces").get<int>(), 0);
  EXPECT_EQ(q.at("coincident_vertices").get<int>(), 0);
  EXPECT_EQ(q.at("self_intersecting_pairs").get<long>(), 0);
  const ToolRun text = run_tool(dir, "info " + shell_quote(mesh_path("fandisk.off")));
  EXPECT_NE(text.out.find("quality: 19419 interior edges: 209 fold > 90 deg"), std::string::npos)
      << text.out;
}

}  // namespace
}  // namespace semireg::test
