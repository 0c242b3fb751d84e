// Issue 16 item 9: runs whose memory estimate exceeds --max-memory are refused at once (exit 2,
// the estimate and the option to change), and compare's memory does not grow with --samples.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "support/paths.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void expect_refused(const ToolRun& r, const std::string& estimate, const std::string& option) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("needs about " + estimate), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(--max-memory)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
}

// bunny00 (75408 faces) with --base-faces 1e7 kept every face: 5 levels, 19.3M finest faces.
TEST(MemoryLimit, convert_refuses_a_hierarchy_that_does_not_fit_before_building_it) {
  TempDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  const ToolRun r = run_tool(dir, "-q convert " + shell_quote(mesh_path("bunny00.off")) + " -o " +
                                      shell_quote(dir.path("b.smr")) +
                                      " --domain simplify --base-faces 10000000 --max-memory 2G");
  expect_refused(r, "11 GiB (5 levels over 75408 base faces: 1.93e+07 finest faces)",
                 "lower --base-faces or --levels");
  EXPECT_LT(seconds_since(t0), 20.0);  // before the simplification, not after minutes
  EXPECT_FALSE(fs::exists(dir.path("b.smr")));
}

TEST(MemoryLimit, decompose_refuses_a_shape_image_that_does_not_fit) {
  TempDir dir;
  const ToolRun r =
      run_tool(dir, "-q decompose " + shell_quote(mesh_path("mushroom.off")) + " -o " +
                        shell_quote(dir.path("b.obj")) + " --image-size 8192 --max-memory 1G");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the shape image needs about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lower --image-size"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path("b.obj")));
}

TEST(MemoryLimit, levels_refuses_a_hierarchy_that_does_not_fit) {
  TempDir dir;
  const std::string smr = dir.path("t.smr");
  ASSERT_EQ(run_tool(dir, "-q convert " + shell_quote(mesh_path("tetrahedron.off")) + " -o " +
                              shell_quote(smr) + " --domain simplify --levels 6")
                .code,
            0);
  // 4 * 4^5 = 4096 finest faces, 450 B each: 1.8 MiB.
  expect_refused(run_tool(dir, "-q levels " + shell_quote(smr) + " -o " +
                                   shell_quote(dir.path("l")) + " --max-memory 1M"),
                 "1.8 MiB (6 levels over 4 base faces", "more memory");
  EXPECT_EQ(run_tool(dir, "-q levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("l")) +
                              " --max-memory 64M")
                .code,
            0);
}

TEST(MemoryLimit, malformed_sizes_are_usage_errors) {
  TempDir dir;
  for (const char* bad : {"12Q", "0", "-5G", "lots"}) {
    const ToolRun r =
        run_tool(dir, std::string("-q compare ") + shell_quote(mesh_path("tetrahedron.off")) + " " +
                          shell_quote(mesh_path("tetrahedron.off")) + " --max-memory " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
  }
}

// Samples were all held at once (32 B each: 24 GB at --samples 1e9); now 2^20 at a time.
TEST(MemoryLimit, compare_memory_does_not_grow_with_the_samples) {
  TempDir dir;
  const std::string tet = shell_quote(mesh_path("tetrahedron.off"));
  const ToolRun r = run_tool(dir, "-q compare " + tet + " " + tet + " --samples 12000000");
  ASSERT_EQ(r.code, 0) << r.err;
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  // The largest child so far (ctest runs each test in its own process; run directly, the tool
  // runs above stay far below): 12M samples held at once peaked at 389 MB, in chunks 48 MB.
  EXPECT_LT(usage.ru_maxrss, 200 * 1024) << "peak RSS " << usage.ru_maxrss << " KiB";
}

// One 20,000-gon: fan-triangulated into long thin faces meeting at one vertex. The point-location
// grids of the shape image and the triangulation held every face in every cell of its bounding
// box: 12 s and 457 MB (a 100,000-gon: minutes and GBs); cells the face meets: 0.7 s, 71 MB.
TEST(MemoryLimit, a_polygon_with_many_sides_is_decomposed_in_little_memory) {
  TempDir dir;
  const int n = 20000;
  std::string off = "OFF\n" + std::to_string(n) + " 1 0\n";
  for (int i = 0; i < n; ++i) {
    char line[80];
    const double a = 2 * M_PI * i / n;
    std::snprintf(line, sizeof line, "%.17g %.17g 0\n", std::cos(a), std::sin(a));
    off += line;
  }
  off += std::to_string(n);
  for (int i = 0; i < n; ++i) off += " " + std::to_string(i);
  off += "\n";
  const std::string gon = dir.write("gon.off", off);
  const ToolRun r =
      run_tool(dir, "-q decompose " + shell_quote(gon) + " -o " + shell_quote(dir.path("b.obj")));
  ASSERT_EQ(r.code, 0) << r.err;
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 200 * 1024) << "peak RSS " << usage.ru_maxrss << " KiB";
}

}  // namespace
}  // namespace semireg::test
