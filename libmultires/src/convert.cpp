// The conversion pipeline: base domain, refinement, resampling, analysis, level errors.
#include "semireg/multires/convert.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "base_interpolation.hpp"
#include "convert_base.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/query/creases.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "semireg/multires/convert_options.hpp"
#include "semireg/multires/crease_tags.hpp"

namespace semireg::multires {
namespace {

LevelError to_level_error(const domain::CompareResult& c) {
  LevelError e;
  e.mean_to_input = c.test_to_reference.mean;
  e.rms_to_input = c.test_to_reference.rms;
  e.max_to_input = c.test_to_reference.max;
  e.mean_from_input = c.reference_to_test.mean;
  e.rms_from_input = c.reference_to_test.rms;
  e.max_from_input = c.reference_to_test.max;
  e.hausdorff = c.hausdorff;
  e.measured = true;
  return e;
}

nlohmann::json error_json(const LevelError& e, double diag) {
  if (!e.measured) return nullptr;
  auto pct = [diag](double d) { return diag > 0 ? 100.0 * d / diag : 0.0; };
  nlohmann::json j;
  j["remesh_to_input"] = {{"mean", e.mean_to_input},
                          {"rms", e.rms_to_input},
                          {"max", e.max_to_input},
                          {"mean_percent", pct(e.mean_to_input)},
                          {"rms_percent", pct(e.rms_to_input)},
                          {"max_percent", pct(e.max_to_input)}};
  j["input_to_remesh"] = {{"mean", e.mean_from_input},
                          {"rms", e.rms_from_input},
                          {"max", e.max_from_input},
                          {"mean_percent", pct(e.mean_from_input)},
                          {"rms_percent", pct(e.rms_from_input)},
                          {"max_percent", pct(e.max_from_input)}};
  j["hausdorff"] = e.hausdorff;
  j["hausdorff_percent"] = pct(e.hausdorff);
  return j;
}

Eigen::MatrixX3d to_matrix(const std::vector<domain::Vec3>& p) {
  Eigen::MatrixX3d m(static_cast<Eigen::Index>(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return m;
}

// `--resample param`: every finest-level vertex at p^-1 of its dyadic point in the parametric
// triangle of its base face. The barycentric coordinates of the finest vertices in their base
// face follow the refinement: children of face f are 4f..4f+3, a parent vertex keeps its index,
// and an edge-child vertex is the midpoint of the two parents with the largest weights of its
// row in the step matrix (3/8, 3/8 inside; 1/2, 1/2 on the boundary). Every step is checked.
// `points`, when given, receives p^-1's surface point of every sample (the sample guide's
// references).
ResampleResult param_resample(const domain::TriMesh& input, const LoopRefiner& refiner,
                              const DecomposedBase& base, const Eigen::MatrixX3d& lim_pos,
                              double diagonal, bool transfer_colors, ResampleReport* report,
                              std::vector<domain::SurfacePoint>* points = nullptr) {
  Timer timer;
  const int finest = refiner.finest_level();
  const int nf0 = refiner.num_faces(0);
  if (static_cast<int>(base.face_uv.size()) != nf0 || !base.inverse)
    throw ProcessingError(
        "convert: --resample param needs the parametric triangle of every base face");
  using Corners = std::array<domain::Vec3, 3>;  // barycentrics of a face's corners in its base face
  std::vector<Corners> cur(static_cast<size_t>(nf0));
  for (auto& c : cur) c = {domain::Vec3(1, 0, 0), domain::Vec3(0, 1, 0), domain::Vec3(0, 0, 1)};
  for (int j = 0; j < finest; ++j) {
    const auto& pf = refiner.faces(j);
    const auto& cf = refiner.faces(j + 1);
    const Eigen::SparseMatrix<double, Eigen::RowMajor> step = refiner.step_matrix(j);
    const int nvj = refiner.num_vertices(j);
    std::vector<Corners> next(cf.size());
    for (size_t c = 0; c < cf.size(); ++c) {
      const size_t f = c / 4;
      for (int k = 0; k < 3; ++k) {
        const int v = cf[c][static_cast<size_t>(k)];
        auto corner_of = [&](int pv) {
          for (int m = 0; m < 3; ++m)
            if (pf[f][static_cast<size_t>(m)] == pv) return m;
          return -1;
        };
        domain::Vec3 b;
        if (v < nvj) {
          const int m = corner_of(v);
          if (m < 0)
            throw ProcessingError("convert: param resampling: unexpected refinement order");
          b = cur[f][static_cast<size_t>(m)];
        } else {
          int p1 = -1, p2 = -1;
          double w1 = -1, w2 = -1;
          for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(step, v); it; ++it) {
            const double w = it.value();
            const int col = static_cast<int>(it.col());
            if (w > w1) {
              p2 = p1, w2 = w1, p1 = col, w1 = w;
            } else if (w > w2) {
              p2 = col, w2 = w;
            }
          }
          const int m1 = corner_of(p1), m2 = corner_of(p2);
          if (m1 < 0 || m2 < 0 || m1 == m2)
            throw ProcessingError(
                "convert: param resampling: an edge vertex is not on its parent face");
          b = 0.5 * (cur[f][static_cast<size_t>(m1)] + cur[f][static_cast<size_t>(m2)]);
        }
        next[c][static_cast<size_t>(k)] = b;
      }
    }
    cur.swap(next);
  }
  // One (base face, barycentrics) per finest vertex: the first face met.
  const int nv = refiner.num_vertices(finest);
  const auto& ff = refiner.faces(finest);
  std::vector<domain::Vec2> uv(static_cast<size_t>(nv));
  std::vector<char> seen(static_cast<size_t>(nv), 0);
  const int shift = 2 * finest;
  for (size_t c = 0; c < ff.size(); ++c) {
    const auto& tri = base.face_uv[c >> shift];
    for (int k = 0; k < 3; ++k) {
      const int v = ff[c][static_cast<size_t>(k)];
      if (seen[static_cast<size_t>(v)]) continue;
      seen[static_cast<size_t>(v)] = 1;
      const domain::Vec3& b = cur[c][static_cast<size_t>(k)];
      uv[static_cast<size_t>(v)] = b[0] * tri[0] + b[1] * tri[1] + b[2] * tri[2];
    }
  }
  int inverted = 0;
  for (const auto& t : base.face_uv) {
    const domain::Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0];
    if (e1.x() * e2.y() - e1.y() * e2.x() <= 0) ++inverted;
  }
  ResampleResult res;
  const bool colors = transfer_colors && input.has_colors();
  res.reset(nv, SampleKind::kParametric, colors);
  std::vector<char> boundary(static_cast<size_t>(nv), 0);
  if (points) points->assign(static_cast<size_t>(nv), domain::SurfacePoint{});
  tbb::parallel_for(tbb::blocked_range<int>(0, nv), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      const size_t s = static_cast<size_t>(v);
      const domain::SurfacePoint p = base.inverse(uv[s]);
      if (points) (*points)[s] = p;
      res.positions.row(v) = p.position.transpose();
      res.faces[s] = p.face;
      boundary[s] = p.on_boundary_map ? 1 : 0;
      res.shift[s] = (lim_pos.row(v).transpose() - p.position).norm();
      if (colors) {
        const domain::Face& t = input.faces[static_cast<size_t>(p.face)];
        domain::Color col{0.f, 0.f, 0.f};
        for (int k = 0; k < 3; ++k)
          for (int ch = 0; ch < 3; ++ch)
            col[static_cast<size_t>(ch)] +=
                static_cast<float>(p.barycentric[k]) *
                input.colors[static_cast<size_t>(t[static_cast<size_t>(k)])]
                            [static_cast<size_t>(ch)];
        for (float& x : col) x = std::clamp(x, 0.f, 1.f);
        res.colors[s] = col;
      }
    }
  });
  ResampleReport rep;
  rep.num_samples = nv;
  rep.num_parametric = nv;
  rep.diagonal = diagonal;
  rep.colors_transferred = colors;
  for (int v = 0; v < nv; ++v) {
    rep.num_boundary_map += boundary[static_cast<size_t>(v)];
    rep.mean_shift += res.shift[static_cast<size_t>(v)];
    rep.max_shift = std::max(rep.max_shift, res.shift[static_cast<size_t>(v)]);
  }
  if (nv > 0) rep.mean_shift /= nv;
  if (inverted > 0)
    rep.warnings.push_back(coded_warning(
        "resample.param-inverted",
        "param resampling: " + std::to_string(inverted) +
            " base faces have a degenerate or inverted parametric triangle, so their samples "
            "may be misplaced",
        "Try --resample shoot"));
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return res;
}

// Level j's control mesh against its own limit normals (summed at the face corners: the normal
// of the limit surface over the face), and the finest limit surface itself.
void measure_level_quality(const LoopRefiner& refiner, const Hierarchy& h, int j,
                           const domain::MeshQualityOptions& options, LevelStats* s) {
  const Eigen::MatrixX3d& control = h.control[static_cast<size_t>(j)];
  Eigen::MatrixX3d lim, nrm;
  refiner.limit_at(j, control, &lim, &nrm);
  const auto& faces = refiner.faces(j);
  std::vector<domain::Vec3> ref(faces.size());
  for (size_t f = 0; f < faces.size(); ++f)
    ref[f] = (nrm.row(faces[f][0]) + nrm.row(faces[f][1]) + nrm.row(faces[f][2])).transpose();
  s->control_quality = domain::measure_mesh_quality(refiner.mesh(j, control), options, &ref);
  if (j == refiner.finest_level())
    s->limit_quality = domain::measure_mesh_quality(refiner.mesh(j, lim), options);
  s->quality_measured = true;
}

}  // namespace

std::string to_string(ResampleMode m) { return m == ResampleMode::param ? "param" : "shoot"; }

ResampleMode parse_resample_mode(const std::string& name) {
  if (name == "shoot") return ResampleMode::shoot;
  if (name == "param") return ResampleMode::param;
  throw InvalidOptions("convert: unknown resampling mode '" + name + "' (shoot or param)");
}

std::string to_string(BaseDomain d) {
  switch (d) {
    case BaseDomain::decompose:
      return "decompose";
    case BaseDomain::simplify:
      return "simplify";
  }
  return "unknown";
}

BaseDomain parse_base_domain(const std::string& name) {
  if (name == "decompose") return BaseDomain::decompose;
  if (name == "simplify") return BaseDomain::simplify;
  throw InvalidOptions("convert: unknown base domain '" + name + "' (decompose or simplify)");
}

void ConvertOptions::validate() const {
  auto fail = [](const char* field, double value, const char* rule) {
    std::ostringstream s;
    s << "convert: option " << field << " = " << value << " breaks the rule " << rule;
    throw InvalidOptions(s.str());
  };
  // The user-facing options first, so a refusal names the option as typed (--levels).
  validate_options(convert_option_specs(), *this, "convert");
  relax.validate();
  repair.validate();
  creases.validate();
  if (!(warn_hausdorff_percent > 0)) fail("warn_hausdorff_percent", warn_hausdorff_percent, "> 0");
  domain::SimplifyOptions s = simplify;
  s.target_faces = std::max(4, s.target_faces);
  s.validate();
  resample.validate();
  analysis.validate();
  quality.validate();
  if (domain == BaseDomain::decompose) validate_decompose_options(decompose.get());
  if (resample_mode == ResampleMode::param && domain != BaseDomain::decompose)
    throw InvalidOptions(
        "convert: resampling mode param needs the decomposition's parametric "
        "triangles (domain decompose)");
}

AnalysisOptions hierarchy_analysis_defaults() {
  AnalysisOptions o;
  o.fairness = 0.05;
  // Issue 11, measured on bunny00 / fandisk / mushroom / elephant, both bases (docs/convert.md):
  // the normal fit of levels 0-2 with a weak anchor and half the weight per level instead of a
  // quarter cuts the level-0 folds 1.6-100x at a limit RMS within 10 % of before (mostly lower).
  // Level 3 (conjugate gradients) gained little from it for 4x the analysis time.
  o.normal_fit_iterations = 10;
  o.normal_fit_max_level = 2;
  o.anchor = 0.1;
  o.fairness_decay = 0.5;
  return o;
}

int automatic_base_faces(int input_faces, int num_levels) {
  const double finest_factor = std::pow(4.0, std::max(0, num_levels - 1));
  const double f = static_cast<double>(input_faces);
  const double n = std::round(3.5 * f / finest_factor);
  // A floor that does not fall with L (issue 11): 3.5 F / 4^(L-1) alone gave 20-88 faces at
  // L = 6 on the eight benchmark meshes, which QEM reaches only by relaxing its constraints, and
  // finest limit RMS of 0.07-4.2 %; a base of about 400 faces (F / 8 for small inputs) keeps
  // the shape (docs/convert.md, "Automatic base size").
  const double floor = std::min(std::round(f / 8.0), 400.0);
  return static_cast<int>(std::clamp(std::max(n, floor), 20.0, 20000.0));
}

domain::TriMesh level_limit_mesh(const LoopRefiner& refiner, int level,
                                 const Eigen::MatrixX3d& control) {
  const int finest = refiner.finest_level();
  Eigen::MatrixX3d fine = refiner.refine_to(level, finest, control);
  Eigen::MatrixX3d pos;
  refiner.limit(fine, &pos, nullptr);
  return refiner.mesh(finest, pos);
}

std::string ConvertReport::brief() const {
  char buf[512];
  double h = levels.empty() || !levels.back().limit.measured ? -1.0 : levels.back().limit.hausdorff;
  char error[96] = "finest limit error not measured (--errors none)";
  if (h >= 0 && diagonal > 0)
    std::snprintf(error, sizeof error, "finest limit Hausdorff %.4g %% of the diagonal",
                  100.0 * h / diagonal);
  std::snprintf(buf, sizeof buf,
                "convert: %d faces -> base %d faces, %d levels, %d samples (%d guards, %d "
                "fallbacks), %s, %.2f s",
                input_faces, base_faces, num_levels, resample.num_samples, resample.num_guards(),
                resample.num_fallbacks(), error, seconds);
  return buf;
}

std::string ConvertReport::to_json() const {
  nlohmann::json j;
  j["input"] = {{"name", input_name},
                {"vertices", input_vertices},
                {"faces", input_faces},
                {"has_colors", input_has_colors},
                {"diagonal", diagonal}};
  j["base"] = {{"domain", domain},
               {"faces_requested", base_faces_requested},
               {"faces", base_faces},
               {"vertices", base_vertices},
               {"interpolation_residual", base_interpolation_residual},
               {"interpolation_capped", base_interpolation_capped},
               {"interpolation_tips", base_interpolation_tips},
               {"interpolation_pulled_back", base_interpolation_pulled_back},
               {"interpolation_turned_faces", base_interpolation_turned}};
  if (domain == "simplify")
    j["base"]["simplify"] = {{"collapses", simplify.num_collapses},
                             {"relaxations", simplify.num_relaxations},
                             {"min_angle_deg", simplify.min_angle_deg},
                             {"mean_min_angle_deg", simplify.mean_min_angle_deg},
                             {"euler_characteristic", simplify.euler_characteristic_out},
                             {"boundary_loops", simplify.boundary_loops_out}};
  if (domain == "decompose")
    j["base"]["decompose"] = decomposition_json.empty() ? nlohmann::json(nullptr)
                                                        : nlohmann::json::parse(decomposition_json);
  if (j["base"].contains("decompose") && j["base"]["decompose"].is_object())
    j["base"]["decompose"].erase("warnings");  // in `warnings` (or `notes`) once, prefixed
  j["num_levels"] = num_levels;
  j["relax"] = {{"iterations", relax.iterations},
                {"moved_last", relax.num_moved},
                {"rejected_last", relax.num_rejected},
                {"fixed", relax.num_fixed},
                {"mean_move", relax.mean_move},
                {"max_move", relax.max_move},
                {"area_ratio_before", relax.area_ratio_before},
                {"area_ratio_after", relax.area_ratio_after},
                {"seconds", relax.seconds}};
  j["repair"] = {{"iterations", repair.iterations},
                 {"samples_moved", repair.num_repaired},
                 {"reference_rounds", repair.reference_rounds},
                 {"samples_from_reference", repair.from_reference},
                 {"bad_faces_before", repair.bad_faces_before},
                 {"bad_faces_after", repair.bad_faces_after},
                 {"folded_before", repair.folded_before},
                 {"folded_after", repair.folded_after},
                 {"collapsed_before", repair.collapsed_before},
                 {"collapsed_after", repair.collapsed_after},
                 {"coincident_before", repair.coincident_before},
                 {"coincident_after", repair.coincident_after},
                 {"fold_edges_before", repair.fold_edges_before},
                 {"fold_edges_after", repair.fold_edges_after},
                 {"self_intersecting_pairs_before", repair.crossings_before},
                 {"self_intersecting_pairs_after", repair.crossings_after},
                 {"seconds", repair.seconds}};
  j["resample_first_pass"] = {{"hits", resample_first.num_hits},
                              {"guards", resample_first.num_guards()},
                              {"off_sheet", resample_first.num_off_sheet},
                              {"fallbacks", resample_first.num_fallbacks()},
                              {"mean_shift", resample_first.mean_shift}};
  j["resample"] = {
      {"mode", resample_mode},
      {"samples", resample.num_samples},
      {"parametric", resample.num_parametric},
      {"boundary_map", resample.num_boundary_map},
      {"hits", resample.num_hits},
      {"guards",
       {{"total", resample.num_guards()},
        {"wrong_sheet_far", resample.num_wrong_sheet_far},
        {"wrong_sheet_facing", resample.num_wrong_sheet_facing},
        {"no_normal", resample.num_no_normal},
        {"off_sheet", resample.num_off_sheet}}},
      {"coincident",
       {{"moved", resample.num_coincident_moved}, {"left", resample.num_coincident_left}}},
      {"guided",
       {{"samples", resample.num_guided},
        {"at_reference", resample.num_reference_points},
        {"later_hits", resample.num_later_hits},
        {"patch_too_big", resample.num_patch_too_big}}},
      {"order",
       {{"measured", resample.order.measured},
        {"faces", resample.order.faces},
        {"reversed", resample.order.reversed},
        {"wrong_sheet", resample.order.wrong_sheet},
        {"unclassed", resample.order.reference_degenerate},
        {"fold_faces", resample.order.fold_faces},
        {"fold_reversed", resample.order.fold_reversed},
        {"fold_wrong_sheet", resample.order.fold_wrong_sheet},
        {"fold_both", resample.order.fold_both},
        {"fold_neither", resample.order.fold_neither},
        {"reordered_faces", resample.order.reordered_faces},
        {"moved_samples", resample.order.moved_samples}}},
      {"fallbacks",
       {{"total", resample.num_fallbacks()},
        {"plane", resample.num_plane_fallbacks},
        {"closest_point", resample.num_closest_fallbacks}}},
      {"max_plane_offset", resample.max_plane_offset},
      {"max_sample_distance_non_fallback", max_sample_distance},
      {"mean_shift", resample.mean_shift},
      {"max_shift", resample.max_shift},
      {"colors_transferred", resample.colors_transferred}};
  j["analysis"] = {{"solver", analysis.solver},
                   {"seconds", analysis.seconds},
                   {"matrix_seconds", analysis.matrix_seconds},
                   {"level_seconds", analysis.level_seconds}};
  nlohmann::json lv = nlohmann::json::array();
  for (const LevelStats& s : levels) {
    nlohmann::json l;
    l["level"] = s.level;
    l["vertices"] = s.num_vertices;
    l["faces"] = s.num_faces;
    l["fit_rms_residual"] = s.fit_rms_residual;
    if (s.quality_measured) {
      l["control_quality"] = nlohmann::json::parse(s.control_quality.to_json());
      if (s.level == num_levels - 1)
        l["limit_quality"] = nlohmann::json::parse(s.limit_quality.to_json());
    }
    l["limit_error"] = error_json(s.limit, diagonal);
    if (s.limit_unfitted.measured)
      l["limit_error_unfitted"] = error_json(s.limit_unfitted, diagonal);
    lv.push_back(l);
  }
  j["levels"] = lv;
  j["finest_control_error"] = error_json(finest_control, diagonal);
  j["seconds"] = {{"base", base_seconds},
                  {"refine", refine_seconds},
                  {"query", query_seconds},
                  {"resample", resample_seconds},
                  {"analysis", analysis_seconds},
                  {"errors", error_seconds},
                  {"total", seconds}};
  j["warnings"] = warnings;
  j["notes"] = notes;
  return j.dump(2, ' ', false,
                nlohmann::json::error_handler_t::replace);  // names need not be UTF-8
}

namespace {

// convert() as a short driver over its named steps (issue 14): each step reads the input and the
// options, fills its part of the report and hands the next step what it needs.
class Converter {
 public:
  Converter(const domain::TriMesh& input, const ConvertOptions& options)
      : input_(input), options_(options), L_(options.num_levels) {}

  ConvertResult run(ConvertReport* report) {
    Timer total;
    options_.validate();
    if (input_.faces.empty()) throw InvalidInput("convert: the input mesh has no faces");
    describe_input();
    build_base();
    refine();
    resample_input();
    analyse();
    measure_levels();
    rep_.seconds = total.seconds();
    progress("convert", rep_.brief());
    if (report) *report = rep_;
    return std::move(result_);
  }

 private:
  void describe_input() {
    rep_.input_vertices = input_.num_vertices();
    rep_.input_faces = input_.num_faces();
    rep_.input_has_colors = input_.has_colors();
    rep_.diagonal = domain::bbox_diagonal(input_);
    rep_.num_levels = options_.num_levels;
  }

  // 1. Base domain.
  void build_base() {
    Timer t;
    rep_.resample_mode = to_string(options_.resample_mode);
    switch (options_.domain) {
      case BaseDomain::decompose:
        decomposed_base();
        break;
      case BaseDomain::simplify:
        simplified_base();
        break;
    }
    base_.colors.clear();
    if (options_.base_crease_angle > 0) {
      const CreaseTagReport tags = tag_base_creases(input_, options_.base_crease_angle, &base_);
      progress("convert", "base creases: " + tags.brief());
    }
    rep_.base_faces = base_.num_faces();
    rep_.base_vertices = base_.num_vertices();
    rep_.base_seconds = t.seconds();
  }

  void decomposed_base() {
    rep_.domain = "decompose";
    progress("convert", "base domain: decomposing " + std::to_string(input_.num_faces()) +
                            " faces (paper §3)");
    rep_.base_faces_requested = options_.base_faces;
    decomposed_ =
        decompose_base(input_, options_.decompose.get(), options_.creases, options_.base_faces);
    DecomposedBase& d = decomposed_;
    base_ = d.mesh;
    rep_.decomposition_brief = std::move(d.brief);
    rep_.decomposition_json = std::move(d.json);
    rep_.base_regions = d.num_regions;
    for (const auto& w : d.warnings) rep_.warnings.push_back("decompose: " + w);
  }

  void simplified_base() {
    rep_.domain = "simplify";
    domain::SimplifyOptions so = options_.simplify;
    so.target_faces = options_.base_faces > 0 ? options_.base_faces
                                              : automatic_base_faces(input_.num_faces(), L_);
    rep_.base_faces_requested = so.target_faces;
    // Simplification never adds faces: refuse a target whose hierarchy cannot fit, early.
    check_hierarchy_memory(std::min(so.target_faces, input_.num_faces()), L_, HierarchyUse::convert,
                           "convert", "lower --base-faces or --levels");
    progress("convert", "base domain: simplifying " + std::to_string(input_.num_faces()) +
                            " faces to " + std::to_string(so.target_faces));
    // QEM never collapses across the sharp curves: they stay chains of base crease edges.
    base_ = domain::simplify_mesh(domain::with_crease_tags(input_, sharp_features()), so,
                                  &rep_.simplify);
    for (const auto& w : rep_.simplify.warnings) rep_.warnings.push_back(w);
  }

  // 2. Refinement and the smooth domain K^{L-1}: limit positions and normals.
  void refine() {
    Timer t;
    progress("convert", "Loop refinement to level " + std::to_string(L_ - 1));
    LoopOptions lo;
    lo.num_levels = L_;
    check_hierarchy_memory(static_cast<std::uint64_t>(base_.num_faces()), L_, HierarchyUse::convert,
                           "convert", "lower --levels");
    refiner_ = std::make_shared<const LoopRefiner>(base_, lo);
    crease_base_positions_ = base_.positions;  // on the sharp curves, before any interpolation
    Eigen::MatrixX3d base_pos = to_matrix(base_.positions);
    if (options_.base_interpolation_iterations > 0) interpolate_base(base_pos);
    refiner_->limit(refiner_->refine_to(0, L_ - 1, base_pos), &lim_pos_, &lim_nrm_);
    rep_.refine_seconds = t.seconds();
  }

  // Moves the base vertices so that the level-0 limit surface interpolates them (interior
  // vertices: along their normals, tangentially at most the cap).
  void interpolate_base(Eigen::MatrixX3d& base_pos) {
    BaseInterpolationReport r;
    const BaseInterpolationOptions bo{options_.base_interpolation_iterations,
                                      options_.base_interpolation_tangent,
                                      options_.base_interpolation_tip};
    base_pos = multires::interpolate_base(*refiner_, base_, base_pos, bo, 1e-9 * rep_.diagonal, &r);
    if (!base_pos.allFinite()) throw ProcessingError("convert: base interpolation diverged");
    rep_.base_interpolation_residual = r.residual;
    rep_.base_interpolation_capped = r.capped;
    rep_.base_interpolation_tips = r.tips;
    rep_.base_interpolation_pulled_back = r.pulled_back;
    rep_.base_interpolation_turned = r.turned;
    if (bo.tangent_cap > 0)
      progress("convert",
               "base interpolation: " + std::to_string(r.capped) + " of " +
                   std::to_string(base_.num_vertices() - r.free) +
                   " capped interior vertices at the tangential cap, " + std::to_string(r.tips) +
                   " tips and " + std::to_string(r.free - r.tips) +
                   " boundary and crease vertices free, " + std::to_string(r.pulled_back) +
                   " pulled back, " + std::to_string(r.turned) + " faces turned");
    for (int v = 0; v < base_.num_vertices(); ++v)
      base_.positions[static_cast<size_t>(v)] = base_pos.row(v).transpose();
  }

  // 3. Resampling the input.
  void resample_input() {
    Timer t;
    query_ = std::make_unique<domain::SurfaceQuery>(input_);
    rep_.query_seconds = t.seconds();
    t = Timer();
    progress("convert", "resampling " + std::to_string(lim_pos_.rows()) + " samples");
    // The direct fits share their normal matrices and factorisations between the reshoot passes
    // and the final analysis (they depend on the refinement only).
    if (options_.analysis.solver == FitSolver::direct && !options_.analysis.robust)
      fitter_ = std::make_unique<DirectFitter>(*refiner_, options_.analysis);
    const bool param = options_.resample_mode == ResampleMode::param;
    // The p^-1 references also measure the finest order (and repair it), guided or not.
    if (!param && options_.domain == BaseDomain::decompose) build_guide();
    if (param)
      result_.samples = param_resample(input_, *refiner_, decomposed_, lim_pos_, rep_.diagonal,
                                       options_.resample.transfer_colors, &rep_.resample);
    else
      result_.samples =
          resample(input_, *query_, lim_pos_, lim_nrm_, options_.resample, &rep_.resample, guide());
    rep_.resample_first = rep_.resample;
    // Crease vertices' samples onto the input's feature edges (a ray lands beside a sharp edge).
    // The input's sharp curves as the domains found them (input tags included).
    features_ = options_.creases.enabled ? sharp_features().edges : input_.creases;
    if (options_.base_crease_angle > 0)
      for (const auto& e : sharp_edges(input_, options_.base_crease_angle)) features_.push_back(e);
    snap_samples();
    reshoot(param ? options_.param_reshoot_passes : options_.reshoot_passes);
    relax_and_repair();
    if (!features_.empty() && refiner_->has_creases()) {
      const SnapReport after_resampling = snap_;
      snap_samples();  // after relaxing and repairing, which move samples along the surface
      snap_.max_move = std::max(snap_.max_move, after_resampling.max_move);  // the last rays'
      progress("convert", snap_.brief());
      progress("convert", crease_limit_.brief());
    }
    if (has_reference_) {
      const OrderReport repaired = rep_.resample.order;
      rep_.resample.order = measure_order(input_, refiner_->faces(L_ - 1), result_.samples, guide_);
      rep_.resample.order.reordered_faces = repaired.reordered_faces;
      rep_.resample.order.moved_samples = repaired.moved_samples;
      progress("convert", rep_.resample.order.brief());
    }
    for (const auto& w : rep_.resample.warnings) rep_.warnings.push_back(w);
    rep_.resample_seconds = t.seconds();
  }

  // Shoots again from the limit surface of a coarse fit of the samples.
  void reshoot(int passes) {
    const int reshoot_level = std::min(options_.reshoot_level, L_ - 2);
    for (int pass = 0; pass < passes && reshoot_level >= 0; ++pass) {
      progress("convert", "reshooting from the limit surface of a level-" +
                              std::to_string(reshoot_level) + " fit");
      // Without the fold rounds: they make the cages fairer, but a fairer reshoot surface moves
      // the samples (measured: fandisk finest limit RMS +11 % with them).
      AnalysisOptions reshoot_options = options_.analysis;
      reshoot_options.fold_rounds = 0;
      reshoot_options.bending_rounds = 0;
      Eigen::MatrixX3d fit =
          fitter_ ? fitter_->fit(reshoot_level, result_.samples.positions, false)
                  : fit_level(*refiner_, reshoot_level, result_.samples.positions, reshoot_options);
      refiner_->limit(refiner_->refine_to(reshoot_level, L_ - 1, fit), &lim_pos_, &lim_nrm_);
      result_.samples =
          resample(input_, *query_, lim_pos_, lim_nrm_, options_.resample, &rep_.resample, guide());
      snap_samples();
    }
  }

  // The sample guide of a decomposition base: p^-1 of every sample's dyadic point and, as the
  // sheet patch's radius, guide_radius x the largest distance to a finest neighbour's p^-1 point.
  void build_guide() {
    if (!decomposed_.inverse ||
        static_cast<int>(decomposed_.face_uv.size()) != refiner_->num_faces(0))
      return;
    progress("convert", "sample guide: p^-1 of every sample's dyadic point");
    ResampleReport ref_report;
    const ResampleResult ref = param_resample(input_, *refiner_, decomposed_, lim_pos_,
                                              rep_.diagonal, false, &ref_report, &guide_.reference);
    const auto n = static_cast<size_t>(ref.positions.rows());
    std::vector<double> spacing(n, 0.0);
    for (const domain::Face& t : refiner_->faces(L_ - 1))
      for (int k = 0; k < 3; ++k) {
        const int a = t[static_cast<size_t>(k)], b = t[static_cast<size_t>((k + 1) % 3)];
        const double d = (ref.positions.row(a) - ref.positions.row(b)).norm();
        spacing[static_cast<size_t>(a)] = std::max(spacing[static_cast<size_t>(a)], d);
        spacing[static_cast<size_t>(b)] = std::max(spacing[static_cast<size_t>(b)], d);
      }
    guide_.radius.assign(n, 0.0);
    for (size_t s = 0; s < n; ++s)
      guide_.radius[s] = std::max(options_.guide_radius * spacing[s], 1e-9 * rep_.diagonal);
    guide_.shift_factor = options_.guide_shift;
    has_reference_ = true;
    guide_on_ = options_.guide_samples;
  }
  const SampleGuide* guide() const { return guide_on_ ? &guide_ : nullptr; }

  // The input's sharp curves (detected + tags), found once per conversion: the QEM base and the
  // crease-sample snapping both need them. QEM keeps the dangling curves too (fandisk's fading
  // creases: chains of crease edges ending in darts), which no decomposition region can follow.
  const domain::SharpFeatures& sharp_features() {
    if (!sharp_) {
      domain::CreaseOptions co = options_.creases;
      co.keep_dangling = options_.domain == BaseDomain::simplify;
      sharp_ = domain::find_sharp_features(input_, co);
    }
    return *sharp_;
  }

  void snap_samples() {
    snap_ =
        place_crease_samples(input_, features_, crease_base_positions_, refiner_->creases(L_ - 1),
                             refiner_->corners(L_ - 1), 0.05 * rep_.diagonal, &result_.samples);
    // ... and their limit there (the crease's B-spline would cut the corners of a curved one).
    if (snap_.snapped > 0)
      crease_limit_ = interpolate_crease_limit(refiner_->creases(L_ - 1), refiner_->corners(L_ - 1),
                                               refiner_->faces(L_ - 1), &result_.samples);
  }

  void relax_and_repair() {
    if (options_.relax.iterations > 0) {
      progress("convert", "relaxing the samples on the input (" +
                              std::to_string(options_.relax.iterations) + " iterations)");
      relax_samples(input_, *query_, refiner_->faces(L_ - 1), options_.relax, &result_.samples,
                    &rep_.relax);
    }
    if (options_.order_repair_steps > 0 && has_reference_) {
      reorder_samples(input_, *query_, refiner_->faces(L_ - 1), guide_, options_.order_repair_steps,
                      &result_.samples, &rep_.resample.order);
      progress("convert", "order repair: " + std::to_string(rep_.resample.order.reordered_faces) +
                              " reversed finest faces reordered");
    }
    if (options_.repair.iterations > 0) {
      // Crease samples stay: the snapping after the repair puts them back on their curves.
      std::vector<int> keep;
      if (!features_.empty() && refiner_->has_creases()) {
        for (const domain::CreaseEdge& e : refiner_->creases(L_ - 1))
          keep.insert(keep.end(), {e.v0, e.v1});
        for (const domain::CornerVertex& c : refiner_->corners(L_ - 1)) keep.push_back(c.v);
      }
      repair_folds(input_, *query_, refiner_->faces(L_ - 1), options_.repair, &result_.samples,
                   &rep_.repair, keep,
                   has_reference_ ? guide_.reference : std::vector<domain::SurfacePoint>{});
      progress("convert", rep_.repair.brief());
      if (rep_.repair.bad_faces_after > 0)
        rep_.warnings.push_back(rep_.repair.brief() +
                                ": some finest faces are still folded or collapsed");
    }
  }

  // 4. Analysis.
  void analyse() {
    Timer t;
    progress("convert", "analysis (" + std::string(options_.analysis.robust ? "robust " : "") +
                            "least-squares fit of " + std::to_string(L_ - 1) + " levels)");
    result_.hierarchy =
        build_hierarchy_from_samples(refiner_, base_, result_.samples.positions, options_.analysis,
                                     &rep_.analysis, fitter_.get());
    result_.hierarchy.colors = result_.samples.colors;
    for (const auto& w : rep_.analysis.warnings) rep_.warnings.push_back(w);
    rep_.analysis_seconds = t.seconds();
  }

  // 5. Level statistics and errors.
  void measure_levels() {
    Timer t;
    const Hierarchy& h = result_.hierarchy;
    for (int j = 0; j < L_; ++j) {
      LevelStats s;
      s.level = j;
      s.num_vertices = refiner_->num_vertices(j);
      s.num_faces = refiner_->num_faces(j);
      if (j < static_cast<int>(rep_.analysis.rms_residual.size()))
        s.fit_rms_residual = rep_.analysis.rms_residual[static_cast<size_t>(j)];
      rep_.levels.push_back(s);
    }
    if (options_.measure_quality) {
      progress("convert", "fold statistics of every level");
      for (int j = 0; j < L_; ++j)
        measure_level_quality(*refiner_, h, j, options_.quality,
                              &rep_.levels[static_cast<size_t>(j)]);
    }
    if (options_.level_errors != LevelErrors::none) {
      measure_level_errors();
      measure_sample_distance();
      judge_finest_error();
    }
    rep_.error_seconds = t.seconds();
  }

  void measure_level_errors() {
    const Hierarchy& h = result_.hierarchy;
    domain::CompareOptions co;
    co.samples_per_face = 0;
    co.min_samples = options_.error_samples;
    co.include_vertices = true;
    const int first = options_.level_errors == LevelErrors::all ? 0 : L_ - 1;
    for (int j = first; j < L_; ++j) {
      progress("convert", "error of level " + std::to_string(j));
      domain::TriMesh lim = level_limit_mesh(*refiner_, j, h.control[static_cast<size_t>(j)]);
      LevelStats& level = rep_.levels[static_cast<size_t>(j)];
      level.limit = to_level_error(domain::compare_meshes(input_, *query_, lim, co));
      if (options_.compare_unfitted && j < L_ - 1) {
        // Unfitted: level j keeps the samples at its own vertices (parents keep their indices).
        Eigen::MatrixX3d sub = h.finest().topRows(refiner_->num_vertices(j));
        domain::TriMesh lim_u = level_limit_mesh(*refiner_, j, sub);
        level.limit_unfitted = to_level_error(domain::compare_meshes(input_, *query_, lim_u, co));
      } else if (options_.compare_unfitted) {
        level.limit_unfitted = level.limit;
      }
    }
    if (options_.measure_finest_control) {
      const domain::TriMesh remesh = refiner_->mesh(L_ - 1, h.finest());
      rep_.finest_control = to_level_error(domain::compare_meshes(input_, *query_, remesh, co));
    }
  }

  // Independent check that the samples lie on the input (hits and guards; fallbacks may not).
  void measure_sample_distance() {
    const Hierarchy& h = result_.hierarchy;
    std::vector<domain::Vec3> pts;
    pts.reserve(static_cast<size_t>(h.finest().rows()));
    for (Eigen::Index i = 0; i < h.finest().rows(); ++i) {
      SampleKind k = result_.samples.kinds[static_cast<size_t>(i)];
      if (k != SampleKind::kPlaneFallback && k != SampleKind::kClosestFallback)
        pts.push_back(h.finest().row(i).transpose());
    }
    for (double d : query_->distances(pts))
      rep_.max_sample_distance = std::max(rep_.max_sample_distance, d);
  }

  // A finest level far from the input means the base left part of it out of reach of the
  // samples (seen with decomposition bases whose long faces span a concavity): say so.
  void judge_finest_error() {
    const LevelError& fin = rep_.levels.back().limit;
    const double percent = rep_.diagonal > 0 ? 100.0 * fin.hausdorff / rep_.diagonal : 0.0;
    if (fin.measured && percent > options_.warn_hausdorff_percent) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "the finest limit surface is %.2f %% of the diagonal from the input at worst "
                    "(Hausdorff; input -> remesh mean %.3f %%): the %s base leaves part of the "
                    "input out of reach",
                    percent, 100.0 * fin.mean_from_input / rep_.diagonal, rep_.domain.c_str());
      rep_.warnings.push_back(
          coded_warning("convert.far-from-input", buf,
                        rep_.domain == "simplify"
                            ? "Try more --levels or a larger --base-faces"
                            : "Compare with --domain simplify, or try a smaller --epsilon"));
    }
    if (fin.measured && percent <= options_.warn_hausdorff_percent) {
      // These explain a far result; this one is close, so they did not hurt it (issue 16).
      auto explains = [](const std::string& w) {
        const std::string c = warning_code(w);
        return c == "resample.wrong-sheet-guards" || c == "triangulate.folded-faces" ||
               c == "quantize.kmeans-cap";
      };
      auto keep = std::stable_partition(rep_.warnings.begin(), rep_.warnings.end(),
                                        [&](const std::string& w) { return !explains(w); });
      rep_.notes.assign(keep, rep_.warnings.end());
      rep_.warnings.erase(keep, rep_.warnings.end());
    }
  }

  const domain::TriMesh& input_;
  const ConvertOptions& options_;
  const int L_;
  ConvertReport rep_;
  domain::TriMesh base_;
  DecomposedBase decomposed_;
  std::shared_ptr<const LoopRefiner> refiner_;
  Eigen::MatrixX3d lim_pos_, lim_nrm_;
  std::unique_ptr<domain::SurfaceQuery> query_;
  std::unique_ptr<DirectFitter> fitter_;
  ConvertResult result_;
  SampleGuide guide_;  // build_guide(): the p^-1 references; a shooting guide when guide_on_
  bool has_reference_ = false;
  bool guide_on_ = false;
  std::vector<domain::CreaseEdge> features_;         // the input's sharp edges (tags and detected)
  std::vector<domain::Vec3> crease_base_positions_;  // the base as built (crease ends on curves)
  std::optional<domain::SharpFeatures> sharp_;       // sharp_features(), once computed
  SnapReport snap_;
  CreaseLimitReport crease_limit_;
};

}  // namespace

ConvertResult convert(const domain::TriMesh& input, const ConvertOptions& options,
                      ConvertReport* report) {
  return Converter(input, options).run(report);
}

}  // namespace semireg::multires
