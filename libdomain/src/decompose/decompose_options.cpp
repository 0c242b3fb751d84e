// The decomposition's options, described once: name, kind, range, help, field.
#include "semireg/domain/decompose/decompose_options.hpp"

#include <string>
#include <vector>

#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"

namespace semireg::domain {
namespace {

using Spec = OptionSpec<DecomposeOptions>;

std::string param_help() {
  std::string methods;
  for (const auto& m : param_method_names()) methods += (methods.empty() ? "" : ", ") + m;
  return "parameterization: " + methods + " (default " + to_string(ParameterizeOptions{}.method) +
         ")";
}

Spec dump_dir_option() {
  Spec s;
  s.name = "dump-dir";
  s.kind = OptionKind::text;
  s.help =
      "write the Figure 5 panels (param, shape, quantized, regions, curves, triangulation .png; "
      "base.obj, wireframe.obj, partition.ply) here";
  s.show_default = false;
  s.shapes_result = false;  // pictures of the run, not part of the result
  s.get = [](const DecomposeOptions& o) { return OptionValue(o.dump_dir); };
  s.set = [](DecomposeOptions& o, const OptionValue& v) { o.dump_dir = std::get<std::string>(v); };
  return s;
}

Spec param_option(const std::string& name, const std::string& help, bool zoom) {
  Spec s = choice_option<DecomposeOptions>(
      name, help, param_method_names(),
      [zoom](const DecomposeOptions& o) {
        return to_string(zoom ? o.zoom.param_method : o.param.method);
      },
      [zoom](DecomposeOptions& o, const std::string& v) {
        (zoom ? o.zoom.param_method : o.param.method) = parse_param_method(v);
      });
  return s;
}

// 0 switches the stage off; other values have a narrower range than the CLI's type check.
std::function<std::string(const OptionValue&)> zero_or_at_least(double low, double high,
                                                                const std::string& rule) {
  return [=](const OptionValue& v) -> std::string {
    const double x =
        std::holds_alternative<long long>(v) ? double(std::get<long long>(v)) : std::get<double>(v);
    return x == 0 || (x >= low && x <= high) ? "" : "must be " + rule;
  };
}

std::vector<Spec> make_specs() {
  std::vector<Spec> t;
  t.push_back(dump_dir_option());
  t.push_back(param_option("param", param_help(), false));
  t.back().show_default = false;  // the help names it in words
  t.push_back(integer_option<DecomposeOptions>(
      "image-size", "shape image size in pixels (longest side)", 8, 16384,
      [](auto& o) -> auto& { return o.image.image_size; }));
  t.push_back(choice_option<DecomposeOptions>(
      "shape", "shape descriptor: normal or curvature", {"normal", "curvature"},
      [](const DecomposeOptions& o) { return to_string(o.image.shape); },
      [](DecomposeOptions& o, const std::string& v) {
        o.image.shape = parse_shape_descriptor(v);
      }));
  t.push_back(integer_option<DecomposeOptions>(
      "clusters", "K-means clusters K (14: the cube directions)", 1, 64,
      [](auto& o) -> auto& { return o.quantize.num_clusters; }));
  t.push_back(real_option<DecomposeOptions>(
      "epsilon", "curve simplification tolerance, percent of the bounding-box diagonal", 0,
      kNoLimit, true, [](auto& o) -> auto& { return o.simplify.epsilon_percent; }));
  t.push_back(real_option<DecomposeOptions>(
      "merge-nodes",
      "curve nodes joined by a region curve shorter than this many shape-image pixels merge into "
      "one (0 = off)",
      0, kNoLimit, false, [](auto& o) -> auto& { return o.curves.merge_nodes_px; }));
  t.push_back(real_option<DecomposeOptions>(
      "steiner",
      "Steiner points while a region vertex is this many epsilons from the region's boundary and "
      "earlier Steiner points",
      0, kNoLimit, true, [](auto& o) -> auto& { return o.triangulate.steiner_distance_factor; }));
  t.push_back(real_option<DecomposeOptions>(
      "steiner-flat",
      "skip Steiner candidates the base already follows within this many epsilons (0: the "
      "paper's maximal-ball rule alone)",
      0, kNoLimit, false, [](auto& o) -> auto& { return o.triangulate.steiner_flat_factor; }));
  t.push_back(real_option<DecomposeOptions>(
      "fidelity",
      "fidelity pass: insert the input vertex inside a base face while it is more than this many "
      "epsilons from the face's plane (0 = off)",
      0, kNoLimit, false, [](auto& o) -> auto& { return o.triangulate.fidelity_factor; }));
  t.push_back(real_option<DecomposeOptions>(
      "steiner-area",
      "area pass: a Steiner point in every base face larger than this many times the mean face "
      "area (0 = off; > 1)",
      0, kNoLimit, false, [](auto& o) -> auto& { return o.triangulate.area_factor; }));
  t.back().rule = zero_or_at_least(1.0001, 1e6, "0 (off) or in (1, 1e6]");
  t.push_back(real_option<DecomposeOptions>(
      "shape-angle",
      "base shaping: flips and on-surface vertex moves where a base face's smallest 3D angle is "
      "below this many degrees (0 = off)",
      0, 59.9, false, [](auto& o) -> auto& { return o.shape.target_angle_deg; }));
  t.push_back(real_option<DecomposeOptions>(
      "shape-repair",
      "base shaping also collapses short edges and snaps cap apexes onto region curves where a "
      "base face's smallest 3D angle is below this many degrees (0 = off, the default; "
      "docs/decomposition.md measures 10)",
      0, 29.9, false, [](auto& o) -> auto& { return o.shape.repair_angle_deg; }));
  t.push_back(flag_option<DecomposeOptions>(
      "move-junctions",
      "base shaping also moves the region curves' junctions (within epsilon of their curves)",
      [](auto& o) -> auto& { return o.shape.move_junctions; }));
  t.push_back(integer_option<DecomposeOptions>(
      "min-component-faces", "components with fewer faces are their own base mesh (not decomposed)",
      0, 1000000, [](auto& o) -> auto& { return o.min_component_faces; }));
  t.push_back(integer_option<DecomposeOptions>(
      "decompose-faces",
      "decompose a QEM-simplified copy of about this many faces (paper §5; 0 = off)", 0, 10000000,
      [](auto& o) -> auto& { return o.decompose_faces; }));
  t.back().rule = zero_or_at_least(100, 10000000, "0 (off) or in [100, 10000000]");
  t.push_back(integer_option<DecomposeOptions>(
      "augment-cut",
      "cut augmentation: up to N cut paths to the worst-stretched vertex, kept while the L2 "
      "stretch drops (0 = off)",
      0, 32, [](auto& o) -> auto& { return o.augment_cut_iterations; }));
  t.push_back(real_option<DecomposeOptions>(
      "zoom-lens",
      "zoom lens (paper §5): parts the flattening compresses more than this factor (area, against "
      "the median) are decomposed on their own (0 = off; >= 2)",
      0, kNoLimit, false, [](auto& o) -> auto& { return o.zoom.compression; }));
  t.back().rule = zero_or_at_least(2, 1e6, "0 (off) or in [2, 1e6]");
  t.push_back(param_option("zoom-param", "parameterization of each zoom lens", true));
  return t;
}

// `semireg decompose`'s own size control; `convert` has a --base-faces of its own that sizes
// either domain, so this entry is not in the shared table (OptionTables.NoNameInBothTables).
Spec base_faces_option() {
  Spec s = integer_option<DecomposeOptions>(
      "base-faces",
      "search --epsilon (starting from it) so the base has about N faces (within 10 %; 0 = off: "
      "the size follows from --epsilon)",
      0, 1000000, [](auto& o) -> auto& { return o.base_faces; });
  s.rule = zero_or_at_least(4, 1000000, "0 (off) or in [4, 1000000]");
  return s;
}

}  // namespace

const std::vector<OptionSpec<DecomposeOptions>>& decompose_option_specs() {
  static const std::vector<Spec> specs = make_specs();
  return specs;
}

const std::vector<OptionSpec<DecomposeOptions>>& decompose_command_option_specs() {
  static const std::vector<Spec> specs = [] {
    std::vector<Spec> t = make_specs();
    t.insert(t.begin() + 6, base_faces_option());  // after --epsilon, which it searches
    for (Spec& c :
         crease_option_specs<DecomposeOptions>([](auto& o) -> auto& { return o.creases; }))
      t.push_back(std::move(c));
    return t;
  }();
  return specs;
}

}  // namespace semireg::domain
