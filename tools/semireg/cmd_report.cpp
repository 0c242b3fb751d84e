// semireg report FILE.smr -o REPORT.html [--json REPORT.json] [--dump-dir D] [--input MESH]:
// the visual report of a hierarchy after the fact (the page convert --html writes). The .smr
// gives the levels; the run's JSON report the errors, folds, times and warnings; the run's
// --dump-dir the panels and the regions; the input mesh (the .smr's provenance path by default,
// used when its hash matches) the error colours.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "html_report.hpp"
#include "memory_option.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/io/input_file.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace semireg::tool {
namespace {

struct ReportArgs {
  std::string input;  // the .smr
  std::string output;
  std::string json;
  std::string dump_dir;
  std::string mesh;  // the converted input; "" = the provenance path
};

nlohmann::json read_json_report(const std::string& path) {
  InputFile file(path, "JSON report");
  try {
    nlohmann::json j = nlohmann::json::parse(file.read_rest());
    if (!j.is_object()) throw InvalidInput(path + ": not a JSON object (a convert --report file)");
    return j;
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInput(path + ": not JSON: " + e.what());
  }
}

//! What the .smr alone says about the run, when there is no JSON report.
nlohmann::json run_from_hierarchy(const multires::Hierarchy& h, const std::string& smr) {
  nlohmann::json run = {
      {"input", {{"name", h.provenance.input_file}}},
      {"num_levels", h.num_levels},
      {"output", smr},
      {"version", h.provenance.version},
      {"base", {{"faces", h.base.num_faces()}, {"vertices", h.base.num_vertices()}}}};
  if (!h.provenance.options_json.empty()) {
    try {
      run["options"] = nlohmann::json::parse(h.provenance.options_json);
    } catch (const nlohmann::json::parse_error&) {  // free-form: shown only when it is JSON
    }
  }
  nlohmann::json levels = nlohmann::json::array();
  for (int j = 0; j < h.num_levels; ++j)
    levels.push_back({{"level", j},
                      {"vertices", h.refiner->num_vertices(j)},
                      {"faces", h.refiner->num_faces(j)},
                      {"limit_error", nullptr}});
  run["levels"] = levels;
  return run;
}

//! The input mesh for the error colours: --input, else the provenance path when its bytes still
//! hash to what the .smr recorded. Why not, in `missing`.
std::unique_ptr<domain::TriMesh> find_input(const ReportArgs& a, const multires::Hierarchy& h,
                                            std::vector<std::string>* missing) {
  std::string path = a.mesh.empty() ? h.provenance.input_file : a.mesh;
  std::error_code ec;
  if (path.empty() || !std::filesystem::is_regular_file(path, ec)) {
    missing->push_back(
        "No error colours: the input mesh " +
        (path.empty() ? std::string("is not named in the .smr") : path + " is not there") +
        " (--input MESH).");
    return nullptr;
  }
  if (a.mesh.empty() && !h.provenance.input_hash.empty() &&
      multires::hash_file(path) != h.provenance.input_hash) {
    missing->push_back("No error colours: " + path +
                       " changed since the conversion (its hash differs; --input MESH to use it).");
    return nullptr;
  }
  return std::make_unique<domain::TriMesh>(domain::load_mesh(path));
}

int run_report(const ReportArgs& a) {
  Timer timer;
  OutputPlan plan;
  plan.add_input("FILE", a.input);
  if (!a.json.empty()) plan.add_input("--json", a.json);
  if (!a.mesh.empty()) plan.add_input("--input", a.mesh);
  plan.add_file("-o", a.output, {".html", ".htm"});
  plan.check();
  multires::Hierarchy h = multires::read_hierarchy(a.input);  // InvalidInput -> exit 3
  HtmlReportData d;
  d.command = "report";
  d.run = a.json.empty() ? run_from_hierarchy(h, a.input) : read_json_report(a.json);
  if (a.json.empty())
    d.missing.push_back(
        "No errors, folds, times or warnings: they are in the run's JSON report "
        "(semireg report --json REPORT.json).");
  if (!a.dump_dir.empty() && !std::filesystem::is_directory(a.dump_dir))
    throw InvalidInput(a.dump_dir + ": --dump-dir is not a folder");
  d.panels = read_report_panels(a.dump_dir);
  d.partition = read_partition(a.dump_dir);
  d.hierarchy = &h;
  std::unique_ptr<domain::TriMesh> input = find_input(a, h, &d.missing);
  d.input = input.get();
  const HtmlReportStats st = write_html_report(a.output, d);
  progress("report", a.output + ": " + std::to_string(st.bytes / 1024) + " KiB, " +
                         std::to_string(h.num_levels) + " levels (" +
                         std::to_string(st.decimated_levels) + " decimated for display), " +
                         std::to_string(timer.seconds()) + " s");
  return kOk;
}

const Register reg(
    "report", "Write the self-contained HTML report of a .smr hierarchy (see convert --html)",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<ReportArgs>();
      sub.add_option("FILE", a->input, "Hierarchy file (.smr)")->required();
      sub.add_option("-o,--output", a->output, "Output page (.html)")->required();
      sub.add_option("--json", a->json,
                     "The run's JSON report (convert --report): errors, folds, times, warnings");
      sub.add_option("--dump-dir", a->dump_dir,
                     "The run's --dump-dir folder: the decomposition panels and regions");
      sub.add_option("--input", a->mesh,
                     "The converted mesh, for the error colours (default: the .smr's provenance "
                     "path, when its hash still matches)");
      add_max_memory_option(sub);
      return [a] { return run_report(*a); };
    });

}  // namespace
}  // namespace semireg::tool
