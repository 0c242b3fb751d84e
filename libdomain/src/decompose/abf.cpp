// Issue 5, item 3: ABF++ angle-based flattening of a cut mesh (Eigen only).
//
// Unknowns: the 3F corner angles alpha and the multipliers of F triangle constraints and of the
// 2 n_I vertex constraints (2 pi sum and wheel condition per interior vertex). Each iteration
// solves the Lagrange-Newton system with the Hessian of the objective (diagonal, 2 / beta^2)
//   [ L   J1^T  J2^T ] [da ]   [ -grad_alpha Lagrangian ]
//   [ J1   0     0   ] [dl1] = [ -C_tri                  ]
//   [ J2   0     0   ] [dl2]   [ -C_vertex               ]
// by the ABF++ reduction: eliminate da (L diagonal), then dl1 (J1 L^-1 J1^T is diagonal: each
// angle lies in one triangle), which leaves the sparse SPD system on the vertex multipliers
//   S dl2 = r,  S = J2 L^-1 J2^T - A12^T A11^-1 A12,  A11 = J1 L^-1 J1^T,  A12 = J1 L^-1 J2^T.
// Dropping the constraints' second derivatives keeps L diagonal and positive (as Blender's and
// Graphite's ABF++ do); the fixed point is still a KKT point of the exact problem.
#include "semireg/domain/decompose/abf.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <utility>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;
using VecX = Eigen::VectorXd;

double corner_angle(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 u = a - p, v = b - p;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double corner_angle_2d(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 u = a - p, v = b - p;
  return std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
}

double signed_area2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool finite(const VecX& x) { return x.allFinite(); }

// The constraint residuals at alpha: [C_tri (F); C_plan (nI); C_len (nI)].
struct Problem {
  int nf = 0, ni = 0;
  std::vector<int> interior;  // per cut vertex: interior index or -1
  std::vector<int> vertex;    // per corner: cut vertex
  VecX beta, weight;          // per corner
};

VecX constraints(const Problem& p, const VecX& alpha) {
  VecX c = VecX::Zero(p.nf + 2 * p.ni);
  for (int f = 0; f < p.nf; ++f) c[f] = alpha[3 * f] + alpha[3 * f + 1] + alpha[3 * f + 2] - M_PI;
  for (int f = 0; f < p.nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int corner = 3 * f + k;
      const int v = p.interior[p.vertex[corner]];
      if (v >= 0) c[p.nf + v] += alpha[corner];
      // Angle at corner is the "next" angle of the vertex before it and the "prev" of the one
      // after.
      const int before = p.interior[p.vertex[3 * f + (k + 2) % 3]];
      const int after = p.interior[p.vertex[3 * f + (k + 1) % 3]];
      const double ls = std::log(std::sin(alpha[corner]));
      if (before >= 0) c[p.nf + p.ni + before] += ls;
      if (after >= 0) c[p.nf + p.ni + after] -= ls;
    }
  for (int v = 0; v < p.ni; ++v) c[p.nf + v] -= 2.0 * M_PI;
  return c;
}

// J2 (2 nI x 3F): rows of the vertex constraints.
SpMat vertex_jacobian(const Problem& p, const VecX& alpha) {
  std::vector<Triplet> t;
  t.reserve(9 * p.nf);
  for (int f = 0; f < p.nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int corner = 3 * f + k;
      const int v = p.interior[p.vertex[corner]];
      if (v >= 0) t.emplace_back(v, corner, 1.0);
      const int before = p.interior[p.vertex[3 * f + (k + 2) % 3]];
      const int after = p.interior[p.vertex[3 * f + (k + 1) % 3]];
      const double cot = std::cos(alpha[corner]) / std::sin(alpha[corner]);
      if (before >= 0) t.emplace_back(p.ni + before, corner, cot);
      if (after >= 0) t.emplace_back(p.ni + after, corner, -cot);
    }
  SpMat j2(2 * p.ni, 3 * p.nf);
  j2.setFromTriplets(t.begin(), t.end());
  return j2;
}

// Least-squares uv from consistent angles: per triangle (i, j, k) with angles (ai, aj, ak),
// p_k - p_i = (sin aj / sin ak) R(ai) (p_j - p_i). Each triangle uses the corner rotation whose
// divisor sin ak is largest. Two boundary vertices are pinned.
std::vector<Vec2> angles_to_uv(const CutMesh& cut, const VecX& alpha, double* rms) {
  const TriMesh& m = cut.mesh;
  const int nv = m.num_vertices(), nf = m.num_faces();
  const int pin0 = cut.boundary[0];
  int pin1 = cut.boundary[cut.boundary.size() / 2];
  double far = -1.0;
  for (int v : cut.boundary) {
    const double d = (m.positions[v] - m.positions[pin0]).squaredNorm();
    if (d > far) {
      far = d;
      pin1 = v;
    }
  }
  std::vector<int> col(nv, -1);
  int nfree = 0;
  for (int v = 0; v < nv; ++v)
    if (v != pin0 && v != pin1) col[v] = nfree++;
  std::vector<Vec2> pinned(nv, Vec2::Zero());
  pinned[pin1] = Vec2(std::sqrt(far), 0.0);
  std::vector<Triplet> t;
  t.reserve(12 * nf);
  VecX rhs = VecX::Zero(2 * nf);
  for (int f = 0; f < nf; ++f) {
    int k0 = 0;
    double best = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double s = std::sin(alpha[3 * f + (k + 2) % 3]);
      if (s > best) {
        best = s;
        k0 = k;
      }
    }
    const int i = m.faces[f][k0], j = m.faces[f][(k0 + 1) % 3], k = m.faces[f][(k0 + 2) % 3];
    const double ai = alpha[3 * f + k0], aj = alpha[3 * f + (k0 + 1) % 3],
                 ak = alpha[3 * f + (k0 + 2) % 3];
    const double r = std::sin(aj) / std::sin(ak), c = r * std::cos(ai), s = r * std::sin(ai);
    // Row x: x_k - x_i - c (x_j - x_i) + s (y_j - y_i) = 0
    // Row y: y_k - y_i - s (x_j - x_i) - c (y_j - y_i) = 0
    const int rx = 2 * f, ry = 2 * f + 1;
    auto add = [&](int row, int v, int axis, double w) {
      if (col[v] >= 0)
        t.emplace_back(row, 2 * col[v] + axis, w);
      else
        rhs[row] -= w * pinned[v][axis];
    };
    add(rx, k, 0, 1.0);
    add(rx, i, 0, -1.0 + c);
    add(rx, j, 0, -c);
    add(rx, j, 1, s);
    add(rx, i, 1, -s);
    add(ry, k, 1, 1.0);
    add(ry, i, 1, -1.0 + c);
    add(ry, j, 1, -c);
    add(ry, j, 0, -s);
    add(ry, i, 0, s);
  }
  SpMat a(2 * nf, 2 * nfree);
  a.setFromTriplets(t.begin(), t.end());
  const SpMat ata = SpMat(a.transpose() * a);
  Eigen::SimplicialLDLT<SpMat> solver(ata);
  if (solver.info() != Eigen::Success)
    throw SolverFailure("abf: the angle-to-uv least-squares system could not be factorised");
  const VecX x = solver.solve(a.transpose() * rhs);
  if (solver.info() != Eigen::Success || !finite(x))
    throw SolverFailure("abf: the angle-to-uv least-squares solve failed");
  *rms = std::sqrt((a * x - rhs).squaredNorm() / std::max(1, 2 * nf));
  std::vector<Vec2> uv(nv);
  for (int v = 0; v < nv; ++v)
    uv[v] = col[v] >= 0 ? Vec2(x[2 * col[v]], x[2 * col[v] + 1]) : pinned[v];
  return uv;
}

}  // namespace

void AbfOptions::validate() const {
  if (max_iterations < 1 || max_iterations > 1000)
    throw InvalidOptions("abf: max_iterations = " + std::to_string(max_iterations) +
                         ": must be in [1, 1000]");
  if (!(tolerance > 0.0 && tolerance <= 1e-2))
    throw InvalidOptions("abf: tolerance = " + std::to_string(tolerance) +
                         ": must be in (0, 1e-2]");
  if (!(min_angle_deg > 0.0 && min_angle_deg <= 10.0))
    throw InvalidOptions("abf: min_angle_deg = " + std::to_string(min_angle_deg) +
                         ": must be in (0, 10]");
}

std::string AbfReport::brief() const {
  std::ostringstream s;
  s << "abf++: " << iterations << " iterations, residual " << initial_residual << " -> "
    << final_residual << (converged ? "" : " (not converged)") << ", angle error mean "
    << mean_angle_error_deg << " max " << max_angle_error_deg << " deg, " << num_flipped
    << " flipped, stretch L2 " << stretch_l2 << " Linf " << stretch_linf << ", area "
    << area_distortion << ", " << seconds << " s";
  return s.str();
}

std::pair<double, double> angle_error_deg(const TriMesh& mesh, const std::vector<Vec2>& uv) {
  double sum = 0.0, worst = 0.0;
  for (const Face& t : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const double e =
          std::abs(corner_angle_2d(uv[a], uv[b], uv[c]) -
                   corner_angle(mesh.positions[a], mesh.positions[b], mesh.positions[c]));
      sum += e;
      worst = std::max(worst, e);
    }
  const double n = std::max<size_t>(1, 3 * mesh.faces.size());
  return {sum / n * 180.0 / M_PI, worst * 180.0 / M_PI};
}

namespace {

// The angle problem of M1: interior vertices numbered 0..ni-1 in vertex order, the optimal
// angles beta (3D angles, scaled to 2 pi around interior vertices, clamped) and their weights.
Problem build_problem(const CutMesh& cut, const AbfOptions& options, AbfReport& rep) {
  const TriMesh& m = cut.mesh;
  const int nv = m.num_vertices(), nf = m.num_faces();
  Problem p;
  p.nf = nf;
  p.interior.assign(nv, 0);
  for (int v : cut.boundary) p.interior[v] = -1;
  for (int v = 0; v < nv; ++v)  // interior vertices numbered 0..ni-1 in vertex order
    if (p.interior[v] >= 0) p.interior[v] = p.ni++;
  rep.num_angles = 3 * nf;
  rep.num_interior_vertices = p.ni;

  // Optimal angles: 3D angles, scaled to 2 pi around interior vertices, clamped.
  p.vertex.resize(3 * nf);
  VecX theta(3 * nf);
  std::vector<double> vertex_sum(nv, 0.0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const Face& t = m.faces[f];
      const int c = 3 * f + k;
      p.vertex[c] = t[k];
      theta[c] =
          corner_angle(m.positions[t[k]], m.positions[t[(k + 1) % 3]], m.positions[t[(k + 2) % 3]]);
      vertex_sum[t[k]] += theta[c];
    }
  const double lo = options.min_angle_deg * M_PI / 180.0, hi = M_PI - lo;
  p.beta.resize(3 * nf);
  int num_clamped = 0;
  for (int c = 0; c < 3 * nf; ++c) {
    double b = theta[c];
    const int v = p.vertex[c];
    if (p.interior[v] >= 0 && vertex_sum[v] > 0) b *= 2.0 * M_PI / vertex_sum[v];
    if (!(b >= lo)) ++num_clamped, b = lo;
    if (b > hi) ++num_clamped, b = hi;
    p.beta[c] = b;
  }
  if (num_clamped > 0)
    rep.warnings.push_back(
        coded_warning("abf.angles-clamped",
                      std::to_string(num_clamped) + " optimal angles clamped to [" +
                          std::to_string(options.min_angle_deg) + ", 180 - " +
                          std::to_string(options.min_angle_deg) +
                          "] degrees: the flattening keeps those triangles less faithful",
                      "Usually harmless (the input has very thin triangles there)"));
  p.weight = p.beta.cwiseInverse().cwiseAbs2();  // w = 1 / beta^2
  return p;
}

// ABF++'s Newton iterations on the angles (Sheffer et al. 2005): the Lagrangian's linear system
// reduced to the vertex constraints, one sparse LDL^T per iteration on a fixed pattern.
class AngleSolver {
 public:
  AngleSolver(const Problem& p, const AbfOptions& options, AbfReport& rep)
      : p_(p), options_(options), rep_(rep), j1_(p.nf, 3 * p.nf) {
    // J1 (F x 3F): each triangle's three angles.
    std::vector<Triplet> t;
    t.reserve(3 * p.nf);
    for (int c = 0; c < 3 * p.nf; ++c) t.emplace_back(c / 3, c, 1.0);
    j1_.setFromTriplets(t.begin(), t.end());
    alpha_ = p.beta;
    lambda_tri_ = VecX::Zero(p.nf);
    lambda_v_ = VecX::Zero(2 * p.ni);
  }

  VecX solve() {
    c_ = constraints(p_, alpha_);
    rep_.initial_residual = c_.size() ? c_.cwiseAbs().maxCoeff() : 0.0;
    rep_.final_residual = rep_.initial_residual;
    const Timer solve_timer;
    progress("abf", std::to_string(p_.nf) + " faces, " + std::to_string(p_.ni) +
                        " interior vertices, initial residual " +
                        std::to_string(rep_.initial_residual));
    while (rep_.final_residual >= options_.tolerance && rep_.iterations < options_.max_iterations)
      newton_step();
    rep_.solve_seconds = solve_timer.seconds();
    rep_.converged = rep_.final_residual < options_.tolerance;
    if (!rep_.converged)
      rep_.warnings.push_back(coded_warning(
          "abf.not-converged",
          "not converged after " + std::to_string(rep_.iterations) + " iterations (residual " +
              std::to_string(rep_.final_residual) + "): the angles are only approximately optimal",
          "Usually harmless if the map is bijective; else try --param lscm"));
    return alpha_;
  }

 private:
  void newton_step() {
    const int nf = p_.nf;
    const SpMat j2 = vertex_jacobian(p_, alpha_);
    // Gradient of the Lagrangian and the Newton right-hand sides.
    const VecX grad = 2.0 * p_.weight.cwiseProduct(alpha_ - p_.beta) +
                      j1_.transpose() * lambda_tri_ + j2.transpose() * lambda_v_;
    const VecX b1 = -grad;
    const VecX lam_inv = (2.0 * p_.weight).cwiseInverse();  // L^-1
    VecX a11 = j1_ * lam_inv;                               // diagonal of J1 L^-1 J1^T
    const SpMat j2l = j2 * lam_inv.asDiagonal();
    const SpMat a12 = (j1_ * j2l.transpose()).eval();  // F x 2nI
    const SpMat a22 = (j2l * j2.transpose()).eval();
    const VecX a11_inv = a11.cwiseInverse();
    const SpMat s = (a22 - SpMat(a12.transpose() * a11_inv.asDiagonal() * a12)).eval();
    const VecX lb1 = lam_inv.cwiseProduct(b1);
    const VecX c1 = j1_ * lb1 + c_.head(nf);  // J1 L^-1 b1 - b2_tri, b2 = -C
    const VecX c2 = j2 * lb1 + c_.tail(2 * p_.ni);
    const VecX rhs = c2 - a12.transpose() * a11_inv.cwiseProduct(c1);
    if (!analysed_) {
      ldlt_.analyzePattern(s);
      analysed_ = true;
    }
    ldlt_.factorize(s);
    if (ldlt_.info() != Eigen::Success)
      throw SolverFailure("abf: the reduced ABF++ system could not be factorised at iteration " +
                          std::to_string(rep_.iterations + 1));
    const VecX dl2 = ldlt_.solve(rhs);
    const VecX dl1 = a11_inv.cwiseProduct(c1 - a12 * dl2);
    const VecX da = lam_inv.cwiseProduct(b1 - j1_.transpose() * dl1 - j2.transpose() * dl2);
    if (!finite(dl2) || !finite(da))
      throw SolverFailure("abf: non-finite Newton step at iteration " +
                          std::to_string(rep_.iterations + 1));
    apply_step(da, dl1, dl2);
  }

  void apply_step(const VecX& da, const VecX& dl1, const VecX& dl2) {
    const double angle_eps = 1e-7;
    alpha_ += da;
    for (int k = 0; k < alpha_.size(); ++k)
      alpha_[k] = std::clamp(alpha_[k], angle_eps, M_PI - angle_eps);
    lambda_tri_ += dl1;
    lambda_v_ += dl2;
    c_ = constraints(p_, alpha_);
    rep_.final_residual = c_.cwiseAbs().maxCoeff();
    ++rep_.iterations;
    progress("abf", "iteration " + std::to_string(rep_.iterations) + ": residual " +
                        std::to_string(rep_.final_residual));
  }

  const Problem& p_;
  const AbfOptions& options_;
  AbfReport& rep_;
  SpMat j1_;
  VecX alpha_, lambda_tri_, lambda_v_, c_;
  Eigen::SimplicialLDLT<SpMat> ldlt_;
  bool analysed_ = false;
};

// Orient and normalise as parameterize() does: mirror if reversed, min corner 0, longest side 1.
// Returns the normalised extent.
Vec2 normalise_uv(const TriMesh& m, std::vector<Vec2>& uv, AbfReport& rep) {
  double total = 0.0;
  for (const Face& t : m.faces) total += signed_area2(uv[t[0]], uv[t[1]], uv[t[2]]);
  if (total < 0)
    for (Vec2& q : uv) q.x() = -q.x();
  Vec2 lo_uv = uv[0], hi_uv = uv[0];
  for (const Vec2& q : uv) {
    lo_uv = lo_uv.cwiseMin(q);
    hi_uv = hi_uv.cwiseMax(q);
  }
  const double side = std::max(hi_uv.x() - lo_uv.x(), hi_uv.y() - lo_uv.y());
  if (!(side > 0)) throw SolverFailure("abf: all uv coordinates coincide");
  for (Vec2& q : uv) q = (q - lo_uv) / side;
  rep.reconstruction_rms /= side;
  return (hi_uv - lo_uv) / side;
}

void measure_map(const CutMesh& cut, const std::vector<Vec2>& uv, AbfReport& rep) {
  const Distortion d = measure_distortion(cut.mesh, uv, cut.boundary);
  rep.num_flipped = d.num_flipped;
  rep.num_degenerate = d.num_degenerate;
  rep.boundary_simple = d.boundary_simple;
  rep.stretch_l2 = d.stretch_l2;
  rep.stretch_linf = d.stretch_linf;
  rep.area_distortion = d.area_distortion;
  std::tie(rep.mean_angle_error_deg, rep.max_angle_error_deg) = angle_error_deg(cut.mesh, uv);
  if (!d.bijective())
    rep.warnings.push_back(
        coded_warning("abf.not-bijective",
                      "the map is not bijective: " + std::to_string(d.num_flipped) + " flipped, " +
                          std::to_string(d.num_degenerate) + " degenerate faces" +
                          (d.boundary_simple ? "" : ", self-intersecting boundary"),
                      "A fallback parameterization follows; --param lscm avoids the attempt"));
}

}  // namespace

Parameterization parameterize_abf(const CutMesh& cut, const AbfOptions& options,
                                  AbfReport* report) {
  options.validate();
  const Timer timer;
  const std::string problem = check_cut_mesh(cut);
  if (!problem.empty()) throw InvalidInput("abf: the cut mesh is not a disk: " + problem);
  AbfReport rep;
  const Problem p = build_problem(cut, options, rep);
  const VecX alpha = AngleSolver(p, options, rep).solve();
  std::vector<Vec2> uv = angles_to_uv(cut, alpha, &rep.reconstruction_rms);
  Parameterization out;
  out.extent = normalise_uv(cut.mesh, uv, rep);
  measure_map(cut, uv, rep);
  out.uv = std::move(uv);
  out.method = ParamMethod::abf;
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return out;
}

}  // namespace semireg::domain
