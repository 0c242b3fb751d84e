// Base size control (issue 12): search the curve tolerance epsilon so that the decomposition's
// base has about the requested number of faces. The face count falls with epsilon (coarser
// curves, fewer Steiner and fidelity points) but not smoothly: every try is a whole run.
#include "decompose/decompose_size.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain::detail {
namespace {

std::string pct(double eps) {
  std::ostringstream s;
  s.precision(4);
  s << eps;
  return s.str();
}

class SizeSearch {
 public:
  SizeSearch(const TriMesh& input, const DecomposeOptions& options, bool want_inverse)
      : input_(input),
        options_(options),
        want_inverse_(want_inverse),
        target_(options.base_faces),
        dump_dir_(options.dump_dir),
        observer_(options.observer) {
    options_.base_faces = 0;
    options_.dump_dir.clear();  // tries draw nothing; the chosen epsilon is re-run if asked
    options_.observer = nullptr;
  }

  BaseMesh run(DecomposeReport* report, InverseParameterization* inverse_out);

 private:
  struct Run {
    BaseMesh base;
    DecomposeReport rep;
    InverseParameterization inverse;
  };
  struct Side {  // the nearest try on one side of the target
    double eps = 0.0;
    int faces = 0;  // 0: the try failed
    bool known = false;
  };

  bool within(int faces) const {
    return std::abs(faces - target_) <= options_.base_faces_tolerance * target_;
  }
  int try_epsilon(double eps);
  std::optional<double> next_epsilon() const;
  [[noreturn]] void fail_unreachable() const;

  const TriMesh& input_;
  DecomposeOptions options_;
  bool want_inverse_;
  int target_ = 0;
  std::string dump_dir_;
  DecomposeObserver* observer_ = nullptr;
  Side fine_;    // largest epsilon that gave too many faces
  Side coarse_;  // smallest epsilon that gave too few faces, or failed
  std::optional<Run> best_;
  std::vector<BaseSizeTry> tries_;
};

int SizeSearch::try_epsilon(double eps) {
  DecomposeOptions o = options_;
  o.simplify.epsilon_percent = eps;
  Run r;
  BaseSizeTry t;
  t.epsilon_percent = eps;
  try {
    r.base = decompose(input_, o, &r.rep, want_inverse_ ? &r.inverse : nullptr);
    t.base_faces = r.base.mesh.num_faces();
  } catch (const InvalidOptions&) {
    throw;
  } catch (const Error& e) {
    t.failure = e.what();
  }
  progress("decompose", "base size: try " + std::to_string(tries_.size() + 1) + ": epsilon " +
                            pct(eps) + " % -> " +
                            (t.failure.empty() ? std::to_string(t.base_faces) + " faces"
                                               : "failed (" + t.failure + ")"));
  tries_.push_back(t);
  if (t.failure.empty() && (!best_ || std::abs(t.base_faces - target_) <
                                          std::abs(best_->base.mesh.num_faces() - target_)))
    best_ = std::move(r);
  return t.base_faces;
}

// The next epsilon: expand by a power-law guess (faces ~ 1/epsilon) until the target is
// bracketed, then interpolate in log-log inside the bracket, kept off its ends (bisection when
// one end failed). None when the search cannot get closer.
std::optional<double> SizeSearch::next_epsilon() const {
  const double lo = options_.base_faces_min_epsilon, hi = options_.base_faces_max_epsilon;
  auto ratio = [](double r) { return std::clamp(r, 1.25, 4.0); };
  if (fine_.known && coarse_.known) {
    const double a = std::log(fine_.eps), b = std::log(coarse_.eps);
    if (b - a < std::log(1.005)) return std::nullopt;  // a jump in the face count
    double t = 0.5;
    if (coarse_.faces > 0) {
      const double fa = std::log(fine_.faces), fb = std::log(coarse_.faces);
      t = (fa - std::log(target_)) / (fa - fb);
    }
    t = std::clamp(t, 0.2, 0.8);
    return std::exp(a + t * (b - a));
  }
  if (fine_.known) {  // too many faces: a larger epsilon
    if (fine_.eps >= hi) return std::nullopt;
    return std::min(hi, fine_.eps * ratio(static_cast<double>(fine_.faces) / target_));
  }
  if (coarse_.eps <= lo) return std::nullopt;  // too few faces (or a failure): smaller
  const double r = coarse_.faces > 0 ? ratio(static_cast<double>(target_) / coarse_.faces) : 2.0;
  return std::max(lo, coarse_.eps / r);
}

void SizeSearch::fail_unreachable() const {
  int most = 0, fewest = 0;
  double eps_most = 0.0, eps_fewest = 0.0;
  for (const BaseSizeTry& t : tries_) {
    if (!t.failure.empty()) continue;
    if (most == 0 || t.base_faces > most) most = t.base_faces, eps_most = t.epsilon_percent;
    if (fewest == 0 || t.base_faces < fewest) fewest = t.base_faces, eps_fewest = t.epsilon_percent;
  }
  std::ostringstream s;
  s << "decompose: a base of " << target_ << " faces is out of reach on this input: epsilon in ["
    << pct(options_.base_faces_min_epsilon) << ", " << pct(options_.base_faces_max_epsilon)
    << "] % gave ";
  if (most == 0)
    s << "no base (" << tries_.back().failure << ")";
  else
    s << "between " << fewest << " (epsilon " << pct(eps_fewest) << " %) and " << most
      << " faces (epsilon " << pct(eps_most) << " %)";
  s << " in " << tries_.size() << " tries";
  if (most > 0 && target_ > most)
    s << "; a larger base needs --domain simplify";
  else if (most > 0)
    s << "; fewer regions (--clusters) give a smaller base";
  throw ProcessingError(s.str());
}

BaseMesh SizeSearch::run(DecomposeReport* report, InverseParameterization* inverse_out) {
  Timer timer;
  double eps = std::clamp(options_.simplify.epsilon_percent, options_.base_faces_min_epsilon,
                          options_.base_faces_max_epsilon);
  while (static_cast<int>(tries_.size()) < options_.base_faces_max_tries) {
    const int faces = try_epsilon(eps);
    if (faces > 0 && within(faces)) break;
    Side& side = faces > target_ ? fine_ : coarse_;
    // A failure below a try with too many faces cannot happen in a monotone count; count it as
    // coarse only above the fine side.
    if (faces == 0 && fine_.known && eps < fine_.eps) break;
    side = Side{eps, faces, true};
    const std::optional<double> next = next_epsilon();
    if (!next) break;
    eps = *next;
  }
  if (!best_) fail_unreachable();
  const int got = best_->base.mesh.num_faces();
  const bool bracketed = fine_.known && coarse_.known;
  if (!within(got) && !bracketed) fail_unreachable();
  Run result = std::move(*best_);
  double chosen = 0.0;
  for (const BaseSizeTry& t : tries_)
    if (t.failure.empty() && t.base_faces == got) chosen = t.epsilon_percent;
  if (!dump_dir_.empty() || observer_) {  // the chosen run again, now drawn / observed
    DecomposeOptions o = options_;
    o.simplify.epsilon_percent = chosen;
    o.dump_dir = dump_dir_;
    o.observer = observer_;
    result.base = decompose(input_, o, &result.rep, want_inverse_ ? &result.inverse : nullptr);
  }
  DecomposeReport& rep = result.rep;
  if (!within(got))
    rep.warnings.push_back(
        coded_warning("decompose.base-size-missed",
                      "base size: " + std::to_string(got) + " faces instead of about " +
                          std::to_string(target_) + " (epsilon " + pct(chosen) +
                          " %): the face count jumps over the target between neighbouring epsilons",
                      "Try a slightly different --base-faces or --clusters"));
  rep.base_faces_target = target_;
  rep.epsilon_used = chosen;
  rep.size_tries = tries_;
  rep.size_search_seconds = timer.seconds();
  rep.seconds = rep.size_search_seconds;
  if (inverse_out) *inverse_out = std::move(result.inverse);
  if (report) *report = std::move(rep);
  return std::move(result.base);
}

}  // namespace

BaseMesh decompose_to_size(const TriMesh& input, const DecomposeOptions& options,
                           DecomposeReport* report, InverseParameterization* inverse_out) {
  SizeSearch search(input, options, inverse_out != nullptr);
  return search.run(report, inverse_out);
}

}  // namespace semireg::domain::detail
