// semireg decompose INPUT -o BASE.obj: image-space domain decomposition (paper §3) -> base mesh.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "command.hpp"
#include "memory_option.hpp"
#include "option_cli.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/decompose_options.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/validate.hpp"

namespace semireg::tool {
namespace {

struct DecomposeArgs {
  std::string input;
  std::string output;
  std::string report;
  CliOptions<domain::DecomposeOptions> decomposition{domain::decompose_command_option_specs(), {}};
  domain::ReadOptions read;
};

int run_decompose(const DecomposeArgs& a) {
  Timer timer;
  const domain::DecomposeOptions o = a.decomposition.values();
  o.validate();
  OutputPlan plan;
  plan.add_input("input", a.input);
  plan.add_file("-o", a.output, {".obj", ".off", ".ply"});  // the formats write_mesh knows
  if (!a.report.empty()) plan.add_file("--report", a.report);
  if (!o.dump_dir.empty()) plan.add_directory("--dump-dir", o.dump_dir);
  plan.check();
  const NewDirectoryCleanup made_dump_dir(o.dump_dir);  // outlives the batch
  OutputBatch outputs;  // the base, the report and the dumps: all or none

  progress("decompose", "reading " + a.input);
  domain::ValidationReport vrep;
  domain::TriMesh input = domain::load_mesh(a.input, a.read, &vrep);
  progress("decompose", vrep.brief());

  domain::DecomposeReport rep;
  domain::BaseMesh base = domain::decompose(input, o, &rep);
  progress("decompose", "writing " + a.output);
  domain::write_mesh(base.mesh, a.output);
  nlohmann::json j;
  if (!a.report.empty()) {
    j = nlohmann::json::parse(rep.to_json());
    j["validation"] = nlohmann::json::parse(vrep.to_json());
    j["options"] = a.decomposition.to_json();
    j["options"]["strict"] = a.read.strict;
    j["input"] = a.input;
    j["output"] = a.output;
  }
  finish_command("decompose", a.report, std::move(j),
                 with_reading_warnings(a.input, vrep.read, rep.warnings), timer.seconds(), outputs);
  return kOk;
}

const Register reg(
    "decompose", "Image-space domain decomposition (paper §3): input mesh -> base mesh",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<DecomposeArgs>();
      sub.add_option("input", a->input,
                     "Input mesh (OBJ, OFF, PLY, STL): an oriented 2-manifold (any genus, boundary "
                     "loops, components)")
          ->required();
      sub.add_option("-o,--output", a->output, "Output base mesh (OBJ, OFF, PLY)")->required();
      a->decomposition.add_to(sub);
      add_strict_flag(sub, a->read);
      sub.add_option("--report", a->report, "Write a JSON report to this file");
      add_max_memory_option(sub);
      return [a] { return run_decompose(*a); };
    });

}  // namespace
}  // namespace semireg::tool
