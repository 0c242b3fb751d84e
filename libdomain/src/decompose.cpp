// Paper §3: the decomposition pipeline, stage by stage, with reports, times and dumps.
#include "semireg/domain/decompose.hpp"

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "semireg/domain/decomposition_dumps.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/mesh_io.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/topology.hpp"

namespace semireg::domain {

void DecomposeOptions::validate() const {
  cut.validate();
  param.validate();
  image.validate();
  quantize.validate();
  curves.validate();
  simplify.validate();
  triangulate.validate();
  base.validate();
}

std::string DecomposeReport::brief() const {
  std::ostringstream s;
  s << base.num_faces << " base faces, " << base.num_vertices << " vertices, "
    << quantize.num_regions << " regions, " << simplify.points_after << " curve points; "
    << seconds << " s (cut " << cut.seconds << ", param " << param.seconds << ", image "
    << image.seconds << ", quantize " << quantize.seconds << ", curves " << curves.seconds
    << ", simplify " << simplify.seconds << ", triangulate " << triangulate.seconds << ", base "
    << base.seconds << ", dumps " << dump_seconds << ")";
  return s.str();
}

std::string DecomposeReport::to_json() const {
  using nlohmann::json;
  json j;
  j["stages"]["cut"] = {{"seconds", cut.seconds}, {"brief", cut.brief()},
                        {"num_seams", cut.num_seams}, {"cut_length", cut.cut_length}};
  j["stages"]["parameterize"] = {{"seconds", param.seconds}, {"brief", param.brief()},
                                 {"method", to_string(param.method_used)},
                                 {"fell_back", param.fell_back},
                                 {"stretch_l2", param.stretch_l2},
                                 {"stretch_linf", param.stretch_linf},
                                 {"area_distortion", param.area_distortion}};
  j["stages"]["shape_image"] = {{"seconds", image.seconds}, {"brief", image.brief()},
                                {"width", image.width}, {"height", image.height}};
  j["stages"]["quantize"] = {{"seconds", quantize.seconds}, {"brief", quantize.brief()},
                             {"iterations", quantize.iterations},
                             {"num_regions", quantize.num_regions}};
  j["stages"]["edge_curves"] = {{"seconds", curves.seconds}, {"brief", curves.brief()},
                                {"num_nodes", curves.num_nodes},
                                {"num_region_curves", curves.num_region_curves}};
  j["stages"]["simplify_curves"] = {{"seconds", simplify.seconds}, {"brief", simplify.brief()},
                                    {"points_before", simplify.points_before},
                                    {"points_after", simplify.points_after},
                                    {"num_conflict_refinements", simplify.num_conflict_refinements},
                                    {"max_error", simplify.max_error}};
  j["stages"]["triangulate"] = {{"seconds", triangulate.seconds}, {"brief", triangulate.brief()},
                                {"num_triangles", triangulate.num_triangles},
                                {"num_steiner", triangulate.num_steiner},
                                {"num_quality_steiner", triangulate.num_quality_steiner},
                                {"min_angle_deg", triangulate.min_angle_deg}};
  j["stages"]["base_mesh"] = {{"seconds", base.seconds}, {"brief", base.brief()}};
  j["base"] = {{"num_vertices", base.num_vertices}, {"num_faces", base.num_faces},
               {"euler_characteristic", base.euler_characteristic},
               {"num_boundary_loops", base.num_boundary_loops},
               {"min_angle_deg", base.min_angle_deg}};
  j["dump_seconds"] = dump_seconds;
  j["dumped_files"] = dumped_files;
  j["seconds"] = seconds;
  j["warnings"] = warnings;
  return j.dump(2) + "\n";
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
    if (e.kind == CurveKind::RegionBoundary) {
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
      s.kind = e.kind == CurveKind::Seam ? SimplifyCurveKind::Seam : SimplifyCurveKind::DomainBoundary;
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

}  // namespace

BaseMesh decompose(const TriMesh& input, const DecomposeOptions& options, DecomposeReport* report,
                   InverseParameterization* inverse_out) {
  Timer total;
  options.validate();
  DecomposeReport rep;

  Topology topo = analyze_topology(input);
  if (topo.num_components != 1 || !topo.is_manifold() || !topo.oriented)
    throw ProcessingError("decompose: the input must be one connected, oriented 2-manifold (it has " +
                          std::to_string(topo.num_components) + " components)");

  namespace fs = std::filesystem;
  const bool dump = !options.dump_dir.empty();
  if (dump) {
    std::error_code ec;
    fs::create_directories(options.dump_dir, ec);
    if (ec) throw IoError("decompose: cannot create dump folder " + options.dump_dir + ": " + ec.message());
  }
  auto dump_file = [&](const std::string& name, const auto& write) {
    if (!dump) return;
    Timer t;
    std::string path = (fs::path(options.dump_dir) / name).string();
    write(path);
    rep.dumped_files.push_back(path);
    rep.dump_seconds += t.seconds();
  };
  auto warn = [&](const std::string& stage, const std::vector<std::string>& ws) {
    for (const auto& w : ws) rep.warnings.push_back(stage + ": " + w);
  };

  progress("decompose", "cut");
  CutMesh cut = cut_to_disk(input, options.cut, &rep.cut);
  warn("cut", rep.cut.warnings);

  progress("decompose", "parameterize");
  Parameterization param = parameterize(cut, options.param, &rep.param);
  warn("parameterize", rep.param.warnings);
  dump_file("param.png", [&](const std::string& p) { write_param_panel(p, cut, param); });

  progress("decompose", "shape image");
  ShapeImage image = render_shape_image(cut, param, options.image, &rep.image);
  warn("shape_image", rep.image.warnings);
  dump_file("shape.png", [&](const std::string& p) { write_shape_panel(p, image); });

  progress("decompose", "quantize");
  RegionMap regions = quantize(image, cut, param.uv, options.quantize, &rep.quantize);
  warn("quantize", rep.quantize.warnings);
  dump_file("quantized.png", [&](const std::string& p) { write_quantized_png(p, regions); });
  dump_file("regions.png", [&](const std::string& p) { write_regions_png(p, regions); });
  dump_file("partition.ply", [&](const std::string& p) { write_partition_ply(p, input, cut, regions); });

  progress("decompose", "edge curves");
  CurveNetwork network = extract_edge_curves(regions, image, cut, param.uv, options.curves, &rep.curves);
  warn("edge_curves", rep.curves.warnings);
  InverseMap inverse(cut, param);
  if (inverse_out) {
    *inverse_out = [inverse, input_face = cut.input_face](const Vec2& uv) {
      const auto s = inverse.locate(uv);
      return InputPoint{input_face.at(static_cast<size_t>(s.face)), s.bary, s.position, s.on_boundary_map};
    };
  }
  dump_file("curves.png", [&](const std::string& p) { write_curves_png(p, regions, image, network); });
  dump_file("wireframe.obj", [&](const std::string& p) {
    write_wireframe_obj(p, network, cut, [&](const Vec2& uv) { return inverse.locate(uv).position; });
  });

  progress("decompose", "simplify curves");
  const double diag = bbox_diagonal(input);
  SimplifiedNetwork simplified = simplify_curves(curves_to_simplify(network, cut, inverse), cut, diag,
                                                 options.simplify, &rep.simplify);
  warn("simplify_curves", rep.simplify.warnings);
  progress("simplify_curves", rep.simplify.brief());

  progress("decompose", "triangulate");
  PlanarTriangulation tri = triangulate(simplified, cut, param.uv, regions.face_region,
                                        regions.num_regions, options.triangulate, &rep.triangulate);
  warn("triangulate", rep.triangulate.warnings);
  progress("triangulate", rep.triangulate.brief());
  dump_file("triangulation.png", [&](const std::string& p) { write_triangulation_png(p, tri); });

  progress("decompose", "base mesh");
  BaseMesh base = build_base_mesh(tri, cut, input, options.base, &rep.base);
  warn("base_mesh", rep.base.warnings);
  dump_file("base.obj", [&](const std::string& p) { write_mesh(base.mesh, p); });

  rep.seconds = total.seconds();
  progress("decompose", rep.brief());
  if (report) *report = std::move(rep);
  return base;
}

}  // namespace semireg::domain
