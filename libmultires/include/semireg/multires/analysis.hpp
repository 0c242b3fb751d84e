#pragma once
//! \file analysis.hpp
//! Analysis (paper §4, eq. 1): for every level j < L-1 the control points
//!   p^j = argmin_p  sum_w || p^{L-1}_w - [S_j p]_w ||^2      (S_j: level j -> finest, stencils)
//! over the finest-level samples p^{L-1}, then details d^j = p^j - S p^{j-1} in local frames
//! (synthesis.hpp). The three coordinates decouple, so one factorisation of S_j^T S_j (+ a tiny
//! Tikhonov term for rank-deficient cases, applied around the sample centroid so the fit stays
//! translation invariant) serves x, y and z. Solvers: CHOLMOD supernodal Cholesky through Eigen
//! (default, fastest), or Ceres (analytic Jacobians, one scalar parameter block per control
//! point and coordinate); the robust fit (Huber loss, for noisy scans) always uses Ceres.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "semireg/multires/loop_refiner.hpp"

namespace semireg::multires {

enum class FitSolver {
  direct,  //!< CHOLMOD supernodal LLT of the normal equations (Eigen CholmodSupport)
  ceres,   //!< Ceres SPARSE_NORMAL_CHOLESKY (SuiteSparse), one Gauss-Newton step when not robust
};

struct AnalysisOptions {
  //! Linear solver of the least-squares fit; `robust` forces ceres.
  FitSolver solver = FitSolver::direct;
  //! Huber loss on each coordinate residual (noisy scans). Needs solver ceres or is forced to it.
  bool robust = false;
  //! Huber threshold, as a fraction of the samples' bounding-box diagonal. Range (0, 1].
  double huber_delta = 1e-3;
  //! Tikhonov weight relative to the mean diagonal of S^T S. Range [0, 1e-3].
  double tikhonov = 1e-12;
  //! Fair cages: the fit of level j minimises
  //!   |S_j p - p^{L-1}|^2 + lambda_j |U_j p|^2,
  //!   lambda_j = fairness * 4^-j * mean diag(S_j^T S_j) / mean diag(U_j^T U_j),
  //! U_j the umbrella operator of level j's control mesh (p_i minus the mean of its neighbours):
  //! a membrane energy that damps the high-frequency control patterns eq. 1 barely sees (they
  //! vanish under subdivision) and that swing coarse control points off the surface. 0 = the
  //! paper's plain fit (the default here; convert uses hierarchy_analysis_defaults(), 0.05). The
  //! 4^-j: coarse cages need it most, finer levels pay more error for it.
  //! Synthesis stays exact (the details store whatever the fit leaves). Range [0, 10];
  //! docs/convert.md has the measurement.
  double fairness = 0.0;
  //! Where the fairness term measures from (issue 11): `zero` = |U_j p|^2 above (a membrane on
  //! the cage itself, which also shrinks it); `samples` = |U_j (p - r_j)|^2 with r_j the samples at
  //! level j's own vertices (parents keep their indices): a membrane on the displacement from
  //! the interpolating cage, which lies on the input, so a smooth offset costs nothing.
  enum class FairnessReference { zero, samples } fairness_reference = FairnessReference::zero;
  //! Anchor (issue 11): adds mu_j |p - r_j|^2, mu_j = anchor * 4^-j * mean diag(S_j^T S_j), r_j
  //! as for FairnessReference::samples: a Tikhonov pull of each control point towards its own
  //! surface sample. 0 = off. Range [0, 10].
  double anchor = 0.0;
  //! Normal fit (issue 11): after the fit of a level j <= normal_fit_max_level, this many refits
  //! to targets t = q + n n^T (p - q) -- q the current fit refined to the finest level, n the
  //! unit vertex normals of the finest control mesh of the samples p: the data term then only
  //! holds the surface's position across it, not the samples' tangential placement (which the
  //! shooting distorts and the plain fit copies into the coarse cages as folds), and the fairness
  //! evens the cage out along the surface. 0 = off. Range [0, 100].
  int normal_fit_iterations = 0;
  int normal_fit_max_level = 2;  //!< levels above keep the plain data term; [0, 7]
  //! Fold-aware fairness (issue 11): after the fit of a level (with its normal fit), the vertices
  //! of both faces at every interior edge of the level's control mesh that turns by more than
  //! fold_angle degrees get their umbrella rows of the fairness term weighted fold_boost times
  //! more (cumulative over rounds), and the level is refitted (the normal-fit levels with
  //! max(1, normal_fit_iterations / 2) normal refits, the others once); up to this many rounds,
  //! fewer when a round leaves no fold. Local: the rest of the cage keeps the uniform weight, so
  //! the limit error barely moves. Needs fairness > 0. 0 = off. Range [0, 10].
  int fold_rounds = 0;
  double fold_boost = 8.0;    //!< [1, 1000]
  double fold_angle = 120.0;  //!< degrees, [10, 179]
  //! What the fold rounds' extra weight lambda_j (w_i - 1) measures from: `samples` (the
  //! default) = |U_j (p - r_j)|^2 at the fold's vertices, so the cage keeps its offset from the
  //! surface (no shrinking, which cost limit RMS); `zero` = |U_j p|^2 like the uniform term.
  FairnessReference fold_reference = FairnessReference::samples;
  //! A fold (or bending) round is kept only while the level's data residual (RMS of p^{L-1} - S_j
  //! p^j, along the samples' normals on the normal-fit levels) stays within (1 + this) times that
  //! of the fit without rounds; the first round that exceeds it is undone and the rounds stop.
  //! Range [0, 100]; 100 = no guard.
  double fold_residual_budget = 0.05;
  //! Bending rounds (issue 11): after the fit of a level (with its normal fit and fold rounds),
  //! up to this many refits that add, per interior edge e = (a, b) of the level's control mesh
  //! with opposite vertices c, d, the linearised bending term
  //!   nu_j w_e |B_e (p - r_j)|^2,  B_e p = (p_c + p_d - p_a - p_b) / 2,
  //! nu_j = bending * fairness_decay^j * mean diag(S_j^T S_j) / (#interior edges / #V_j), r_j the
  //! samples at the level's vertices (as FairnessReference::samples). w_e accumulates
  //! ((1 - cos theta_e) / 2)^2 of the cage's turning angle theta_e in every round (a fold of 120
  //! degrees adds 0.56, a 30-degree bend 0.004), so the term acts on the dihedral of the folded
  //! hinges and grows where they stay folded; the rounds stop early once no edge turns by more
  //! than fold_angle, and fold_residual_budget guards them like the fold rounds. Independent of
  //! `fairness`. 0 = off. Ranges [0, 10] and [0, 1000].
  int bending_rounds = 0;
  double bending = 0.0;
  //! The fairness and anchor weights of level j carry fairness_decay^j (0.25: a quarter per
  //! level, see `fairness`). Range (0, 1].
  double fairness_decay = 0.25;
  //! Direct solver, fit_levels / DirectFitter: levels with more control points than this are
  //! solved by conjugate gradients on the same normal equations (warm start: the samples at the
  //! level's vertices; relative residual cg_tolerance), the others by CHOLMOD; a CG that does
  //! not converge falls back to CHOLMOD. 0 = CHOLMOD everywhere. >= 0. (bunny00, L = 6: CG
  //! needs 45 iterations on level 4, 0.12 s against 1.0 s for the factorisation; the control
  //! points differ by ~3e-12 relative.) fit_level() always uses CHOLMOD.
  int cg_min_unknowns = 5000;
  double cg_tolerance = 1e-13;  //!< (0, 1e-6]
  //! CG iteration cap per coordinate; 0 = max(200, #V_j / 50). >= 0. A cap CG cannot meet sends
  //! the level to CHOLMOD (the tests force the fallback with 1).
  int cg_max_iterations = 0;
  //! Ceres threads. Range [1, 64].
  int num_threads = 2;
  //! Throws InvalidOptions naming the field, the value and the rule.
  void validate() const;
};

struct AnalysisReport {
  std::string solver;  //!< "cholmod", "cholmod + cg" or "ceres" (+ " huber")
  //! per level j < L-1: the solver that produced it: "cholmod", "cg", "cg -> cholmod" (CG did not
  //! converge, CHOLMOD solved it; also a warning) or "ceres"
  std::vector<std::string> level_solver;
  std::vector<int> num_control;       //!< #V_j per level
  std::vector<double> rms_residual;   //!< per level j: RMS of p^{L-1} - S_j p^j (world units)
  std::vector<double> level_seconds;  //!< per level j: matrix + factorisation + solve
  double matrix_seconds = 0;          //!< building the subdivision matrices
  double seconds = 0;
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! The direct (CHOLMOD) fits of one refiner for any number of sample sets: the normal matrices
//! A_j = S_j^T S_j (built by the one-step recursion, shared down the levels) and their
//! factorisations are made once, on first use, and reused (convert: the reshoot passes, then the
//! final analysis). Results equal fit_level / fit_levels with FitSolver::direct bit for bit.
//! Not for concurrent use; the refiner must outlive it.
class DirectFitter {
 public:
  //! \throws InvalidOptions for bad options (only tikhonov and fairness matter here).
  DirectFitter(const LoopRefiner& refiner, const AnalysisOptions& options = {});
  ~DirectFitter();
  DirectFitter(const DirectFitter&) = delete;
  DirectFitter& operator=(const DirectFitter&) = delete;
  //! The fit of level j < L-1 of `finest` (#V_{L-1} x 3). \throws as fit_level.
  //! `fold_rounds` false skips AnalysisOptions::fold_rounds and bending_rounds (convert's reshoot
  //! fits: the rounds are for the cages, and a fairer reshoot surface moved the samples and cost
  //! finest RMS).
  Eigen::MatrixX3d fit(int level, const Eigen::MatrixX3d& finest, bool fold_rounds = true);
  //! Normal matrices and factorisations of levels [lowest, L-2] made ahead (factorisations in
  //! parallel); per-level seconds of that work are added to `level_seconds` if not null.
  void prepare(int lowest, std::vector<double>* level_seconds = nullptr);
  //! The solver of the last fit(): "cholmod", "cg" or "cg -> cholmod".
  const std::string& last_solver() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! The fitted control points of every level: result[j] is #V_j x 3, result[L-1] = `finest`.
//! \throws InvalidInput when `finest` does not have #V_{L-1} finite rows; SolverFailure when a
//!   factorisation fails. `fitter` (direct solver only; null = a fresh one) reuses the normal
//!   matrices and factorisations of earlier fits of the same refiner.
std::vector<Eigen::MatrixX3d> fit_levels(const LoopRefiner& refiner, const Eigen::MatrixX3d& finest,
                                         const AnalysisOptions& options = {},
                                         AnalysisReport* report = nullptr,
                                         DirectFitter* fitter = nullptr);

//! The fit of one level j < L-1 (used by fit_levels and the benchmarks).
Eigen::MatrixX3d fit_level(const LoopRefiner& refiner, int level, const Eigen::MatrixX3d& finest,
                           const AnalysisOptions& options = {});

//! Details of every level from fitted control points: result[0] = 0 x 3 (level 0 keeps its
//! control points), result[j] = encode_details(j, control[j-1], control[j]).
std::vector<Eigen::MatrixX3d> analyze_details(const LoopRefiner& refiner,
                                              const std::vector<Eigen::MatrixX3d>& control);

}  // namespace semireg::multires
