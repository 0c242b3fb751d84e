// semireg export IN.smr -o OUT.usda [--level J | --all-levels] [--format usda|obj|ply]: one
// level's control mesh (default the finest) for renderers that subdivide (docs/export.md). USD
// text gets subdivisionScheme "loop" and, with --all-levels, every level as a variant of the
// variant set `level`; OBJ and PLY are the level's control mesh as `semireg levels` writes it.
#include <filesystem>
#include <memory>
#include <string>

#include "command.hpp"
#include "memory_option.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "semireg/multires/usd_writer.hpp"

namespace semireg::tool {
namespace {

struct ExportArgs {
  std::string input;
  std::string output;
  std::string format;  // empty: from the -o extension (usda when it names none of ours)
  int level = -1;
  bool all_levels = false;
  std::string up_axis = "Y";
  double meters_per_unit = 1.0;
  bool force_name = false;
};

std::string format_of(const ExportArgs& a) {
  if (!a.format.empty()) return a.format;
  std::string ext = std::filesystem::path(a.output).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj" ? "obj" : ext == ".ply" ? "ply" : "usda";
}

int run_export(const ExportArgs& a) {
  Timer timer;
  const std::string format = format_of(a);
  if (a.all_levels && format != "usda")
    throw InvalidOptions(
        "export: --all-levels needs --format usda (a variant set per level); "
        "`semireg levels` writes every level as " +
        format);
  if (a.force_name && format != "usda")  // domain::write_mesh picks the format by the extension
    throw InvalidOptions(
        "export: --force-name is for --format usda; OBJ and PLY need the -o "
        "extension ." +
        format);
  OutputPlan plan;
  plan.add_input("input", a.input);
  plan.add_file("-o", a.output, {"." + format});
  plan.force_name = a.force_name;
  plan.offer_force_name = true;
  plan.check();
  OutputBatch outputs;
  const multires::Hierarchy h = multires::read_hierarchy(a.input);  // InvalidInput -> exit 3
  multires::UsdExportOptions o;
  o.level = a.level;
  o.all_levels = a.all_levels;
  o.up_axis = a.up_axis;
  o.meters_per_unit = a.meters_per_unit;
  try {
    o.validate(h.num_levels);
  } catch (const InvalidOptions& e) {  // the message names the input the levels are of
    throw InvalidOptions(std::string(e.what()) + " (" + a.input + ")");
  }
  const int level = a.level < 0 ? h.num_levels - 1 : a.level;
  if (format == "usda") {
    multires::UsdExportReport r;
    write_file_atomically(a.output,
                          [&](std::ostream& out) { r = multires::write_usda(h, out, o); });
    progress("export",
             a.output + ": " +
                 (a.all_levels
                      ? std::to_string(r.levels_written) + " levels as variants, default level " +
                            std::to_string(h.num_levels - 1) + ": "
                      : "level " + std::to_string(level) + ": ") +
                 std::to_string(r.points) + " points, " + std::to_string(r.faces) + " faces" +
                 (r.colors ? ", displayColor" : "") +
                 (r.creases + r.corners > 0 ? ", " + std::to_string(r.creases) + " crease edges, " +
                                                  std::to_string(r.corners) + " corners"
                                            : ""));
    finish_command("export", "", nlohmann::json(), r.warnings, timer.seconds(), outputs);
  } else {
    const domain::TriMesh m = h.level_mesh(level);
    domain::write_mesh(m, a.output);
    progress("export",
             a.output + ": level " + std::to_string(level) + ": " +
                 std::to_string(m.num_vertices()) + " vertices, " + std::to_string(m.num_faces()) +
                 " faces" +
                 (m.has_creases() ? ", " + std::to_string(m.creases.size()) + " crease edges, " +
                                        std::to_string(m.corners.size()) + " corners"
                                  : ""));
    finish_command("export", "", nlohmann::json(), {}, timer.seconds(), outputs);
  }
  return kOk;
}

const Register reg(
    "export", "Export a level of a .smr hierarchy for renderers: USD (Loop subdivision), OBJ, PLY",
    [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<ExportArgs>();
      sub.add_option("input", a->input, "Hierarchy file (.smr)")->required();
      sub.add_option("-o,--output", a->output, "Output file (.usda, .obj or .ply)")->required();
      sub.add_option("--format", a->format,
                     "usda, obj or ply (default: from the -o extension, else usda)")
          ->check(CLI::IsMember({"usda", "obj", "ply"}));
      auto* level = sub.add_option("--level", a->level, "Write level J (0 = base; default finest)")
                        ->check(CLI::Range(0, multires::kMaxLoopLevels - 1));
      sub.add_flag("--all-levels", a->all_levels,
                   "USD: every level as a variant of the variant set `level` (default: finest)")
          ->excludes(level);
      sub.add_option("--up-axis", a->up_axis, "USD stage upAxis")
          ->check(CLI::IsMember({"Y", "Z"}))
          ->capture_default_str();
      sub.add_option("--meters-per-unit", a->meters_per_unit, "USD stage metersPerUnit")
          ->check(number_above(0.0, false))
          ->capture_default_str();
      sub.add_flag("--force-name", a->force_name,
                   "USD: write under an -o name without the .usda extension");
      add_max_memory_option(sub);
      return [a]() -> int { return run_export(*a); };
    });

}  // namespace
}  // namespace semireg::tool
