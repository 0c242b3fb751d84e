#include "semireg/multires/analysis.hpp"

#include <ceres/ceres.h>
#include <tbb/task_group.h>

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/multires/synthesis.hpp"

namespace semireg::multires {

using SpMat = Eigen::SparseMatrix<double>;
using RowSpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

void AnalysisOptions::validate() const {
  if (!(huber_delta > 0.0 && huber_delta <= 1.0))
    throw InvalidOptions("AnalysisOptions.huber_delta = " + std::to_string(huber_delta) +
                         ": must be in (0, 1]");
  if (!(tikhonov >= 0.0 && tikhonov <= 1e-3))
    throw InvalidOptions("AnalysisOptions.tikhonov = " + std::to_string(tikhonov) +
                         ": must be in [0, 1e-3]");
  if (!(fairness >= 0.0 && fairness <= 10.0))
    throw InvalidOptions("AnalysisOptions.fairness = " + std::to_string(fairness) +
                         ": must be in [0, 10]");
  if (normal_fit_iterations < 0 || normal_fit_iterations > 100)
    throw InvalidOptions("AnalysisOptions.normal_fit_iterations = " +
                         std::to_string(normal_fit_iterations) + ": must be in [0, 100]");
  if (normal_fit_max_level < 0 || normal_fit_max_level > 7)
    throw InvalidOptions("AnalysisOptions.normal_fit_max_level = " +
                         std::to_string(normal_fit_max_level) + ": must be in [0, 7]");
  if (!(fairness_decay > 0.0 && fairness_decay <= 1.0))
    throw InvalidOptions("AnalysisOptions.fairness_decay = " + std::to_string(fairness_decay) +
                         ": must be in (0, 1]");
  if (!(anchor >= 0.0 && anchor <= 10.0))
    throw InvalidOptions("AnalysisOptions.anchor = " + std::to_string(anchor) +
                         ": must be in [0, 10]");
  if (bending_rounds < 0 || bending_rounds > 10)
    throw InvalidOptions("AnalysisOptions.bending_rounds = " + std::to_string(bending_rounds) +
                         ": must be in [0, 10]");
  if (!(bending >= 0.0 && bending <= 1000.0))
    throw InvalidOptions("AnalysisOptions.bending = " + std::to_string(bending) +
                         ": must be in [0, 1000]");
  if (fold_rounds < 0 || fold_rounds > 10)
    throw InvalidOptions("AnalysisOptions.fold_rounds = " + std::to_string(fold_rounds) +
                         ": must be in [0, 10]");
  if (!(fold_boost >= 1.0 && fold_boost <= 1000.0))
    throw InvalidOptions("AnalysisOptions.fold_boost = " + std::to_string(fold_boost) +
                         ": must be in [1, 1000]");
  if (!(fold_residual_budget >= 0.0 && fold_residual_budget <= 100.0))
    throw InvalidOptions("AnalysisOptions.fold_residual_budget = " +
                         std::to_string(fold_residual_budget) + ": must be in [0, 100]");
  if (!(fold_angle >= 10.0 && fold_angle <= 179.0))
    throw InvalidOptions("AnalysisOptions.fold_angle = " + std::to_string(fold_angle) +
                         ": must be in [10, 179]");
  if (cg_min_unknowns < 0)
    throw InvalidOptions("AnalysisOptions.cg_min_unknowns = " + std::to_string(cg_min_unknowns) +
                         ": must be >= 0");
  if (!(cg_tolerance > 0.0 && cg_tolerance <= 1e-6))
    throw InvalidOptions("AnalysisOptions.cg_tolerance = " + std::to_string(cg_tolerance) +
                         ": must be in (0, 1e-6]");
  if (cg_max_iterations < 0)
    throw InvalidOptions("AnalysisOptions.cg_max_iterations = " +
                         std::to_string(cg_max_iterations) + ": must be >= 0");
  if (num_threads < 1 || num_threads > 64)
    throw InvalidOptions("AnalysisOptions.num_threads = " + std::to_string(num_threads) +
                         ": must be in [1, 64]");
}

std::string AnalysisReport::brief() const {
  std::ostringstream os;
  os << "analysis (" << solver << "): " << num_control.size() << " levels, " << seconds << " s";
  for (size_t j = 0; j < rms_residual.size(); ++j)
    os << (j ? ", " : "; rms residual ") << "L" << j << " " << rms_residual[j];
  return os.str();
}

namespace {

void check_samples(const LoopRefiner& refiner, const Eigen::MatrixX3d& finest) {
  const int n = refiner.num_vertices(refiner.num_levels() - 1);
  if (finest.rows() != n)
    throw InvalidInput("analysis: " + std::to_string(finest.rows()) +
                       " samples for a finest level of " + std::to_string(n) + " vertices");
  for (Eigen::Index i = 0; i < finest.rows(); ++i)
    if (!finest.row(i).allFinite())
      throw InvalidInput("analysis: sample " + std::to_string(i) + " is not finite");
}

double diagonal_of(const Eigen::MatrixX3d& x) {
  return (x.colwise().maxCoeff() - x.colwise().minCoeff()).norm();
}

// Fairness (AnalysisOptions::fairness): the membrane energy lambda_j |U p|^2 of the level's control
// mesh, U the umbrella operator (p_i minus the mean of its neighbours), lambda_j scaled to the data
// term so that one weight means the same at every level. U annihilates constants: the fit stays
// translation invariant.
SpMat umbrella(const std::vector<domain::Face>& faces, int nv) {
  std::vector<std::vector<int>> nb(static_cast<size_t>(nv));
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[static_cast<size_t>(k)], b = f[static_cast<size_t>((k + 1) % 3)];
      nb[static_cast<size_t>(a)].push_back(b);
      nb[static_cast<size_t>(b)].push_back(a);
    }
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < nv; ++i) {
    auto& n = nb[static_cast<size_t>(i)];
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    if (n.empty()) continue;
    t.emplace_back(i, i, 1.0);
    for (int j : n) t.emplace_back(i, j, -1.0 / static_cast<double>(n.size()));
  }
  SpMat u(nv, nv);
  u.setFromTriplets(t.begin(), t.end());
  return u;
}

// sqrt(lambda_j) U for a level whose normal matrix has mean diagonal `mean_diag_a`, lambda_j =
// fairness * mean_diag_a / mean diag(U^T U); empty when fairness is 0. `w` (fold reweighting,
// may be null): per-vertex weights of the umbrella rows, row i scaled by sqrt(w_i).
RowSpMat fairness_rows(const LoopRefiner& r, int level, double mean_diag_a, double fairness,
                       double decay, const Eigen::VectorXd* w = nullptr) {
  if (!(fairness > 0)) return RowSpMat();
  const SpMat u = umbrella(r.faces(level), r.num_vertices(level));
  const double utu_diag = u.squaredNorm() / std::max<Eigen::Index>(1, u.cols());
  // Coarse cages need it most; finer levels are better conditioned and pay more in error for it
  // (measured: the same weight at level 2 raised its limit RMS by 12-17 %): a quarter per level.
  const double wl = fairness * std::pow(decay, level);
  const RowSpMat rows(std::sqrt(wl * mean_diag_a / std::max(1e-300, utu_diag)) * u);
  if (!w) return rows;
  return RowSpMat(w->cwiseSqrt().asDiagonal() * rows);
}

// lambda_j U^T W U for the normal matrix `a` of level j (empty when fairness is 0; W = I when
// `w` is null).
SpMat fairness_matrix(const LoopRefiner& r, int level, const SpMat& a, double fairness,
                      double decay, const Eigen::VectorXd* w = nullptr) {
  if (!(fairness > 0)) return SpMat();
  const SpMat rows = fairness_rows(r, level, a.diagonal().mean(), fairness, decay, w);
  return SpMat(rows.transpose()) * rows;
}

// An interior edge (a, b) of a control mesh, its two faces f, g and their vertices c, d opposite
// the edge.
struct Hinge {
  int a, b, c, d, f, g;
};

// The interior edges (exactly two faces) of `faces`.
std::vector<Hinge> interior_hinges(const std::vector<domain::Face>& faces) {
  // (min vertex, max vertex, face, opposite vertex) per half-edge; an interior edge is two
  // adjacent entries.
  std::vector<std::array<int, 4>> he;
  he.reserve(3 * faces.size());
  for (size_t f = 0; f < faces.size(); ++f)
    for (size_t k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3], c = faces[f][(k + 2) % 3];
      he.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f), c});
    }
  std::sort(he.begin(), he.end());
  std::vector<Hinge> out;
  for (size_t i = 0; i + 1 < he.size(); ++i) {
    if (he[i][0] != he[i + 1][0] || he[i][1] != he[i + 1][1]) continue;
    if (i + 2 < he.size() && he[i + 2][0] == he[i][0] && he[i + 2][1] == he[i][1]) continue;
    if (i > 0 && he[i - 1][0] == he[i][0] && he[i - 1][1] == he[i][1]) continue;
    out.push_back({he[i][0], he[i][1], he[i][3], he[i + 1][3], he[i][2], he[i + 1][2]});
  }
  return out;
}

// Unit face normals of (faces, x); zero for a degenerate face.
std::vector<Eigen::Vector3d> unit_face_normals(const std::vector<domain::Face>& faces,
                                               const Eigen::MatrixX3d& x) {
  std::vector<Eigen::Vector3d> n(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    const Eigen::Vector3d a = x.row(t[0]).transpose(), b = x.row(t[1]).transpose(),
                          c = x.row(t[2]).transpose();
    n[f] = (b - a).cross(c - a);
    const double len = n[f].norm();
    n[f] = len > 0 ? Eigen::Vector3d(n[f] / len) : Eigen::Vector3d::Zero();
  }
  return n;
}

// Fold reweighting (AnalysisOptions::fold_rounds): multiplies by `boost` the weight w_i of every
// vertex of both faces at each interior edge of (faces, x) whose face normals turn by more than
// the angle whose cosine is `cos_limit`; w starts at 1. Returns the number of such edges.
int boost_fold_weights(const std::vector<domain::Face>& faces, const std::vector<Hinge>& hinges,
                       const Eigen::MatrixX3d& x, double cos_limit, double boost,
                       Eigen::VectorXd* w) {
  if (w->size() != x.rows()) *w = Eigen::VectorXd::Ones(x.rows());
  const std::vector<Eigen::Vector3d> n = unit_face_normals(faces, x);
  std::vector<char> mark(static_cast<size_t>(x.rows()), 0);
  int folds = 0;
  for (const Hinge& h : hinges) {
    const auto& nf = n[static_cast<size_t>(h.f)];
    const auto& ng = n[static_cast<size_t>(h.g)];
    if (nf.isZero() || ng.isZero() || nf.dot(ng) >= cos_limit) continue;
    ++folds;
    for (const int v : {h.a, h.b, h.c, h.d}) mark[static_cast<size_t>(v)] = 1;
  }
  for (Eigen::Index v = 0; v < x.rows(); ++v)
    if (mark[static_cast<size_t>(v)]) (*w)(v) *= boost;
  return folds;
}

// Bending reweighting (AnalysisOptions::bending): adds ((1 - cos theta_e) / 2)^2 to the weight
// of every interior edge e of (faces, x), theta_e its turning angle (0 flat, 1 folded flat onto
// itself; an edge turning by 120 degrees gets 0.56, by 30 degrees 0.004). Returns the number of
// edges turning by more than the angle whose cosine is `cos_limit`.
int add_bending_weights(const std::vector<domain::Face>& faces, const std::vector<Hinge>& hinges,
                        const Eigen::MatrixX3d& x, double cos_limit, Eigen::VectorXd* w) {
  const auto ne = static_cast<Eigen::Index>(hinges.size());
  if (w->size() != ne) *w = Eigen::VectorXd::Zero(ne);
  const std::vector<Eigen::Vector3d> n = unit_face_normals(faces, x);
  int folds = 0;
  for (Eigen::Index e = 0; e < ne; ++e) {
    const Hinge& h = hinges[static_cast<size_t>(e)];
    const auto& nf = n[static_cast<size_t>(h.f)];
    const auto& ng = n[static_cast<size_t>(h.g)];
    if (nf.isZero() || ng.isZero()) continue;
    const double c = nf.dot(ng);
    if (c < cos_limit) ++folds;
    const double s = 0.5 * (1.0 - c);
    (*w)(e) += s * s;
  }
  return folds;
}

// sqrt(nu_j w_e) B_e, one row per hinge with w_e > 0: B_e p = (p_c + p_d - p_a - p_b) / 2, the
// linearised bending of the hinge (0 on a flat parallelogram, large where the two faces fold
// onto each other). nu_j = bending * decay^j * mean_diag_a / mean diag(B^T B) (all w_e = 1),
// scaled to the data term like the fairness.
RowSpMat bending_rows(const std::vector<Hinge>& hinges, const Eigen::VectorXd& w, Eigen::Index nv,
                      double mean_diag_a, double bending, double decay, int level) {
  const double btb_diag =
      static_cast<double>(hinges.size()) / static_cast<double>(std::max<Eigen::Index>(1, nv));
  const double nu = bending * std::pow(decay, level) * mean_diag_a / std::max(1e-300, btb_diag);
  std::vector<Eigen::Triplet<double>> t;
  Eigen::Index row = 0;
  for (size_t e = 0; e < hinges.size(); ++e) {
    const double we = w(static_cast<Eigen::Index>(e));
    if (!(we > 0)) continue;
    const double c = 0.5 * std::sqrt(nu * we);
    const Hinge& h = hinges[e];
    t.emplace_back(row, h.c, c);
    t.emplace_back(row, h.d, c);
    t.emplace_back(row, h.a, -c);
    t.emplace_back(row, h.b, -c);
    ++row;
  }
  RowSpMat m(row, nv);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

// The extra least-squares rows of a fold or bending round: residual rows p - target, added to
// the level's fit (|rows p - target|^2, p and target centred on the samples' centroid). `id`
// tells apart the terms of one fit_level_with call (the direct fitter factorises once per term).
struct ExtraTerm {
  RowSpMat rows;
  Eigen::MatrixX3d target;
  int id = 0;
};

// One fit of a level to `targets` (the samples or normal targets of them) with the extra rows
// `extra` (null: none).
using TargetFit = std::function<Eigen::MatrixX3d(const Eigen::MatrixX3d&, const ExtraTerm*)>;

// mu_j of the anchor term (AnalysisOptions::anchor), same 4^-j decay as the fairness.
double anchor_weight(int level, double mean_diag_a, double anchor, double decay) {
  return anchor > 0 ? anchor * std::pow(decay, level) * mean_diag_a : 0.0;
}

bool fair_to_samples(const AnalysisOptions& o) {
  return o.fairness > 0 && o.fairness_reference == AnalysisOptions::FairnessReference::samples;
}

// The reference r_j of level j, centred like the data: the samples at the level's own vertices
// (parents keep their indices, so they are the first #V_j rows).
Eigen::MatrixX3d level_reference(const Eigen::MatrixX3d& finest, Eigen::Index nv,
                                 const Eigen::RowVector3d& centroid) {
  return finest.topRows(nv).rowwise() - centroid;
}

// The regularisation's share of the right-hand side: lambda U^T U r (reference `samples`) plus
// mu r, for `fair` = lambda U^T U (may be empty).
void add_reference_rhs(const SpMat& fair, double mu, bool to_samples, const Eigen::MatrixX3d& ref,
                       Eigen::MatrixX3d* b) {
  if (to_samples && fair.size() > 0) *b += fair * ref;
  if (mu > 0) *b += mu * ref;
}

SpMat plus_scaled_identity(SpMat m, double mu) {
  if (mu > 0) {
    SpMat id(m.rows(), m.cols());
    id.setIdentity();
    m += mu * id;
  }
  return m;
}

// Unit vertex normals (angle-weighted) of the finest control mesh of `samples`.
Eigen::MatrixX3d sample_normals(const LoopRefiner& r, const Eigen::MatrixX3d& samples) {
  const std::vector<domain::Vec3> n = domain::vertex_normals(r.mesh(r.num_levels() - 1, samples));
  Eigen::MatrixX3d out(samples.rows(), 3);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = n[static_cast<size_t>(i)].transpose();
  return out;
}

// Targets for the normal fit: the current fit x of `level` refined to the finest level, q, moved
// along the samples' normals to the samples' offset, t = q + n n^T (p - q). Fitting t instead of
// p leaves the tangential position of the data free, so the fairness can even it out.
Eigen::MatrixX3d normal_targets(const LoopRefiner& r, int level, const Eigen::MatrixX3d& x,
                                const Eigen::MatrixX3d& samples, const Eigen::MatrixX3d& normals) {
  const Eigen::MatrixX3d q = r.refine_to(level, r.num_levels() - 1, x);
  const Eigen::VectorXd d = (samples - q).cwiseProduct(normals).rowwise().sum();
  return q + (normals.array().colwise() * d.array()).matrix();
}

bool normal_fit_applies(const AnalysisOptions& o, int level) {
  return o.normal_fit_iterations > 0 && level <= o.normal_fit_max_level;
}

// What the rounds of fit_level_with share: the level, the samples, their normals on the
// normal-fit levels, the reference r_j and the data residual the rounds may spend
// (fold_residual_budget; along the normals where the normal fit holds only that).
struct Rounds {
  const LoopRefiner& r;
  int level;
  const Eigen::MatrixX3d& finest;
  const AnalysisOptions& o;
  const TargetFit& fit;
  bool nf;
  Eigen::MatrixX3d n;
  Eigen::MatrixX3d ref;  // r_j, centred
  double mean_diag_a = 0;
  double limit = 0;
  int next_id = 1;

  double residual(const Eigen::MatrixX3d& c) const {
    const Eigen::MatrixX3d d = finest - r.refine_to(level, r.num_levels() - 1, c);
    return nf ? d.cwiseProduct(n).rowwise().sum().squaredNorm() : d.squaredNorm();
  }
  // The refit of a round from x with `term`; x itself if that costs more than the budget.
  bool refit(const ExtraTerm& term, Eigen::MatrixX3d* x) const {
    const int refits = nf ? std::max(1, o.normal_fit_iterations / 2) : 1;
    Eigen::MatrixX3d y = *x;
    for (int it = 0; it < refits; ++it)
      y = fit(nf ? normal_targets(r, level, y, finest, n) : finest, &term);
    if (residual(y) > limit) return false;  // over budget: keep the last round's cage
    *x = std::move(y);
    return true;
  }
};

// The rows of `top` (may be empty, 0 x 0) above those of `bottom`.
RowSpMat stack_rows(const RowSpMat& top, const RowSpMat& bottom) {
  if (top.rows() == 0) return bottom;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(top.nonZeros() + bottom.nonZeros()));
  for (const auto* m : {&top, &bottom}) {
    const Eigen::Index off = m == &top ? 0 : top.rows();
    for (int k = 0; k < m->outerSize(); ++k)
      for (RowSpMat::InnerIterator it(*m, k); it; ++it)
        t.emplace_back(off + it.row(), it.col(), it.value());
  }
  RowSpMat out(top.rows() + bottom.rows(), bottom.cols());
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

// Fold rounds (AnalysisOptions::fold_rounds): the extra rows sqrt(w - 1) sqrt(lambda_j) U,
// measured from r_j with fold_reference `samples`. Returns the accepted rows (empty: none).
ExtraTerm fold_rounds(Rounds& s, const std::vector<Hinge>& hinges, Eigen::MatrixX3d* x) {
  const AnalysisOptions& o = s.o;
  const double cos_limit = std::cos(o.fold_angle * M_PI / 180.0);
  const bool to_samples = o.fold_reference == AnalysisOptions::FairnessReference::samples;
  Eigen::VectorXd w;
  ExtraTerm kept;
  for (int round = 0; round < o.fold_rounds; ++round) {
    if (boost_fold_weights(s.r.faces(s.level), hinges, *x, cos_limit, o.fold_boost, &w) == 0) break;
    const Eigen::VectorXd extra = w.array() - 1.0;
    ExtraTerm t;
    t.rows = fairness_rows(s.r, s.level, s.mean_diag_a, o.fairness, o.fairness_decay, &extra);
    t.target =
        to_samples ? Eigen::MatrixX3d(t.rows * s.ref) : Eigen::MatrixX3d::Zero(t.rows.rows(), 3);
    t.id = s.next_id++;
    if (!s.refit(t, x)) break;
    kept = std::move(t);
  }
  return kept;
}

// Bending rounds (AnalysisOptions::bending): the rows of bending_rows with the accumulated edge
// weights, measured from r_j, stacked under the fold rounds' kept rows `base`.
void bending_rounds(Rounds& s, const std::vector<Hinge>& hinges, const ExtraTerm& base,
                    Eigen::MatrixX3d* x) {
  const AnalysisOptions& o = s.o;
  const double cos_limit = std::cos(o.fold_angle * M_PI / 180.0);
  const auto nv = static_cast<Eigen::Index>(x->rows());
  Eigen::VectorXd w;
  for (int round = 0; round < o.bending_rounds; ++round) {
    if (add_bending_weights(s.r.faces(s.level), hinges, *x, cos_limit, &w) == 0 && round > 0) break;
    const RowSpMat b =
        bending_rows(hinges, w, nv, s.mean_diag_a, o.bending, o.fairness_decay, s.level);
    ExtraTerm t;
    t.rows = stack_rows(base.rows, b);
    t.target.resize(t.rows.rows(), 3);
    if (base.rows.rows() > 0) t.target.topRows(base.rows.rows()) = base.target;
    t.target.bottomRows(b.rows()) = b * s.ref;
    t.id = s.next_id++;
    if (!s.refit(t, x)) break;
  }
}

// The whole fit of one level: eq. 1 (with the regularisers), the normal refits, then the fold
// rounds (AnalysisOptions::fold_rounds) and the bending rounds (AnalysisOptions::bending), each
// through `fit`. `mean_diag_a`: mean diagonal of the level's normal matrix S_j^T S_j (asked for
// only when there are rounds).
// `normals` (may be null: computed here): sample_normals(r, finest), for a caller that fits
// several levels to the same samples.
Eigen::MatrixX3d fit_level_with(const LoopRefiner& r, int level, const Eigen::MatrixX3d& finest,
                                const AnalysisOptions& o, const TargetFit& fit,
                                const std::function<double()>& mean_diag_a,
                                const Eigen::MatrixX3d* normals = nullptr) {
  Eigen::MatrixX3d x = fit(finest, nullptr);
  Rounds s{r, level, finest, o, fit, normal_fit_applies(o, level), {}, {}};
  if (s.nf) {
    s.n = normals ? *normals : sample_normals(r, finest);
    for (int it = 0; it < o.normal_fit_iterations; ++it)
      x = fit(normal_targets(r, level, x, finest, s.n), nullptr);
  }
  const bool folds = o.fairness > 0 && o.fold_rounds > 0;
  const bool bends = o.bending > 0 && o.bending_rounds > 0;
  if (!folds && !bends) return x;
  s.ref = level_reference(finest, r.num_vertices(level), finest.colwise().mean());
  s.mean_diag_a = mean_diag_a();
  s.limit = s.residual(x) * std::pow(1.0 + o.fold_residual_budget, 2);
  const std::vector<Hinge> hinges = interior_hinges(r.faces(level));
  ExtraTerm kept;
  if (folds) kept = fold_rounds(s, hinges, &x);
  if (bends) bending_rounds(s, hinges, kept, &x);
  return x;
}

// Direct: one CHOLMOD factorisation of A + lambda I, three right-hand sides.
Eigen::MatrixX3d solve_normal(SpMat a, const Eigen::MatrixX3d& rhs, double lambda, int level) {
  if (lambda > 0) {
    SpMat reg(a.rows(), a.cols());
    reg.setIdentity();
    a += lambda * reg;
  }
  Eigen::CholmodSupernodalLLT<SpMat> llt;
  llt.compute(a);
  if (llt.info() != Eigen::Success)
    throw SolverFailure("analysis: CHOLMOD factorisation of level " + std::to_string(level) +
                        " failed (normal matrix not positive definite)");
  Eigen::MatrixX3d x = llt.solve(rhs);
  if (llt.info() != Eigen::Success || !x.allFinite())
    throw SolverFailure("analysis: CHOLMOD solve of level " + std::to_string(level) + " failed");
  return x;
}

// The normal equations of level j, S_j^T S_j x = S_j^T b, built by the recursion
// A_{L-1} = I, b_{L-1} = b, A_j = R_j^T A_{j+1} R_j, b_j = R_j^T b_{j+1} (R_j: one step as a
// matrix). Same matrices as forming the tall S_j = R_{L-2} ... R_j, at a fraction of the cost:
// every A_j is as sparse as a two-ring stencil, whereas S_j of a coarse level has long rows.
class NormalEquations {
 public:
  NormalEquations(const LoopRefiner& r, const Eigen::MatrixX3d& b)
      : r_(r), level_(r.num_levels() - 1), b_(b) {}
  int level() const { return level_; }
  void step_down() {
    const SpMat& step = r_.step_matrix(level_ - 1);
    SpMat st = step.transpose();
    a_ = identity_ ? SpMat(st * step) : SpMat(st * SpMat(a_ * step));
    identity_ = false;
    b_ = st * b_;
    --level_;
  }
  const SpMat& a() const { return a_; }
  const Eigen::MatrixX3d& b() const { return b_; }

 private:
  const LoopRefiner& r_;
  int level_;
  bool identity_ = true;
  SpMat a_;
  Eigen::MatrixX3d b_;
};

// One finest-level sample, one coordinate: r = b - sum_k w_k x_k (analytic Jacobian -w_k).
class RowCost final : public ceres::CostFunction {
 public:
  RowCost(double b, std::vector<double> w) : b_(b), w_(std::move(w)) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->assign(w_.size(), 1);
  }
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    double s = b_;
    for (size_t k = 0; k < w_.size(); ++k) s -= w_[k] * x[k][0];
    r[0] = s;
    if (jac)
      for (size_t k = 0; k < w_.size(); ++k)
        if (jac[k]) jac[k][0] = -w_[k];
    return true;
  }

 private:
  double b_;
  std::vector<double> w_;
};

// Tikhonov: r = sqrt(lambda) (x - t) (t = 0, or the anchor's reference).
class RegCost final : public ceres::SizedCostFunction<1, 1> {
 public:
  explicit RegCost(double sqrt_lambda, double target = 0.0) : c_(sqrt_lambda), t_(target) {}
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    r[0] = c_ * (x[0][0] - t_);
    if (jac && jac[0]) jac[0][0] = c_;
    return true;
  }

 private:
  double c_, t_;
};

// `fair_rows`: sqrt(lambda_j) U (fairness_matrix), one residual per row (target 0, or
// fair_rows r_j with the reference `samples`); may be empty. `extra`: the rows of a fold or
// bending round (ExtraTerm; null: none). `ref`: r_j, centred.
Eigen::MatrixX3d solve_ceres(const SpMat& s, const Eigen::MatrixX3d& centred,
                             const Eigen::MatrixX3d* start, const AnalysisOptions& options,
                             double delta, int level, const RowSpMat& fair_rows,
                             const ExtraTerm* extra, const Eigen::MatrixX3d& ref) {
  RowSpMat rows = s;
  double mean_diag = 0;
  for (int k = 0; k < rows.outerSize(); ++k)
    for (RowSpMat::InnerIterator it(rows, k); it; ++it) mean_diag += it.value() * it.value();
  mean_diag /= std::max<Eigen::Index>(1, s.cols());
  const double sqrt_lambda = std::sqrt(options.tikhonov * mean_diag);
  const double sqrt_mu =
      std::sqrt(anchor_weight(level, mean_diag, options.anchor, options.fairness_decay));
  const Eigen::MatrixX3d fair_target = fair_to_samples(options) && fair_rows.size() > 0
                                           ? Eigen::MatrixX3d(fair_rows * ref)
                                           : Eigen::MatrixX3d();

  Eigen::MatrixX3d x = start ? *start : Eigen::MatrixX3d::Zero(s.cols(), 3);
  for (int c = 0; c < 3; ++c) {
    std::vector<double> xc(static_cast<size_t>(s.cols()));
    for (Eigen::Index k = 0; k < s.cols(); ++k) xc[static_cast<size_t>(k)] = x(k, c);
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    ceres::LossFunction* loss = options.robust ? new ceres::HuberLoss(delta) : nullptr;
    for (Eigen::Index k = 0; k < s.cols(); ++k)
      problem.AddParameterBlock(&xc[static_cast<size_t>(k)], 1);
    // One residual per row of `m`: target(w) - sum_k m_wk x_k (target null: 0).
    auto add_rows = [&](const RowSpMat& m, const Eigen::MatrixX3d* target, ceres::LossFunction* l) {
      std::vector<double*> blocks;
      for (int w = 0; w < m.outerSize(); ++w) {
        std::vector<double> wt;
        blocks.clear();
        for (RowSpMat::InnerIterator it(m, w); it; ++it) {
          wt.push_back(it.value());
          blocks.push_back(&xc[static_cast<size_t>(it.col())]);
        }
        if (blocks.empty()) continue;
        problem.AddResidualBlock(new RowCost(target ? (*target)(w, c) : 0.0, std::move(wt)), l,
                                 blocks);
      }
    };
    add_rows(rows, &centred, loss);
    if (sqrt_lambda > 0)
      for (Eigen::Index k = 0; k < s.cols(); ++k)
        problem.AddResidualBlock(new RegCost(sqrt_lambda), nullptr, &xc[static_cast<size_t>(k)]);
    add_rows(fair_rows, fair_target.size() ? &fair_target : nullptr, nullptr);
    if (extra) add_rows(extra->rows, &extra->target, nullptr);
    if (sqrt_mu > 0)
      for (Eigen::Index k = 0; k < s.cols(); ++k)
        problem.AddResidualBlock(new RegCost(sqrt_mu, ref(k, c)), nullptr,
                                 &xc[static_cast<size_t>(k)]);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    so.num_threads = options.num_threads;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    // Linear least squares: an (almost) undamped step is the Gauss-Newton solution.
    so.initial_trust_region_radius = 1e12;
    so.max_num_iterations = options.robust ? 50 : 10;
    so.function_tolerance = 1e-15;
    so.gradient_tolerance = 1e-16;
    so.parameter_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw SolverFailure("analysis: Ceres fit of level " + std::to_string(level) +
                          " failed: " + summary.message);
    for (Eigen::Index k = 0; k < s.cols(); ++k) x(k, c) = xc[static_cast<size_t>(k)];
  }
  if (!x.allFinite())
    throw SolverFailure("analysis: Ceres fit of level " + std::to_string(level) + " is not finite");
  return x;
}

}  // namespace

struct DirectFitter::Impl {
  const LoopRefiner& r;
  double tikhonov;
  double fairness;
  double anchor;
  bool to_samples;  // fairness measured from the level's samples
  int top;
  std::vector<SpMat> a;  // a[j]: normal matrix of level j, built for j >= lowest_built
  int lowest_built;      // top: none built yet (A_top = I)
  std::vector<std::unique_ptr<Eigen::CholmodSupernodalLLT<SpMat>>> llt;
  std::vector<SpMat> st;       // st[j]: transposed step matrix of level j (empty until used)
  std::vector<SpMat> fair;     // fair[j]: lambda_j U^T U (empty until used or fairness 0)
  std::vector<SpMat> reg_sys;  // reg_sys[j]: kept_regularised(j) (empty until used)
  // sample_normals of the last samples fitted on a normal-fit level: every level of one analysis
  // fits the same samples (normals_of), so the finest mesh's normals are computed once.
  Eigen::MatrixX3d normals_of, normals;
  int cg_min_unknowns;
  double cg_tolerance;
  int cg_max_iterations;
  int cg_fallbacks = 0;
  std::string last_solver;
  AnalysisOptions options;

  Impl(const LoopRefiner& refiner, const AnalysisOptions& o)
      : r(refiner),
        tikhonov(o.tikhonov),
        fairness(o.fairness),
        anchor(o.anchor),
        to_samples(fair_to_samples(o)),
        top(refiner.num_levels() - 1),
        a(static_cast<size_t>(top + 1)),
        lowest_built(top),
        llt(static_cast<size_t>(top + 1)),
        st(static_cast<size_t>(top + 1)),
        fair(static_cast<size_t>(top + 1)),
        reg_sys(static_cast<size_t>(top + 1)),
        cg_min_unknowns(o.cg_min_unknowns),
        cg_tolerance(o.cg_tolerance),
        cg_max_iterations(o.cg_max_iterations),
        options(o) {}

  bool use_cg(int j) const {
    return cg_min_unknowns > 0 && r.num_vertices(j) > cg_min_unknowns && cg_fallbacks == 0;
  }

  const SpMat& transposed_step(int j) {
    SpMat& t = st[static_cast<size_t>(j)];
    if (t.size() == 0) t = r.step_matrix(j).transpose();
    return t;
  }

  // The same products as NormalEquations::step_down.
  void build_down_to(int level) {
    while (lowest_built > level) {
      const int j = lowest_built - 1;
      const SpMat& step = r.step_matrix(j);
      const SpMat& t = transposed_step(j);
      a[static_cast<size_t>(j)] =
          j == top - 1 ? SpMat(t * step) : SpMat(t * SpMat(a[static_cast<size_t>(j) + 1] * step));
      lowest_built = j;
    }
  }
  const SpMat& fairness_of(int j) {
    SpMat& f = fair[static_cast<size_t>(j)];
    if (f.size() == 0 && fairness > 0)
      f = fairness_matrix(r, j, a[static_cast<size_t>(j)], fairness, options.fairness_decay);
    return f;
  }
  double mu(int j) const {
    return anchor_weight(j, a[static_cast<size_t>(j)].diagonal().mean(), anchor,
                         options.fairness_decay);
  }
  // A_j plus the fairness and anchor terms.
  SpMat regularised(int j) {
    const SpMat& aj = a[static_cast<size_t>(j)];
    if (!(fairness > 0)) return plus_scaled_identity(aj, mu(j));
    return plus_scaled_identity(aj + fairness_of(j), mu(j));
  }
  // The same, made once for a normal-fit level: its conjugate gradients use it in every refit
  // (11 fits per level by default); the other levels are fitted once and keep no copy.
  const SpMat& kept_regularised(int j) {
    SpMat& m = reg_sys[static_cast<size_t>(j)];
    if (m.size() == 0) m = regularised(j);
    return m;
  }
  const Eigen::MatrixX3d& normals_for(const Eigen::MatrixX3d& finest) {
    if (normals_of.rows() != finest.rows() || normals_of != finest) {
      normals = sample_normals(r, finest);
      normals_of = finest;
    }
    return normals;
  }
  // The same factorisation as solve_normal.
  void factor(int j) {
    if (llt[static_cast<size_t>(j)]) return;
    SpMat m = regularised(j);
    const double lambda = tikhonov * a[static_cast<size_t>(j)].diagonal().mean();
    if (lambda > 0) {
      SpMat reg(m.rows(), m.cols());
      reg.setIdentity();
      m += lambda * reg;
    }
    auto f = std::make_unique<Eigen::CholmodSupernodalLLT<SpMat>>();
    f->compute(m);
    if (f->info() != Eigen::Success)
      throw SolverFailure("analysis: CHOLMOD factorisation of level " + std::to_string(j) +
                          " failed (normal matrix not positive definite)");
    llt[static_cast<size_t>(j)] = std::move(f);
  }
  Eigen::MatrixX3d solve(int j, const Eigen::MatrixX3d& rhs) const {
    return solve_with(*llt[static_cast<size_t>(j)], j, rhs);
  }
  static Eigen::MatrixX3d solve_with(const Eigen::CholmodSupernodalLLT<SpMat>& f, int j,
                                     const Eigen::MatrixX3d& rhs) {
    Eigen::MatrixX3d x = f.solve(rhs);
    if (f.info() != Eigen::Success || !x.allFinite())
      throw SolverFailure("analysis: CHOLMOD solve of level " + std::to_string(j) + " failed");
    return x;
  }

  // A level's system with the extra rows of a fold or bending round (ExtraTerm): made for one
  // term, not cached across fits.
  struct Weighted {
    int id = 0;            // the ExtraTerm's id (0: none made yet)
    Eigen::MatrixX3d rhs;  // R^T target
    SpMat m;               // A_j + fair + mu I + R^T R (+ the Tikhonov term when factorised)
    std::unique_ptr<Eigen::CholmodSupernodalLLT<SpMat>> llt;
  };
  void make_weighted(int j, const ExtraTerm& e, Weighted* ws) {
    ws->id = e.id;
    const SpMat rt = SpMat(e.rows.transpose());
    ws->rhs = rt * e.target;
    ws->m = regularised(j) + SpMat(rt * SpMat(e.rows));
    ws->llt.reset();
  }
  const Eigen::CholmodSupernodalLLT<SpMat>& factor_weighted(int j, Weighted* ws) {
    if (ws->llt) return *ws->llt;
    SpMat m = ws->m;
    const double lambda = tikhonov * a[static_cast<size_t>(j)].diagonal().mean();
    if (lambda > 0) {
      SpMat reg(m.rows(), m.cols());
      reg.setIdentity();
      m += lambda * reg;
    }
    ws->llt = std::make_unique<Eigen::CholmodSupernodalLLT<SpMat>>();
    ws->llt->compute(m);
    if (ws->llt->info() != Eigen::Success)
      throw SolverFailure("analysis: CHOLMOD factorisation of level " + std::to_string(j) +
                          " failed (normal matrix not positive definite)");
    return *ws->llt;
  }
  Eigen::MatrixX3d fit_targets(int level, const Eigen::MatrixX3d& targets,
                               const Eigen::MatrixX3d& finest, Weighted* ws);
};

Eigen::MatrixX3d DirectFitter::Impl::fit_targets(int level, const Eigen::MatrixX3d& targets,
                                                 const Eigen::MatrixX3d& finest, Weighted* ws) {
  build_down_to(level);
  const Eigen::RowVector3d centroid = finest.colwise().mean();
  Eigen::MatrixX3d b = targets.rowwise() - centroid;
  for (int j = top - 1; j >= level; --j) b = transposed_step(j) * b;
  if (fairness > 0 || anchor > 0) {
    const Eigen::MatrixX3d ref = level_reference(finest, r.num_vertices(level), centroid);
    add_reference_rhs(fairness_of(level), mu(level), to_samples, ref, &b);
    if (ws) b += ws->rhs;
  }
  if (use_cg(level)) {
    // Conjugate gradients on the normal equations (symmetric positive definite, well
    // conditioned for the fine levels), warm-started from the samples at the level's own
    // vertices (parents keep their indices). Falls back to CHOLMOD if it does not converge.
    SpMat once;
    if (!ws && !normal_fit_applies(options, level)) once = regularised(level);
    const SpMat& sys = ws ? ws->m : once.size() > 0 ? once : kept_regularised(level);
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(cg_tolerance);
    cg.setMaxIterations(cg_max_iterations > 0 ? cg_max_iterations
                                              : std::max<Eigen::Index>(200, sys.rows() / 50));
    cg.compute(sys);
    const Eigen::Index nl = sys.rows();
    const Eigen::MatrixX3d x0 = finest.topRows(nl).rowwise() - centroid;
    Eigen::MatrixX3d x(nl, 3);
    bool ok = true;
    for (int c = 0; c < 3 && ok; ++c) {
      x.col(c) = cg.solveWithGuess(b.col(c), x0.col(c));
      ok = cg.info() == Eigen::Success;
    }
    if (ok && x.allFinite()) {
      last_solver = "cg";
      return x.rowwise() + centroid;
    }
    cg_fallbacks++;
    last_solver = "cg -> cholmod";
  }
  if (ws) return solve_with(factor_weighted(level, ws), level, b).rowwise() + centroid;
  factor(level);
  return solve(level, b).rowwise() + centroid;
}

DirectFitter::DirectFitter(const LoopRefiner& refiner, const AnalysisOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(refiner, options);
}
DirectFitter::~DirectFitter() = default;

void DirectFitter::prepare(int lowest, std::vector<double>* level_seconds) {
  Impl& m = *impl_;
  lowest = std::max(0, lowest);
  if (lowest >= m.top) return;
  // Factorise level j while the normal matrix of level j-1 is formed.
  tbb::task_group tasks;
  for (int j = m.top - 1; j >= lowest; --j) {
    Timer tb;
    m.build_down_to(j);
    const double build_s = tb.seconds();
    if (level_seconds) (*level_seconds)[static_cast<size_t>(j)] += build_s;
    if (m.llt[static_cast<size_t>(j)] || m.use_cg(j)) continue;
    tasks.run([&m, j, level_seconds]() {
      Timer tf;
      m.factor(j);
      if (level_seconds) (*level_seconds)[static_cast<size_t>(j)] += tf.seconds();
    });
  }
  tasks.wait();
}

Eigen::MatrixX3d DirectFitter::fit(int level, const Eigen::MatrixX3d& finest, bool fold_rounds) {
  Impl& m = *impl_;
  check_samples(m.r, finest);
  if (level < 0 || level > m.top)
    throw InvalidOptions("analysis: level " + std::to_string(level) + " outside [0, " +
                         std::to_string(m.top) + "]");
  m.last_solver = "cholmod";
  if (level == m.top) return finest;
  Impl::Weighted ws;
  AnalysisOptions o = m.options;
  if (!fold_rounds) {
    o.fold_rounds = 0;
    o.bending_rounds = 0;
  }
  return fit_level_with(
      m.r, level, finest, o,
      [&](const Eigen::MatrixX3d& targets, const ExtraTerm* e) {
        if (!e) return m.fit_targets(level, targets, finest, nullptr);
        if (ws.id != e->id) m.make_weighted(level, *e, &ws);
        return m.fit_targets(level, targets, finest, &ws);
      },
      [&] {
        m.build_down_to(level);
        return m.a[static_cast<size_t>(level)].diagonal().mean();
      },
      normal_fit_applies(o, level) ? &m.normals_for(finest) : nullptr);
}

const std::string& DirectFitter::last_solver() const { return impl_->last_solver; }

namespace {

// One fit of level `level` to `targets` (the samples, or normal_targets of them); the centroid
// and the regularisers' reference come from the samples `finest`; `extra`: the rows of a fold or
// bending round (null: none).
Eigen::MatrixX3d fit_level_targets(const LoopRefiner& refiner, int level,
                                   const Eigen::MatrixX3d& targets, const Eigen::MatrixX3d& finest,
                                   const AnalysisOptions& options, const ExtraTerm* extra) {
  // Centre on the samples' centroid: the Tikhonov term then keeps translation invariance.
  const Eigen::RowVector3d centroid = finest.colwise().mean();
  Eigen::MatrixX3d centred = targets.rowwise() - centroid;
  const Eigen::MatrixX3d ref = level_reference(finest, refiner.num_vertices(level), centroid);
  Eigen::MatrixX3d x;
  if (options.solver == FitSolver::direct || options.robust) {
    NormalEquations ne(refiner, centred);
    while (ne.level() > level) ne.step_down();
    SpMat a = ne.a();
    const SpMat fair =
        fairness_matrix(refiner, level, ne.a(), options.fairness, options.fairness_decay);
    if (options.fairness > 0) a += fair;
    const double mu =
        anchor_weight(level, ne.a().diagonal().mean(), options.anchor, options.fairness_decay);
    Eigen::MatrixX3d b = ne.b();
    add_reference_rhs(fair, mu, fair_to_samples(options), ref, &b);
    if (extra) {
      const SpMat rt = SpMat(extra->rows.transpose());
      a += SpMat(rt * SpMat(extra->rows));
      b += rt * extra->target;
    }
    x = solve_normal(plus_scaled_identity(a, mu), b, options.tikhonov * ne.a().diagonal().mean(),
                     level);
  }
  if (options.robust || options.solver == FitSolver::ceres) {
    const SpMat& sj = refiner.subdivision_matrix(level);
    const double mean_diag = sj.squaredNorm() / std::max<Eigen::Index>(1, sj.cols());
    x = solve_ceres(
        sj, centred, options.robust ? &x : nullptr, options,
        options.robust ? options.huber_delta * diagonal_of(finest) : 1.0, level,
        fairness_rows(refiner, level, mean_diag, options.fairness, options.fairness_decay), extra,
        ref);
  }
  return x.rowwise() + centroid;
}

}  // namespace

Eigen::MatrixX3d fit_level(const LoopRefiner& refiner, int level, const Eigen::MatrixX3d& finest,
                           const AnalysisOptions& options) {
  options.validate();
  check_samples(refiner, finest);
  const int top = refiner.num_levels() - 1;
  if (level < 0 || level > top)
    throw InvalidOptions("analysis: level " + std::to_string(level) + " outside [0, " +
                         std::to_string(top) + "]");
  if (level == top) return finest;
  return fit_level_with(
      refiner, level, finest, options,
      [&](const Eigen::MatrixX3d& targets, const ExtraTerm* e) {
        return fit_level_targets(refiner, level, targets, finest, options, e);
      },
      [&] {
        const SpMat& sj = refiner.subdivision_matrix(level);
        return sj.squaredNorm() / std::max<Eigen::Index>(1, sj.cols());
      });
}

std::vector<Eigen::MatrixX3d> fit_levels(const LoopRefiner& refiner, const Eigen::MatrixX3d& finest,
                                         const AnalysisOptions& options, AnalysisReport* report,
                                         DirectFitter* fitter) {
  Timer total;
  options.validate();
  check_samples(refiner, finest);
  const int num_levels = refiner.num_levels();
  AnalysisReport rep;
  rep.solver = options.robust ? "ceres huber"
               : options.solver == FitSolver::direct
                   ? (options.cg_min_unknowns > 0 && num_levels >= 2 &&
                              refiner.num_vertices(num_levels - 2) > options.cg_min_unknowns
                          ? "cholmod + cg"
                          : "cholmod")
                   : "ceres";
  const int top = num_levels - 1;
  std::vector<Eigen::MatrixX3d> control(static_cast<size_t>(num_levels));
  control[static_cast<size_t>(top)] = finest;
  rep.level_seconds.assign(static_cast<size_t>(num_levels), 0.0);
  rep.level_solver.assign(static_cast<size_t>(std::max(0, num_levels - 1)), rep.solver);
  if (options.solver == FitSolver::ceres || options.robust) {
    Timer t;
    refiner.subdivision_matrix(0);  // Ceres works on the tall S_j: build (and cache) them all
    rep.matrix_seconds = t.seconds();
    for (int j = top - 1; j >= 0; --j) {
      Timer tl;
      control[static_cast<size_t>(j)] = fit_level(refiner, j, finest, options);
      rep.level_seconds[static_cast<size_t>(j)] = tl.seconds();
      progress("analysis", "level " + std::to_string(j) + ": " +
                               std::to_string(refiner.num_vertices(j)) + " control points in " +
                               std::to_string(tl.seconds()) + " s (" + rep.solver + ")");
    }
  } else if (top > 0) {
    Timer t;
    refiner.step_matrix(0);  // OpenSubdiv's one-step stencils as matrices
    rep.matrix_seconds = t.seconds();
    std::unique_ptr<DirectFitter> own;
    if (!fitter) {
      own = std::make_unique<DirectFitter>(refiner, options);
      fitter = own.get();
    }
    fitter->prepare(0, &rep.level_seconds);
    for (int j = top - 1; j >= 0; --j) {
      Timer ts;
      control[static_cast<size_t>(j)] = fitter->fit(j, finest);
      rep.level_seconds[static_cast<size_t>(j)] += ts.seconds();
      rep.level_solver[static_cast<size_t>(j)] = fitter->last_solver();
      if (fitter->last_solver() == "cg -> cholmod")
        rep.warnings.push_back("analysis: conjugate gradients did not converge on level " +
                               std::to_string(j) + "; CHOLMOD solved it (and the coarser levels)");
    }
    for (int j = top - 1; j >= 0; --j)
      progress("analysis", "level " + std::to_string(j) + ": " +
                               std::to_string(refiner.num_vertices(j)) + " control points in " +
                               std::to_string(rep.level_seconds[static_cast<size_t>(j)]) + " s (" +
                               rep.level_solver[static_cast<size_t>(j)] + ")");
  }
  for (int j = 0; j < num_levels; ++j) {
    rep.num_control.push_back(refiner.num_vertices(j));
    Eigen::MatrixX3d r = finest - refiner.refine_to(j, top, control[static_cast<size_t>(j)]);
    rep.rms_residual.push_back(std::sqrt(r.squaredNorm() / std::max<Eigen::Index>(1, r.rows())));
  }
  rep.seconds = total.seconds();
  if (report) *report = std::move(rep);
  return control;
}

std::vector<Eigen::MatrixX3d> analyze_details(const LoopRefiner& refiner,
                                              const std::vector<Eigen::MatrixX3d>& control) {
  if (static_cast<int>(control.size()) != refiner.num_levels())
    throw InvalidInput("analysis: control points for " + std::to_string(control.size()) +
                       " levels, expected " + std::to_string(refiner.num_levels()));
  std::vector<Eigen::MatrixX3d> details(control.size());
  details[0].resize(0, 3);
  for (int j = 1; j < refiner.num_levels(); ++j)
    details[static_cast<size_t>(j)] = encode_details(
        refiner, j, control[static_cast<size_t>(j - 1)], control[static_cast<size_t>(j)]);
  return details;
}

}  // namespace semireg::multires
