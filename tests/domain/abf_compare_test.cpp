// Benchmark (labels slow, bench): ABF++ against parameterize()'s methods on the issue-5 meshes.
// Prints the markdown table of docs/any_topology.md; asserts only what must hold (ABF++ converges
// without flips on these disks), never a timing.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/abf.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/cut_graph.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/simplify.hpp"
#include "support/paths.hpp"

namespace semireg::domain {
namespace {

// The disk every method flattens: cut_to_disk for disks and closed genus 0, the cut graph else.
CutMesh disk_of(const TriMesh& mesh) {
  const Topology t = analyze_topology(mesh);
  if (t.genus == 0 && t.num_boundary_loops <= 1) return cut_to_disk(mesh);
  return cut_along_edges(mesh, compute_cut_graph(mesh));
}

void print_row(const std::string& mesh, const std::string& method, double l2, double linf,
               double area, double angle, int flips, double seconds, const std::string& note) {
  std::printf("| %s | %s | %.3f | %.2f | %.3f | %.2f | %d | %.3f | %s |\n", mesh.c_str(),
              method.c_str(), l2, linf, area, angle, flips, seconds, note.c_str());
}

void compare(const std::string& name, const TriMesh& mesh) {
  const CutMesh cut = disk_of(mesh);
  for (ParamMethod method :
       {ParamMethod::tutte_square, ParamMethod::mean_value_circle, ParamMethod::discrete_conformal,
        ParamMethod::lscm, ParamMethod::arap, ParamMethod::abf}) {
    if (method == ParamMethod::arap && mesh.num_faces() > 20000) {
      print_row(name, "arap", 0, 0, 0, 0, 0, 0, "skipped (> 20k faces)");
      continue;
    }
    ParameterizeOptions opt;
    opt.method = method;
    ParameterizeReport rep;
    try {
      const Parameterization p = parameterize(cut, opt, &rep);
      const double angle = angle_error_deg(cut.mesh, p.uv).first;
      print_row(
          name, to_string(method), rep.stretch_l2, rep.stretch_linf, rep.area_distortion, angle,
          rep.num_flipped, rep.seconds,
          rep.fell_back ? "fell back to " + to_string(rep.method_used) + " (numbers of it)" : "");
    } catch (const Error& e) {
      print_row(name, to_string(method), 0, 0, 0, 0, rep.num_flipped, 0,
                std::string("failed: ") + e.what());
    }
  }
  AbfReport rep;
  parameterize_abf(cut, {}, &rep);
  print_row(name, "abf++ direct", rep.stretch_l2, rep.stretch_linf, rep.area_distortion,
            rep.mean_angle_error_deg, rep.num_flipped, rep.seconds,
            std::to_string(rep.iterations) + " it, residual " + std::to_string(rep.final_residual) +
                ", solve " + std::to_string(rep.solve_seconds) + " s");
  EXPECT_TRUE(rep.converged) << name << ": " << rep.brief();
  EXPECT_EQ(rep.num_flipped, 0) << name;
  EXPECT_EQ(rep.num_degenerate, 0) << name;
  EXPECT_TRUE(rep.boundary_simple) << name;
}

TEST(AbfCompare, Table) {
  set_progress_enabled(false);
  std::printf(
      "| mesh | method | L2 stretch | Linf stretch | area dist. | mean angle err (deg) | "
      "flips | time (s) | note |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"mushroom.off", "head.off", "fandisk.off", "bunny00.off"})
    compare(name, load_mesh(test::mesh_path(name)));
  SimplifyOptions so;
  so.target_faces = 1700;
  const TriMesh small = simplify_mesh(load_mesh(test::mesh_path("bunny00.off")), so);
  compare("bunny00 QEM " + std::to_string(small.num_faces()) + " faces", small);
}

}  // namespace
}  // namespace semireg::domain
