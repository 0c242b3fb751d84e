// Issue 16 items 14 and 15: file names that are not UTF-8 never end a run, usage errors are one
// line with the documented prefix, option rules read in words, -q hides progress only and
// --no-warnings the warnings. Each test is the command from the issue.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/paths.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

namespace fs = std::filesystem;

std::string q(const std::string& s) { return shell_quote(s); }
std::string mushroom() { return q(mesh_path("mushroom.off")); }
const char* kFast = " --levels 2 --domain simplify --base-faces 200";

void expect_one_usage_line(const ToolRun& r) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("semireg: error: ", 0), 0u) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "exactly one line: " << r.err;
}

TEST(Messages, NonUtf8FileNamesAreEscapedNotFatal) {
  TempDir d;
  const std::string in = d.path("m\xff\xfe.off");  // Latin-1 bytes, invalid UTF-8
  fs::copy_file(mesh_path("mushroom.off"), in);
  const std::string out = d.path("o\xe9.smr"), rep = d.path("r\xe9.json");
  ToolRun r = run_tool(d, "convert " + q(in) + " -o " + q(out) + " --report " + q(rep) + kFast);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(rep));
  EXPECT_NE(j["output"].get<std::string>().find("\xef\xbf\xbd"), std::string::npos);  // U+FFFD
  r = run_tool(d, "levels " + q(out) + " -o " + q(d.path("lv")));  // the provenance parses
  EXPECT_EQ(r.code, 0) << r.err;

  r = run_tool(d, "decompose " + q(in) + " -o " + q(d.path("b\xe9.obj")) + " --report " +
                      q(d.path("d.json")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NO_THROW(nlohmann::json::parse(slurp(d.path("d.json"))));
  r = run_tool(d, "info --json " + q(in));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NO_THROW(nlohmann::json::parse(r.out));
  r = run_tool(d, "compare --json --samples 1000 " + q(in) + " " + q(in));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NO_THROW(nlohmann::json::parse(r.out));
}

TEST(Messages, UsageErrorsAreOneLineWithThePrefix) {
  TempDir d;
  expect_one_usage_line(run_tool(d, "convert"));
  expect_one_usage_line(run_tool(d, "convert " + mushroom() + " -o x.smr --frobnicate"));
  expect_one_usage_line(run_tool(d, ""));
  const ToolRun u = run_tool(d, "-q convrt x.off");
  expect_one_usage_line(u);
  EXPECT_NE(u.err.find("unknown command 'convrt'"), std::string::npos) << u.err;
  const ToolRun r =
      run_tool(d, "decompose " + mushroom() + " -o " + q(d.path("b.obj")) + " --epsilon 0");
  expect_one_usage_line(r);
  EXPECT_NE(r.err.find("--epsilon"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 120u) << "the rule in words, not DBL_MAX's digits: " << r.err;
  EXPECT_NE(r.err.find("> 0"), std::string::npos) << r.err;
  const ToolRun f =
      run_tool(d, "decompose " + mushroom() + " -o " + q(d.path("b.obj")) + " --fidelity -1");
  expect_one_usage_line(f);
  EXPECT_LT(f.err.size(), 120u) << f.err;
}

TEST(Messages, ErrorsNoneSaysNotMeasured) {
  TempDir d;
  const ToolRun r =
      run_tool(d, "convert " + mushroom() + " -o " + q(d.path("m.smr")) + kFast + " --errors none");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("-1 %"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not measured"), std::string::npos) << r.err;
}

TEST(Messages, QuietHidesProgressOnlyAndNoWarningsTheWarnings) {
  // --levels 1 on a 20-face simplified base: the finest level is far from the input, a warning.
  TempDir d;
  const std::string cmd = "convert " + mushroom() + " -o " + q(d.path("m.smr")) +
                          " --levels 1 --domain simplify --base-faces 20";
  ToolRun r = run_tool(d, cmd + " -q");  // -q after the subcommand
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("reading"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning:"), std::string::npos) << r.err;
  r = run_tool(d, "-q " + cmd + " --no-warnings");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = run_tool(d, cmd + " --no-warnings");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reading"), std::string::npos) << r.err;
}

TEST(Messages, InfoSaysWhichPinchesTheWeldingMade) {
  // elephant-with-holes: welding 65 coincident vertices pinches 65 vertices, which are split
  // again. It used to read as two unrelated repairs of 65 vertices each.
  TempDir d;
  const ToolRun r = run_tool(d, "info " + q(mesh_path("elephant-with-holes.off")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("welded 65 coincident vertices"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(65 of them pinched by the welding above"), std::string::npos) << r.out;
  // cow.off: the same, one vertex; polygon_mesh.off splits pinches without welding: no remark.
  const ToolRun p = run_tool(d, "info " + q(mesh_path("polygon_mesh.off")));
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.out.find("split 2 pinched"), std::string::npos) << p.out;
  EXPECT_EQ(p.out.find("pinched by the welding"), std::string::npos) << p.out;
}

}  // namespace
}  // namespace semireg::test
