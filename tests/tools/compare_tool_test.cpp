// `semireg compare` as a user runs it: table, JSON that parses, known answers, exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

namespace fs = std::filesystem;

class CompareToolTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.path(name); }
  ToolRun run(const std::string& args) const { return run_tool(dir_, "-q compare " + args); }

  // mushroom.off translated by `fraction` of its bounding-box diagonal along (1, 2, -1).
  std::string translated_mushroom(double fraction) const {
    std::ifstream in(mesh_path("mushroom.off"));
    std::string magic;
    int nv = 0, nf = 0, ne = 0;
    in >> magic >> nv >> nf >> ne;
    std::vector<double> xyz(3 * nv);
    for (double& c : xyz) in >> c;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], xyz[3 * v + k]);
        hi[k] = std::max(hi[k], xyz[3 * v + k]);
      }
    double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const double dir[3] = {1 / std::sqrt(6.0), 2 / std::sqrt(6.0), -1 / std::sqrt(6.0)};
    const std::string out_path = path("moved.off");
    std::ofstream out(out_path);
    out.precision(17);
    out << "OFF\n" << nv << " " << nf << " 0\n";
    for (int v = 0; v < nv; ++v)
      out << xyz[3 * v] + fraction * diag * dir[0] << " "
          << xyz[3 * v + 1] + fraction * diag * dir[1] << " "
          << xyz[3 * v + 2] + fraction * diag * dir[2] << "\n";
    std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    out << rest;
    return out_path;
  }

  TempDir dir_;
};

TEST_F(CompareToolTest, SelfCompareJsonIsZero) {
  const std::string m = shell_quote(mesh_path("mushroom.off"));
  ToolRun r = run(m + " " + m + " --json --samples 20000");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["hausdorff"].get<double>(), 1e-12);
  EXPECT_LT(j["rms"].get<double>(), 1e-12);
  EXPECT_GE(j["reference_to_test"]["num_samples"].get<long>(), 20000);
  EXPECT_EQ(j["options"]["min_samples"].get<long>(), 20000);
  EXPECT_GT(j["diagonal"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("psnr_db"));
}

TEST_F(CompareToolTest, MovedMushroomIsOnePercent) {
  const std::string moved = translated_mushroom(0.01);
  ToolRun r =
      run(shell_quote(mesh_path("mushroom.off")) + " " + shell_quote(moved) + " --json --seed 7");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  // The translated copy's Hausdorff distance is the translation, attained at a vertex; the
  // OFF text round trip (17 digits) keeps it to ~1e-15 relative.
  EXPECT_NEAR(j["hausdorff_percent"].get<double>(), 1.0, 1e-9);
  EXPECT_GT(j["psnr_db"].get<double>(), 0.0);
  // Same seed, same numbers; the table mode prints them too.
  ToolRun again =
      run(shell_quote(mesh_path("mushroom.off")) + " " + shell_quote(moved) + " --json --seed 7");
  nlohmann::json k = nlohmann::json::parse(again.out);
  EXPECT_EQ(j["reference_to_test"]["mean"], k["reference_to_test"]["mean"]);
  EXPECT_EQ(j["test_to_reference"]["rms"], k["test_to_reference"]["rms"]);
  ToolRun table = run(shell_quote(mesh_path("mushroom.off")) + " " + shell_quote(moved));
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("Hausdorff"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("(1.00000 % of the diagonal)"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("PSNR"), std::string::npos);
}

TEST_F(CompareToolTest, BadFilesExitThree) {
  const std::string good = shell_quote(mesh_path("mushroom.off"));
  ToolRun missing = run(good + " " + shell_quote(path("missing.off")));
  EXPECT_EQ(missing.code, 3) << missing.err;
  EXPECT_NE(missing.err.find("missing.off"), std::string::npos) << missing.err;
  EXPECT_TRUE(missing.out.empty());
  {
    std::ofstream junk(path("junk.off"), std::ios::binary);
    junk << "OFF\n3 1 0\n0 0 0\n1 0 nan\n";
  }
  ToolRun bad = run(shell_quote(path("junk.off")) + " " + good);
  EXPECT_EQ(bad.code, 3) << bad.err;
  EXPECT_NE(bad.err.find("junk.off"), std::string::npos) << bad.err;
}

TEST_F(CompareToolTest, BadOptionsExitTwo) {
  const std::string m = shell_quote(mesh_path("mushroom.off"));
  EXPECT_EQ(run(m + " " + m + " --samples 0").code, 2);
  EXPECT_EQ(run(m + " " + m + " --samples-per-face -3").code, 2);
  EXPECT_EQ(run(m).code, 2);  // TEST missing
}

}  // namespace
}  // namespace semireg::test
