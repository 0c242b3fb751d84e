// semireg convert INPUT -o OUT.smr: mesh -> Loop multiresolution hierarchy (.smr).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "command.hpp"
#include "decompose_cli.hpp"
#include "html_report.hpp"
#include "memory_option.hpp"
#include "output_plan.hpp"
#include "semireg/domain/decompose.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/validate.hpp"
#include "semireg/domain/version.hpp"
#include "semireg/multires/convert.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace semireg::tool {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  std::string report;
  std::string html;  // --html: the visual report (html_report.hpp)
  int levels = 5;
  std::string domain = "decompose";
  int base_faces = 0;
  DecomposeCli decomposition{multires::hierarchy_decompose_defaults()};  // --domain decompose
  std::string resample = "shoot";
  int reshoot_passes = multires::ConvertOptions{}.reshoot_passes;
  int reshoot_level = multires::ConvertOptions{}.reshoot_level;
  int relax = multires::ConvertOptions{}.relax.iterations;
  int param_reshoot_passes = multires::ConvertOptions{}.param_reshoot_passes;
  int base_interpolation = multires::ConvertOptions{}.base_interpolation_iterations;
  bool robust = false;
  double fairness = multires::ConvertOptions{}.analysis.fairness;
  std::string fairness_reference = multires::ConvertOptions{}.analysis.fairness_reference ==
                                           multires::AnalysisOptions::FairnessReference::samples
                                       ? "samples"
                                       : "zero";
  double anchor = multires::ConvertOptions{}.analysis.anchor;
  int normal_fit = multires::ConvertOptions{}.analysis.normal_fit_iterations;
  int normal_fit_levels = multires::ConvertOptions{}.analysis.normal_fit_max_level + 1;
  double fairness_decay = multires::ConvertOptions{}.analysis.fairness_decay;
  int fold_repair = multires::ConvertOptions{}.repair.iterations;
  std::string solver = "direct";
  std::string errors;  // empty: "all" with --report, else "finest"
  bool unfitted = false;
  long error_samples = multires::ConvertOptions{}.error_samples;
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
  if (!a.decomposition.dump_dir.empty()) plan.add_directory("--dump-dir", a.decomposition.dump_dir);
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
           {"options", {{"levels", a.levels}, {"domain", a.domain}}},
           {"version", version()}};
  if (a.domain == "decompose") d.run["options"]["decompose"] = a.decomposition.to_json();
  if (html.private_dump_dir()) {
    outputs.commit();
    d.panels = read_report_panels(html.dump_dir());
    d.partition = read_partition(html.dump_dir());
  } else if (!a.decomposition.dump_dir.empty()) {
    d.missing.push_back(
        "The panels of a failed run are not kept when --dump-dir is given (that "
        "folder is written all or none); run without --dump-dir to see them.");
  }
  write_html_report(a.html, d);
  outputs.commit();
}

int run_convert(const ConvertArgs& a) {
  Timer timer;
  multires::ConvertOptions o;
  o.num_levels = a.levels;
  const bool reporting = !a.report.empty() || !a.html.empty();
  o.measure_finest_control = reporting;  // only the reports show it
  o.measure_quality = reporting;         // the same for the fold statistics
  o.base_faces = a.base_faces;
  o.domain = multires::parse_base_domain(a.domain);
  if (o.domain != multires::BaseDomain::decompose && a.decomposition.any_set())
    throw InvalidOptions(
        "convert: the decomposition's options (--clusters, --epsilon, --param, "
        "--dump-dir, ...) belong to --domain decompose");
  auto dec = std::make_shared<domain::DecomposeOptions>(a.decomposition.options());
  std::unique_ptr<HtmlCapture> html;  // the panels (a private dump folder) and the progress lines
  if (!a.html.empty()) {
    html = std::make_unique<HtmlCapture>(a.decomposition.dump_dir,
                                         o.domain == multires::BaseDomain::decompose);
    if (o.domain == multires::BaseDomain::decompose) dec->dump_dir = html->dump_dir();
  }
  o.decompose = dec;
  o.resample_mode = multires::parse_resample_mode(a.resample);
  o.reshoot_passes = a.reshoot_passes;
  o.param_reshoot_passes = a.param_reshoot_passes;
  o.reshoot_level = a.reshoot_level;
  o.relax.iterations = a.relax;
  o.base_interpolation_iterations = a.base_interpolation;
  o.analysis.robust = a.robust;
  o.analysis.fairness = a.fairness;
  o.analysis.fairness_reference = a.fairness_reference == "samples"
                                      ? multires::AnalysisOptions::FairnessReference::samples
                                      : multires::AnalysisOptions::FairnessReference::zero;
  o.analysis.anchor = a.anchor;
  o.analysis.normal_fit_iterations = a.normal_fit;
  o.analysis.normal_fit_max_level = a.normal_fit_levels - 1;
  o.analysis.fairness_decay = a.fairness_decay;
  o.repair.iterations = a.fold_repair;
  o.analysis.solver =
      a.solver == "ceres" ? multires::FitSolver::ceres : multires::FitSolver::direct;
  const std::string errors = a.errors.empty() ? (reporting ? "all" : "finest") : a.errors;
  o.level_errors = errors == "none"     ? multires::LevelErrors::none
                   : errors == "finest" ? multires::LevelErrors::finest
                                        : multires::LevelErrors::all;
  o.compare_unfitted = a.unfitted;
  o.error_samples = a.error_samples;
  o.validate();
  check_outputs(a);
  const NewDirectoryCleanup made_dump_dir(a.decomposition.dump_dir);  // outlives the batch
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

  nlohmann::json opts = {{"levels", a.levels},
                         {"domain", a.domain},
                         {"base_faces", a.base_faces},
                         {"base_faces_used", rep.base_faces},
                         {"robust", a.robust},
                         {"strict", a.read.strict},
                         {"solver", a.solver},
                         {"resample", a.resample},
                         {"reshoot_passes", a.reshoot_passes},
                         {"reshoot_level", a.reshoot_level},
                         {"relax", a.relax},
                         {"base_interpolation", a.base_interpolation},
                         {"error_samples", a.error_samples},
                         {"fairness", a.fairness},
                         {"fairness_reference", a.fairness_reference},
                         {"anchor", a.anchor},
                         {"normal_fit", a.normal_fit},
                         {"normal_fit_levels", a.normal_fit_levels},
                         {"fairness_decay", a.fairness_decay},
                         {"fold_repair", a.fold_repair}};
  if (o.domain == multires::BaseDomain::decompose) opts["decompose"] = a.decomposition.to_json();
  result.hierarchy.provenance.input_file = utf8_safe(a.input);
  result.hierarchy.provenance.input_hash = multires::hash_file(a.input);
  result.hierarchy.provenance.version = version();
  result.hierarchy.provenance.options_json = json_text(opts);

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
      sub.add_option("--levels", a->levels, "Number of levels L (L-1 subdivision steps)")
          ->check(CLI::Range(1, multires::kMaxLoopLevels))
          ->capture_default_str();
      sub.add_option(
             "--domain", a->domain,
             "Base domain: decompose (image-space decomposition, paper §3) or simplify (QEM "
             "simplification to --base-faces)")
          ->check(CLI::IsMember({"decompose", "simplify"}))
          ->capture_default_str();
      sub.add_option("--base-faces", a->base_faces,
                     "Base mesh faces: simplify: the QEM target (0: about 3.5 x input faces / "
                     "4^(L-1)); decompose: --epsilon is searched so the base has about N faces "
                     "(within 10 %; 0: the size follows from --epsilon)")
          ->check(CLI::Range(0, 10000000))
          ->capture_default_str();
      a->decomposition.add_options(sub, "decompose: ", false);
      sub.add_option("--resample", a->resample,
                     "Sample placement: shoot (rays along the limit normals, with guards) or param "
                     "(--domain decompose only: p^-1 of the dyadic points of the base faces' "
                     "parametric triangles, no rays)")
          ->check(CLI::IsMember({"shoot", "param"}))
          ->capture_default_str();
      sub.add_option("--reshoot-passes", a->reshoot_passes,
                     "shoot: extra passes shooting from the limit surface of a fit to the samples")
          ->check(CLI::Range(0, 5))
          ->capture_default_str();
      sub.add_option(
             "--param-reshoot-passes", a->param_reshoot_passes,
             "param: reshoot passes after the parametric samples (0: exact p^-1 points only)")
          ->check(CLI::Range(0, 5))
          ->capture_default_str();
      sub.add_option("--reshoot-level", a->reshoot_level,
                     "shoot: level fitted for a reshoot pass (clamped to L-2)")
          ->check(CLI::Range(0, 9))
          ->capture_default_str();
      sub.add_option("--relax", a->relax,
                     "Iterations of tangential relaxation of the final samples on the input "
                     "(evens out the finest faces; 0: off)")
          ->check(CLI::Range(0, 100))
          ->capture_default_str();
      sub.add_option("--base-interpolation", a->base_interpolation,
                     "Iterations moving the base control points so that the base's limit surface "
                     "passes through the base vertices (0: off)")
          ->check(CLI::Range(0, 1000))
          ->capture_default_str();
      sub.add_option("--fairness", a->fairness,
                     "Weight of the fair-cage membrane term of the fit, 4^-j at level j (0: the "
                     "paper's plain least-squares fit; docs/convert.md)")
          ->check(CLI::Range(0.0, 10.0))
          ->capture_default_str();
      sub.add_option("--fairness-reference", a->fairness_reference,
                     "What the membrane term measures: zero (the cage itself) or samples (its "
                     "displacement from the surface samples at the level's vertices)")
          ->check(CLI::IsMember({"zero", "samples"}))
          ->capture_default_str();
      sub.add_option("--normal-fit", a->normal_fit,
                     "Refits of the coarse levels (--normal-fit-levels) that hold only the "
                     "samples' offset along the surface normal, not their tangential placement "
                     "(0: the plain data term)")
          ->check(CLI::Range(0, 100))
          ->capture_default_str();
      sub.add_option("--normal-fit-levels", a->normal_fit_levels,
                     "The normal fit applies to levels 0 .. N-1")
          ->check(CLI::Range(1, 8))
          ->capture_default_str();
      sub.add_option("--fairness-decay", a->fairness_decay,
                     "Factor of the fairness and anchor weights per level (level j: decay^j)")
          ->check(CLI::Range(0.01, 1.0))
          ->capture_default_str();
      sub.add_option("--anchor", a->anchor,
                     "Weight of the pull of each coarse control point towards its own surface "
                     "sample, 4^-j at level j (0: off; docs/convert.md)")
          ->check(CLI::Range(0.0, 10.0))
          ->capture_default_str();
      sub.add_option("--fold-repair", a->fold_repair,
                     "Sweeps untangling folded, collapsed or coincident finest faces on the input "
                     "before the fit (0: off)")
          ->check(CLI::Range(0, 100))
          ->capture_default_str();
      sub.add_flag("--robust", a->robust,
                   "Robust (Huber) least-squares fit (Ceres), for noisy scans");
      sub.add_option("--solver", a->solver, "Fit solver: direct (CHOLMOD) or ceres")
          ->check(CLI::IsMember({"direct", "ceres"}))
          ->capture_default_str();
      sub.add_option("--errors", a->errors,
                     "Levels whose limit-surface error is measured: none, finest, all "
                     "(default: all with --report, else finest)")
          ->check(CLI::IsMember({"none", "finest", "all"}));
      sub.add_flag("--unfitted", a->unfitted, "Also measure the errors without the fit");
      sub.add_option(
             "--error-samples", a->error_samples,
             "Area samples per surface and direction for the level errors (plus every vertex)")
          ->check(CLI::Range(1000L, 100000000L))
          ->capture_default_str();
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
