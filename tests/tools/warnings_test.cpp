// Issue 16 item 16: warnings say what they mean and what to try, carry a stable code, appear once
// in the report, and fire only when the result is at risk: the default demo mesh (mushroom, whose
// finest level is within 1 % of the diagonal) no longer warns.
#include <gtest/gtest.h>

#include <cctype>
#include <nlohmann/json.hpp>
#include <string>

#include "support/paths.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

std::string q(const std::string& s) { return shell_quote(s); }

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

bool has_code(const nlohmann::json& list, const std::string& code) {
  for (const auto& w : list)
    if (w["code"] == code) return true;
  return false;
}

//! Every entry has a code and an advice sentence, and no message is listed twice anywhere.
void expect_coded_once(const nlohmann::json& report) {
  const std::string all = report.dump();
  for (const char* key : {"warnings", "notes"})
    for (const auto& w : report[key]) {
      const std::string code = w["code"].get<std::string>(), msg = w["message"].get<std::string>();
      EXPECT_FALSE(code.empty()) << msg;
      std::string lower = msg;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      EXPECT_TRUE(lower.find("try") != std::string::npos ||
                  lower.find("usually") != std::string::npos ||
                  lower.find("compare") != std::string::npos)
          << "no advice: " << msg;
      EXPECT_EQ(count(all, nlohmann::json(msg).dump()), 1) << msg;
    }
}

TEST(Warnings, DefaultDemoMeshDoesNotWarn) {
  // scripts/demo.sh's conversion. It used to print two warnings (2 folded base faces, 11.8 %
  // wrong-sheet guards) for a hierarchy 0.18 % of the diagonal from the input.
  TempDir d;
  const ToolRun r = run_tool(d, "convert " + q(mesh_path("mushroom.off")) + " -o " +
                                    q(d.path("m.smr")) + " --report " + q(d.path("r.json")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning:"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(d.path("r.json")));
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump(2);
  // What would explain a bad result is still reported, as notes with their codes. (The
  // wrong-sheet guards were one, 11.8 % of the samples; with the base interpolation's
  // tangential cap they are under the 5 % that reports them.)
  EXPECT_TRUE(has_code(j["notes"], "triangulate.folded-faces")) << j["notes"].dump(2);
  expect_coded_once(j);
}

TEST(Warnings, AtRiskResultsWarnWithCodeAndAdviceOnce) {
  // One level on a 20-face simplified base: the finest level is ~20 % of the diagonal away.
  TempDir d;
  const ToolRun r = run_tool(d, "convert " + q(mesh_path("mushroom.off")) + " -o " +
                                    q(d.path("m.smr")) + " --report " + q(d.path("r.json")) +
                                    " --levels 1 --domain simplify --base-faces 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(d.path("r.json")));
  EXPECT_TRUE(has_code(j["warnings"], "convert.far-from-input")) << j["warnings"].dump(2);
  // The guards explain that result, so they stay a warning here.
  EXPECT_TRUE(has_code(j["warnings"], "resample.wrong-sheet-guards")) << j["warnings"].dump(2);
  expect_coded_once(j);
  EXPECT_EQ(count(r.err, "[convert.far-from-input]"), 1) << r.err;
  EXPECT_EQ(count(r.err, "warning:"), static_cast<int>(j["warnings"].size())) << r.err;
}

TEST(Warnings, UnmeasuredResultsKeepTheirWarnings) {
  // --errors none: nobody knows whether the folded base faces hurt, so they are not silenced.
  TempDir d;
  const ToolRun r = run_tool(d, "convert " + q(mesh_path("mushroom.off")) + " -o " +
                                    q(d.path("m.smr")) + " --errors none");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[triangulate.folded-faces]"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace semireg::test
