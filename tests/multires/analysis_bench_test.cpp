// Benchmark (labels slow, bench): the eq. (1) fit of every level on a bunny-sized problem, CHOLMOD
// against Ceres, plus refinement, matrices and details. Prints the timings; asserts only that the
// two solvers agree (no timing assertions). Base: bunny00.off simplified to 262 faces (QEM), L = 6.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <random>

#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/simplify.hpp"
#include "semireg/multires/analysis.hpp"
#include "semireg/multires/hierarchy.hpp"
#include "semireg/multires/synthesis.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

struct Problem {
  domain::TriMesh base;
  std::shared_ptr<const LoopRefiner> refiner;
  Eigen::MatrixX3d finest;
  double diag = 0, refine_s = 0;
};

const Problem& problem() {
  static Problem p = [] {
    set_progress_enabled(false);
    Problem q;
    domain::TriMesh input = domain::load_mesh(test::mesh_path("bunny00.off"));
    domain::SimplifyOptions so;
    so.target_faces = 262;
    q.base = domain::simplify_mesh(input, so);
    q.base.colors.clear();
    Timer t;
    q.refiner = std::make_shared<const LoopRefiner>(q.base, LoopOptions{6});
    q.refine_s = t.seconds();
    // Samples: the subdivided base plus a deterministic perturbation (the cost of the fit does not
    // depend on where the samples come from; resampling is measured by the conversion benchmark).
    q.finest = q.refiner->refine_to(0, 5, test::positions(q.base));
    q.diag = (q.finest.colwise().maxCoeff() - q.finest.colwise().minCoeff()).norm();
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0, 1e-3 * q.diag);
    for (Eigen::Index i = 0; i < q.finest.rows(); ++i)
      for (int c = 0; c < 3; ++c) q.finest(i, c) += n(rng);
    std::printf(
        "bench: base %d faces / %d vertices, L = 6, finest %d faces / %d vertices, refine %.3f s\n",
        q.base.num_faces(), q.base.num_vertices(), q.refiner->num_faces(5),
        q.refiner->num_vertices(5), q.refine_s);
    return q;
  }();
  return p;
}

void print_levels(const char* name, const AnalysisReport& rep) {
  for (size_t j = 0; j + 1 < rep.level_seconds.size(); ++j)
    std::printf("bench:   %s level %zu (%6d control points): %.3f s, rms residual %.3e\n", name, j,
                rep.num_control[j], rep.level_seconds[j], rep.rms_residual[j]);
}

TEST(AnalysisBench, bunny_sized_direct_fit) {
  const Problem& p = problem();
  const LoopRefiner& r = *p.refiner;
  AnalysisReport rep;
  Timer t_direct;
  const std::clock_t c0 = std::clock();
  auto direct = fit_levels(r, p.finest, {}, &rep);
  const double direct_s = t_direct.seconds(),
               direct_cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  Timer t_det;
  auto details = analyze_details(r, direct);
  const double details_s = t_det.seconds();
  Timer t_syn;
  auto syn = synthesize(r, direct[0], details);
  const double synth_s = t_syn.seconds();
  std::printf(
      "bench: analysis all levels, cholmod: %.3f s wall, %.3f s cpu (step matrices %.3f s)\n",
      direct_s, direct_cpu, rep.matrix_seconds);
  print_levels("cholmod", rep);
  std::printf("bench: details %.3f s, synthesis %.3f s\n", details_s, synth_s);
  EXPECT_LE((syn.back() - p.finest).rowwise().norm().maxCoeff(), 1e-9 * p.diag);
}

TEST(AnalysisBench, bunny_sized_fit_cholmod_vs_ceres) {
  const Problem& p = problem();
  const LoopRefiner& r = *p.refiner;
  AnalysisReport direct_rep, ceres_rep;
  auto direct = fit_levels(r, p.finest, {}, &direct_rep);
  AnalysisOptions co;
  co.solver = FitSolver::ceres;
  Timer t_ceres;
  const std::clock_t c0 = std::clock();
  auto ceres = fit_levels(r, p.finest, co, &ceres_rep);
  const double ceres_s = t_ceres.seconds(), ceres_cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf(
      "bench: analysis all levels: cholmod %.3f s wall, ceres %.3f s wall / %.3f s cpu (of which "
      "tall S_j "
      "matrices %.3f s)\n",
      direct_rep.seconds, ceres_s, ceres_cpu, ceres_rep.matrix_seconds);
  print_levels("ceres", ceres_rep);
  for (int j = 0; j < 6; ++j) {
    const double diff = (direct[size_t(j)] - ceres[size_t(j)]).rowwise().norm().maxCoeff();
    std::printf("bench:   level %d: max |cholmod - ceres| = %.2e diagonal\n", j, diff / p.diag);
    EXPECT_LE(diff, 1e-6 * p.diag) << "level " << j;
  }
}

}  // namespace
}  // namespace semireg::multires
