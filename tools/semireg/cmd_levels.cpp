// semireg levels FILE.smr -o DIR [--format obj|ply] [--limit] [--level J]: dump a hierarchy for
// renderers: the control mesh of every level (level_0.obj ...; only level J with --level), with
// --limit also each written level's limit surface on its own connectivity (limit_0.obj ...) and
// the finest level's limit surface (limit.obj). PLY keeps the finest level's colours. Every file
// carries vertex normals (OBJ `vn`, PLY nx ny nz): the limit normals of the level's limit surface
// at the limit points of its vertices (--no-normals: none).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "memory_option.hpp"
#include "output_plan.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "semireg/multires/loop_refiner.hpp"

namespace semireg::tool {
namespace {

struct LevelsArgs {
  std::string input;
  std::string out_dir;
  std::string format = "obj";
  bool limit = false;
  int level = -1;  // -1: every level
  bool no_normals = false;
};

std::vector<domain::Vec3> to_vec3(const Eigen::MatrixX3d& m) {
  std::vector<domain::Vec3> v(static_cast<size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) v[static_cast<size_t>(i)] = m.row(i).transpose();
  return v;
}

void write_with_normals(const domain::TriMesh& m, const std::string& path,
                        const Eigen::MatrixX3d* normals) {
  if (normals)
    domain::write_mesh(m, path, to_vec3(*normals));
  else
    domain::write_mesh(m, path);
}

Register levels_command(
    "levels", "Write the control mesh of every level of a .smr hierarchy (and its limit surface)",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<LevelsArgs>();
      sub.add_option("FILE", args->input, "Hierarchy file (.smr)")->required();
      sub.add_option("-o,--output", args->out_dir, "Output directory (created if missing)")
          ->required();
      sub.add_option("--format", args->format, "Mesh format of the outputs")
          ->check(CLI::IsMember({"obj", "ply"}))
          ->capture_default_str();
      sub.add_flag(
          "--limit", args->limit,
          "Also write limit_J.<format> for every written level J (the limit surface of "
          "its control mesh, on its connectivity) and limit.<format> (the finest level's)");
      sub.add_option("--level", args->level, "Write only level J (0 = base)")
          // NonNegativeNumber printed DBL_MAX's 309 digits; a .smr holds at most 8 levels.
          ->check(CLI::Range(0, multires::kMaxLoopLevels - 1));
      sub.add_flag("--no-normals", args->no_normals,
                   "Write no vertex normals (default: the limit normals, OBJ vn / PLY nx ny nz)");
      add_max_memory_option(sub);
      return [args]() -> int {
        Timer timer;
        multires::Hierarchy h = multires::read_hierarchy(args->input);  // InvalidInput -> exit 3
        if (args->level >= h.num_levels)
          throw InvalidOptions("levels: --level " + std::to_string(args->level) + ": " +
                               args->input + " has levels 0 to " +
                               std::to_string(h.num_levels - 1));
        namespace fs = std::filesystem;
        const std::string ext = "." + args->format;
        const auto out_path = [&](const std::string& stem) {
          return (fs::path(args->out_dir) / (stem + ext)).string();
        };
        OutputPlan plan;
        plan.add_input("FILE", args->input);
        plan.add_directory("-o", args->out_dir);
        std::error_code ec;
        if (fs::exists(args->out_dir, ec)) {  // the files inside: absent or regular, none the input
          for (int j = 0; j < h.num_levels; ++j) {
            plan.add_file("-o", out_path("level_" + std::to_string(j)));
            if (args->limit) plan.add_file("-o", out_path("limit_" + std::to_string(j)));
          }
          if (args->limit) plan.add_file("-o", out_path("limit"));
        }
        plan.check();
        const NewDirectoryCleanup made(args->out_dir);  // declared first: removed after the batch
        fs::create_directories(args->out_dir, ec);
        if (ec || !fs::is_directory(args->out_dir))
          throw IoError(args->out_dir + ": cannot create output directory" +
                        (ec ? ": " + ec.message() : ""));
        OutputBatch outputs;  // every level or none
        for (int j = 0; j < h.num_levels; ++j) {
          if (args->level >= 0 && j != args->level) continue;
          Eigen::MatrixX3d lim, nrm;
          if (args->limit || !args->no_normals)
            h.refiner->limit_at(j, h.control[static_cast<size_t>(j)], &lim, &nrm);
          const Eigen::MatrixX3d* normals = args->no_normals ? nullptr : &nrm;
          if (args->limit) {
            const std::string lpath = out_path("limit_" + std::to_string(j));
            write_with_normals(h.refiner->mesh(j, lim), lpath, normals);
            progress("levels", lpath + ": limit surface of level " + std::to_string(j));
          }
          const std::string path = out_path("level_" + std::to_string(j));
          domain::TriMesh m = h.level_mesh(j);
          write_with_normals(m, path, normals);
          progress("levels", path + ": " + std::to_string(m.num_vertices()) + " vertices, " +
                                 std::to_string(m.num_faces()) + " faces");
        }
        if (args->limit && (args->level < 0 || args->level == h.num_levels - 1)) {
          const std::string path = out_path("limit");
          Eigen::MatrixX3d nrm;
          h.refiner->limit(h.finest(), nullptr, &nrm);
          write_with_normals(h.limit_mesh(), path, args->no_normals ? nullptr : &nrm);
          progress("levels", path + ": limit surface of level " + std::to_string(h.num_levels - 1));
        }
        outputs.commit();
        progress("levels", std::to_string(args->level < 0 ? h.num_levels : 1) +
                               " levels written in " + std::to_string(timer.seconds()) + " s");
        return kOk;
      };
    });

}  // namespace
}  // namespace semireg::tool
