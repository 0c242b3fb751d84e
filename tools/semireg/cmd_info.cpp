// semireg info FILE [--json]: read and validate a mesh, print what was found and repaired.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/mesh_quality.hpp"

namespace semireg::tool {
namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
  domain::ReadOptions read;
};

Register info_command(
    "info",
    "Read and validate a mesh; print vertices, faces, components, boundary loops, genus, repairs",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<InfoArgs>();
      sub.add_option("FILE", args->input, "Mesh file (.obj .off .ply .stl)")->required();
      sub.add_flag("--json", args->json,
                   "Machine-readable report on stdout (docs/cli.md lists the keys)");
      add_strict_flag(sub, args->read);
      return [args]() -> int {
        domain::ValidationReport report;
        // throws InvalidInput -> exit 3, one line on stderr
        const domain::TriMesh mesh = domain::load_mesh(args->input, args->read, &report);
        // Folds and defects measured as the convert report measures every level.
        const domain::MeshQuality quality = domain::measure_mesh_quality(mesh);
        std::string out;
        if (args->json) {
          nlohmann::json j = nlohmann::json::parse(report.to_json());
          j["quality"] = nlohmann::json::parse(quality.to_json());
          out = json_text(j, 2) + "\n";
        } else {
          out = report.to_text() + "quality: " + quality.brief() + "\n";
          for (const std::string& w : quality.warnings) out += "quality: " + w + "\n";
        }
        std::fwrite(out.data(), 1, out.size(), stdout);
        std::fflush(stdout);
        return kOk;
      };
    });

}  // namespace
}  // namespace semireg::tool
