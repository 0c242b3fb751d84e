// Analysis (eq. 1) and synthesis round trips, editing, and the agreement of the two solvers.
#include "semireg/multires/analysis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/multires/hierarchy.hpp"
#include "semireg/multires/synthesis.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;

constexpr double kRoundTripTol = 1e-9;    // relative to the bounding-box diagonal
constexpr double kSolverAgreeTol = 1e-7;  // Ceres vs CHOLMOD, relative to the diagonal

double diag(const Eigen::MatrixX3d& x) {
  return (x.colwise().maxCoeff() - x.colwise().minCoeff()).norm();
}
double max_dist(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  return (a - b).rowwise().norm().maxCoeff();
}

Eigen::MatrixX3d noisy(const Eigen::MatrixX3d& x, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, amount);
  Eigen::MatrixX3d y = x;
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    for (int c = 0; c < 3; ++c) y(i, c) += n(rng);
  return y;
}

struct Case {
  const char* name;
  TriMesh mesh;
  int levels;
};
std::vector<Case> cases() {
  return {{"torus", test::torus(8, 6, 2.0, 0.7), 4},
          {"grid", test::bumped(test::grid(4, 4)), 4},
          {"icosahedron", test::icosahedron(), 4}};
}

TEST(Analysis, exact_subdivision_surface_is_recovered_at_every_level) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    auto r = std::make_shared<const LoopRefiner>(c.mesh, LoopOptions{c.levels});
    Eigen::MatrixX3d p0 = noisy(test::positions(c.mesh), 0.05, 3);
    Eigen::MatrixX3d finest = r->refine_to(0, r->finest_level(), p0);
    Hierarchy h = build_hierarchy_from_samples(r, c.mesh, finest);
    const double d = diag(finest);
    for (int j = 0; j < c.levels; ++j) {
      EXPECT_LE(max_dist(h.control[size_t(j)], r->refine_to(0, j, p0)), kRoundTripTol * d)
          << "level " << j;
      if (j > 0) {
        EXPECT_LE(h.details[size_t(j)].cwiseAbs().maxCoeff(), kRoundTripTol * d);
      }
    }
    std::vector<Eigen::MatrixX3d> syn = synthesize(*r, h.control[0], h.details);
    EXPECT_LE(max_dist(syn.back(), finest), kRoundTripTol * d);
  }
}

TEST(Analysis, general_samples_round_trip_and_fit_is_least_squares) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    auto r = std::make_shared<const LoopRefiner>(c.mesh, LoopOptions{c.levels});
    Eigen::MatrixX3d finest =
        noisy(r->refine_to(0, r->finest_level(), test::positions(c.mesh)), 0.01, 5);
    AnalysisReport rep;
    Hierarchy h = build_hierarchy_from_samples(r, c.mesh, finest, {}, &rep);
    const double d = diag(finest);
    // Synthesis from base + details gives the samples back.
    Hierarchy again = hierarchy_from_details(h.base, h.num_levels, h.details);
    EXPECT_LE(max_dist(again.finest(), finest), kRoundTripTol * d);
    for (int j = 0; j < c.levels; ++j)
      EXPECT_LE(max_dist(again.control[size_t(j)], h.control[size_t(j)]), kRoundTripTol * d);
    // Normal equations: the residual is orthogonal to the columns of S_j.
    for (int j = 0; j + 1 < c.levels; ++j) {
      const auto& s = r->subdivision_matrix(j);
      Eigen::MatrixX3d res = finest - s * h.control[size_t(j)];
      Eigen::MatrixX3d g = s.transpose() * res;
      Eigen::MatrixX3d g0 = s.transpose() * (finest.rowwise() - finest.colwise().mean());
      EXPECT_LE(g.cwiseAbs().maxCoeff(), 1e-8 * g0.cwiseAbs().maxCoeff()) << "level " << j;
      // Perturbing the solution increases the residual.
      Eigen::MatrixX3d other = noisy(h.control[size_t(j)], 1e-3, 9);
      EXPECT_GT((finest - s * other).squaredNorm(), res.squaredNorm());
    }
    // Nested spaces: finer levels fit at least as well.
    ASSERT_EQ(int(rep.rms_residual.size()), c.levels);
    for (int j = 0; j + 1 < c.levels; ++j)
      EXPECT_GE(rep.rms_residual[size_t(j)] + 1e-15, rep.rms_residual[size_t(j + 1)]);
    EXPECT_LE(rep.rms_residual.back(), 1e-15);
    EXPECT_GT(rep.rms_residual.front(), 0.0);
  }
}

TEST(Analysis, rigid_transform_of_level0_transforms_every_level) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    auto r = std::make_shared<const LoopRefiner>(c.mesh, LoopOptions{c.levels});
    Eigen::MatrixX3d finest =
        noisy(r->refine_to(0, r->finest_level(), test::positions(c.mesh)), 0.02, 13);
    Hierarchy h = build_hierarchy_from_samples(r, c.mesh, finest);
    ASSERT_GT(h.details.back().cwiseAbs().maxCoeff(), 1e-4);  // real details, not a trivial case
    Eigen::Matrix3d rot =
        Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    Eigen::RowVector3d shift(3.0, -1.5, 0.25);
    auto transform = [&](const Eigen::MatrixX3d& x) -> Eigen::MatrixX3d {
      return (x * rot.transpose()).rowwise() + shift;
    };
    const auto before = h.control;
    h.edit(0, transform(h.control[0]));
    const double d = diag(finest);
    for (int j = 0; j < c.levels; ++j)
      EXPECT_LE(max_dist(h.control[size_t(j)], transform(before[size_t(j)])), kRoundTripTol * d)
          << "level " << j;
    // The same through a fresh synthesis from the stored data.
    Hierarchy again = hierarchy_from_details(h.base, h.num_levels, h.details);
    EXPECT_LE(max_dist(again.finest(), transform(finest)), kRoundTripTol * d);
  }
}

TEST(Analysis, moving_a_vertex_keeps_coarser_levels_and_finer_details) {
  Case c{"torus", test::torus(8, 6, 2.0, 0.7), 4};
  auto r = std::make_shared<const LoopRefiner>(c.mesh, LoopOptions{c.levels});
  Eigen::MatrixX3d finest = noisy(r->refine_to(0, 3, test::positions(c.mesh)), 0.02, 17);
  Hierarchy h = build_hierarchy_from_samples(r, c.mesh, finest);
  const auto before = h;
  Eigen::MatrixX3d edited = h.control[1];
  edited.row(7) += Eigen::RowVector3d(0, 0, 0.5);
  h.edit(1, edited);
  EXPECT_EQ((h.control[0] - before.control[0]).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(max_dist(h.control[1], edited), 0.0);
  for (int j = 2; j < 4; ++j)
    EXPECT_EQ((h.details[size_t(j)] - before.details[size_t(j)]).cwiseAbs().maxCoeff(), 0.0);
  // The edit moved the finer levels near vertex 7 only (it stays a vertex of every level).
  EXPECT_NEAR((h.control[3].row(7) - before.control[3].row(7)).norm(), 0.5, 0.3);
  Eigen::VectorXd moved = (h.control[3] - before.control[3]).rowwise().norm();
  EXPECT_LT((moved.array() > 1e-12).count(), moved.size() / 2);
  // And the result is what synthesis from the edited base + details gives.
  Hierarchy again = hierarchy_from_details(h.base, h.num_levels, h.details);
  EXPECT_LE(max_dist(again.finest(), h.finest()), kRoundTripTol * diag(finest));
}

TEST(Analysis, ceres_and_cholmod_agree) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    auto r = std::make_shared<const LoopRefiner>(c.mesh, LoopOptions{c.levels});
    Eigen::MatrixX3d finest =
        noisy(r->refine_to(0, r->finest_level(), test::positions(c.mesh)), 0.01, 21);
    AnalysisOptions ceres_opts;
    ceres_opts.solver = FitSolver::ceres;
    AnalysisReport a, b;
    auto direct = fit_levels(*r, finest, {}, &a);
    auto ceres = fit_levels(*r, finest, ceres_opts, &b);
    EXPECT_EQ(a.solver, "cholmod");
    EXPECT_EQ(b.solver, "ceres");
    for (int j = 0; j < c.levels; ++j)
      EXPECT_LE(max_dist(direct[size_t(j)], ceres[size_t(j)]), kSolverAgreeTol * diag(finest))
          << "level " << j;
  }
}

// The solver real runs use (issue 18 item 4): levels above cg_min_unknowns (5000 by default) are
// solved by conjugate gradients. The same fit with CG forced on for every level (cg_min_unknowns
// = 1) and off (0) must agree (docs/convert.md: ~3e-12 relative on bunny00), and a CG that cannot
// converge must hand the level to CHOLMOD with a warning and the CHOLMOD answer.
struct CgCase {
  std::unique_ptr<LoopRefiner> r;
  Eigen::MatrixX3d finest;
};
CgCase cg_case() {
  const TriMesh m =
      test::torus(12, 8, 2.0, 0.7);  // 96 vertices; L = 5: 24576 vertices at the finest level
  CgCase c{std::make_unique<LoopRefiner>(m, LoopOptions{5}), {}};
  c.finest = noisy(c.r->refine_to(0, 4, test::positions(m)), 0.01, 41);
  return c;
}

TEST(Analysis, cg_on_and_off_agree) {
  const CgCase c = cg_case();
  AnalysisOptions on, off;
  on.cg_min_unknowns = 1;
  off.cg_min_unknowns = 0;
  AnalysisReport ron, roff;
  const auto x_on = fit_levels(*c.r, c.finest, on, &ron);
  const auto x_off = fit_levels(*c.r, c.finest, off, &roff);
  EXPECT_EQ(ron.solver, "cholmod + cg");
  EXPECT_EQ(roff.solver, "cholmod");
  ASSERT_EQ(ron.level_solver.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(ron.level_solver[size_t(j)], "cg") << "level " << j;
    EXPECT_EQ(roff.level_solver[size_t(j)], "cholmod") << "level " << j;
    const double scale = x_off[size_t(j)].cwiseAbs().maxCoeff();
    EXPECT_LE(max_dist(x_on[size_t(j)], x_off[size_t(j)]), 1e-10 * scale) << "level " << j;
  }
  EXPECT_TRUE(ron.warnings.empty());
  // The default threshold: only the level with more than 5000 control points (level 3, 6144).
  AnalysisReport rdef;
  fit_levels(*c.r, c.finest, {}, &rdef);
  ASSERT_GT(c.r->num_vertices(3), 5000);
  ASSERT_LE(c.r->num_vertices(2), 5000);
  EXPECT_EQ(rdef.level_solver, (std::vector<std::string>{"cholmod", "cholmod", "cholmod", "cg"}));
}

TEST(Analysis, cg_that_does_not_converge_falls_back_to_cholmod) {
  const CgCase c = cg_case();
  AnalysisOptions capped, off;
  capped.cg_min_unknowns = 1;
  capped.cg_max_iterations = 1;
  off.cg_min_unknowns = 0;
  AnalysisReport rc;
  const auto x_capped = fit_levels(*c.r, c.finest, capped, &rc);
  const auto x_off = fit_levels(*c.r, c.finest, off);
  // The finest fitted level is tried first and falls back; the coarser ones go to CHOLMOD directly.
  EXPECT_EQ(rc.level_solver,
            (std::vector<std::string>{"cholmod", "cholmod", "cholmod", "cg -> cholmod"}));
  ASSERT_EQ(rc.warnings.size(), 1u);
  EXPECT_NE(rc.warnings[0].find("did not converge on level 3"), std::string::npos)
      << rc.warnings[0];
  for (int j = 0; j < 4; ++j)
    EXPECT_LE(max_dist(x_capped[size_t(j)], x_off[size_t(j)]),
              1e-12 * x_off[size_t(j)].cwiseAbs().maxCoeff())
        << "level " << j;
  AnalysisOptions bad;
  bad.cg_max_iterations = -1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

TEST(Analysis, robust_fit_resists_outliers) {
  TriMesh m = test::torus(8, 6, 2.0, 0.7);
  LoopRefiner r(m, {4});
  Eigen::MatrixX3d p0 = test::positions(m);
  Eigen::MatrixX3d clean = r.refine_to(0, 3, p0);
  Eigen::MatrixX3d dirty = noisy(clean, 1e-4, 31);
  std::mt19937 rng(37);
  std::uniform_int_distribution<int> pick(0, int(dirty.rows()) - 1);
  for (int k = 0; k < 40; ++k) dirty.row(pick(rng)) += Eigen::RowVector3d(0.8, -0.6, 1.0);
  AnalysisOptions robust;
  robust.robust = true;
  robust.huber_delta = 1e-3;
  Eigen::MatrixX3d ls = fit_level(r, 0, dirty), hub = fit_level(r, 0, dirty, robust);
  const double err_ls = max_dist(ls, p0), err_hub = max_dist(hub, p0);
  EXPECT_LT(err_hub, 0.2 * err_ls) << "least squares " << err_ls << ", Huber " << err_hub;
}

TEST(Analysis, rejects_bad_samples_and_options) {
  LoopRefiner r(test::grid(2, 2), {3});
  EXPECT_THROW(fit_levels(r, Eigen::MatrixX3d::Zero(5, 3)), InvalidInput);
  Eigen::MatrixX3d s = Eigen::MatrixX3d::Zero(r.num_vertices(2), 3);
  s(3, 1) = std::nan("");
  EXPECT_THROW(fit_levels(r, s), InvalidInput);
  AnalysisOptions bad;
  bad.tikhonov = -1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad = {};
  bad.huber_delta = 0;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::multires

namespace semireg::multires {
namespace {

// Umbrella energy sum_i |p_i - mean of its neighbours|^2 of a control mesh.
double membrane_energy(const std::vector<domain::Face>& faces, const Eigen::MatrixX3d& p) {
  std::vector<std::vector<int>> nb(static_cast<size_t>(p.rows()));
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      nb[size_t(f[k])].push_back(f[(k + 1) % 3]);
      nb[size_t(f[(k + 1) % 3])].push_back(f[k]);
    }
  double e = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    auto& n = nb[size_t(i)];
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    Eigen::RowVector3d m = Eigen::RowVector3d::Zero();
    for (int j : n) m += p.row(j);
    e += (p.row(i) - m / double(n.size())).squaredNorm();
  }
  return e;
}

// Issue 11: the fairness term makes coarse cages fairer on noisy samples, keeps the fit's
// translation invariance, the solvers agree, and synthesis still reproduces the samples exactly.
TEST(Analysis, fairness_smooths_coarse_cages_and_synthesis_stays_exact) {
  const TriMesh mesh = test::torus(8, 6, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(mesh, LoopOptions{4});
  const Eigen::MatrixX3d finest = noisy(r->refine_to(0, 3, test::positions(mesh)), 0.05, 11);
  AnalysisOptions plain, fair;
  fair.fairness = 0.5;
  for (int j = 0; j < 3; ++j) {
    const Eigen::MatrixX3d a = fit_level(*r, j, finest, plain), b = fit_level(*r, j, finest, fair);
    EXPECT_LT(membrane_energy(r->faces(j), b), membrane_energy(r->faces(j), a)) << j;
    // The plain fit has the smaller data residual: it is the least-squares solution.
    EXPECT_LT((finest - r->refine_to(j, 3, a)).squaredNorm(),
              (finest - r->refine_to(j, 3, b)).squaredNorm());
    DirectFitter fitter(*r, fair);
    EXPECT_LE(max_dist(fitter.fit(j, finest), b), 1e-12 * diag(finest)) << j;
    AnalysisOptions ceres = fair;
    ceres.solver = FitSolver::ceres;
    EXPECT_LE(max_dist(fit_level(*r, j, finest, ceres), b), kSolverAgreeTol * diag(finest)) << j;
    const Eigen::RowVector3d shift(3.0, -2.0, 1.0);
    const Eigen::MatrixX3d moved = fit_level(*r, j, finest.rowwise() + shift, fair);
    EXPECT_LE(max_dist(moved.rowwise() - shift, b), 1e-9 * diag(finest)) << j;
  }
  Hierarchy h = build_hierarchy_from_samples(r, mesh, finest, fair);
  const std::vector<Eigen::MatrixX3d> syn = synthesize(*r, h.control[0], h.details);
  EXPECT_LE(max_dist(syn.back(), finest), kRoundTripTol * diag(finest));
  AnalysisOptions bad;
  bad.fairness = -0.1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.fairness = 11;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

// Issue 11: the anchor (mu_j |p - r_j|^2) and the membrane on the displacement from the samples
// (|U_j (p - r_j)|^2), r_j the samples at level j's vertices. A growing anchor pulls the cage to
// r_j; the membrane from the samples lowers |U (p - r)|^2 at the price of the data residual;
// every solver gives the same answer; translation invariance and exact synthesis stay.
TEST(Analysis, anchor_and_fairness_from_the_samples) {
  const TriMesh mesh = test::torus(8, 6, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(mesh, LoopOptions{4});
  const Eigen::MatrixX3d finest = noisy(r->refine_to(0, 3, test::positions(mesh)), 0.05, 12);
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    const Eigen::MatrixX3d ref = finest.topRows(r->num_vertices(j));
    double last = max_dist(fit_level(*r, j, finest, {}), ref);
    for (double w : {0.1, 1.0, 10.0}) {
      AnalysisOptions o;
      o.anchor = w;
      const Eigen::MatrixX3d x = fit_level(*r, j, finest, o);
      const double d = max_dist(x, ref);
      EXPECT_LT(d, last) << "anchor " << w;
      last = d;
      DirectFitter fitter(*r, o);
      EXPECT_LE(max_dist(fitter.fit(j, finest), x), 1e-12 * diag(finest));
      AnalysisOptions ceres = o;
      ceres.solver = FitSolver::ceres;
      EXPECT_LE(max_dist(fit_level(*r, j, finest, ceres), x), kSolverAgreeTol * diag(finest));
      const Eigen::RowVector3d shift(3.0, -2.0, 1.0);
      const Eigen::MatrixX3d moved = fit_level(*r, j, finest.rowwise() + shift, o);
      EXPECT_LE(max_dist(moved.rowwise() - shift, x), 1e-9 * diag(finest));
    }
    // Membrane from the samples: a smaller |U (p - r)|^2 than the plain fit, a larger residual.
    AnalysisOptions fs;
    fs.fairness = 0.5;
    fs.fairness_reference = AnalysisOptions::FairnessReference::samples;
    const Eigen::MatrixX3d plain = fit_level(*r, j, finest, {});
    const Eigen::MatrixX3d x = fit_level(*r, j, finest, fs);
    EXPECT_LT(membrane_energy(r->faces(j), x - ref), membrane_energy(r->faces(j), plain - ref));
    EXPECT_LT((finest - r->refine_to(j, 3, plain)).squaredNorm(),
              (finest - r->refine_to(j, 3, x)).squaredNorm());
    DirectFitter fitter(*r, fs);
    EXPECT_LE(max_dist(fitter.fit(j, finest), x), 1e-12 * diag(finest));
    AnalysisOptions ceres = fs;
    ceres.solver = FitSolver::ceres;
    EXPECT_LE(max_dist(fit_level(*r, j, finest, ceres), x), kSolverAgreeTol * diag(finest));
  }
  AnalysisOptions both;
  both.anchor = 1.0;
  both.fairness = 0.5;
  both.fairness_reference = AnalysisOptions::FairnessReference::samples;
  Hierarchy h = build_hierarchy_from_samples(r, mesh, finest, both);
  const std::vector<Eigen::MatrixX3d> syn = synthesize(*r, h.control[0], h.details);
  EXPECT_LE(max_dist(syn.back(), finest), kRoundTripTol * diag(finest));
  AnalysisOptions bad;
  bad.anchor = -0.1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.anchor = 11;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

// Issue 11: the normal fit. Samples of a subdivision surface moved along their tangent planes
// (what the shooting's tangential distortion does): the normal fit is a majorise-minimise of
// the residual along the sample normals, so it ends with a smaller normal residual than the plain
// fit (and a larger 3D one: the plain fit is the 3D least-squares optimum). DirectFitter and
// fit_level agree, Ceres too, and synthesis still reproduces the samples.
TEST(Analysis, normal_fit_frees_the_tangential_placement) {
  const TriMesh mesh = test::torus(8, 6, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(mesh, LoopOptions{4});
  const Eigen::MatrixX3d exact = r->refine_to(0, 3, test::positions(mesh));
  const std::vector<domain::Vec3> vn = domain::vertex_normals(r->mesh(3, exact));
  const Eigen::MatrixX3d noise = noisy(Eigen::MatrixX3d::Zero(exact.rows(), 3), 0.03, 13);
  Eigen::MatrixX3d finest = exact;
  Eigen::MatrixX3d n(exact.rows(), 3);
  for (Eigen::Index i = 0; i < exact.rows(); ++i) {
    const domain::Vec3& ni = vn[size_t(i)];
    const domain::Vec3 e = noise.row(i).transpose();
    finest.row(i) += (e - ni * ni.dot(e)).transpose();  // tangential only
  }
  const std::vector<domain::Vec3> sn = domain::vertex_normals(r->mesh(3, finest));
  for (Eigen::Index i = 0; i < n.rows(); ++i) n.row(i) = sn[size_t(i)].transpose();
  auto normal_residual = [&](int j, const Eigen::MatrixX3d& x) {
    return (finest - r->refine_to(j, 3, x)).cwiseProduct(n).rowwise().sum().squaredNorm();
  };
  AnalysisOptions nf;
  nf.normal_fit_iterations = 10;
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    const Eigen::MatrixX3d plain = fit_level(*r, j, finest, {});
    const Eigen::MatrixX3d x = fit_level(*r, j, finest, nf);
    EXPECT_LT(normal_residual(j, x), 0.99 * normal_residual(j, plain))
        << normal_residual(j, x) << " vs " << normal_residual(j, plain);
    EXPECT_GT((finest - r->refine_to(j, 3, x)).squaredNorm(),
              (finest - r->refine_to(j, 3, plain)).squaredNorm());
    DirectFitter fitter(*r, nf);
    EXPECT_LE(max_dist(fitter.fit(j, finest), x), 1e-12 * diag(finest));
    if (j > 0) continue;  // Ceres refits: slow, level 0 is enough
    AnalysisOptions ceres = nf;
    ceres.solver = FitSolver::ceres;
    EXPECT_LE(max_dist(fit_level(*r, j, finest, ceres), x), kSolverAgreeTol * diag(finest));
  }
  // Above normal_fit_max_level the plain data term is kept.
  nf.normal_fit_max_level = 0;
  EXPECT_LE(max_dist(fit_level(*r, 1, finest, nf), fit_level(*r, 1, finest, {})),
            1e-12 * diag(finest));
  AnalysisOptions all;  // convert's defaults (hierarchy_analysis_defaults)
  all.fairness = 0.05;
  all.normal_fit_iterations = 10;
  all.normal_fit_max_level = 2;
  all.anchor = 0.1;
  all.fairness_decay = 0.5;
  Hierarchy h = build_hierarchy_from_samples(r, mesh, finest, all);
  const std::vector<Eigen::MatrixX3d> syn = synthesize(*r, h.control[0], h.details);
  EXPECT_LE(max_dist(syn.back(), finest), kRoundTripTol * diag(finest));
  AnalysisOptions bad;
  bad.normal_fit_iterations = -1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.normal_fit_iterations = 1;
  bad.fairness_decay = 0;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

// Issue 11: the fold rounds. Noisy samples crumple the coarse cages of the plain fair fit; the
// rounds that weight the fairness up at the folds' vertices leave fewer folds (measured by the
// project's fold statistics, not the analysis' own count), change nothing on a level without a
// fold, agree between fit_level and DirectFitter, and synthesis still reproduces the samples.
TEST(Analysis, fold_rounds_unfold_coarse_cages) {
  const TriMesh mesh = test::torus(8, 6, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(mesh, LoopOptions{4});
  const Eigen::MatrixX3d exact = r->refine_to(0, 3, test::positions(mesh));
  const Eigen::MatrixX3d finest = noisy(exact, 0.25, 5);
  domain::MeshQualityOptions mq;
  mq.self_intersection_max_faces = 0;
  auto folds = [&](int j, const Eigen::MatrixX3d& x) {
    return domain::measure_mesh_quality(r->mesh(j, x), mq).folds_120;
  };
  AnalysisOptions fair;
  fair.fairness = 0.05;
  fair.fairness_decay = 0.5;
  AnalysisOptions rounds = fair;
  rounds.fold_rounds = 3;
  // The noise is in the samples themselves here, so the extra weight is measured from zero (the
  // default reference, the samples, would keep their crumple; on shot samples, which lie on the
  // surface, it keeps the cage's offset instead: docs/convert.md).
  rounds.fold_reference = AnalysisOptions::FairnessReference::zero;
  rounds.fold_residual_budget = 100;  // no guard: the test is about the unfolding
  int before = 0, after = 0;
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    const Eigen::MatrixX3d a = fit_level(*r, j, finest, fair);
    const Eigen::MatrixX3d b = fit_level(*r, j, finest, rounds);
    before += folds(j, a);
    after += folds(j, b);
    EXPECT_LE(folds(j, b), folds(j, a));
    if (folds(j, a) == 0) {
      EXPECT_LE(max_dist(a, b), 1e-12 * diag(finest));
    }
    DirectFitter fitter(*r, rounds);
    EXPECT_LE(max_dist(fitter.fit(j, finest), b), 1e-12 * diag(finest));
  }
  EXPECT_GT(before, 0) << "the noise must fold the plain fair cages for this test to mean anything";
  EXPECT_LT(after, before);
  // Exact samples: no fold, so the rounds change nothing.
  EXPECT_LE(max_dist(fit_level(*r, 0, exact, rounds), fit_level(*r, 0, exact, fair)),
            1e-12 * diag(exact));
  // The default reference (samples), on level 2 (it folds): the three solver paths agree, and
  // synthesis stays exact.
  AnalysisOptions to_samples = fair;
  to_samples.fold_rounds = 3;
  to_samples.fold_residual_budget = 100;
  // The budget: 0 undoes every round that costs residual; a budget keeps the residual within it.
  AnalysisOptions none = to_samples;
  none.fold_residual_budget = 0;
  EXPECT_LE(max_dist(fit_level(*r, 2, finest, none), fit_level(*r, 2, finest, fair)),
            1e-12 * diag(finest));
  AnalysisOptions guarded = to_samples;
  guarded.fold_residual_budget = 0.05;
  auto res = [&](const Eigen::MatrixX3d& x) { return (finest - r->refine_to(2, 3, x)).norm(); };
  EXPECT_LE(res(fit_level(*r, 2, finest, guarded)),
            1.05 * res(fit_level(*r, 2, finest, fair)) + 1e-12);
  const Eigen::MatrixX3d s2 = fit_level(*r, 2, finest, to_samples);
  EXPECT_GT(max_dist(s2, fit_level(*r, 2, finest, fair)), 1e-6 * diag(finest));
  DirectFitter fitter2(*r, to_samples);
  EXPECT_LE(max_dist(fitter2.fit(2, finest), s2), 1e-12 * diag(finest));
  EXPECT_LE(max_dist(fitter2.fit(2, finest, false), fit_level(*r, 2, finest, fair)),
            1e-12 * diag(finest));
  AnalysisOptions ceres = to_samples;
  ceres.solver = FitSolver::ceres;
  EXPECT_LE(max_dist(fit_level(*r, 2, finest, ceres), s2), kSolverAgreeTol * diag(finest));
  for (const AnalysisOptions& o : {rounds, to_samples}) {
    Hierarchy h = build_hierarchy_from_samples(r, mesh, finest, o);
    const std::vector<Eigen::MatrixX3d> syn = synthesize(*r, h.control[0], h.details);
    EXPECT_LE(max_dist(syn.back(), finest), kRoundTripTol * diag(finest));
  }
  AnalysisOptions bad;
  bad.fold_rounds = 11;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.fold_rounds = 1;
  bad.fold_boost = 0.5;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.fold_boost = 8;
  bad.fold_angle = 180;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.fold_angle = 120;
  bad.fold_residual_budget = -0.1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

// Issue 11: the bending rounds. Noisy samples between on-surface samples at the coarse vertices
// (r_j lies on the surface, as shot samples do) crumple the plain fair cages; the hinge term
// measured from r_j, weighted per edge by how far it turns, leaves fewer folds (the project's
// fold statistics), agrees between fit_level, DirectFitter and Ceres, keeps synthesis exact, and
// a zero budget undoes every round.
TEST(Analysis, bending_rounds_unfold_coarse_cages) {
  const TriMesh mesh = test::torus(8, 6, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(mesh, LoopOptions{4});
  const Eigen::MatrixX3d exact = r->refine_to(0, 3, test::positions(mesh));
  Eigen::MatrixX3d finest = noisy(exact, 0.25, 5);
  const Eigen::Index n2 = r->num_vertices(2);
  finest.topRows(n2) = exact.topRows(n2);
  domain::MeshQualityOptions mq;
  mq.self_intersection_max_faces = 0;
  auto folds = [&](int j, const Eigen::MatrixX3d& x) {
    return domain::measure_mesh_quality(r->mesh(j, x), mq).folds_120;
  };
  AnalysisOptions fair;
  fair.fairness = 0.05;
  fair.fairness_decay = 0.5;
  AnalysisOptions bend = fair;
  bend.bending_rounds = 3;
  bend.bending = 10;
  bend.fold_residual_budget = 100;  // no guard: the test is about the unfolding
  int before = 0, after = 0;
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    const Eigen::MatrixX3d a = fit_level(*r, j, finest, fair);
    const Eigen::MatrixX3d b = fit_level(*r, j, finest, bend);
    before += folds(j, a);
    after += folds(j, b);
    EXPECT_LE(folds(j, b), folds(j, a));
    DirectFitter fitter(*r, bend);
    EXPECT_LE(max_dist(fitter.fit(j, finest), b), 1e-12 * diag(finest));
  }
  EXPECT_GT(before, 0) << "the noise must fold the plain fair cages for this test to mean anything";
  EXPECT_LT(after, before);
  AnalysisOptions ceres = bend;
  ceres.solver = FitSolver::ceres;
  EXPECT_LE(max_dist(fit_level(*r, 1, finest, ceres), fit_level(*r, 1, finest, bend)),
            kSolverAgreeTol * diag(finest));
  AnalysisOptions none = bend;
  none.fold_residual_budget = 0;
  EXPECT_LE(max_dist(fit_level(*r, 1, finest, none), fit_level(*r, 1, finest, fair)),
            1e-12 * diag(finest));
  // With the fold rounds too (their kept rows stay under the bending rows).
  AnalysisOptions both = bend;
  both.fold_rounds = 3;
  for (const AnalysisOptions& o : {bend, both}) {
    Hierarchy h = build_hierarchy_from_samples(r, mesh, finest, o);
    const std::vector<Eigen::MatrixX3d> syn = synthesize(*r, h.control[0], h.details);
    EXPECT_LE(max_dist(syn.back(), finest), kRoundTripTol * diag(finest));
  }
  AnalysisOptions bad;
  bad.bending_rounds = 11;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad.bending_rounds = 1;
  bad.bending = -1;
  EXPECT_THROW(bad.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::multires
