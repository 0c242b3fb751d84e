// Paper §3: the decomposition pipeline, stage by stage, with reports, times and dumps.
#include "semireg/domain/decompose/decompose.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "decompose/crease_alignment.hpp"
#include "decompose/decompose_size.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/decompose/decompose_options.hpp"
#include "semireg/domain/decompose/flat_domain.hpp"
#include "semireg/domain/dump/decomposition_dumps.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/components.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/query/simplify.hpp"
#include "semireg/domain/query/surface_query.hpp"

namespace semireg::domain {

void DecomposeOptions::validate() const {
  // The user-facing options first, so a refusal names the option as typed (--clusters).
  validate_options(decompose_command_option_specs(), *this, "decompose");
  cut.validate();
  param.validate();
  image.validate();
  quantize.validate();
  zoom.validate();
  curves.validate();
  simplify.validate();
  triangulate.validate();
  base.validate();
  shape.validate();
  // Internal fields of the base-size search (the user-facing --base-faces is in the table).
  if (!(base_faces_tolerance > 0.0 && base_faces_tolerance < 1.0))
    throw InvalidOptions("decompose: base_faces_tolerance = " +
                         std::to_string(base_faces_tolerance) + ": must be in (0, 1)");
  if (base_faces_max_tries < 2 || base_faces_max_tries > 64)
    throw InvalidOptions("decompose: base_faces_max_tries = " +
                         std::to_string(base_faces_max_tries) + ": must be in [2, 64]");
  if (!(base_faces_min_epsilon > 0.0 && base_faces_min_epsilon < base_faces_max_epsilon &&
        base_faces_max_epsilon <= 50.0))
    throw InvalidOptions(
        "decompose: base_faces_min_epsilon = " + std::to_string(base_faces_min_epsilon) +
        ", base_faces_max_epsilon = " + std::to_string(base_faces_max_epsilon) +
        ": must satisfy 0 < min < max <= 50");
  creases.validate();
}

std::string DecomposeReport::brief() const {
  std::ostringstream s;
  if (num_components > 1)
    s << num_components << " components (" << num_components_as_is << " used as is), ";
  s << base.num_faces << " base faces, " << base.num_vertices << " vertices, "
    << quantize.num_regions << " regions, " << simplify.points_after << " curve points; " << seconds
    << " s (cut " << cut.seconds << ", param " << param.seconds << ", image " << image.seconds
    << ", quantize " << quantize.seconds << ", curves " << curves.seconds << ", simplify "
    << simplify.seconds << ", triangulate " << triangulate.seconds << ", base " << base.seconds
    << ", dumps " << dump_seconds << ")";
  if (base_faces_target > 0)
    s << "; base size " << base_faces_target << ": epsilon " << epsilon_used << " % after "
      << size_tries.size() << " tries (" << size_search_seconds << " s)";
  return s.str();
}

std::string DecomposeReport::to_json() const {
  using nlohmann::json;
  json j;
  j["stages"]["cut"] = {{"seconds", cut.seconds},
                        {"brief", cut.brief()},
                        {"num_seams", cut.num_seams},
                        {"cut_length", cut.cut_length}};
  j["stages"]["parameterize"] = {{"seconds", param.seconds},
                                 {"brief", param.brief()},
                                 {"method", to_string(param.method_used)},
                                 {"fell_back", param.fell_back},
                                 {"stretch_l2", param.stretch_l2},
                                 {"stretch_linf", param.stretch_linf},
                                 {"area_distortion", param.area_distortion}};
  j["stages"]["shape_image"] = {{"seconds", image.seconds},
                                {"brief", image.brief()},
                                {"width", image.width},
                                {"height", image.height}};
  j["stages"]["quantize"] = {{"seconds", quantize.seconds},
                             {"brief", quantize.brief()},
                             {"iterations", quantize.iterations},
                             {"num_regions", quantize.num_regions}};
  j["stages"]["edge_curves"] = {{"seconds", curves.seconds},
                                {"brief", curves.brief()},
                                {"num_nodes", curves.num_nodes},
                                {"num_region_curves", curves.num_region_curves}};
  j["stages"]["simplify_curves"] = {{"seconds", simplify.seconds},
                                    {"brief", simplify.brief()},
                                    {"points_before", simplify.points_before},
                                    {"points_after", simplify.points_after},
                                    {"num_conflict_refinements", simplify.num_conflict_refinements},
                                    {"num_rerouted_ends", simplify.num_rerouted_ends},
                                    {"num_collapsed_loops", simplify.num_collapsed_loops},
                                    {"max_error", simplify.max_error}};
  j["stages"]["triangulate"] = {{"seconds", triangulate.seconds},
                                {"brief", triangulate.brief()},
                                {"num_triangles", triangulate.num_triangles},
                                {"num_steiner", triangulate.num_steiner},
                                {"num_quality_steiner", triangulate.num_quality_steiner},
                                {"min_angle_deg", triangulate.min_angle_deg}};
  j["stages"]["base_mesh"] = {{"seconds", base.seconds}, {"brief", base.brief()}};
  j["stages"]["base_shape"] = {{"seconds", shape.seconds},
                               {"brief", shape.brief()},
                               {"min_angle_before", shape.min_angle_before},
                               {"min_angle_after", shape.min_angle_after},
                               {"angle_bins_deg", kAngleBinLower},
                               {"histogram_before", shape.histogram_before},
                               {"histogram_after", shape.histogram_after},
                               {"num_flips", shape.num_flips},
                               {"num_interior_moves", shape.num_interior_moves},
                               {"num_curve_moves", shape.num_curve_moves},
                               {"num_junction_moves", shape.num_junction_moves},
                               {"num_collapses", shape.num_collapses},
                               {"num_snaps", shape.num_snaps}};
  {
    json lenses = json::array();
    for (const ZoomLensInfo& l : zoom.lenses)
      lenses.push_back({{"num_faces", l.num_faces},
                        {"area_fraction", l.area_fraction},
                        {"uv_area_fraction", l.uv_area_fraction},
                        {"compression", l.compression},
                        {"num_loop_vertices", l.num_loop_vertices},
                        {"num_regions", l.num_regions},
                        {"num_lens_curves", l.num_lens_curves},
                        {"num_global_curves_attached", l.num_global_curves_attached},
                        {"num_loop_curves", l.num_loop_curves},
                        {"param", l.param_brief}});
    j["stages"]["zoom_lens"] = {{"seconds", zoom.seconds},
                                {"brief", zoom.brief()},
                                {"applied", zoom_applied},
                                {"median_ratio", zoom.median_ratio},
                                {"max_compression", zoom.max_compression},
                                {"num_masked_pixels", zoom.num_masked_pixels},
                                {"lenses", lenses}};
  }
  j["stages"]["creases"] = {{"brief", creases.brief()},
                            {"num_detected_edges", creases.num_detected_edges},
                            {"num_tagged_edges", creases.num_tagged_edges},
                            {"num_spur_edges", creases.num_spur_edges},
                            {"num_small_patch_edges", creases.num_small_patch_edges},
                            {"num_dangling_edges", creases.num_dangling_edges},
                            {"num_sharp_edges", creases.num_sharp_edges},
                            {"num_curves", creases.num_curves},
                            {"num_patches", creases.num_patches},
                            {"num_base_creases", creases.num_base_creases},
                            {"num_base_corners", creases.num_base_corners},
                            {"num_snapped", creases.num_snapped},
                            {"max_snap", creases.max_snap},
                            {"num_unsnapped", creases.num_unsnapped},
                            {"num_snap_flips", creases.num_snap_flips},
                            {"num_shortcut_edges", creases.num_shortcut_edges},
                            {"num_unaligned_edges", creases.num_unaligned_edges},
                            {"num_covered_edges", creases.num_covered_edges},
                            {"min_curve_coverage", creases.min_curve_coverage}};
  j["base"] = {{"num_vertices", base.num_vertices},
               {"num_faces", base.num_faces},
               {"euler_characteristic", base.euler_characteristic},
               {"num_boundary_loops", base.num_boundary_loops},
               {"min_angle_deg", base.min_angle_deg}};
  j["num_components"] = num_components;
  j["num_components_as_is"] = num_components_as_is;
  j["components"] = component_briefs;
  j["decompose_copy_faces"] = decompose_copy_faces;
  j["copy_seconds"] = copy_seconds;
  j["cut_augmentation"] = {{"accepted", num_cut_augmentations},
                           {"stretch_before", stretch_before_augmentation},
                           {"seconds", augmentation_seconds}};
  {
    json tries = json::array();
    for (const BaseSizeTry& t : size_tries)
      tries.push_back({{"epsilon_percent", t.epsilon_percent},
                       {"base_faces", t.base_faces},
                       {"failure", t.failure}});
    j["base_size"] = {{"target_faces", base_faces_target},
                      {"epsilon_percent", epsilon_used},
                      {"tries", tries},
                      {"seconds", size_search_seconds}};
  }
  j["dump_seconds"] = dump_seconds;
  j["dumped_files"] = dumped_files;
  j["seconds"] = seconds;
  j["warnings"] = warnings;
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";  // names need not be UTF-8
}

namespace {

// The edge-curve network in the form the simplification takes; region-curve points go
// through p^-1, every M1 vertex keeps its exact position.
std::vector<CurveToSimplify> curves_to_simplify(const CurveNetwork& net, const CutMesh& cut,
                                                const InverseMap& inverse) {
  std::vector<CurveToSimplify> out;
  out.reserve(net.curves.size());
  for (size_t c = 0; c < net.curves.size(); ++c) {
    const EdgeCurve& e = net.curves[c];
    CurveToSimplify s;
    s.uv = e.uv;
    s.from_node = e.from;
    s.to_node = e.to;
    s.region_left = e.regions[0];
    s.region_right = e.regions[1];
    s.seam = e.seam;
    if (e.kind == CurveKind::RegionBoundary && !e.cut_vertices.empty()) {
      // A zoom-lens loop piece: every point is an M1 vertex (exact 3D, shared by key).
      s.kind = SimplifyCurveKind::Region;
      if (e.cut_vertices.size() != e.uv.size())
        throw ProcessingError("decompose: lens curve " + std::to_string(c) +
                              " has a broken vertex chain");
      s.cut_vertex = e.cut_vertices;
      for (int v : e.cut_vertices) s.position.push_back(cut.mesh.positions.at(v));
    } else if (e.kind == CurveKind::RegionBoundary) {
      s.kind = SimplifyCurveKind::Region;
      s.cut_vertex.assign(e.uv.size(), -1);
      for (const Vec2& p : e.uv) s.position.push_back(inverse.locate(p).position);
      auto pin = [&](int node, size_t i) {
        if (node < 0) return;
        int v = net.nodes.at(node).cut_vertex;
        if (v < 0) return;
        s.cut_vertex[i] = v;
        s.position[i] = cut.mesh.positions.at(v);
        s.uv[i] = inverse.uv_of_vertex(v);
      };
      pin(e.from, 0);
      pin(e.to, e.uv.size() - 1);
    } else {
      s.kind =
          e.kind == CurveKind::Seam ? SimplifyCurveKind::Seam : SimplifyCurveKind::DomainBoundary;
      if (e.cut_vertices.size() != e.uv.size())
        throw ProcessingError("decompose: boundary curve " + std::to_string(c) +
                              " has no M1 vertex chain");
      s.cut_vertex = e.cut_vertices;
      for (int v : e.cut_vertices) s.position.push_back(cut.mesh.positions.at(v));
    }
    out.push_back(std::move(s));
  }
  return out;
}

// p^-1 of a flat domain onto the (component's) input faces.
InverseParameterization input_inverse(const FlatDomain& domain) {
  return [inverse = domain.inverse, input_face = domain.cut.input_face](const Vec2& uv) {
    SurfacePoint s = inverse.locate(uv);
    s.face = input_face.at(static_cast<size_t>(s.face));
    return s;
  };
}

CreaseReport sum_crease_reports(const std::vector<DecomposeReport>& reps) {
  CreaseReport s;
  for (const DecomposeReport& r : reps) {
    const CreaseReport& c = r.creases;
    s.num_detected_edges += c.num_detected_edges;
    s.num_tagged_edges += c.num_tagged_edges;
    s.num_ignored_tags += c.num_ignored_tags;
    s.num_spur_edges += c.num_spur_edges;
    s.num_small_patch_edges += c.num_small_patch_edges;
    s.num_dangling_edges += c.num_dangling_edges;
    s.num_sharp_edges += c.num_sharp_edges;
    s.num_curves += c.num_curves;
    s.num_patches += c.num_patches;
    s.num_base_creases += c.num_base_creases;
    s.num_base_corners += c.num_base_corners;
    s.num_snapped += c.num_snapped;
    s.max_snap = std::max(s.max_snap, c.max_snap);
    s.num_unsnapped += c.num_unsnapped;
    s.num_snap_flips += c.num_snap_flips;
    s.num_shortcut_edges += c.num_shortcut_edges;
    s.num_unaligned_edges += c.num_unaligned_edges;
    if (c.num_covered_edges >= 0) {  // measured where the component has sharp edges
      s.num_covered_edges = std::max(s.num_covered_edges, 0) + c.num_covered_edges;
      s.min_curve_coverage = s.min_curve_coverage < 0.0
                                 ? c.min_curve_coverage
                                 : std::min(s.min_curve_coverage, c.min_curve_coverage);
    }
  }
  return s;
}

void add_warnings(DecomposeReport& rep, const std::string& stage,
                  const std::vector<std::string>& ws) {
  for (const auto& w : ws) rep.warnings.push_back(stage + ": " + w);
}

// A component too small to decompose is its own base mesh: it is still cut and flattened (so
// every face has a parametric triangle and p^-1 exists), but not quantized or simplified.
BaseMesh component_as_is(const TriMesh& input, const DecomposeOptions& options,
                         DecomposeReport& rep, InverseParameterization* inverse_out) {
  Timer total;
  CutMesh cut = cut_to_disk(input, options.cut, &rep.cut);
  Parameterization param = parameterize(cut, options.param, &rep.param);
  BaseMesh base;
  base.mesh = with_crease_tags(input, find_sharp_features(input, options.creases, &rep.creases));
  rep.creases.num_base_creases = static_cast<int>(base.mesh.creases.size());
  rep.creases.num_base_corners = static_cast<int>(base.mesh.corners.size());
  base.input_vertex.resize(input.num_vertices());
  for (int v = 0; v < input.num_vertices(); ++v) base.input_vertex[v] = v;
  base.face_region.assign(input.num_faces(), -1);
  base.face_uv.resize(input.num_faces());
  for (int f = 0; f < cut.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) base.face_uv[cut.input_face[f]][k] = param.uv[cut.mesh.faces[f][k]];
  if (inverse_out)
    *inverse_out =
        input_inverse(FlatDomain(std::move(cut), std::move(param), bbox_diagonal(input)));
  const Topology t = analyze_topology(base.mesh);
  rep.base.num_vertices = t.num_vertices;
  rep.base.num_faces = t.num_faces;
  rep.base.euler_characteristic = t.euler_characteristic;
  rep.base.num_boundary_loops = t.num_boundary_loops;
  rep.base.min_angle_deg = 180.0;
  for (const Face& f : base.mesh.faces)
    rep.base.min_angle_deg =
        std::min(rep.base.min_angle_deg,
                 min_triangle_angle_deg(base.mesh.positions[f[0]], base.mesh.positions[f[1]],
                                        base.mesh.positions[f[2]]));
  // Not shaped (its faces are the input's): the report says so with equal angles.
  rep.shape.min_angle_before = rep.shape.min_angle_after = rep.base.min_angle_deg;
  rep.shape.histogram_before = rep.shape.histogram_after = min_angle_histogram(base.mesh);
  rep.seconds = total.seconds();
  return base;
}

// Every observer of one component's run: the dump writer (options.dump_dir) and the caller's.
class ComponentObservers : public DecomposeObserver {
 public:
  ComponentObservers(const DecomposeOptions& options, const TriMesh& input) {
    if (!options.dump_dir.empty()) {
      dumps_ = std::make_unique<DumpWriter>(options.dump_dir, input);
      all_.push_back(dumps_.get());
    }
    if (options.observer) all_.push_back(options.observer);
  }
  void flattened(const FlatDomain& d) override {
    for (auto* o : all_) o->flattened(d);
  }
  void shape_image(const ShapeImage& i) override {
    for (auto* o : all_) o->shape_image(i);
  }
  void regions(const FlatDomain& d, const RegionMap& r) override {
    for (auto* o : all_) o->regions(d, r);
  }
  void zoom_lens(const ShapeImage& i, const ZoomLensResult& z) override {
    for (auto* o : all_) o->zoom_lens(i, z);
  }
  void curves(const FlatDomain& d, const ShapeImage& i, const RegionMap& r,
              const CurveNetwork& n) override {
    for (auto* o : all_) o->curves(d, i, r, n);
  }
  void triangulation(const PlanarTriangulation& t) override {
    for (auto* o : all_) o->triangulation(t);
  }
  void base_mesh(const BaseMesh& b) override {
    for (auto* o : all_) o->base_mesh(b);
  }
  //! The dump writer's files and time into the report.
  void report(DecomposeReport& rep) const {
    if (!dumps_) return;
    rep.dumped_files = dumps_->files();
    rep.dump_seconds = dumps_->seconds();
  }

 private:
  std::unique_ptr<DumpWriter> dumps_;
  std::vector<DecomposeObserver*> all_;
};

// The worst-stretched face with a vertex off the cut: that input vertex (-1 if none).
int worst_stretched_vertex(const CutMesh& cut, const Parameterization& param) {
  const std::vector<double> s = face_stretch(cut.mesh, param.uv);
  std::vector<char> on_boundary(cut.mesh.num_vertices(), 0);
  for (int b : cut.boundary) on_boundary[b] = 1;
  int from = -1;
  double worst = -1.0;
  for (int f = 0; f < cut.mesh.num_faces(); ++f) {
    if (!(s[f] > worst)) continue;
    for (int v : cut.mesh.faces[f])
      if (!on_boundary[v]) {
        from = cut.input_vertex[v];
        worst = s[f];
        break;
      }
  }
  return from;
}

// Cut augmentation: a slit from the worst-stretched vertex to the cut, while L2 improves.
void augment_cut_while_better(const TriMesh& input, const DecomposeOptions& options,
                              DecomposeReport& rep, CutMesh& cut, Parameterization& param) {
  Timer t_aug;
  for (int it = 0; it < options.augment_cut_iterations; ++it) {
    const int from = worst_stretched_vertex(cut, param);
    if (from < 0) break;
    CutMesh next;
    Parameterization next_param;
    ParameterizeReport next_rep;
    try {
      next = augment_cut(input, cut, from);
      next_param = parameterize(next, options.param, &next_rep);
    } catch (const Error& e) {
      rep.warnings.push_back(coded_warning(
          "decompose.augment-stopped",
          std::string("cut augmentation stopped (") + e.what() +
              "): the cut found so far is used, the flattening may stay more stretched",
          "Try a smaller --augment-cut"));
      break;
    }
    if (!(next_rep.stretch_l2 < rep.param.stretch_l2)) break;
    cut = std::move(next);
    param = std::move(next_param);
    rep.param = next_rep;
    ++rep.num_cut_augmentations;
    progress("decompose", "cut augmentation " + std::to_string(rep.num_cut_augmentations) +
                              ": L2 stretch " + std::to_string(rep.param.stretch_l2));
  }
  rep.cut.num_seams = static_cast<int>(cut.seams.size());
  rep.cut.num_cut_vertices = cut.mesh.num_vertices();
  rep.cut.num_boundary_vertices = static_cast<int>(cut.boundary.size());
  rep.augmentation_seconds = t_aug.seconds();
}

// Stages 1-2 (+ the cut augmentation): the flat domain.
FlatDomain flatten_component(const TriMesh& input, const DecomposeOptions& options,
                             DecomposeReport& rep) {
  progress("decompose", "cut");
  CutMesh cut = cut_to_disk(input, options.cut, &rep.cut);
  add_warnings(rep, "cut", rep.cut.warnings);

  progress("decompose", "parameterize");
  Parameterization param = parameterize(cut, options.param, &rep.param);
  add_warnings(rep, "parameterize", rep.param.warnings);
  rep.stretch_before_augmentation = rep.param.stretch_l2;
  if (options.augment_cut_iterations > 0) augment_cut_while_better(input, options, rep, cut, param);
  return FlatDomain(std::move(cut), std::move(param), bbox_diagonal(input));
}

// Stages 6-7 on one curve network.
PlanarTriangulation simplify_and_triangulate(const FlatDomain& domain, const CurveNetwork& net,
                                             const RegionMap& reg, const DecomposeOptions& options,
                                             DecomposeReport& rep) {
  progress("decompose", "simplify curves");
  SimplifiedNetwork simplified =
      simplify_curves(curves_to_simplify(net, domain.cut, domain.inverse), domain.cut,
                      domain.diagonal, options.simplify, &rep.simplify);
  progress("simplify_curves", rep.simplify.brief());
  progress("decompose", "triangulate");
  PlanarTriangulation t = triangulate(simplified, domain.cut, domain.param.uv, reg.face_region,
                                      reg.num_regions, options.triangulate, &rep.triangulate);
  progress("triangulate", rep.triangulate.brief());
  return t;
}

// Stages 6-7 on the merged curves when the lens applied, else (or when those fail) the plain ones.
PlanarTriangulation triangulate_curves(const FlatDomain& domain, const DecomposeOptions& options,
                                       DecomposeReport& rep, FlatDecomposition& flat) {
  if (!flat.zoom.applied)
    return simplify_and_triangulate(domain, flat.network, flat.regions, options, rep);
  try {
    PlanarTriangulation t =
        simplify_and_triangulate(domain, flat.zoom.network, flat.zoom.regions, options, rep);
    rep.zoom_applied = true;
    return t;
  } catch (const InvalidOptions&) {
    throw;
  } catch (const Error& e) {
    // The merged curves could not be simplified or triangulated (e.g. a lens curve crossing
    // the loop after mapping; simplify_curves reports a malformed curve as InvalidInput): the
    // base is still built, without the lens, and says so.
    rep.warnings.push_back(
        coded_warning("zoom.not-applied",
                      std::string("zoom_lens: not applied, the merged curves failed (") + e.what() +
                          "): compressed parts get no regions of their own",
                      "Compare with --zoom-lens 0"));
  }
  drop_zoom_lens(domain, options, rep, flat);
  return simplify_and_triangulate(domain, flat.network, flat.regions, options, rep);
}

// Stage 8b: flips and on-surface moves for better 3D angles (issue 12), through p^-1.
void improve_shape(const FlatDomain& domain, const CurveNetwork& curves,
                   const DecomposeOptions& options, DecomposeReport& rep, BaseMesh& base) {
  if (options.shape.target_angle_deg <= 0.0) {
    rep.shape.min_angle_before = rep.shape.min_angle_after = rep.base.min_angle_deg;
    rep.shape.histogram_before = rep.shape.histogram_after = min_angle_histogram(base.mesh);
    return;
  }
  progress("decompose", "base shape");
  const InverseMap& inverse = domain.inverse;
  const double tolerance = options.simplify.epsilon_percent * domain.diagonal / 100.0;
  improve_base_shape(
      base, [&inverse](const Vec2& uv) { return inverse.locate(uv).position; }, curves, tolerance,
      options.shape, &rep.shape);
  rep.base.min_angle_deg = rep.shape.min_angle_after;
  rep.base.num_vertices = base.mesh.num_vertices();  // collapses remove vertices and faces
  rep.base.num_faces = base.mesh.num_faces();
  progress("base_shape", rep.shape.brief());
}

// The base along the sharp curves: vertices between patches snapped onto them (within the
// curve tolerance), the edges there tagged as creases.
void align_with_creases(const TriMesh& input, const FlatDomain& domain,
                        const FlatDecomposition& flat, const SharpFeatures& sharp,
                        const DecomposeOptions& options, DecomposeReport& rep, BaseMesh& base) {
  if (domain.input_patch.empty()) {
    rep.creases.num_unaligned_edges = rep.creases.num_sharp_edges;
    if (!sharp.empty())
      rep.warnings.push_back(coded_warning(
          "creases.unaligned",
          "creases: " + std::to_string(rep.creases.num_sharp_edges) +
              " sharp edges separate no parts of the surface: no base edge follows them",
          "Lower --crease-angle to find the curves that close them, or --creases none"));
    return;
  }
  // A region-curve vertex between two patches lies on their sharp curve up to the image's
  // accuracy (a few pixels, more where nodes merged): it may move up to 3 epsilon.
  const double tolerance = 3.0 * options.simplify.epsilon_percent / 100.0 * domain.diagonal;
  detail::align_base_to_creases(base, input, domain.cut, domain.param.uv, sharp, domain.input_patch,
                                flat.curve_regions().face_region, tolerance,
                                options.base.min_angle_deg, rep.creases);
  rep.creases.num_unaligned_edges = detail::count_unaligned_edges(input, sharp, domain.input_patch);
  if (rep.creases.num_unsnapped > 0)
    rep.warnings.push_back(coded_warning(
        "creases.unsnapped",
        "creases: " + std::to_string(rep.creases.num_unsnapped) +
            " base vertices between two sharp-curve patches are farther than the curve "
            "tolerance from a sharp curve: their edges are not creases",
        "Try a larger --image-size"));
  progress("creases", rep.creases.brief());
}

// How much of the sharp curves the final base's creases cover, within 1.5 epsilon (the chord
// tolerance: base crease edges are chords between vertices on the curve, within epsilon of the
// traced region curve, itself a few pixels off the sharp curve).
void measure_crease_coverage(const TriMesh& input, const SharpFeatures& sharp,
                             const DecomposeOptions& options, double diagonal, const BaseMesh& base,
                             CreaseReport& rep) {
  if (sharp.empty()) return;
  const CreaseCoverage cover = crease_coverage(
      input, sharp, base.mesh, 1.5 * options.simplify.epsilon_percent / 100.0 * diagonal);
  rep.num_covered_edges = cover.num_covered;
  rep.min_curve_coverage = cover.min_curve_share;
  progress("creases", "sharp edges on a base crease: " + std::to_string(cover.num_covered) +
                          " of " + std::to_string(cover.num_edges) + ", " +
                          std::to_string(cover.num_uncovered_curves) + " curves not followed");
}

// Stage 8 with the sharp curves' region boundaries kept by the base's angle repair; when the
// repair cannot reach the smallest angle without touching them, the plain repair (which may
// flip or collapse them away: those curves then get no creases), said so.
BaseMesh build_base_keeping_curves(const FlatDomain& domain, const FlatDecomposition& flat,
                                   const PlanarTriangulation& tri, const TriMesh& input,
                                   const DecomposeOptions& options, DecomposeReport& rep) {
  if (domain.input_patch.empty())
    return build_base_mesh(tri, domain.cut, input, options.base, &rep.base);
  const std::vector<std::array<int, 2>> kept = detail::sharp_constraint_edges(
      tri, domain.cut, flat.curve_regions().face_region, domain.input_patch);
  try {
    return build_base_mesh(tri, domain.cut, input, options.base, &rep.base, kept);
  } catch (const ProcessingError& e) {
    rep.warnings.push_back(coded_warning(
        "creases.curves-repaired",
        std::string("creases: the base's angle repair could not keep every sharp curve (") +
            e.what() + "): it was repaired without keeping them, so some may get no creases",
        "Try a smaller --epsilon or a larger --image-size"));
    return build_base_mesh(tri, domain.cut, input, options.base, &rep.base);
  }
}

// The §3 pipeline on one connected component.
BaseMesh decompose_component_with(const TriMesh& input, const DecomposeOptions& options,
                                  const SharpFeatures& sharp, DecomposeReport& rep,
                                  InverseParameterization* inverse_out) {
  Timer total;
  ComponentObservers observers(options, input);
  FlatDomain domain = flatten_component(input, options, rep);
  if (!sharp.empty() && rep.creases.num_patches > 1)
    domain.input_patch = face_patches(input, sharp);
  observers.flattened(domain);
  if (inverse_out) *inverse_out = input_inverse(domain);

  FlatDecomposition flat = decompose_flat(domain, options, rep, &observers);
  const PlanarTriangulation tri = triangulate_curves(domain, options, rep, flat);
  observers.curves(domain, flat.image, flat.curve_regions(), flat.curves());
  add_warnings(rep, "edge_curves", rep.curves.warnings);
  add_warnings(rep, "simplify_curves", rep.simplify.warnings);
  add_warnings(rep, "triangulate", rep.triangulate.warnings);
  observers.triangulation(tri);

  progress("decompose", "base mesh");
  BaseMesh base = build_base_keeping_curves(domain, flat, tri, input, options, rep);
  add_warnings(rep, "base_mesh", rep.base.warnings);
  align_with_creases(input, domain, flat, sharp, options, rep, base);
  improve_shape(domain, flat.curves(), options, rep, base);
  measure_crease_coverage(input, sharp, options, domain.diagonal, base, rep.creases);
  observers.base_mesh(base);

  observers.report(rep);
  rep.seconds = total.seconds();
  return base;
}

// The component along its sharp curves; when the split regions cannot be simplified or
// triangulated (their curves crowd near a seam), the plain decomposition with a warning.
BaseMesh decompose_component(const TriMesh& input, const DecomposeOptions& options,
                             DecomposeReport& rep, InverseParameterization* inverse_out) {
  CreaseReport found;
  const SharpFeatures sharp = find_sharp_features(input, options.creases, &found);
  rep.creases = found;
  add_warnings(rep, "creases", found.warnings);
  if (sharp.empty() || found.num_patches < 2)
    return decompose_component_with(input, options, sharp, rep, inverse_out);
  const std::vector<std::string> warnings = rep.warnings;
  try {
    return decompose_component_with(input, options, sharp, rep, inverse_out);
  } catch (const InvalidOptions&) {
    throw;
  } catch (const Error& e) {
    rep = DecomposeReport{};
    rep.warnings = warnings;
    rep.warnings.push_back(coded_warning(
        "creases.not-aligned",
        std::string("creases: the regions split along the sharp curves failed (") + e.what() +
            "): the base is decomposed without following them and carries no creases",
        "Try another --crease-angle or --image-size, or --domain simplify"));
    found.num_unaligned_edges = found.num_sharp_edges;
    found.num_covered_edges = 0;  // the plain base carries no creases
    found.min_curve_coverage = 0.0;
    rep.creases = found;
    return decompose_component_with(input, options, SharpFeatures{}, rep, inverse_out);
  }
}

// §5: decompose a QEM-simplified copy of a large component (options.decompose_faces).
BaseMesh decompose_maybe_on_copy(const TriMesh& input, const DecomposeOptions& options,
                                 DecomposeReport& rep, InverseParameterization* inverse_out) {
  if (options.decompose_faces <= 0 || input.num_faces() <= options.decompose_faces)
    return decompose_component(input, options, rep, inverse_out);
  Timer t_copy;
  progress("decompose", "simplifying " + std::to_string(input.num_faces()) + " faces to about " +
                            std::to_string(options.decompose_faces) + " for the decomposition");
  SimplifyOptions so;
  so.target_faces = options.decompose_faces;
  SimplifyReport srep;
  const TriMesh copy = simplify_mesh(input, so, &srep);
  double copy_seconds = t_copy.seconds();
  InverseParameterization on_copy;
  BaseMesh base = decompose_component(copy, options, rep, inverse_out ? &on_copy : nullptr);
  Timer t_proj;
  rep.decompose_copy_faces = copy.num_faces();
  for (const auto& w : srep.warnings) rep.warnings.push_back("simplified copy: " + w);
  // Copy vertices sit at input vertex positions (halfedge collapses move no vertex).
  std::map<std::array<double, 3>, int> by_position;
  for (int v = 0; v < input.num_vertices(); ++v)
    by_position.emplace(std::array<double, 3>{input.positions[v].x(), input.positions[v].y(),
                                              input.positions[v].z()},
                        v);
  // Closest points on the input (one Embree scene, shared by the inverse below).
  const auto query = std::make_shared<const SurfaceQuery>(input);
  for (size_t v = 0; v < base.input_vertex.size(); ++v) {
    int& iv = base.input_vertex[v];
    if (iv >= 0) {
      const Vec3& p = copy.positions[iv];
      const auto it = by_position.find({p.x(), p.y(), p.z()});
      iv = it == by_position.end() ? -1 : it->second;
    }
    if (iv < 0) {  // a region-curve point on the copy: onto the input
      base.mesh.positions[v] = query->closest_point(base.mesh.positions[v]).position;
    }
  }
  if (inverse_out)
    *inverse_out = [on_copy = std::move(on_copy), query](const Vec2& uv) {
      const SurfacePoint c = on_copy(uv);
      SurfacePoint p = query->closest_point(c.position);
      p.on_boundary_map = c.on_boundary_map;
      return p;
    };
  copy_seconds += t_proj.seconds();
  rep.copy_seconds = copy_seconds;
  rep.seconds += copy_seconds;
  return base;
}

}  // namespace

BaseMesh decompose(const TriMesh& input, const DecomposeOptions& options, DecomposeReport* report,
                   InverseParameterization* inverse_out) {
  Timer total;
  options.validate();
  if (options.base_faces > 0) return detail::decompose_to_size(input, options, report, inverse_out);
  const Topology topo = analyze_topology(input);
  if (topo.num_faces == 0) throw ProcessingError("decompose: the input has no faces");
  if (!topo.is_manifold() || !topo.oriented)
    throw ProcessingError("decompose: the input must be an oriented 2-manifold (" +
                          std::to_string(topo.num_nonmanifold_edges) + " non-manifold edges, " +
                          std::to_string(topo.num_nonmanifold_vertices) + " non-manifold vertices" +
                          (topo.oriented ? "" : ", not consistently oriented") + ")");
  std::vector<Component> components = split_components(input);
  const int nc = static_cast<int>(components.size());
  DecomposeReport rep;
  rep.num_components = nc;
  std::vector<BaseMesh> bases(nc);
  std::vector<InverseParameterization> inverses(inverse_out ? nc : 0);
  size_t largest = 0;
  for (int c = 0; c < nc; ++c)
    if (components[c].mesh.num_faces() > components[largest].mesh.num_faces()) largest = c;
  std::vector<DecomposeReport> reps(nc);
  for (int c = 0; c < nc; ++c) {
    const TriMesh& mesh = components[c].mesh;
    DecomposeOptions o = options;
    if (nc > 1 && !o.dump_dir.empty())
      o.dump_dir =
          (std::filesystem::path(options.dump_dir) / ("component_" + std::to_string(c))).string();
    InverseParameterization* inv = inverse_out ? &inverses[c] : nullptr;
    const std::string name = nc > 1 ? "component " + std::to_string(c) + ": " : std::string();
    if (nc > 1)
      progress("decompose", "component " + std::to_string(c) + " of " + std::to_string(nc) + " (" +
                                std::to_string(mesh.num_faces()) + " faces)");
    if (mesh.num_faces() < options.min_component_faces) {
      bases[c] = component_as_is(mesh, o, reps[c], inv);
      ++rep.num_components_as_is;
      reps[c].warnings.push_back(coded_warning(
          "decompose.component-as-is",
          "component has " + std::to_string(mesh.num_faces()) + " < " +
              std::to_string(options.min_component_faces) +
              " faces: used as is (its own base mesh, so its levels subdivide its input faces)",
          "Lower --min-component-faces to decompose it"));
    } else {
      bases[c] = decompose_maybe_on_copy(mesh, o, reps[c], inv);
    }
    for (const auto& w : reps[c].warnings) rep.warnings.push_back(name + w);
    rep.component_briefs.push_back(name + std::to_string(mesh.num_faces()) + " faces -> " +
                                   std::to_string(bases[c].mesh.num_faces()) + " base faces");
  }
  // The stage reports are those of the largest component; times add up.
  {
    std::vector<std::string> warnings = std::move(rep.warnings);
    std::vector<std::string> briefs = std::move(rep.component_briefs);
    const int as_is = rep.num_components_as_is;
    DecomposeReport& big = reps[largest];
    double dump_seconds = 0.0;
    std::vector<std::string> dumped;
    for (const auto& r : reps) {
      dump_seconds += r.dump_seconds;
      dumped.insert(dumped.end(), r.dumped_files.begin(), r.dumped_files.end());
    }
    rep = std::move(big);
    rep.warnings = std::move(warnings);
    rep.component_briefs = std::move(briefs);
    rep.num_components = nc;
    rep.num_components_as_is = as_is;
    rep.dump_seconds = dump_seconds;
    rep.dumped_files = std::move(dumped);
    double copy_seconds = 0.0;
    for (const auto& r : reps) copy_seconds += r.copy_seconds;
    rep.copy_seconds = copy_seconds;
    rep.creases = sum_crease_reports(reps);
  }

  BaseMesh base;
  if (nc == 1) {
    base = std::move(bases[0]);
    for (int& v : base.input_vertex)
      if (v >= 0) v = components[0].vertex_map[v];
    base.face_component.assign(base.mesh.num_faces(), 0);
    if (inverse_out) *inverse_out = std::move(inverses[0]);
  } else {
    // Merge: vertices and faces in component order; regions renumbered to be unique; the
    // parametric triangles of component c shifted by (component_uv_offset * c, 0).
    std::vector<TriMesh> meshes;
    meshes.reserve(bases.size());
    for (const BaseMesh& b : bases) meshes.push_back(b.mesh);
    base.mesh = merge_components(meshes);  // carries each base's crease tags
    int region_offset = 0;
    for (int c = 0; c < nc; ++c) {
      const BaseMesh& b = bases[c];
      for (int v : b.input_vertex)
        base.input_vertex.push_back(v >= 0 ? components[c].vertex_map[v] : -1);
      int num_regions = 0;
      for (int r : b.face_region) {
        base.face_region.push_back(r >= 0 ? r + region_offset : -1);
        num_regions = std::max(num_regions, r + 1);
      }
      region_offset += num_regions;
      const Vec2 shift(component_uv_offset * c, 0.0);
      for (const auto& t : b.face_uv)
        base.face_uv.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
      base.face_component.insert(base.face_component.end(), b.mesh.num_faces(), c);
    }
    if (inverse_out) {
      std::vector<std::vector<int>> face_maps;
      face_maps.reserve(components.size());
      for (const Component& comp : components) face_maps.push_back(comp.face_map);
      *inverse_out = [inverses = std::move(inverses),
                      face_maps = std::move(face_maps)](const Vec2& uv) {
        const int n = static_cast<int>(inverses.size());
        const int c = std::clamp(uv_component(uv), 0, n - 1);
        SurfacePoint p = inverses[c](uv - Vec2(component_uv_offset * c, 0.0));
        p.face = face_maps[c].at(static_cast<size_t>(p.face));
        return p;
      };
    }
  }
  // The result must have the input's topology (each component's base was checked on its own).
  const Topology bt = analyze_topology(base.mesh);
  if (bt.num_components != topo.num_components ||
      bt.euler_characteristic != topo.euler_characteristic ||
      bt.num_boundary_loops != topo.num_boundary_loops || !bt.is_manifold())
    throw ProcessingError(
        "decompose: the merged base mesh has " + std::to_string(bt.num_components) +
        " components, Euler characteristic " + std::to_string(bt.euler_characteristic) + " and " +
        std::to_string(bt.num_boundary_loops) + " boundary loops; the input " +
        std::to_string(topo.num_components) + ", " + std::to_string(topo.euler_characteristic) +
        " and " + std::to_string(topo.num_boundary_loops));
  rep.base.num_vertices = bt.num_vertices;
  rep.base.num_faces = bt.num_faces;
  rep.base.euler_characteristic = bt.euler_characteristic;
  rep.base.num_boundary_loops = bt.num_boundary_loops;
  if (nc > 1) {
    rep.base.min_angle_deg = 180.0;
    for (const Face& f : base.mesh.faces)
      rep.base.min_angle_deg =
          std::min(rep.base.min_angle_deg,
                   min_triangle_angle_deg(base.mesh.positions[f[0]], base.mesh.positions[f[1]],
                                          base.mesh.positions[f[2]]));
  }
  rep.seconds = total.seconds();
  progress("decompose", rep.brief());
  if (report) *report = std::move(rep);
  return base;
}

}  // namespace semireg::domain
