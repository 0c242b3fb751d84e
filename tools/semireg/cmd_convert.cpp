// semireg convert INPUT -o OUT.smr: mesh -> Loop multiresolution hierarchy (.smr).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "command.hpp"
#include "memory_option.hpp"
#include "option_cli.hpp"
#include "output_plan.hpp"
#include "semireg/domain/decompose.hpp"
#include "semireg/domain/decompose_options.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/validate.hpp"
#include "semireg/domain/version.hpp"
#include "semireg/multires/convert.hpp"
#include "semireg/multires/convert_options.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace semireg::tool {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  std::string report;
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
  const std::string dump_dir = a.decomposition.values().dump_dir;
  if (!dump_dir.empty()) plan.add_directory("--dump-dir", dump_dir);
  plan.force_name = a.force_name;
  plan.offer_force_name = true;
  plan.check();
}

int run_convert(const ConvertArgs& a) {
  Timer timer;
  multires::ConvertOptions o = a.conversion.values();
  o.measure_finest_control = !a.report.empty();  // only the report shows it
  o.measure_quality = !a.report.empty();         // the same for the fold statistics
  if (!a.conversion.given("errors") && a.report.empty())
    o.level_errors = multires::LevelErrors::finest;
  multires::check_option_combination(o, a.decomposition.changed());
  o.decompose = std::make_shared<domain::DecomposeOptions>(a.decomposition.values());
  o.validate();
  check_outputs(a);
  const NewDirectoryCleanup made_dump_dir(o.decompose->dump_dir);  // outlives the batch
  OutputBatch outputs;  // the .smr, the report and the dumps: all or none

  progress("convert", "reading " + a.input);
  domain::ValidationReport vrep;
  domain::TriMesh input = domain::load_mesh(a.input, a.read, &vrep);
  progress("convert", vrep.brief());

  multires::ConvertReport rep;
  rep.input_name = a.input;
  multires::ConvertResult result = multires::convert(input, o, &rep);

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
  if (!a.report.empty()) {
    j = nlohmann::json::parse(rep.to_json());
    j["validation"] = nlohmann::json::parse(vrep.to_json());
    j["options"] = opts;
    j["output"] = a.output;
  }
  finish_command("convert", a.report, std::move(j),
                 with_reading_warnings(a.input, vrep.read, rep.warnings), timer.seconds(), outputs);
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
      sub.add_flag("--force-name", a->force_name,
                   "Write the .smr under an -o name without the .smr extension");
      add_strict_flag(sub, a->read);
      add_max_memory_option(sub);
      return [a] { return run_convert(*a); };
    });

}  // namespace
}  // namespace semireg::tool
