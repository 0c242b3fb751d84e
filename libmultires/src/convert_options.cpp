// The conversion's options, described once, and the provenance the .smr records from them.
#include "semireg/multires/convert_options.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semireg/domain/core/version.hpp"
#include "semireg/domain/decompose/decompose_options.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "semireg/multires/loop_refiner.hpp"

namespace semireg::multires {
namespace {

using Spec = OptionSpec<ConvertOptions>;

std::string level_errors_name(LevelErrors e) {
  return e == LevelErrors::none ? "none" : e == LevelErrors::finest ? "finest" : "all";
}

std::vector<Spec> sampling_specs() {
  std::vector<Spec> t;
  t.push_back(choice_option<ConvertOptions>(
      "resample",
      "Sample placement: shoot (rays along the limit normals, with guards) or param (--domain "
      "decompose only: p^-1 of the dyadic points of the base faces' parametric triangles, no rays)",
      {"shoot", "param"}, [](const ConvertOptions& o) { return to_string(o.resample_mode); },
      [](ConvertOptions& o, const std::string& v) { o.resample_mode = parse_resample_mode(v); }));
  t.push_back(integer_option<ConvertOptions>(
      "reshoot-passes",
      "shoot: extra passes shooting from the limit surface of a fit to the samples", 0, 5,
      [](auto& o) -> auto& { return o.reshoot_passes; }));
  t.push_back(integer_option<ConvertOptions>(
      "param-reshoot-passes",
      "param: reshoot passes after the parametric samples (0: exact p^-1 points only)", 0, 5,
      [](auto& o) -> auto& { return o.param_reshoot_passes; }));
  t.push_back(choice_option<ConvertOptions>(
      "sample-guide",
      "shoot, --domain decompose: none, or param (each hit restricted to the input around p^-1 of "
      "the sample's dyadic point: the right sheet of thin parts; docs/convert.md)",
      {"none", "param"},
      [](const ConvertOptions& o) { return std::string(o.guide_samples ? "param" : "none"); },
      [](ConvertOptions& o, const std::string& v) { o.guide_samples = v == "param"; }));
  t.push_back(real_option<ConvertOptions>(
      "guide-radius",
      "The guided sample's sheet patch: this factor x the largest distance from its p^-1 point "
      "to its neighbours'",
      0.5, 100.0, false, [](auto& o) -> auto& { return o.guide_radius; }));
  t.push_back(real_option<ConvertOptions>(
      "guide-shift",
      "The guided sheet patch's radius is also at least this factor x the distance from the "
      "sample's limit point to its p^-1 point (0: --guide-radius alone)",
      0.0, 100.0, false, [](auto& o) -> auto& { return o.guide_shift; }));
  t.push_back(integer_option<ConvertOptions>(
      "reshoot-level", "shoot: level fitted for a reshoot pass (clamped to L-2)", 0, 9,
      [](auto& o) -> auto& { return o.reshoot_level; }));
  t.push_back(integer_option<ConvertOptions>(
      "relax",
      "Iterations of tangential relaxation of the final samples on the input (evens out the "
      "finest faces; 0: off)",
      0, 100, [](auto& o) -> auto& { return o.relax.iterations; }));
  t.push_back(integer_option<ConvertOptions>(
      "base-interpolation",
      "Iterations moving the base control points so that the base's limit surface passes through "
      "the base vertices (0: off)",
      0, 1000, [](auto& o) -> auto& { return o.base_interpolation_iterations; }));
  t.push_back(real_option<ConvertOptions>(
      "base-interpolation-tangent",
      "Cap on each interior base vertex's tangential move in the base interpolation, x its mean "
      "edge length (it moves freely along its normal; 0: no cap)",
      0.0, 100.0, false, [](auto& o) -> auto& { return o.base_interpolation_tangent; }));
  t.push_back(real_option<ConvertOptions>(
      "base-interpolation-tip",
      "With the tangential cap: base vertices whose limit is farther than this x their mean edge "
      "length from them (tips) are not capped (0: none)",
      0.0, 100.0, false, [](auto& o) -> auto& { return o.base_interpolation_tip; }));
  return t;
}

std::vector<Spec> fit_specs() {
  std::vector<Spec> t;
  t.push_back(real_option<ConvertOptions>(
      "fairness",
      "Weight of the fair-cage term of the fit, which pulls each level's control points towards "
      "the surface samples at its vertices (0: the paper's plain least-squares fit; "
      "docs/convert.md)",
      0.0, 10.0, false, [](auto& o) -> auto& { return o.analysis.fairness; }));
  t.push_back(choice_option<ConvertOptions>(
      "fairness-reference",
      "What the membrane term measures: zero (the cage itself) or samples (its displacement from "
      "the surface samples at the level's vertices)",
      {"zero", "samples"},
      [](const ConvertOptions& o) {
        return std::string(
            o.analysis.fairness_reference == AnalysisOptions::FairnessReference::samples ? "samples"
                                                                                         : "zero");
      },
      [](ConvertOptions& o, const std::string& v) {
        o.analysis.fairness_reference = v == "samples" ? AnalysisOptions::FairnessReference::samples
                                                       : AnalysisOptions::FairnessReference::zero;
      }));
  t.push_back(integer_option<ConvertOptions>(
      "normal-fit",
      "Refits of the coarse levels (--normal-fit-levels) that hold only the samples' offset along "
      "the surface normal, not their tangential placement (0: the plain data term)",
      0, 100, [](auto& o) -> auto& { return o.analysis.normal_fit_iterations; }));
  {
    Spec s;  // typed as a count of levels, stored as the last level
    s.name = "normal-fit-levels";
    s.kind = OptionKind::integer;
    s.help = "The normal fit applies to levels 0 .. N-1";
    s.low = 1;
    s.high = 8;
    s.get = [](const ConvertOptions& o) {
      return OptionValue(static_cast<long long>(o.analysis.normal_fit_max_level + 1));
    };
    s.set = [](ConvertOptions& o, const OptionValue& v) {
      o.analysis.normal_fit_max_level = static_cast<int>(std::get<long long>(v)) - 1;
    };
    t.push_back(std::move(s));
  }
  t.push_back(real_option<ConvertOptions>(
      "fairness-decay", "Factor of the fairness and anchor weights per level (level j: decay^j)",
      0.01, 1.0, false, [](auto& o) -> auto& { return o.analysis.fairness_decay; }));
  t.push_back(real_option<ConvertOptions>(
      "anchor",
      "Weight of the pull of each coarse control point towards its own surface sample, decayed "
      "per level like --fairness (0: off; docs/convert.md)",
      0.0, 10.0, false, [](auto& o) -> auto& { return o.analysis.anchor; }));
  t.push_back(integer_option<ConvertOptions>(
      "fold-rounds",
      "Rounds that refit each coarse level with a --fold-boost times stronger fairness at the "
      "vertices of its folds (interior edges turning by more than --fold-angle; 0: off)",
      0, 10, [](auto& o) -> auto& { return o.analysis.fold_rounds; }));
  t.push_back(real_option<ConvertOptions>(
      "fold-boost", "Factor of the fairness weight at a fold's vertices per --fold-rounds round",
      1.0, 1000.0, false, [](auto& o) -> auto& { return o.analysis.fold_boost; }));
  t.push_back(real_option<ConvertOptions>(
      "fold-angle",
      "Turning angle (degrees) of an interior edge that --fold-rounds treats as a fold", 10.0,
      179.0, false, [](auto& o) -> auto& { return o.analysis.fold_angle; }));
  t.push_back(real_option<ConvertOptions>(
      "fold-budget",
      "Relative rise of a level's data residual a --fold-rounds round may cost; the first round "
      "over it is undone (100: no guard)",
      0.0, 100.0, false, [](auto& o) -> auto& { return o.analysis.fold_residual_budget; }));
  t.push_back(integer_option<ConvertOptions>(
      "bending-rounds",
      "Rounds that refit each coarse level with a bending term on its folded hinges, weighted per "
      "edge by how far it turns and growing each round (--bending; 0: off)",
      0, 10, [](auto& o) -> auto& { return o.analysis.bending_rounds; }));
  t.push_back(real_option<ConvertOptions>(
      "bending",
      "Weight of the --bending-rounds term, relative to the data term like --fairness and decayed "
      "per level by --fairness-decay",
      0.0, 1000.0, false, [](auto& o) -> auto& { return o.analysis.bending; }));
  t.push_back(choice_option<ConvertOptions>(
      "fold-reference",
      "What the --fold-rounds extra fairness measures: samples (the cage's offset from the "
      "surface samples at its vertices) or zero (the cage itself)",
      {"samples", "zero"},
      [](const ConvertOptions& o) {
        return std::string(o.analysis.fold_reference == AnalysisOptions::FairnessReference::zero
                               ? "zero"
                               : "samples");
      },
      [](ConvertOptions& o, const std::string& v) {
        o.analysis.fold_reference = v == "zero" ? AnalysisOptions::FairnessReference::zero
                                                : AnalysisOptions::FairnessReference::samples;
      }));
  t.push_back(integer_option<ConvertOptions>(
      "fold-repair",
      "Rounds untangling folded, collapsed, coincident or self-intersecting finest faces on the "
      "input before the fit (0: off; docs/finest_table.md)",
      0, 100, [](auto& o) -> auto& { return o.repair.iterations; }));
  t.push_back(integer_option<ConvertOptions>(
      "fold-repair-references",
      "With --fold-repair on a decomposition base: rounds moving the samples of faces still in "
      "self-intersecting pairs to their p^-1 points (0: off; docs/finest_table.md section 10)",
      0, 100, [](auto& o) -> auto& { return o.repair.reference_rounds; }));
  t.push_back(integer_option<ConvertOptions>(
      "order-repair",
      "Steps moving the samples of reversed finest faces towards their p^-1 points on the input "
      "(decomposition base, shoot; 0: off; docs/finest_table.md)",
      0, 100, [](auto& o) -> auto& { return o.order_repair_steps; }));
  t.push_back(flag_option<ConvertOptions>(
      "robust", "Robust (Huber) least-squares fit (Ceres), for noisy scans",
      [](auto& o) -> auto& { return o.analysis.robust; }));
  t.push_back(choice_option<ConvertOptions>(
      "solver", "Fit solver: direct (CHOLMOD) or ceres", {"direct", "ceres"},
      [](const ConvertOptions& o) {
        return std::string(o.analysis.solver == FitSolver::ceres ? "ceres" : "direct");
      },
      [](ConvertOptions& o, const std::string& v) {
        o.analysis.solver = v == "ceres" ? FitSolver::ceres : FitSolver::direct;
      }));
  return t;
}

std::vector<Spec> measurement_specs() {
  std::vector<Spec> t;
  t.push_back(choice_option<ConvertOptions>(
      "errors",
      "Levels whose limit-surface error is measured: none, finest, all (default: all with "
      "--report, else finest)",
      {"none", "finest", "all"},
      [](const ConvertOptions& o) { return level_errors_name(o.level_errors); },
      [](ConvertOptions& o, const std::string& v) {
        o.level_errors = v == "none"     ? LevelErrors::none
                         : v == "finest" ? LevelErrors::finest
                                         : LevelErrors::all;
      }));
  t.back().show_default = false;  // the front end picks it (the help says how)
  t.back().shapes_result = false;
  t.push_back(flag_option<ConvertOptions>(
      "unfitted", "Also measure the errors without the fit",
      [](auto& o) -> auto& { return o.compare_unfitted; }));
  t.back().shapes_result = false;
  t.push_back(integer_option<ConvertOptions>(
      "error-samples",
      "Area samples per surface and direction for the level errors (plus every vertex)", 1000,
      100000000, [](auto& o) -> auto& { return o.error_samples; }));
  t.back().shapes_result = false;
  return t;
}

std::vector<Spec> make_specs() {
  std::vector<Spec> t;
  t.push_back(integer_option<ConvertOptions>(
      "levels", "Number of levels L (L-1 subdivision steps)", 1, kMaxLoopLevels,
      [](auto& o) -> auto& { return o.num_levels; }));
  t.push_back(choice_option<ConvertOptions>(
      "domain",
      "Base domain: decompose (image-space decomposition, paper §3) or simplify (QEM "
      "simplification to --base-faces)",
      {"decompose", "simplify"}, [](const ConvertOptions& o) { return to_string(o.domain); },
      [](ConvertOptions& o, const std::string& v) { o.domain = parse_base_domain(v); }));
  t.push_back(integer_option<ConvertOptions>(
      "base-faces",
      "Base mesh faces: the QEM target of --domain simplify (0: about 3.5 x input faces / "
      "4^(L-1), at least min(input faces / 8, 400)); with --domain decompose, --epsilon is "
      "searched for about N faces (0: the size "
      "follows from --epsilon)",
      0, 10000000, [](auto& o) -> auto& { return o.base_faces; }));
  t.back().rule = [](const OptionValue& v) -> std::string {
    const long long n = std::get<long long>(v);
    return n == 0 || n >= 4 ? "" : "must be 0 (automatic) or >= 4";
  };
  for (Spec& c :
       domain::crease_option_specs<ConvertOptions>([](auto& o) -> auto& { return o.creases; }))
    t.push_back(std::move(c));
  // Interim (issue 12): until the domains tag their own crease curves.
  t.push_back(real_option<ConvertOptions>(
      "tag-base-creases",
      "Crease tags for the base: base edges sharper than DEG degrees whose ends are input vertices "
      "on input edges sharper than DEG (the --domain simplify base) become infinitely sharp "
      "creases, their ends and junctions corners (0: off)",
      0, 179, false, [](auto& o) -> auto& { return o.base_crease_angle; }));
  for (auto* part : {&sampling_specs, &fit_specs, &measurement_specs})
    for (Spec& s : (*part)()) t.push_back(std::move(s));
  return t;
}

nlohmann::json value_json(const OptionValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

}  // namespace

const std::vector<OptionSpec<ConvertOptions>>& convert_option_specs() {
  static const std::vector<Spec> specs = make_specs();
  return specs;
}

void check_option_combination(const ConvertOptions& o, bool decomposition_changed) {
  if (o.domain != BaseDomain::decompose && decomposition_changed)
    throw InvalidOptions(
        "convert: the decomposition's options (--clusters, --epsilon, --param, --dump-dir, ...) "
        "belong to --domain decompose");
}

std::string provenance_options_json(const ConvertOptions& o, const ConvertReport& report) {
  nlohmann::json j = nlohmann::json::object();
  for (const Spec& s : convert_option_specs())
    if (s.shapes_result) j[s.key()] = value_json(s.get(o));
  j["base_faces_used"] = report.base_faces;
  if (o.domain == BaseDomain::decompose) {
    const domain::DecomposeOptions d = o.decompose ? *o.decompose : hierarchy_decompose_defaults();
    nlohmann::json dj = nlohmann::json::object();
    for (const auto& s : domain::decompose_option_specs())
      if (s.shapes_result) dj[s.key()] = value_json(s.get(d));
    j["decompose"] = dj;
  }
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void record_provenance(Hierarchy& h, const ConvertOptions& o, const ConvertReport& report,
                       const std::string& input_path) {
  h.provenance.version = version();
  h.provenance.options_json = provenance_options_json(o, report);
  if (input_path.empty()) return;
  // The name as valid UTF-8 (the file's JSON header must parse).
  h.provenance.input_file =
      nlohmann::json::parse(
          nlohmann::json(input_path).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace))
          .get<std::string>();
  h.provenance.input_hash = hash_file(input_path);
}

}  // namespace semireg::multires
