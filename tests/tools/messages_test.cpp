// Issue 16 items 14 and 15: file names that are not UTF-8 never end a run, usage errors are one
// line with the documented prefix, option rules read in words, -q hides progress only and
// --no-warnings the warnings. Each test is the command from the issue.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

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

// The option part of a `--help` line ("  --levels INT:INT in [1 - 8]=5   Number of ...").
struct HelpOption {
  std::string name;  // "--levels"
  std::string type;  // "INT:INT in [1 - 8]=5"; empty for a flag
  bool required = false;
};

// Options and positionals (in order) of `semireg COMMAND --help`.
void parse_help(const std::string& help, std::vector<HelpOption>& options, int& num_positionals) {
  std::istringstream in(help);
  std::string line, section;
  num_positionals = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ') {
      section = line;
      continue;
    }
    if (line.rfind("  ", 0) != 0 || line.size() < 3 || line[2] == ' ') continue;
    // Columns are separated by two or more spaces.
    const std::string column = line.substr(2, line.find("  ", 2) - 2);
    if (section.rfind("Positionals", 0) == 0) {
      ++num_positionals;
      continue;
    }
    if (section.rfind("Options", 0) != 0 || column.rfind("-", 0) != 0) continue;
    HelpOption o;
    // CLI11 appends option relations to the name column ("--all-levels Excludes: --level").
    std::string head = column;
    for (const char* relation : {" Excludes:", " Needs:"})
      if (head.find(relation) != std::string::npos) head = head.substr(0, head.find(relation));
    const std::size_t space = head.find(' ');
    std::string names = head.substr(0, space);
    o.name = names.substr(names.rfind(',') == std::string::npos ? 0 : names.rfind(',') + 1);
    if (space != std::string::npos) o.type = head.substr(space + 1);
    o.required = o.type.find("REQUIRED") != std::string::npos;
    options.push_back(o);
  }
}

// Issue 16 item 15: a value a CLI11 validator or conversion refuses is one line with the
// prefix, naming the option, on every command (levels --level printed DBL_MAX's 309 digits,
// compare --no-vertices=abc ended in std::terminate).
TEST(Messages, RefusedOptionValuesAreOneLineOnEveryCommand) {
  TempDir d;
  const ToolRun top = run_tool(d, "--help");
  ASSERT_EQ(top.code, 0);
  std::vector<std::string> commands;
  const std::size_t at = top.out.find("Subcommands:");
  ASSERT_NE(at, std::string::npos) << top.out;
  std::istringstream in(top.out.substr(at));
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("  ", 0) == 0) commands.push_back(line.substr(2, line.find(' ', 2) - 2));
  ASSERT_GE(commands.size(), 6u);
  int num_checked = 0;
  for (const std::string& c : commands) {
    std::vector<HelpOption> options;
    int num_positionals = 0;
    parse_help(run_tool(d, c + " --help").out, options, num_positionals);
    // Arguments that get parsing past the required ones; parsing fails before any is opened.
    std::string base = c;
    for (int i = 0; i < num_positionals; ++i) base += " " + q(d.path("in" + std::to_string(i)));
    for (const HelpOption& o : options)
      if (o.required) base += " " + o.name + " " + q(d.path("out"));
    for (const HelpOption& o : options) {
      if (o.type.empty() || o.required || o.name == "--help") continue;
      // A validator's description joins the type word: "INT:INT in [1 - 8]", "TEXT:{obj,ply}".
      const bool checked = o.type.substr(0, o.type.find(' ')).find(':') != std::string::npos;
      const bool typed = o.type.rfind("TEXT", 0) != 0;  // INT, FLOAT, UINT, SIZE
      if (!checked && !typed) continue;
      std::vector<std::string> bad = {"abc", "12Q"};
      if (checked) bad.insert(bad.end(), {"-1e300", "1e400"});
      for (const std::string& v : bad) {
        SCOPED_TRACE(c + " " + o.name + "=" + v);
        const ToolRun r = run_tool(d, base + " " + o.name + "=" + q(v) + " -q");
        expect_one_usage_line(r);
        EXPECT_NE(r.err.find(o.name), std::string::npos) << r.err;
        EXPECT_LT(r.err.size(), 200u) << r.err;
        ++num_checked;
      }
    }
    // Flags take no value worth converting: a bad one is refused the same way, never a crash.
    for (const HelpOption& o : options) {
      if (!o.type.empty() || o.name == "--help") continue;
      SCOPED_TRACE(c + " " + o.name + "=abc");
      const ToolRun r = run_tool(d, base + " " + o.name + "=abc -q");
      expect_one_usage_line(r);
      ++num_checked;
    }
  }
  EXPECT_GT(num_checked, 100);
}

// Issue 16 item 11: --strict reaches every command that reads a mesh, not only info.
TEST(Messages, StrictReachesEveryCommandThatReadsAMesh) {
  TempDir d;
  // A closed tetrahedron and one face line more than the header announces.
  const std::string in =
      d.write("extra.off",
              "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
              "3 1 2 3\n3 1 2 3\n");
  const std::string smr = d.path("t.smr"), base = d.path("b.obj");
  for (const std::string& cmd :
       {"convert " + q(in) + " -o " + q(smr), "decompose " + q(in) + " -o " + q(base),
        "compare " + q(in) + " " + q(in), "info " + q(in)}) {
    SCOPED_TRACE(cmd);
    const ToolRun loose = run_tool(d, cmd + " -q");
    EXPECT_EQ(loose.code, 0) << loose.err;
    // Without --strict every command warns, naming the file (info in its table on stdout).
    const std::string& said = cmd.rfind("info", 0) == 0 ? loose.out : loose.err;
    EXPECT_NE(said.find("1 more line after the 4 faces the OFF header announces"),
              std::string::npos)
        << said;
    EXPECT_NE(said.find("[read.trailing-content]"), std::string::npos) << said;
    if (cmd.rfind("info", 0) != 0) {
      EXPECT_NE(said.find("warning: " + in + ": 1 more line"), std::string::npos) << said;
    }
    const ToolRun strict = run_tool(d, cmd + " --strict -q");
    EXPECT_EQ(strict.code, 3) << strict.err;
    EXPECT_EQ(strict.err,
              "semireg: error: " + in +
                  ": 1 more line after the 4 faces the OFF header announces (first: line "
                  "11) (strict reading)\n");
    EXPECT_TRUE(strict.out.empty()) << strict.out;
    fs::remove(smr);
    fs::remove(base);
  }
  // Refused before anything was written.
  EXPECT_EQ(run_tool(d, "convert " + q(in) + " -o " + q(smr) + " --strict").code, 3);
  EXPECT_FALSE(fs::exists(smr));
}

// Item 15: --levels 9 and 10 were allowed by --help and then refused by an internal field name
// (LoopOptions.num_levels); --help and the refusal now name the same range, in the option's terms.
TEST(Messages, LevelsBeyondEightRefusedAsTheHelpSays) {
  TempDir d;
  const ToolRun help = run_tool(d, "convert --help");
  EXPECT_NE(help.out.find("--levels INT:INT in [1 - 8]"), std::string::npos) << help.out;
  for (const char* levels : {"9", "10"}) {
    const ToolRun r =
        run_tool(d, "convert " + mushroom() + " -o " + q(d.path("m.smr")) + " --levels " + levels);
    expect_one_usage_line(r);
    EXPECT_NE(r.err.find("--levels"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1 to 8"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("num_levels"), std::string::npos) << r.err;
  }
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
