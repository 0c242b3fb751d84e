#include "decompose_cli.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "command.hpp"
#include "semireg/domain/parameterize.hpp"

namespace semireg::tool {

DecomposeCli::DecomposeCli(const domain::DecomposeOptions& d)
    : defaults(d),
      dump_dir(d.dump_dir),
      image_size(d.image.image_size),
      shape(domain::to_string(d.image.shape)),
      clusters(d.quantize.num_clusters),
      epsilon(d.simplify.epsilon_percent),
      steiner(d.triangulate.steiner_distance_factor),
      steiner_flat(d.triangulate.steiner_flat_factor),
      fidelity(d.triangulate.fidelity_factor),
      min_component_faces(d.min_component_faces),
      decompose_faces(d.decompose_faces),
      augment_cut(d.augment_cut_iterations),
      shape_angle(d.shape.target_angle_deg),
      base_faces(d.base_faces),
      zoom_lens(d.zoom.compression),
      zoom_param(domain::to_string(d.zoom.param_method)) {}

void DecomposeCli::add_options(CLI::App& sub, const std::string& p, bool with_base_faces) {
  sub.add_option("--dump-dir", dump_dir,
                 p + "write the Figure 5 panels (param, shape, quantized, regions, curves, "
                     "triangulation .png; base.obj, wireframe.obj, partition.ply) here");
  std::string methods;
  for (const auto& m : domain::param_method_names()) methods += (methods.empty() ? "" : ", ") + m;
  sub.add_option("--param", param,
                 p + "parameterization: " + methods + " (default " +
                     domain::to_string(domain::ParameterizeOptions{}.method) + ")")
      ->check(CLI::IsMember(domain::param_method_names()));
  sub.add_option("--image-size", image_size, p + "shape image size in pixels (longest side)")
      ->check(CLI::Range(8, 16384))
      ->capture_default_str();
  sub.add_option("--shape", shape, p + "shape descriptor: normal or curvature")
      ->check(CLI::IsMember({"normal", "curvature"}))
      ->capture_default_str();
  sub.add_option("--clusters", clusters, p + "K-means clusters K (14: the cube directions)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub.add_option("--epsilon", epsilon,
                 p + "curve simplification tolerance, percent of the bounding-box diagonal")
      ->check(number_above(0, false))
      ->capture_default_str();
  if (with_base_faces)
    sub.add_option("--base-faces", base_faces,
                   p + "search --epsilon (starting from it) so the base has about N faces "
                       "(within 10 %; 0 = off: the size follows from --epsilon)")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
  sub.add_option("--steiner", steiner,
                 p + "Steiner points while a region vertex is this many epsilons from the "
                     "region's boundary and earlier Steiner points")
      ->check(number_above(0, false))
      ->capture_default_str();
  sub.add_option("--steiner-flat", steiner_flat,
                 p + "skip Steiner candidates the base already follows within this many epsilons "
                     "(0: the paper's maximal-ball rule alone)")
      ->check(number_above(0, true))
      ->capture_default_str();
  sub.add_option("--fidelity", fidelity,
                 p + "fidelity pass: insert the input vertex inside a base face while it is more "
                     "than this many epsilons from the face's plane (0 = off)")
      ->check(number_above(0, true))
      ->capture_default_str();
  sub.add_option("--shape-angle", shape_angle,
                 p + "base shaping: flips and on-surface vertex moves where a base face's "
                     "smallest 3D angle is below this many degrees (0 = off)")
      ->check(CLI::Range(0.0, 59.9))
      ->capture_default_str();
  sub.add_option("--min-component-faces", min_component_faces,
                 p + "components with fewer faces are their own base mesh (not decomposed)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  sub.add_option("--decompose-faces", decompose_faces,
                 p + "decompose a QEM-simplified copy of about this many faces (paper §5; 0 = off)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  sub.add_option("--augment-cut", augment_cut,
                 p + "cut augmentation: up to N cut paths to the worst-stretched vertex, kept "
                     "while the L2 stretch drops (0 = off)")
      ->check(CLI::Range(0, 32))
      ->capture_default_str();
  sub.add_option("--zoom-lens", zoom_lens,
                 p + "zoom lens (paper §5): parts the flattening compresses more than this factor "
                     "(area, against the median) are decomposed on their own (0 = off; >= 2)")
      ->check(number_above(0, true))
      ->capture_default_str();
  sub.add_option("--zoom-param", zoom_param, p + "parameterization of each zoom lens")
      ->check(CLI::IsMember(domain::param_method_names()))
      ->capture_default_str();
}

bool DecomposeCli::any_set() const {
  const DecomposeCli d(defaults);
  return dump_dir != d.dump_dir || param != d.param || image_size != d.image_size ||
         shape != d.shape || clusters != d.clusters || epsilon != d.epsilon ||
         steiner != d.steiner || steiner_flat != d.steiner_flat || fidelity != d.fidelity ||
         min_component_faces != d.min_component_faces || decompose_faces != d.decompose_faces ||
         augment_cut != d.augment_cut || base_faces != d.base_faces ||
         shape_angle != d.shape_angle || zoom_lens != d.zoom_lens || zoom_param != d.zoom_param;
}

domain::DecomposeOptions DecomposeCli::options() const {
  domain::DecomposeOptions o = defaults;
  if (!param.empty()) o.param.method = domain::parse_param_method(param);
  o.image.image_size = image_size;
  o.image.shape = domain::parse_shape_descriptor(shape);
  o.quantize.num_clusters = clusters;
  o.simplify.epsilon_percent = epsilon;
  o.triangulate.steiner_distance_factor = steiner;
  o.triangulate.steiner_flat_factor = steiner_flat;
  o.triangulate.fidelity_factor = fidelity;
  o.dump_dir = dump_dir;
  o.min_component_faces = min_component_faces;
  o.decompose_faces = decompose_faces;
  o.augment_cut_iterations = augment_cut;
  o.base_faces = base_faces;
  o.shape.target_angle_deg = shape_angle;
  o.zoom.compression = zoom_lens;
  o.zoom.param_method = domain::parse_param_method(zoom_param);
  return o;
}

nlohmann::json DecomposeCli::to_json() const {
  const domain::DecomposeOptions o = options();
  return {{"param", domain::to_string(o.param.method)},
          {"image_size", image_size},
          {"shape", shape},
          {"clusters", clusters},
          {"epsilon", epsilon},
          {"steiner", steiner},
          {"steiner_flat", steiner_flat},
          {"fidelity", fidelity},
          {"min_component_faces", min_component_faces},
          {"decompose_faces", decompose_faces},
          {"augment_cut", augment_cut},
          {"base_faces", base_faces},
          {"shape_angle", shape_angle},
          {"zoom_lens", zoom_lens},
          {"zoom_param", zoom_param},
          {"dump_dir", dump_dir}};
}

}  // namespace semireg::tool
