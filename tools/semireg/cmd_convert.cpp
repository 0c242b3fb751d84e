// semireg convert INPUT -o OUT.smr: mesh -> Loop multiresolution hierarchy (.smr).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "command.hpp"
#include "html_report.hpp"
#include "memory_option.hpp"
#include "option_cli.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/decompose_options.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/multires/convert.hpp"
#include "semireg/multires/convert_options.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace semireg::tool {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  std::string report;
  std::string html;  // --html: the visual report (html_report.hpp)
  // The options, from the library's tables (convert_options.hpp, decompose_options.hpp).
  CliOptions<multires::ConvertOptions> conversion{multires::convert_option_specs(), {}};
  CliOptions<domain::DecomposeOptions> decomposition{domain::decompose_option_specs(),
                                                     multires::hierarchy_decompose_defaults()};
  bool force_name = false;
  domain::ReadOptions read;
};

//! Every path convert writes, checked before the conversion starts.
void check_outputs(const ConvertArgs& a) {
  OutputPlan plan;
  plan.add_input("input", a.input);
  plan.add_file("-o", a.output, {".smr"});
  if (!a.report.empty()) plan.add_file("--report", a.report);
  if (!a.html.empty()) plan.add_file("--html", a.html, {".html", ".htm"});
  const std::string dump_dir = a.decomposition.values().dump_dir;
  if (!dump_dir.empty()) plan.add_directory("--dump-dir", dump_dir);
  plan.force_name = a.force_name;
  plan.offer_force_name = true;
  plan.check();
}

//! --html after a successful run (the other outputs are committed: the panels are in place).
void write_page(const ConvertArgs& a, const HtmlCapture& html, const domain::TriMesh& input,
                const multires::ConvertResult& result, nlohmann::json run, OutputBatch& outputs) {
  HtmlReportData d;
  d.command = "convert";
  d.run = std::move(run);
  d.log = html.log();
  d.panels = read_report_panels(html.dump_dir());
  d.partition = read_partition(html.dump_dir());
  d.hierarchy = &result.hierarchy;
  d.input = &input;
  const auto& s = result.samples;
  for (size_t i = 0; i < s.kinds.size(); ++i) {
    const multires::SampleKind k = s.kinds[i];
    auto& to =
        k == multires::SampleKind::kPlaneFallback || k == multires::SampleKind::kClosestFallback
            ? d.fallbacks
            : d.guards;
    if (k != multires::SampleKind::kHit && k != multires::SampleKind::kParametric)
      to.push_back(s.positions.row(static_cast<Eigen::Index>(i)).transpose());
  }
  const HtmlReportStats st = write_html_report(a.html, d);
  outputs.commit();  // the page alone: the rest is committed already
  progress("convert", a.html + ": HTML report, " + std::to_string(st.bytes / 1024) + " KiB");
}

//! --html after a failure: the input's counts, the options, the progress up to the failure and
//! its reason. With a private dump folder the panels drawn so far are kept for the page (the
//! batch then holds only them); a --dump-dir of the user's stays all or none.
void write_failure_page(const ConvertArgs& a, const HtmlCapture& html, const domain::TriMesh& input,
                        const domain::ValidationReport& vrep, const Error& e,
                        OutputBatch& outputs) {
  HtmlReportData d;
  d.command = "convert";
  d.failure = e.what();
  d.exit_code = dynamic_cast<const InvalidOptions*>(&e)    ? kUsageError
                : dynamic_cast<const InvalidInput*>(&e)    ? kInvalidInput
                : dynamic_cast<const ProcessingError*>(&e) ? kProcessingFailure
                                                           : kInternalError;
  d.log = html.log();
  d.run = {{"input",
            {{"name", a.input}, {"vertices", input.num_vertices()}, {"faces", input.num_faces()}}},
           {"validation", nlohmann::json::parse(vrep.to_json())},
           {"options", a.conversion.to_json()},
           {"version", version()}};
  if (a.conversion.values().domain == multires::BaseDomain::decompose)
    d.run["options"]["decompose"] = a.decomposition.to_json();
  if (html.private_dump_dir()) {
    outputs.commit();
    d.panels = read_report_panels(html.dump_dir());
    d.partition = read_partition(html.dump_dir());
  } else if (!a.decomposition.values().dump_dir.empty()) {
    d.missing.push_back(
        "The panels of a failed run are not kept when --dump-dir is given (that "
        "folder is written all or none); run without --dump-dir to see them.");
  }
  write_html_report(a.html, d);
  outputs.commit();
}

int run_convert(const ConvertArgs& a) {
  Timer timer;
  multires::ConvertOptions o = a.conversion.values();
  const bool reporting = !a.report.empty() || !a.html.empty();
  o.measure_finest_control = reporting;  // only the reports show it
  o.measure_quality = reporting;         // the same for the fold statistics
  if (!a.conversion.given("errors") && !reporting) o.level_errors = multires::LevelErrors::finest;
  multires::check_option_combination(o, a.decomposition.changed());
  auto dec = std::make_shared<domain::DecomposeOptions>(a.decomposition.values());
  std::unique_ptr<HtmlCapture> html;  // the panels (a private dump folder) and the progress lines
  if (!a.html.empty()) {
    html =
        std::make_unique<HtmlCapture>(dec->dump_dir, o.domain == multires::BaseDomain::decompose);
    if (o.domain == multires::BaseDomain::decompose) dec->dump_dir = html->dump_dir();
  }
  o.decompose = dec;
  o.validate();
  check_outputs(a);
  const NewDirectoryCleanup made_dump_dir(a.decomposition.values().dump_dir);  // outlives the batch
  OutputBatch outputs;  // the .smr, the report and the dumps: all or none

  progress("convert", "reading " + a.input);
  domain::ValidationReport vrep;
  domain::TriMesh input;
  multires::ConvertReport rep;
  rep.input_name = a.input;
  multires::ConvertResult result;
  try {
    input = domain::load_mesh(a.input, a.read, &vrep);
    progress("convert", vrep.brief());
    result = multires::convert(input, o, &rep);
  } catch (const Error& e) {  // the page shows what was done up to here, and why it stopped
    if (html) write_failure_page(a, *html, input, vrep, e, outputs);
    throw;
  }

  multires::record_provenance(result.hierarchy, o, rep, a.input);
  // The report shows every option (the provenance only those that shape the hierarchy).
  nlohmann::json opts = options_json(multires::convert_option_specs(), o);
  opts["base_faces_used"] = rep.base_faces;
  opts["strict"] = a.read.strict;
  if (o.domain == multires::BaseDomain::decompose)
    opts["decompose"] = options_json(domain::decompose_option_specs(), *o.decompose);

  progress("convert", "writing " + a.output);
  multires::write_hierarchy(result.hierarchy, a.output);
  nlohmann::json j;
  if (reporting) {
    j = nlohmann::json::parse(rep.to_json());
    j["validation"] = nlohmann::json::parse(vrep.to_json());
    j["options"] = opts;
    j["output"] = a.output;
  }
  nlohmann::json run = finish_command("convert", a.report, std::move(j),
                                      with_reading_warnings(a.input, vrep.read, rep.warnings),
                                      timer.seconds(), outputs);
  if (html) write_page(a, *html, input, result, std::move(run), outputs);
  return kOk;
}

const Register reg(
    "convert", "Convert a triangle mesh into a Loop multiresolution hierarchy (.smr)",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<ConvertArgs>();
      sub.add_option("input", a->input, "Input mesh (OBJ, OFF, PLY, STL)")->required();
      sub.add_option("-o,--output", a->output, "Output hierarchy file (.smr)")->required();
      a->conversion.add_to(sub);
      a->decomposition.add_to(sub, "decompose: ");
      sub.add_option("--report", a->report, "Write a JSON report to this file");
      sub.add_option("--html", a->html,
                     "Write a self-contained HTML report (.html): the run, the decomposition "
                     "panels, error plots, a 3D viewer of every level; also for a failed run");
      sub.add_flag("--force-name", a->force_name,
                   "Write the .smr under an -o name without the .smr extension");
      add_strict_flag(sub, a->read);
      add_max_memory_option(sub);
      return [a] { return run_convert(*a); };
    });

}  // namespace
}  // namespace semireg::tool
