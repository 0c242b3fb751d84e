// `semireg convert --html` and `semireg report` without a browser: the page's embedded data
// against the .smr (levels, counts, the base edges carried to every level), a failed run's page,
// refused inputs. tests/browser/report_check.sh checks the page itself in Chromium.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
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
  const std::string cmd = "'" + semireg::test::tool_path() + "' -q " + args + " 2>/dev/null";
  int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("semireg_html_report_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

//! The JSON of the page's #semireg-data element ("<\/" back to "</").
nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"semireg-data\">";
  const size_t a = page.find(open);
  if (a == std::string::npos) return nullptr;
  const size_t b = page.find("</script>", a);
  std::string text = page.substr(a + open.size(), b - a - open.size());
  for (size_t at = 0; (at = text.find("<\\/", at)) != std::string::npos;) text.replace(at, 3, "</");
  return nlohmann::json::parse(text);
}

size_t base64_bytes(const std::string& s) {
  size_t pad = s.size() >= 2 ? (s[s.size() - 1] == '=') + (s[s.size() - 2] == '=') : 0;
  return s.size() / 4 * 3 - pad;
}

TEST(HtmlReport, ConvertPageCarriesEveryLevel) {
  fs::path d = temp_dir("ok");
  const fs::path in = d / "sphere.off", smr = d / "s.smr", html = d / "s.html";
  semireg::domain::write_mesh(semireg::test::icosphere(3), in.string());
  ASSERT_EQ(run("convert '" + in.string() + "' -o '" + smr.string() + "' --levels 3 --html '" +
                html.string() + "'"),
            0);
  const std::string page = slurp(html);
  EXPECT_EQ(page.rfind("<!doctype html>", 0), 0u);
  EXPECT_EQ(page.find("@SEMIREG_"), std::string::npos) << "a template marker was left";
  const nlohmann::json j = page_data(page);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["failure"], "");
  EXPECT_EQ(j["exit_code"], 0);
  const semireg::multires::Hierarchy h = semireg::multires::read_hierarchy(smr.string());
  ASSERT_EQ(j["levels"].size(), 3u);
  const int base_edges = h.base.num_faces() * 3 / 2;  // closed mesh
  for (int l = 0; l < 3; ++l) {
    const nlohmann::json& lv = j["levels"][l];
    SCOPED_TRACE(l);
    EXPECT_EQ(lv["vertices"], h.refiner->num_vertices(l));
    EXPECT_EQ(lv["faces"], h.refiner->num_faces(l));
    EXPECT_EQ(lv["shown_from_level"], l);  // far below the display cap
    EXPECT_EQ(base64_bytes(lv["control_b64"]), 12u * h.refiner->num_vertices(l));
    EXPECT_EQ(base64_bytes(lv["limit_b64"]), 12u * h.refiner->num_vertices(l));
    EXPECT_EQ(base64_bytes(lv["faces_b64"]), 12u * h.refiner->num_faces(l));
    // Every base edge splits in two per level: the lines follow the base curves exactly.
    EXPECT_EQ(lv["base_edges"], base_edges << l);
    EXPECT_EQ(base64_bytes(lv["base_edges_b64"]), 8u * (base_edges << l));
  }
  EXPECT_EQ(base64_bytes(j["levels"][2]["error_b64"]), 4u * h.refiner->num_vertices(2));
  EXPECT_TRUE(j["run"]["levels"][2]["limit_error"].is_object()) << "--html measures every level";
  EXPECT_FALSE(j["panels"].empty());
  EXPECT_TRUE(j.contains("partition"));
  // semireg report: the same levels from the .smr alone; the input found by its provenance.
  const fs::path again = d / "again.html";
  ASSERT_EQ(run("report '" + smr.string() + "' -o '" + again.string() + "'"), 0);
  const nlohmann::json k = page_data(slurp(again));
  ASSERT_EQ(k["levels"].size(), 3u);
  EXPECT_EQ(k["levels"][2]["base_edges"], base_edges << 2);
  EXPECT_TRUE(k["levels"][2].contains("error_b64"));
  EXPECT_FALSE(k["missing"].empty());  // no JSON report: the page says what it lacks
  fs::remove_all(d);
}

TEST(HtmlReport, FailedConversionStillWritesItsPage) {
  // Two spheres from an 8-pixel shape image: the decomposition fails (exit 4; convert_tool_test).
  fs::path d = temp_dir("failed");
  const fs::path in = d / "two.off", smr = d / "two.smr", html = d / "two.html";
  semireg::domain::TriMesh m = semireg::test::icosphere(3);
  const semireg::domain::TriMesh other = semireg::test::icosphere(3);
  const int nv = m.num_vertices();
  for (const auto& p : other.positions) m.positions.push_back(p + semireg::domain::Vec3(3, 0, 0));
  for (auto f : other.faces) m.faces.push_back({f[0] + nv, f[1] + nv, f[2] + nv});
  semireg::domain::write_mesh(m, in.string());
  ASSERT_EQ(run("convert '" + in.string() + "' -o '" + smr.string() +
                "' --levels 2 --image-size 8 --html '" + html.string() + "'"),
            4);
  EXPECT_FALSE(fs::exists(smr));
  ASSERT_TRUE(fs::exists(html));
  const nlohmann::json j = page_data(slurp(html));
  EXPECT_EQ(j["exit_code"], 4);
  EXPECT_NE(j["failure"].get<std::string>().find("decomposition failed"), std::string::npos)
      << j["failure"];
  EXPECT_FALSE(j.contains("levels"));
  EXPECT_EQ(j["run"]["input"]["faces"], m.num_faces());
  EXPECT_FALSE(j["log"].empty());
  fs::remove_all(d);
}

TEST(HtmlReport, RefusedInputsWriteNoPage) {
  fs::path d = temp_dir("refused");
  const fs::path in = d / "sphere.off", smr = d / "s.smr", html = d / "r.html";
  semireg::domain::write_mesh(semireg::test::icosphere(2), in.string());
  ASSERT_EQ(run("convert '" + in.string() + "' -o '" + smr.string() + "' --levels 2"), 0);
  EXPECT_EQ(
      run("report '" + smr.string() + "' -o '" + html.string() + "' --json '" + in.string() + "'"),
      3);  // not JSON
  EXPECT_EQ(run("report '" + smr.string() + "' -o '" + (d / "r.txt").string() + "'"), 2);
  EXPECT_EQ(run("convert '" + in.string() + "' -o '" + smr.string() + "' --html '" +
                (d / "r.png").string() + "'"),
            2);  // the extension says what is written
  EXPECT_FALSE(fs::exists(html));
  fs::remove_all(d);
}

}  // namespace
