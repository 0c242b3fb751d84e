// Normal shooting with wrong-sheet guards and the paper's plane fallback (paper §4).
#include "semireg/multires/resample.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/position_key.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/query/surface_query.hpp"

namespace semireg::multires {
namespace {

using domain::SurfacePoint;
using domain::Vec3;

domain::Color interpolate_color(const domain::TriMesh& mesh, const SurfacePoint& sp) {
  const domain::Face& t = mesh.faces[static_cast<size_t>(sp.face)];
  domain::Color c{0.f, 0.f, 0.f};
  for (int k = 0; k < 3; ++k) {
    const domain::Color& ck = mesh.colors[static_cast<size_t>(t[static_cast<size_t>(k)])];
    for (int ch = 0; ch < 3; ++ch)
      c[static_cast<size_t>(ch)] +=
          static_cast<float>(sp.barycentric[k]) * ck[static_cast<size_t>(ch)];
  }
  for (float& v : c) v = std::clamp(v, 0.f, 1.f);
  return c;
}

}  // namespace

void ResampleResult::reset(int n, SampleKind kind, bool with_colors) {
  const auto count = static_cast<size_t>(n);
  positions.setZero(n, 3);
  kinds.assign(count, kind);
  faces.assign(count, -1);
  surface_distance.assign(count, 0.0);
  shift.assign(count, 0.0);
  colors.clear();
  if (with_colors) colors.assign(count, domain::Color{0.f, 0.f, 0.f});
}

void ResampleOptions::validate() const {
  auto fail = [](const char* field, double value, const char* rule) {
    std::ostringstream s;
    s << "resample: option " << field << " = " << value << " breaks the rule " << rule;
    throw InvalidOptions(s.str());
  };
  if (!(wrong_sheet_factor > 1.0) || !std::isfinite(wrong_sheet_factor))
    fail("wrong_sheet_factor", wrong_sheet_factor, "> 1 and finite");
  if (!(wrong_sheet_slack >= 0.0) || !std::isfinite(wrong_sheet_slack))
    fail("wrong_sheet_slack", wrong_sheet_slack, ">= 0 and finite");
  if (!(min_normal_dot >= -1.0 && min_normal_dot <= 1.0))
    fail("min_normal_dot", min_normal_dot, "in [-1, 1]");
  if (!(max_plane_offset >= 0.0)) fail("max_plane_offset", max_plane_offset, ">= 0");
}

std::string ResampleReport::brief() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "resample: %d samples, %d hits, guards %d (far %d, facing %d, no normal %d, off "
                "sheet %d), "
                "fallbacks %d (plane %d, closest %d), max off-surface %.3g (non-fallback %.3g), "
                "%.2f s",
                num_samples, num_hits, num_guards(), num_wrong_sheet_far, num_wrong_sheet_facing,
                num_no_normal, num_off_sheet, num_fallbacks(), num_plane_fallbacks,
                num_closest_fallbacks, max_surface_distance, max_surface_distance_non_fallback,
                seconds);
  std::string out = buf;
  if (num_coincident_moved > 0 || num_coincident_left > 0) {
    std::snprintf(buf, sizeof buf, "; coincident samples moved apart %d, left %d",
                  num_coincident_moved, num_coincident_left);
    out += buf;
  }
  if (num_guided > 0 || num_patch_too_big > 0) {
    std::snprintf(buf, sizeof buf,
                  "; guided %d (off sheet %d, at the reference %d, later hits %d, patch too big "
                  "%d)",
                  num_guided, num_off_sheet, num_reference_points, num_later_hits,
                  num_patch_too_big);
    out += buf;
  }
  return out;
}

namespace {

void check_resample_inputs(const domain::TriMesh& mesh, const domain::SurfaceQuery& input,
                           const Eigen::MatrixX3d& limit_positions,
                           const Eigen::MatrixX3d& limit_normals) {
  if (limit_positions.rows() != limit_normals.rows())
    throw InvalidInput("resample: " + std::to_string(limit_positions.rows()) +
                       " limit positions but " + std::to_string(limit_normals.rows()) + " normals");
  const Eigen::Index n = limit_positions.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!limit_positions.row(i).allFinite())
      throw InvalidInput("resample: limit position " + std::to_string(i) + " is not finite");
  }
  if (input.mesh().num_faces() != mesh.num_faces() ||
      input.mesh().num_vertices() != mesh.num_vertices())
    throw InvalidInput("resample: the surface query was not built from the input mesh");
  if (mesh.has_colors() && mesh.colors.size() != mesh.positions.size())
    throw InvalidInput("resample: the input has " + std::to_string(mesh.colors.size()) +
                       " colours for " + std::to_string(mesh.positions.size()) + " vertices");
}

// One sample: shoot along the limit normal both ways, guard against the wrong sheet, fall back
// to the plane of the closest face (paper §4), then to the closest point.
class Shooter {
 public:
  Shooter(const domain::TriMesh& mesh, const domain::SurfaceQuery& input,
          const ResampleOptions& options, double diag)
      : mesh_(mesh),
        input_(input),
        options_(options),
        slack_(options.wrong_sheet_slack * diag),
        max_plane_(options.max_plane_offset * diag) {}

  //! The chosen surface point of sample x (normal nrm); sets its kind and its plane offset.
  SurfacePoint shoot(const Vec3& x, Vec3 nrm, SampleKind* kind, double* plane_offset) const {
    // The closest point is only needed for the far-hit test of a hit beyond the slack (a
    // nearer hit passes it whatever the closest distance), for misses and for no normal:
    // computed lazily, the result is the same.
    SurfacePoint cp;
    bool have_cp = false;
    auto closest = [&]() -> const SurfacePoint& {
      if (!have_cp) cp = input_.closest_point(x), have_cp = true;
      return cp;
    };
    *kind = SampleKind::kHit;
    double nlen = nrm.norm();
    if (!(nlen > 1e-12) || !nrm.allFinite()) {
      *kind = SampleKind::kNoNormal;
      return closest();
    }
    nrm /= nlen;
    // Both directions: the closest hit wins; on a tie the one in front.
    std::optional<SurfacePoint> best = input_.intersect(x, nrm, 0.0);
    std::optional<SurfacePoint> back = input_.intersect(x, -nrm, 0.0);
    if (back && (!best || back->distance < best->distance)) best = back;
    if (!best) return plane_fallback(x, nrm, closest(), kind, plane_offset);
    const Vec3 fn = domain::face_normal(mesh_, best->face);
    if (best->distance > slack_ &&
        best->distance > options_.wrong_sheet_factor * closest().distance + slack_) {
      *kind = SampleKind::kWrongSheetFar;
      return closest();
    }
    if (fn.dot(nrm) < options_.min_normal_dot) {
      *kind = SampleKind::kWrongSheetFacing;
      return closest();
    }
    return *best;
  }

 private:
  // Paper: intersect the line with the plane of the closest input face.
  SurfacePoint plane_fallback(const Vec3& x, const Vec3& nrm, const SurfacePoint& cp,
                              SampleKind* kind, double* plane_offset) const {
    SurfacePoint chosen = cp;
    const Vec3 fn = domain::face_normal(mesh_, cp.face);
    const double denom = fn.dot(nrm);
    bool plane_ok = false;
    if (std::abs(denom) > 1e-6) {
      const double t = fn.dot(cp.position - x) / denom;
      const Vec3 q = x + t * nrm;
      const SurfacePoint qc = input_.closest_point(q);
      *plane_offset = qc.distance;
      if (q.allFinite() && qc.distance <= max_plane_) {
        chosen = qc;
        chosen.position = q;
        chosen.distance = qc.distance;
        plane_ok = true;
      }
    } else {
      *plane_offset = std::numeric_limits<double>::infinity();
    }
    *kind = plane_ok ? SampleKind::kPlaneFallback : SampleKind::kClosestFallback;
    return chosen;
  }

  const domain::TriMesh& mesh_;
  const domain::SurfaceQuery& input_;
  const ResampleOptions& options_;
  const double slack_, max_plane_;
};

// The input's faces around each vertex and the faces' bounding spheres: what a guided sample's
// sheet patch (SampleGuide) is grown from.
class SheetPatches {
 public:
  //! Per thread: stamp[f] == cur marks the faces of the last patch built.
  struct Scratch {
    std::vector<unsigned> stamp;
    unsigned cur = 0;
    std::vector<int> queue;
  };

  explicit SheetPatches(const domain::TriMesh& mesh) : mesh_(mesh) {
    const size_t nv = mesh.positions.size(), nf = mesh.faces.size();
    start_.assign(nv + 1, 0);
    for (const domain::Face& t : mesh.faces)
      for (int v : t) ++start_[static_cast<size_t>(v) + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    incident_.resize(3 * nf);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    center_.resize(nf);
    radius_.resize(nf);
    for (size_t f = 0; f < nf; ++f) {
      const domain::Face& t = mesh.faces[f];
      Vec3 c = Vec3::Zero();
      for (int v : t) {
        incident_[static_cast<size_t>(fill[static_cast<size_t>(v)]++)] = static_cast<int>(f);
        c += mesh.positions[static_cast<size_t>(v)] / 3.0;
      }
      double r = 0.0;
      for (int v : t) r = std::max(r, (mesh.positions[static_cast<size_t>(v)] - c).norm());
      center_[f] = c;
      radius_[f] = r;
    }
  }

  //! Marks the patch of `ref` (faces reached from ref.face across shared vertices whose bounding
  //! sphere meets the ball of radius `rho` around ref.position) in `sc`; false (nothing usable)
  //! when it has more than `max_faces` faces.
  bool build(const SurfacePoint& ref, double rho, int max_faces, Scratch& sc) const {
    if (sc.stamp.size() != center_.size()) sc.stamp.assign(center_.size(), 0), sc.cur = 0;
    if (++sc.cur == 0) std::fill(sc.stamp.begin(), sc.stamp.end(), 0), sc.cur = 1;
    sc.queue.clear();
    sc.queue.push_back(ref.face);
    sc.stamp[static_cast<size_t>(ref.face)] = sc.cur;
    for (size_t q = 0; q < sc.queue.size(); ++q) {
      for (int v : mesh_.faces[static_cast<size_t>(sc.queue[q])]) {
        for (int k = start_[static_cast<size_t>(v)]; k < start_[static_cast<size_t>(v) + 1]; ++k) {
          const int g = incident_[static_cast<size_t>(k)];
          const auto gs = static_cast<size_t>(g);
          if (sc.stamp[gs] == sc.cur || (center_[gs] - ref.position).norm() - radius_[gs] > rho)
            continue;
          sc.stamp[gs] = sc.cur;
          sc.queue.push_back(g);
          if (static_cast<int>(sc.queue.size()) > max_faces) return false;
        }
      }
    }
    return true;
  }

 private:
  const domain::TriMesh& mesh_;
  std::vector<int> start_, incident_;
  std::vector<Vec3> center_;
  std::vector<double> radius_;
};

// What happened to a guided sample beyond its kind (ResampleReport's guided counters).
enum GuideFlag : unsigned char {
  kGuided = 1,
  kLaterHit = 2,
  kReferencePoint = 4,
  kPatchTooBig = 8
};

// Guided shooting (SampleGuide): the hits along the line are restricted to the sample's sheet
// patch; guards fall back to the patch point (the closest point if it lies in the patch, else
// the reference point).
class GuidedShooter {
 public:
  GuidedShooter(const domain::TriMesh& mesh, const domain::SurfaceQuery& input,
                const ResampleOptions& options, const SampleGuide& guide, double diag)
      : mesh_(mesh),
        input_(input),
        options_(options),
        guide_(guide),
        plain_(mesh, input, options, diag),
        patches_(mesh),
        slack_(options.wrong_sheet_slack * diag),
        step_(1e-6 * diag) {}

  SurfacePoint shoot(size_t s, const Vec3& x, Vec3 nrm, SheetPatches::Scratch& sc, SampleKind* kind,
                     double* plane_offset, unsigned char* flags) const {
    const SurfacePoint& ref = guide_.reference[s];
    if (ref.face < 0) return plain_.shoot(x, nrm, kind, plane_offset);
    const double rho = std::max(guide_.radius[s], guide_.shift_factor * (x - ref.position).norm());
    if (!patches_.build(ref, rho, guide_.max_patch_faces, sc)) {
      *flags = kPatchTooBig;
      return plain_.shoot(x, nrm, kind, plane_offset);
    }
    *flags = kGuided;
    auto in_patch = [&sc](int f) { return f >= 0 && sc.stamp[static_cast<size_t>(f)] == sc.cur; };
    auto patch_point = [&]() {
      SurfacePoint cp = input_.closest_point(x);
      if (in_patch(cp.face)) return cp;
      *flags |= kReferencePoint;
      cp = ref;
      cp.distance = (x - ref.position).norm();
      return cp;
    };
    *kind = SampleKind::kHit;
    const double nlen = nrm.norm();
    if (!(nlen > 1e-12) || !nrm.allFinite()) {
      *kind = SampleKind::kNoNormal;
      return patch_point();
    }
    nrm /= nlen;
    const std::optional<SurfacePoint> front = input_.intersect(x, nrm, 0.0);
    const std::optional<SurfacePoint> back = input_.intersect(x, -nrm, 0.0);
    if (!front && !back) return plain_.shoot(x, nrm, kind, plane_offset);  // the paper's fallback
    // The nearest hit on the patch, walking along the line each way.
    SurfacePoint best;
    bool have_best = false, later = false;
    for (int dir = 0; dir < 2; ++dir) {
      const std::optional<SurfacePoint>& first = dir == 0 ? front : back;
      if (!first) continue;
      const Vec3 d = dir == 0 ? nrm : Vec3(-nrm);
      SurfacePoint h = *first;
      for (int k = 0; !(have_best && h.distance >= best.distance);) {
        if (in_patch(h.face)) {
          best = h, have_best = true, later = k > 0;
          break;
        }
        if (++k >= guide_.max_hits) break;
        const std::optional<SurfacePoint> next = input_.intersect(x, d, h.distance + step_);
        if (!next) break;
        h = *next;
      }
    }
    if (later) *flags |= kLaterHit;
    if (!have_best) {
      *kind = SampleKind::kOffSheet;
      return patch_point();
    }
    if (best.distance > slack_) {
      SurfacePoint p = patch_point();
      if (best.distance > options_.wrong_sheet_factor * p.distance + slack_) {
        *kind = SampleKind::kWrongSheetFar;
        return p;
      }
      *flags &= static_cast<unsigned char>(~kReferencePoint);
    }
    if (domain::face_normal(mesh_, best.face).dot(nrm) < options_.min_normal_dot) {
      *kind = SampleKind::kWrongSheetFacing;
      return patch_point();
    }
    return best;
  }

 private:
  const domain::TriMesh& mesh_;
  const domain::SurfaceQuery& input_;
  const ResampleOptions& options_;
  const SampleGuide& guide_;
  const Shooter plain_;
  const SheetPatches patches_;
  const double slack_, step_;
};

// A sample that took a closest point (a guard or the closest-point fallback); plane points and
// hits are placed by their own line.
bool took_closest_point(SampleKind kind) {
  return kind == SampleKind::kWrongSheetFar || kind == SampleKind::kWrongSheetFacing ||
         kind == SampleKind::kClosestFallback || kind == SampleKind::kNoNormal ||
         kind == SampleKind::kOffSheet;
}

// Exactly coincident samples (issue 11 item 2). The closest point of every query in an input
// vertex's Voronoi cone is that vertex (of every query in an edge's wedge, a point of that edge),
// so the guards collapse neighbouring samples shot from a limit surface far from a thin part
// (legs, horns, ridges) onto one point, and the finest level welds into a pinch. Each group of
// equal positions keeps one sample (a hit if it has one, else the one nearest its limit
// position); every other member that took a closest point is placed at the closest point of its
// limit position projected on the input's tangent plane at the shared point (the normal summed
// over the input faces there): distinct limit positions land apart, in their order around it.
// At a sharp tip that projection can fall back onto the tip; then the sample goes into the face
// around the point that lies in the direction of its tangential offset, less than half way to
// that face's centroid.
class CoincidentSeparator {
 public:
  CoincidentSeparator(const domain::TriMesh& mesh, const domain::SurfaceQuery& input, double diag)
      : mesh_(mesh), input_(input), tol_(1e-12 * diag) {}

  //! Separates `res`'s coincident groups; returns {moved, left} (samples moved; samples still
  //! sharing a position with another after the pass).
  std::pair<int, int> separate(const Eigen::MatrixX3d& limit_positions, ResampleResult& res,
                               bool colors) {
    int moved = 0;
    // Every position in use: a moved sample must not land on another group's or sample's.
    domain::PositionSet used;
    const std::vector<std::vector<int>> coincident = groups(res);
    if (!coincident.empty()) {
      used.reserve(static_cast<size_t>(res.positions.rows()));
      for (Eigen::Index i = 0; i < res.positions.rows(); ++i) used.insert(key(res.positions, i));
    }
    for (const std::vector<int>& group : coincident) {
      const int keep = kept_member(group, res);
      const Vec3 p = res.positions.row(keep).transpose();
      const std::vector<int> around = faces_around(p, res.faces[static_cast<size_t>(keep)]);
      Vec3 n = Vec3::Zero();
      for (int g : around) n += domain::face_normal_area(mesh_, g);
      if (!(n.norm() > 0.0)) continue;
      n.normalize();
      for (int s : group) {
        const auto su = static_cast<size_t>(s);
        if (s == keep || !took_closest_point(res.kinds[su])) continue;
        const Vec3 x = limit_positions.row(s).transpose();
        const Vec3 offset = (x - p) - (x - p).dot(n) * n;  // tangential
        auto taken = [&used](const SurfacePoint& sp) {
          return sp.face < 0 || used.count(domain::position_key(sp.position.x(), sp.position.y(),
                                                                sp.position.z())) > 0;
        };
        SurfacePoint sp = input_.closest_point(p + offset);
        for (int k = 0; k < 4 && taken(sp); ++k)
          sp = into_face(p, offset, around, std::ldexp(1.0, -k));
        if (taken(sp)) continue;
        used.insert(domain::position_key(sp.position.x(), sp.position.y(), sp.position.z()));
        res.positions.row(s) = sp.position.transpose();
        res.faces[su] = sp.face;
        res.surface_distance[su] = 0.0;
        res.shift[su] = (sp.position - x).norm();
        if (colors) res.colors[su] = interpolate_color(mesh_, sp);
        ++moved;
      }
    }
    // Nothing moved (the usual case): the groups are still the groups; skip the second sort.
    int left = 0;
    for (const std::vector<int>& group : moved > 0 ? groups(res) : coincident)
      left += static_cast<int>(group.size());
    return {moved, left};
  }

 private:
  static domain::PositionKey key(const Eigen::MatrixX3d& x, Eigen::Index i) {
    return domain::position_key(x(i, 0), x(i, 1), x(i, 2));
  }

  // The groups of two or more samples at exactly the same position with at least one member
  // that took a closest point (only those members move; two hits never meet exactly), members in
  // index order, groups in the order of their positions. A hash of the closest-point samples'
  // positions (a few percent of all) probed by every sample: no sort of all samples, which
  // cost about 3 % of `convert bunny00 --levels 6` as this runs after every pass.
  static std::vector<std::vector<int>> groups(const ResampleResult& res) {
    const Eigen::MatrixX3d& x = res.positions;
    domain::PositionMap<std::vector<int>> at;
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      if (took_closest_point(res.kinds[static_cast<size_t>(i)]))
        at[key(x, i)].push_back(static_cast<int>(i));
    if (at.empty()) return {};
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      if (took_closest_point(res.kinds[static_cast<size_t>(i)])) continue;
      const auto it = at.find(key(x, i));
      if (it != at.end()) it->second.push_back(static_cast<int>(i));
    }
    std::vector<std::vector<int>> out;
    for (auto& entry : at)
      if (entry.second.size() > 1) {
        std::sort(entry.second.begin(), entry.second.end());
        out.push_back(std::move(entry.second));
      }
    // In the order of their positions (coordinates, not bit patterns): a reproducible order.
    std::sort(out.begin(), out.end(), [&x](const std::vector<int>& a, const std::vector<int>& b) {
      const Eigen::Index i = a.front(), j = b.front();
      return std::array<double, 3>{x(i, 0), x(i, 1), x(i, 2)} <
             std::array<double, 3>{x(j, 0), x(j, 1), x(j, 2)};
    });
    return out;
  }

  // A member placed by its own line if there is one, else the one that moved least.
  static int kept_member(const std::vector<int>& group, const ResampleResult& res) {
    int keep = group.front();
    auto rank = [&res](int s) {
      const auto su = static_cast<size_t>(s);
      return std::make_pair(took_closest_point(res.kinds[su]), res.shift[su]);
    };
    for (int s : group)
      if (rank(s) < rank(keep)) keep = s;
    return keep;
  }

  // The input faces around p on face f: all faces at p's vertex or edge, else f alone.
  std::vector<int> faces_around(const Vec3& p, int f) {
    if (f < 0) return {};
    const domain::Face& t = mesh_.faces[static_cast<size_t>(f)];
    std::vector<int> at;  // the face's vertices p lies at (1) or between (2)
    for (int v : t)
      if ((mesh_.positions[static_cast<size_t>(v)] - p).norm() <= tol_) at = {v};
    for (int k = 0; k < 3 && at.empty(); ++k) {
      const int ia = t[static_cast<size_t>(k)], ib = t[static_cast<size_t>((k + 1) % 3)];
      const Vec3& a = mesh_.positions[static_cast<size_t>(ia)];
      const Vec3 ab = mesh_.positions[static_cast<size_t>(ib)] - a;
      const double u = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
      if ((a + u * ab - p).norm() <= tol_) at = {ia, ib};
    }
    if (at.empty()) return {f};
    if (vertex_faces_.empty()) {
      vertex_faces_.resize(mesh_.positions.size());
      for (size_t g = 0; g < mesh_.faces.size(); ++g)
        for (int v : mesh_.faces[g])
          vertex_faces_[static_cast<size_t>(v)].push_back(static_cast<int>(g));
    }
    std::vector<int> out;
    for (int g : vertex_faces_[static_cast<size_t>(at[0])]) {
      const domain::Face& tg = mesh_.faces[static_cast<size_t>(g)];
      if (at.size() == 1 || std::find(tg.begin(), tg.end(), at[1]) != tg.end()) out.push_back(g);
    }
    return out;
  }

  // A point of the face around p whose centroid c lies most in the direction of `offset`: on the
  // segment p -> c at t = scale / 2 * |offset| / (|offset| + |c - p|), less than half way and
  // distinct for distinct offset lengths. No face: face -1.
  SurfacePoint into_face(const Vec3& p, const Vec3& offset, const std::vector<int>& around,
                         double scale) const {
    SurfacePoint none;
    const double len = offset.norm();
    if (!(len > 0.0)) return none;
    double best = -2.0;
    Vec3 target = p;
    for (int g : around) {
      Vec3 c = Vec3::Zero();
      for (int v : mesh_.faces[static_cast<size_t>(g)])
        c += mesh_.positions[static_cast<size_t>(v)] / 3.0;
      const double d = (c - p).norm();
      const double cosine = d > 0.0 ? (c - p).dot(offset) / (d * len) : -2.0;
      if (cosine > best) best = cosine, target = p + 0.5 * scale * len / (len + d) * (c - p);
    }
    return best > -2.0 ? input_.closest_point(target) : none;
  }

  const domain::TriMesh& mesh_;
  const domain::SurfaceQuery& input_;
  const double tol_;
  std::vector<std::vector<int>> vertex_faces_;  // built on the first vertex or edge point
};

void count_kind(SampleKind kind, ResampleReport& rep) {
  switch (kind) {
    case SampleKind::kHit:
      ++rep.num_hits;
      break;
    case SampleKind::kWrongSheetFar:
      ++rep.num_wrong_sheet_far;
      break;
    case SampleKind::kWrongSheetFacing:
      ++rep.num_wrong_sheet_facing;
      break;
    case SampleKind::kPlaneFallback:
      ++rep.num_plane_fallbacks;
      break;
    case SampleKind::kClosestFallback:
      ++rep.num_closest_fallbacks;
      break;
    case SampleKind::kNoNormal:
      ++rep.num_no_normal;
      break;
    case SampleKind::kParametric:
      ++rep.num_parametric;
      break;
    case SampleKind::kOffSheet:
      ++rep.num_off_sheet;
      break;
  }
}

// The counts, distances and shifts of the samples, and the guard warning.
void summarise(const ResampleResult& res, const std::vector<double>& plane_offset,
               ResampleReport& rep) {
  const size_t n = res.kinds.size();
  double sum_shift = 0.0;
  for (size_t s = 0; s < n; ++s) {
    count_kind(res.kinds[s], rep);
    if (res.kinds[s] == SampleKind::kPlaneFallback || res.kinds[s] == SampleKind::kClosestFallback)
      rep.max_plane_offset = std::max(rep.max_plane_offset, plane_offset[s]);
    rep.max_surface_distance = std::max(rep.max_surface_distance, res.surface_distance[s]);
    if (res.kinds[s] != SampleKind::kPlaneFallback && res.kinds[s] != SampleKind::kClosestFallback)
      rep.max_surface_distance_non_fallback =
          std::max(rep.max_surface_distance_non_fallback, res.surface_distance[s]);
    sum_shift += res.shift[s];
    rep.max_shift = std::max(rep.max_shift, res.shift[s]);
  }
  rep.num_misses = rep.num_fallbacks();
  rep.mean_shift = n > 0 ? sum_shift / static_cast<double>(n) : 0.0;
  if (n > 0 && rep.num_guards() > static_cast<Eigen::Index>(n) / 20) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "resample: %d of %d samples (%.1f %%) needed a wrong-sheet guard: the base "
                  "domain is far from the surface in places, so details there are long",
                  rep.num_guards(), rep.num_samples, 100.0 * rep.num_guards() / rep.num_samples);
    rep.warnings.push_back(coded_warning(
        "resample.wrong-sheet-guards", buf,
        "If the hierarchy's error is high, try a smaller --epsilon or --domain simplify"));
  }
}

void check_guide(const SampleGuide& guide, Eigen::Index n, int num_faces) {
  if (static_cast<Eigen::Index>(guide.reference.size()) != n ||
      static_cast<Eigen::Index>(guide.radius.size()) != n)
    throw InvalidInput("resample: the sample guide has " + std::to_string(guide.reference.size()) +
                       " references and " + std::to_string(guide.radius.size()) + " radii for " +
                       std::to_string(n) + " samples");
  if (guide.max_hits < 1 || guide.max_hits > 64 || guide.max_patch_faces < 1 ||
      !(guide.shift_factor >= 0.0))
    throw InvalidOptions(
        "resample: sample guide max_hits = " + std::to_string(guide.max_hits) +
        " (rule [1, 64]) or max_patch_faces = " + std::to_string(guide.max_patch_faces) +
        " (rule >= 1) or shift_factor = " + std::to_string(guide.shift_factor) + " (rule >= 0)");
  for (size_t s = 0; s < guide.reference.size(); ++s) {
    if (guide.reference[s].face >= num_faces || !(guide.radius[s] > 0.0))
      throw InvalidInput("resample: sample guide entry " + std::to_string(s) +
                         " has no input face or a radius that is not > 0");
  }
}

void count_guide_flags(const std::vector<unsigned char>& flags, ResampleReport& rep) {
  for (unsigned char f : flags) {
    rep.num_guided += (f & kGuided) != 0;
    rep.num_later_hits += (f & kLaterHit) != 0;
    rep.num_reference_points += (f & kReferencePoint) != 0;
    rep.num_patch_too_big += (f & kPatchTooBig) != 0;
  }
}

}  // namespace

ResampleResult resample(const domain::TriMesh& mesh, const domain::SurfaceQuery& input,
                        const Eigen::MatrixX3d& limit_positions,
                        const Eigen::MatrixX3d& limit_normals, const ResampleOptions& options,
                        ResampleReport* report, const SampleGuide* guide) {
  Timer timer;
  options.validate();
  check_resample_inputs(mesh, input, limit_positions, limit_normals);
  const Eigen::Index n = limit_positions.rows();
  if (guide) check_guide(*guide, n, mesh.num_faces());
  const double diag = domain::bbox_diagonal(mesh);
  const bool colors = options.transfer_colors && mesh.has_colors();
  const Shooter shooter(mesh, input, options, diag);
  std::optional<GuidedShooter> guided;
  if (guide) guided.emplace(mesh, input, options, *guide, diag);
  tbb::enumerable_thread_specific<SheetPatches::Scratch> scratch;

  ResampleResult res;
  res.reset(n, SampleKind::kHit, colors);
  std::vector<double> plane_offset(static_cast<size_t>(n), 0.0);
  std::vector<unsigned char> flags(static_cast<size_t>(n), 0);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 256), [&](const auto& range) {
    SheetPatches::Scratch& sc = scratch.local();
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const size_t s = static_cast<size_t>(i);
      const Vec3 x = limit_positions.row(i).transpose();
      const Vec3 nrm = limit_normals.row(i).transpose();
      SampleKind kind;
      const SurfacePoint chosen =
          guided ? guided->shoot(s, x, nrm, sc, &kind, &plane_offset[s], &flags[s])
                 : shooter.shoot(x, nrm, &kind, &plane_offset[s]);
      res.kinds[s] = kind;
      res.faces[s] = chosen.face;
      res.positions.row(i) = chosen.position.transpose();
      // The hit / closest point lies on its face; a plane point lies qc.distance off.
      res.surface_distance[s] = kind == SampleKind::kPlaneFallback ? chosen.distance : 0.0;
      res.shift[s] = (chosen.position - x).norm();
      if (colors) res.colors[s] = interpolate_color(mesh, chosen);
    }
  });

  ResampleReport rep;
  if (options.separate_coincident)
    std::tie(rep.num_coincident_moved, rep.num_coincident_left) =
        CoincidentSeparator(mesh, input, diag).separate(limit_positions, res, colors);
  rep.num_samples = static_cast<int>(n);
  rep.diagonal = diag;
  rep.colors_transferred = colors;
  summarise(res, plane_offset, rep);
  count_guide_flags(flags, rep);
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return res;
}

void RelaxOptions::validate() const {
  if (iterations < 0 || iterations > 100)
    throw InvalidOptions("relax: option iterations = " + std::to_string(iterations) +
                         " breaks the rule [0, 100]");
  if (!(step > 0.0 && step <= 1.0))
    throw InvalidOptions("relax: option step = " + std::to_string(step) +
                         " breaks the rule (0, 1]");
}

std::string RelaxReport::brief() const {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "relax: %d iterations, last moved %d (rejected %d, fixed %d), mean move %.3g, "
                "face area max/median %.1f -> %.1f, %.2f s",
                iterations, num_moved, num_rejected, num_fixed, mean_move, area_ratio_before,
                area_ratio_after, seconds);
  return buf;
}

namespace {

double max_over_median_area(const Eigen::MatrixX3d& x, const std::vector<domain::Face>& faces) {
  if (faces.empty()) return 0.0;
  std::vector<double> a(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const Vec3 p = x.row(faces[f][0]).transpose(), q = x.row(faces[f][1]).transpose(),
               r = x.row(faces[f][2]).transpose();
    a[f] = 0.5 * (q - p).cross(r - p).norm();
  }
  const double mx = *std::max_element(a.begin(), a.end());
  std::nth_element(a.begin(), a.begin() + static_cast<long>(a.size() / 2), a.end());
  const double med = a[a.size() / 2];
  return med > 0.0 ? mx / med : std::numeric_limits<double>::infinity();
}

}  // namespace

void relax_samples(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                   const std::vector<domain::Face>& faces, const RelaxOptions& options,
                   ResampleResult* samples, RelaxReport* report) {
  Timer timer;
  options.validate();
  ResampleResult& res = *samples;
  const Eigen::Index n = res.positions.rows();
  for (const domain::Face& t : faces)
    for (int v : t)
      if (v < 0 || v >= n)
        throw InvalidInput("relax: a finest face has vertex " + std::to_string(v) + " of " +
                           std::to_string(n) + " samples");
  RelaxReport rep;
  rep.area_ratio_before = max_over_median_area(res.positions, faces);

  // Vertex -> incident faces (CSR), and the fixed samples: ends of boundary edges (an edge
  // with one face) and plane points, which lie off the surface by design.
  std::vector<int> start(static_cast<size_t>(n) + 1, 0), incident(3 * faces.size());
  for (const domain::Face& t : faces)
    for (int v : t) ++start[static_cast<size_t>(v) + 1];
  for (Eigen::Index v = 0; v < n; ++v) start[v + 1] += start[v];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t f = 0; f < faces.size(); ++f)
      for (int v : faces[f])
        incident[static_cast<size_t>(fill[static_cast<size_t>(v)]++)] = static_cast<int>(f);
  }
  std::vector<char> fixed(static_cast<size_t>(n), 0);
  {
    std::vector<std::pair<int, int>> edges;
    edges.reserve(3 * faces.size());
    for (const domain::Face& t : faces)
      for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size();) {
      size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      if (j - i == 1)
        fixed[static_cast<size_t>(edges[i].first)] = fixed[static_cast<size_t>(edges[i].second)] =
            1;
      i = j;
    }
  }
  for (Eigen::Index v = 0; v < n; ++v)
    if (res.kinds[static_cast<size_t>(v)] == SampleKind::kPlaneFallback)
      fixed[static_cast<size_t>(v)] = 1;
  rep.num_fixed = static_cast<int>(std::count(fixed.begin(), fixed.end(), 1));

  const bool colors = !res.colors.empty() && input.has_colors();
  std::vector<double> moved(static_cast<size_t>(n), 0.0);
  for (int it = 0; it < options.iterations; ++it) {
    const Eigen::MatrixX3d x = res.positions;  // Jacobi: every move reads the previous sweep
    std::vector<char> state(static_cast<size_t>(n), 0);  // 1 moved, 2 rejected
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 512), [&](const auto& range) {
      for (Eigen::Index v = range.begin(); v != range.end(); ++v) {
        const size_t s = static_cast<size_t>(v);
        if (fixed[s]) continue;
        const Vec3 p = x.row(v).transpose();
        Vec3 centroid = Vec3::Zero(), normal = Vec3::Zero();
        double area = 0.0;
        for (int k = start[s]; k < start[s + 1]; ++k) {
          const domain::Face& t = faces[static_cast<size_t>(incident[static_cast<size_t>(k)])];
          const Vec3 a = x.row(t[0]).transpose(), b = x.row(t[1]).transpose(),
                     c = x.row(t[2]).transpose();
          const Vec3 an = (b - a).cross(c - a);
          const double ar = 0.5 * an.norm();
          centroid += ar * (a + b + c) / 3.0;
          normal += an;
          area += ar;
        }
        if (!(area > 0.0) || !(normal.norm() > 0.0)) continue;
        normal.normalize();
        Vec3 d = centroid / area - p;
        d -= d.dot(normal) * normal;
        const double len = options.step * d.norm();
        if (!(len > 0.0)) continue;
        const SurfacePoint sp = query.closest_point(p + options.step * d);
        // The projection must stay near the tangent move (not another sheet) and no incident
        // face may flip against its current orientation.
        bool ok = sp.face >= 0 && sp.distance <= len;
        for (int k = start[s]; ok && k < start[s + 1]; ++k) {
          const domain::Face& t = faces[static_cast<size_t>(incident[static_cast<size_t>(k)])];
          Vec3 q[3];
          for (int m = 0; m < 3; ++m) q[m] = x.row(t[m]).transpose();
          const Vec3 before = (q[1] - q[0]).cross(q[2] - q[0]);
          for (int m = 0; m < 3; ++m)
            if (t[m] == v) q[m] = sp.position;
          const Vec3 after = (q[1] - q[0]).cross(q[2] - q[0]);
          ok = after.dot(before) > 0.25 * before.squaredNorm();  // < ~75 degrees of turn
        }
        if (!ok) {
          state[s] = 2;
          continue;
        }
        state[s] = 1;
        moved[s] += (sp.position - p).norm();
        res.positions.row(v) = sp.position.transpose();
        res.faces[s] = sp.face;
        res.surface_distance[s] = 0.0;
        if (colors) res.colors[s] = interpolate_color(input, sp);
      }
    });
    rep.iterations = it + 1;
    rep.num_moved = static_cast<int>(std::count(state.begin(), state.end(), 1));
    rep.num_rejected = static_cast<int>(std::count(state.begin(), state.end(), 2));
  }
  double sum = 0.0;
  for (double m : moved) sum += m, rep.max_move = std::max(rep.max_move, m);
  rep.mean_move = n > 0 ? sum / static_cast<double>(n) : 0.0;
  rep.area_ratio_after = max_over_median_area(res.positions, faces);
  rep.seconds = timer.seconds();
  if (report) *report = rep;
}

// ---- Order of the finest faces against their p^-1 references (issue 11 item 2) ----
namespace {

Vec3 row3(const Eigen::MatrixX3d& x, int i) { return x.row(i).transpose(); }

// The input normal at a face's references: the sum of their input faces' unit normals.
Vec3 reference_normal(const domain::TriMesh& input, const SampleGuide& guide,
                      const domain::Face& t) {
  Vec3 n = Vec3::Zero();
  for (int v : t) {
    const int f = guide.reference[static_cast<size_t>(v)].face;
    if (f >= 0) n += domain::face_normal(input, f);
  }
  return n;
}

double signed_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n) {
  return (b - a).cross(c - a).dot(n);
}

// +1 right order, -1 reversed, 0 not classed (no reference, or a degenerate reference triangle).
int face_order(const domain::TriMesh& input, const SampleGuide& guide, const Eigen::MatrixX3d& x,
               const domain::Face& t) {
  for (int v : t)
    if (guide.reference[static_cast<size_t>(v)].face < 0) return 0;
  const Vec3 n = reference_normal(input, guide, t);
  const Vec3& ra = guide.reference[static_cast<size_t>(t[0])].position;
  const Vec3& rb = guide.reference[static_cast<size_t>(t[1])].position;
  const Vec3& rc = guide.reference[static_cast<size_t>(t[2])].position;
  const double ref = signed_area(ra, rb, rc, n);
  const double scale = (rb - ra).squaredNorm() + (rc - ra).squaredNorm() + (rc - rb).squaredNorm();
  if (!(std::abs(ref) > 1e-12 * scale * n.norm())) return 0;
  const double got = signed_area(row3(x, t[0]), row3(x, t[1]), row3(x, t[2]), n);
  return (got > 0.0) == (ref > 0.0) ? 1 : -1;
}

bool wrong_sheet_face(const SampleGuide& guide, const Eigen::MatrixX3d& x, const domain::Face& t) {
  for (int v : t) {
    const auto s = static_cast<size_t>(v);
    if (guide.reference[s].face >= 0 &&
        (row3(x, v) - guide.reference[s].position).norm() > guide.radius[s])
      return true;
  }
  return false;
}

// Faces touching an interior edge that turns by more than 120 degrees (mesh_quality's folds).
// The half-edges are grouped by their smaller vertex (a counting sort) and sorted within each
// vertex's few entries, not sorted all at once (that sort was ~1 % of a convert at L = 6).
std::vector<unsigned char> fold_faces(const std::vector<domain::Face>& faces,
                                      const Eigen::MatrixX3d& x) {
  const auto nv = static_cast<size_t>(x.rows());
  std::vector<int> start(nv + 1, 0);
  for (const domain::Face& t : faces)
    for (size_t k = 0; k < 3; ++k) ++start[static_cast<size_t>(std::min(t[k], t[(k + 1) % 3])) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<int, int>> edges(static_cast<size_t>(start[nv]));  // (larger vertex, face)
  std::vector<int> next(start.begin(), start.end() - 1);
  for (size_t f = 0; f < faces.size(); ++f)
    for (size_t k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      edges[static_cast<size_t>(next[static_cast<size_t>(std::min(a, b))]++)] = {
          std::max(a, b), static_cast<int>(f)};
    }
  std::vector<Vec3> normals(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const domain::Face& t = faces[f];
    normals[f] = (row3(x, t[1]) - row3(x, t[0])).cross(row3(x, t[2]) - row3(x, t[0]));
  }
  const double cos120 = -0.5;
  std::vector<unsigned char> out(faces.size(), 0);
  for (size_t v = 0; v < nv; ++v) {
    const auto first = static_cast<size_t>(start[v]), last = static_cast<size_t>(start[v + 1]);
    std::sort(edges.begin() + static_cast<std::ptrdiff_t>(first),
              edges.begin() + static_cast<std::ptrdiff_t>(last));
    for (size_t i = first; i + 1 < last; ++i) {
      if (edges[i].first != edges[i + 1].first) continue;
      if (i + 2 < last && edges[i + 2].first == edges[i].first) continue;  // non-manifold
      if (i > first && edges[i - 1].first == edges[i].first) continue;
      const auto f = static_cast<size_t>(edges[i].second);
      const auto g = static_cast<size_t>(edges[i + 1].second);
      const double d = normals[f].norm() * normals[g].norm();
      if (d > 0.0 && normals[f].dot(normals[g]) < cos120 * d) out[f] = out[g] = 1;
    }
  }
  return out;
}

void check_order_inputs(const SampleGuide& guide, const ResampleResult& samples) {
  if (static_cast<Eigen::Index>(guide.reference.size()) != samples.positions.rows() ||
      guide.radius.size() != guide.reference.size())
    throw InvalidInput("order: the sample guide has " + std::to_string(guide.reference.size()) +
                       " references for " + std::to_string(samples.positions.rows()) + " samples");
}

}  // namespace

std::string OrderReport::brief() const {
  if (!measured) return "finest order: not measured (no p^-1 reference)";
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "finest order: %d of %d faces reversed, %d with a wrong-sheet sample; %d faces "
                "touch a fold: %d reversed, %d wrong sheet, %d both, %d neither "
                "(%d unclassed references); reordered %d faces (%d samples), %d reversed after",
                reversed, faces, wrong_sheet, fold_faces, fold_reversed, fold_wrong_sheet,
                fold_both, fold_neither, reference_degenerate, reordered_faces, moved_samples,
                reversed_after);
  return buf;
}

OrderReport measure_order(const domain::TriMesh& input, const std::vector<domain::Face>& faces,
                          const ResampleResult& samples, const SampleGuide& guide) {
  check_order_inputs(guide, samples);
  OrderReport r;
  r.measured = true;
  r.faces = static_cast<int>(faces.size());
  const std::vector<unsigned char> folds = fold_faces(faces, samples.positions);
  for (size_t f = 0; f < faces.size(); ++f) {
    const int order = face_order(input, guide, samples.positions, faces[f]);
    const bool rev = order < 0;
    const bool wrong = wrong_sheet_face(guide, samples.positions, faces[f]);
    r.reference_degenerate += order == 0;
    r.reversed += rev;
    r.wrong_sheet += wrong;
    if (!folds[f]) continue;
    ++r.fold_faces;
    r.fold_both += rev && wrong;
    r.fold_reversed += rev && !wrong;
    r.fold_wrong_sheet += wrong && !rev;
    r.fold_neither += !rev && !wrong;
  }
  return r;
}

namespace {

// Faces incident to each sample.
std::vector<std::vector<int>> vertex_faces(const std::vector<domain::Face>& faces, size_t n) {
  std::vector<std::vector<int>> vf(n);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int v : faces[f]) vf[static_cast<size_t>(v)].push_back(static_cast<int>(f));
  return vf;
}

// The faces around a face's three samples.
std::vector<int> faces_around(const std::vector<std::vector<int>>& vf, const domain::Face& t) {
  std::vector<int> around;
  for (int v : t)
    for (int g : vf[static_cast<size_t>(v)]) around.push_back(g);
  std::sort(around.begin(), around.end());
  around.erase(std::unique(around.begin(), around.end()), around.end());
  return around;
}

int reversed_among(const domain::TriMesh& input, const SampleGuide& guide,
                   const std::vector<domain::Face>& faces, const std::vector<int>& around,
                   const Eigen::MatrixX3d& x) {
  int n = 0;
  for (int g : around) n += face_order(input, guide, x, faces[static_cast<size_t>(g)]) < 0;
  return n;
}

Vec3 area_normal(const Eigen::MatrixX3d& x, const domain::Face& t) {
  return (row3(x, t[1]) - row3(x, t[0])).cross(row3(x, t[2]) - row3(x, t[0]));
}

// Fold edges (> 120 degrees) between a face of `around` and a neighbour sharing two samples
// (each pair counted from both sides; only compared with itself).
int folds_among(const std::vector<domain::Face>& faces, const std::vector<std::vector<int>>& vf,
                const std::vector<int>& around, const Eigen::MatrixX3d& x) {
  int n = 0;
  for (int f : around) {
    const domain::Face& t = faces[static_cast<size_t>(f)];
    const Vec3 nf = area_normal(x, t);
    for (size_t k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      for (int g : vf[static_cast<size_t>(a)]) {
        if (g == f) continue;
        const domain::Face& u = faces[static_cast<size_t>(g)];
        if (std::find(u.begin(), u.end(), b) == u.end()) continue;
        const Vec3 ng = area_normal(x, u);
        const double d = nf.norm() * ng.norm();
        n += d > 0.0 && nf.dot(ng) < -0.5 * d;
      }
    }
  }
  return n;
}

}  // namespace

void reorder_samples(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                     const std::vector<domain::Face>& faces, const SampleGuide& guide, int steps,
                     ResampleResult* samples, OrderReport* report) {
  check_order_inputs(guide, *samples);
  if (steps < 1) throw InvalidOptions("order repair: steps " + std::to_string(steps) + " < 1");
  Eigen::MatrixX3d& x = samples->positions;
  const auto vf = vertex_faces(faces, static_cast<size_t>(x.rows()));
  const bool colors = !samples->colors.empty() && input.has_colors();
  std::vector<unsigned char> moved(static_cast<size_t>(x.rows()), 0);
  int reordered = 0;
  for (const domain::Face& t : faces) {
    if (face_order(input, guide, x, t) >= 0) continue;
    const std::vector<int> around = faces_around(vf, t);
    const int before = reversed_among(input, guide, faces, around, x);
    const int folds_before = folds_among(faces, vf, around, x);
    std::array<Vec3, 3> start{};
    for (size_t k = 0; k < 3; ++k) start[k] = row3(x, t[k]);
    bool done = false;
    for (int step = 1; step <= steps && !done; ++step) {
      const double a = static_cast<double>(step) / steps;
      std::array<SurfacePoint, 3> sp{};
      for (size_t k = 0; k < 3; ++k) {
        const SurfacePoint& ref = guide.reference[static_cast<size_t>(t[k])];
        sp[k] = step == steps ? ref : query.closest_point(start[k] + a * (ref.position - start[k]));
        x.row(t[k]) = sp[k].position.transpose();
      }
      done = face_order(input, guide, x, t) > 0 &&
             reversed_among(input, guide, faces, around, x) < before &&
             folds_among(faces, vf, around, x) <= folds_before;
      if (!done) continue;
      for (size_t k = 0; k < 3; ++k) {
        const auto s = static_cast<size_t>(t[k]);
        moved[s] = 1;
        samples->faces[s] = sp[k].face;
        samples->surface_distance[s] = 0.0;
        if (colors) samples->colors[s] = interpolate_color(input, sp[k]);
      }
    }
    if (done)
      ++reordered;
    else
      for (size_t k = 0; k < 3; ++k) x.row(t[k]) = start[k].transpose();
  }
  report->reordered_faces = reordered;
  report->moved_samples = static_cast<int>(std::count(moved.begin(), moved.end(), 1));
  int after = 0;
  for (const domain::Face& t : faces) after += face_order(input, guide, x, t) < 0;
  report->reversed_after = after;
}

}  // namespace semireg::multires
