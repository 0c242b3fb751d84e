// `semireg convert` end to end: output and report on a small mesh, exit codes, no partial files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = "'" + semireg::test::tool_path() + "' " + args + " 2>/dev/null";
  int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("semireg_convert_tool_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ConvertTool, SmallMeshEndToEnd) {
  fs::path d = temp_dir("ok");
  fs::path out = d / "mushroom.smr", rep = d / "report.json";
  ASSERT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --levels 3 --domain simplify --base-faces 100 --report '" + rep.string() + "'"),
            0);
  ASSERT_TRUE(fs::exists(out));
  ASSERT_TRUE(fs::exists(rep));
  std::ifstream in(rep);
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["num_levels"], 3);
  EXPECT_LE(j["base"]["faces"].get<int>(), 100);
  EXPECT_EQ(j["levels"].size(), 3u);
  EXPECT_TRUE(j["levels"][0]["limit_error"].is_object());  // --report measures every level
  EXPECT_TRUE(j.contains("validation"));
  EXPECT_GT(j["resample"]["samples"].get<int>(), 0);
  semireg::multires::Hierarchy h = semireg::multires::read_hierarchy(out.string());
  EXPECT_EQ(h.num_levels, 3);
  EXPECT_EQ(h.base.num_faces(), j["base"]["faces"].get<int>());
  fs::remove_all(d);
}

// One range for --levels, the refiner's [1, 8], checked before any work: a missing input with
// --levels 9 is a usage error (2), not an unreadable file (3), and nothing is written.
TEST(ConvertTool, LevelsOutsideOneToEightIsAUsageErrorBeforeAnyWork) {
  fs::path d = temp_dir("levels");
  fs::path out = d / "out.smr", missing = d / "missing.off";
  for (const char* levels : {"0", "9", "10"}) {
    EXPECT_EQ(
        run("convert '" + missing.string() + "' -o '" + out.string() + "' --levels " + levels), 2)
        << "--levels " << levels;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(run("convert '" + missing.string() + "' -o '" + out.string() + "' --levels 8"), 3);
  fs::remove_all(d);
}

// --error-samples reaches the error measurement (docs/convert.md's table uses 200000).
TEST(ConvertTool, ErrorSamplesIsPassedOnAndChecked) {
  fs::path d = temp_dir("error_samples");
  fs::path out = d / "m.smr", rep = d / "r.json";
  const std::string base = "convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" +
                           out.string() +
                           "' --levels 2 --domain simplify --base-faces 100 --errors finest";
  EXPECT_EQ(run(base + " --error-samples 999"), 2);
  EXPECT_EQ(run(base + " --error-samples 100000001"), 2);
  ASSERT_EQ(run(base + " --error-samples 5000 --report '" + rep.string() + "'"), 0);
  std::ifstream in(rep);
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["options"]["error_samples"], 5000);
  fs::remove_all(d);
}

// Issue 16 item 12: the mushroom moved by 1e7 got 0 of its 1241 ray hits (every sample fell back
// to a closest point; 16x slower). Moved, it must resample as it does at the origin.
TEST(ConvertTool, MushroomFarFromTheOriginGetsItsRayHits) {
  fs::path d = temp_dir("far");
  semireg::domain::TriMesh moved =
      semireg::domain::read_mesh(semireg::test::mesh_path("mushroom.off"));
  for (semireg::domain::Vec3& p : moved.positions) p += semireg::domain::Vec3(1e7, 1e7, 1e7);
  semireg::domain::write_mesh(moved, (d / "moved.off").string());
  nlohmann::json resample[2];
  for (int k = 0; k < 2; ++k) {
    const std::string input =
        k == 0 ? semireg::test::mesh_path("mushroom.off") : (d / "moved.off").string();
    const fs::path rep = d / ("report" + std::to_string(k) + ".json");
    ASSERT_EQ(run("convert '" + input + "' -o '" + (d / "m.smr").string() +
                  "' --levels 3 --report '" + rep.string() + "'"),
              0);
    std::ifstream in(rep);
    resample[k] = nlohmann::json::parse(in)["resample"];
  }
  const int samples = resample[0]["samples"].get<int>();
  EXPECT_EQ(resample[1]["samples"].get<int>(), samples);
  EXPECT_GT(resample[0]["hits"].get<int>(), samples * 9 / 10);
  const int slack = samples / 100;  // the moved input is rounded to doubles near 1e7
  EXPECT_NEAR(resample[1]["hits"].get<int>(), resample[0]["hits"].get<int>(), slack);
  EXPECT_NEAR(resample[1]["fallbacks"]["total"].get<int>(),
              resample[0]["fallbacks"]["total"].get<int>(), slack);
  EXPECT_NEAR(resample[1]["guards"]["total"].get<int>(), resample[0]["guards"]["total"].get<int>(),
              slack);
  fs::remove_all(d);
}

TEST(ConvertTool, BadInputExitsWith3AndWritesNothing) {
  fs::path d = temp_dir("bad");
  fs::path bad = d / "broken.off", out = d / "out.smr", rep = d / "report.json";
  {
    std::ofstream f(bad);
    f << "OFF\n3 1 0\n0 0 0\n1 0 0\n";  // truncated
  }
  EXPECT_EQ(run("convert '" + bad.string() + "' -o '" + out.string() + "' --report '" +
                rep.string() + "'"),
            3);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(rep));
  EXPECT_EQ(run("convert '" + (d / "missing.off").string() + "' -o '" + out.string() + "'"), 3);
  EXPECT_FALSE(fs::exists(out));
  // No temporary files left behind either.
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);  // broken.off only
  fs::remove_all(d);
}

TEST(ConvertTool, BadOptionsExitWith2) {
  fs::path d = temp_dir("opt");
  fs::path out = d / "out.smr";
  EXPECT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --levels 0"),
            2);
  EXPECT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --domain simplify --base-faces 2"),
            2);
  // --base-faces 1..3 is refused for the decomposition too; its options need --domain decompose.
  EXPECT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --base-faces 2"),
            2);
  EXPECT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --domain simplify --clusters 8"),
            2);
  EXPECT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --domain voronoi"),
            2);
  EXPECT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --domain simplify --resample param"),
            2);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(d);
}

TEST(ConvertTool, DefaultDomainIsTheDecomposition) {
  fs::path d = temp_dir("dec");
  fs::path out = d / "mushroom.smr", rep = d / "report.json", dump = d / "panels";
  ASSERT_EQ(run("convert '" + semireg::test::mesh_path("mushroom.off") + "' -o '" + out.string() +
                "' --levels 3 --errors finest --dump-dir '" + dump.string() + "' --report '" +
                rep.string() + "'"),
            0);
  std::ifstream in(rep);
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["base"]["domain"], "decompose");
  EXPECT_TRUE(j["base"]["decompose"].is_object());
  EXPECT_GT(j["base"]["faces"].get<int>(), 0);
  EXPECT_TRUE(fs::exists(dump / "regions.png"));
  EXPECT_TRUE(fs::exists(dump / "base.obj"));
  semireg::multires::Hierarchy h = semireg::multires::read_hierarchy(out.string());
  EXPECT_EQ(h.base.num_faces(), j["base"]["faces"].get<int>());
  fs::remove_all(d);
}

// Issue 12: --base-faces sizes the decomposition's base (epsilon searched, within 10 %); a size
// out of reach is exit 4 naming the reachable range, and nothing is written.
TEST(ConvertTool, BaseFacesSizesTheDecomposition) {
  fs::path d = temp_dir("size");
  fs::path out = d / "mushroom.smr", rep = d / "report.json";
  const std::string mesh = semireg::test::mesh_path("mushroom.off");
  ASSERT_EQ(run("convert '" + mesh + "' -o '" + out.string() +
                "' --levels 2 --errors none --base-faces 100 --report '" + rep.string() + "'"),
            0);
  std::ifstream in(rep);
  nlohmann::json j = nlohmann::json::parse(in);
  const int faces = j["base"]["faces"].get<int>();
  EXPECT_LE(std::abs(faces - 100), 10) << faces;
  const nlohmann::json size = j["base"]["decompose"]["base_size"];
  EXPECT_EQ(size["target_faces"].get<int>(), 100);
  EXPECT_GT(size["epsilon_percent"].get<double>(), 0.0);
  EXPECT_GE(size["tries"].size(), 1u);
  fs::path out2 = d / "big.smr";
  EXPECT_EQ(run("convert '" + mesh + "' -o '" + out2.string() +
                "' --levels 2 --base-faces 20000 --epsilon 0.5"),
            4);
  EXPECT_FALSE(fs::exists(out2));
  fs::remove_all(d);
}

TEST(ConvertTool, DecompositionFailureExitsWith4AndWritesNothing) {
  // Two separate spheres decomposed from an 8-pixel shape image: the curves cannot be simplified
  // without crossings, so the conversion stops with exit 4 (no silent fallback to --domain
  // simplify, which does work). (At the default image size the spheres decompose now.)
  fs::path d = temp_dir("two");
  fs::path in = d / "two.off", out = d / "two.smr";
  semireg::domain::TriMesh m = semireg::test::icosphere(3);
  semireg::domain::TriMesh other = semireg::test::icosphere(3);
  const int nv = m.num_vertices();
  for (const auto& p : other.positions) m.positions.push_back(p + semireg::domain::Vec3(3, 0, 0));
  for (auto f : other.faces) m.faces.push_back({f[0] + nv, f[1] + nv, f[2] + nv});
  semireg::domain::write_mesh(m, in.string());
  EXPECT_EQ(
      run("convert '" + in.string() + "' -o '" + out.string() + "' --levels 2 --image-size 8"), 4);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("convert '" + in.string() + "' -o '" + out.string() +
                "' --levels 2 --domain simplify --base-faces 100"),
            0);
  EXPECT_TRUE(fs::exists(out));
  fs::remove_all(d);
}

}  // namespace
