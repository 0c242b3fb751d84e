// semireg decompose INPUT -o BASE.obj: image-space domain decomposition (paper §3) -> base mesh.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "semireg/domain/atomic_file.hpp"
#include "semireg/domain/decompose.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/mesh_io.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/validate.hpp"
#include "semireg/domain/version.hpp"

namespace semireg::tool {
namespace {

struct DecomposeArgs {
  std::string input;
  std::string output;
  std::string dump_dir;
  std::string param;
  int image_size = 512;
  std::string shape = "normal";
  int clusters = 14;
  double epsilon = domain::SimplifyCurvesOptions{}.epsilon_percent;
  double steiner = domain::TriangulateOptions{}.steiner_distance_factor;
  double steiner_flat = domain::TriangulateOptions{}.steiner_flat_factor;
  std::string report;
  int min_component_faces = domain::DecomposeOptions{}.min_component_faces;
  int decompose_faces = domain::DecomposeOptions{}.decompose_faces;
  int augment_cut = domain::DecomposeOptions{}.augment_cut_iterations;
};

int run_decompose(const DecomposeArgs& a) {
  Timer timer;
  domain::DecomposeOptions o;
  if (!a.param.empty()) o.param.method = domain::parse_param_method(a.param);
  o.image.image_size = a.image_size;
  o.image.shape = domain::parse_shape_descriptor(a.shape);
  o.quantize.num_clusters = a.clusters;
  o.simplify.epsilon_percent = a.epsilon;
  o.triangulate.steiner_distance_factor = a.steiner;
  o.triangulate.steiner_flat_factor = a.steiner_flat;
  o.dump_dir = a.dump_dir;
  o.min_component_faces = a.min_component_faces;
  o.decompose_faces = a.decompose_faces;
  o.augment_cut_iterations = a.augment_cut;
  o.validate();

  progress("decompose", "reading " + a.input);
  domain::ValidationReport vrep;
  domain::TriMesh input = domain::load_mesh(a.input, &vrep);
  progress("decompose", vrep.brief());

  domain::DecomposeReport rep;
  domain::BaseMesh base = domain::decompose(input, o, &rep);
  progress("decompose", "writing " + a.output);
  domain::write_mesh(base.mesh, a.output);
  if (!a.report.empty()) {
    nlohmann::json j = nlohmann::json::parse(rep.to_json());
    j["validation"] = nlohmann::json::parse(vrep.to_json());
    j["options"] = {{"param", domain::to_string(o.param.method)}, {"image_size", a.image_size},
                    {"shape", a.shape}, {"clusters", a.clusters}, {"epsilon", a.epsilon}, {"steiner", a.steiner}, {"steiner_flat", a.steiner_flat},
                    {"dump_dir", a.dump_dir}};
    j["input"] = a.input;
    j["output"] = a.output;
    j["version"] = version();
    j["tool_seconds"] = timer.seconds();
    const std::string text = j.dump(2) + "\n";
    write_file_atomically(a.report, [&](std::ostream& out) { out << text; });
  }
  for (const std::string& w : rep.warnings) progress("decompose", "warning: " + w);
  progress("decompose", "done in " + std::to_string(timer.seconds()) + " s");
  return kOk;
}

const Register reg(
    "decompose", "Image-space domain decomposition (paper §3): input mesh -> base mesh",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<DecomposeArgs>();
      sub.add_option("input", a->input, "Input mesh (OBJ, OFF, PLY, STL): an oriented 2-manifold (any genus, boundary loops, components)")
          ->required();
      sub.add_option("-o,--output", a->output, "Output base mesh (OBJ, OFF, PLY)")->required();
      sub.add_option("--dump-dir", a->dump_dir,
                     "Write the Figure 5 panels (param, shape, quantized, regions, curves, "
                     "triangulation .png; base.obj, wireframe.obj, partition.ply) here");
      std::string methods;
      for (const auto& m : domain::param_method_names()) methods += (methods.empty() ? "" : ", ") + m;
      sub.add_option("--param", a->param,
                     "Parameterization: " + methods + " (default " +
                         domain::to_string(domain::ParameterizeOptions{}.method) + ")")
          ->check(CLI::IsMember(domain::param_method_names()));
      sub.add_option("--image-size", a->image_size, "Shape image size in pixels (longest side)")
          ->check(CLI::Range(8, 16384))
          ->capture_default_str();
      sub.add_option("--shape", a->shape, "Shape descriptor: normal or curvature")
          ->check(CLI::IsMember({"normal", "curvature"}))
          ->capture_default_str();
      sub.add_option("--clusters", a->clusters, "K-means clusters K (14: the cube directions)")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
      sub.add_option("--epsilon", a->epsilon,
                     "Curve simplification tolerance, percent of the bounding-box diagonal")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      sub.add_option("--steiner", a->steiner,
                     "Steiner points while a region vertex is this many epsilons from the "
                     "region's boundary and earlier Steiner points")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      sub.add_option("--steiner-flat", a->steiner_flat,
                     "Skip Steiner candidates the base already follows within this many epsilons "
                     "(0: the paper's maximal-ball rule alone)")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub.add_option("--report", a->report, "Write a JSON report to this file");
      sub.add_option("--min-component-faces", a->min_component_faces,
                     "Components with fewer faces are their own base mesh (not decomposed)")
          ->check(CLI::Range(0, 1000000))
          ->capture_default_str();
      sub.add_option("--decompose-faces", a->decompose_faces,
                     "Decompose a QEM-simplified copy of about this many faces (paper §5; 0 = off)")
          ->check(CLI::Range(0, 10000000))
          ->capture_default_str();
      sub.add_option("--augment-cut", a->augment_cut,
                     "Cut augmentation: up to N cut paths to the worst-stretched vertex, kept while the L2 stretch drops (0 = off)")
          ->check(CLI::Range(0, 32))
          ->capture_default_str();
      return [a] { return run_decompose(*a); };
    });

}  // namespace
}  // namespace semireg::tool
