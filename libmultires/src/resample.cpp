// Normal shooting with wrong-sheet guards and the paper's plane fallback (paper §4).
#include "semireg/multires/resample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "semireg/domain/error.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/surface_query.hpp"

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
      c[static_cast<size_t>(ch)] += static_cast<float>(sp.barycentric[k]) * ck[static_cast<size_t>(ch)];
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
                "resample: %d samples, %d hits, guards %d (far %d, facing %d, no normal %d), "
                "fallbacks %d (plane %d, closest %d), max off-surface %.3g (non-fallback %.3g), "
                "%.2f s",
                num_samples, num_hits, num_guards(), num_wrong_sheet_far, num_wrong_sheet_facing,
                num_no_normal, num_fallbacks(), num_plane_fallbacks, num_closest_fallbacks,
                max_surface_distance, max_surface_distance_non_fallback, seconds);
  return buf;
}

ResampleResult resample(const domain::TriMesh& mesh, const domain::SurfaceQuery& input,
                        const Eigen::MatrixX3d& limit_positions,
                        const Eigen::MatrixX3d& limit_normals, const ResampleOptions& options,
                        ResampleReport* report) {
  Timer timer;
  options.validate();
  if (limit_positions.rows() != limit_normals.rows())
    throw InvalidInput("resample: " + std::to_string(limit_positions.rows()) +
                       " limit positions but " + std::to_string(limit_normals.rows()) + " normals");
  const Eigen::Index n = limit_positions.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!limit_positions.row(i).allFinite())
      throw InvalidInput("resample: limit position " + std::to_string(i) + " is not finite");
  }
  if (input.mesh().num_faces() != mesh.num_faces() || input.mesh().num_vertices() != mesh.num_vertices())
    throw InvalidInput("resample: the surface query was not built from the input mesh");
  if (mesh.has_colors() && mesh.colors.size() != mesh.positions.size())
    throw InvalidInput("resample: the input has " + std::to_string(mesh.colors.size()) +
                       " colours for " + std::to_string(mesh.positions.size()) + " vertices");
  const double diag = domain::bbox_diagonal(mesh);
  const double slack = options.wrong_sheet_slack * diag;
  const double max_plane = options.max_plane_offset * diag;
  const bool colors = options.transfer_colors && mesh.has_colors();

  ResampleResult res;
  res.reset(n, SampleKind::kHit, colors);
  std::vector<double> plane_offset(static_cast<size_t>(n), 0.0);

  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 256), [&](const auto& range) {
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const size_t s = static_cast<size_t>(i);
      const Vec3 x = limit_positions.row(i).transpose();
      Vec3 nrm = limit_normals.row(i).transpose();
      // The closest point is only needed for the far-hit test of a hit beyond the slack (a
      // nearer hit passes it whatever the closest distance), for misses and for no normal:
      // computed lazily, the result is the same.
      SurfacePoint cp;
      bool have_cp = false;
      auto closest = [&]() -> const SurfacePoint& {
        if (!have_cp) cp = input.closest_point(x), have_cp = true;
        return cp;
      };
      SurfacePoint chosen;
      SampleKind kind = SampleKind::kHit;
      double nlen = nrm.norm();
      if (!(nlen > 1e-12) || !nrm.allFinite()) {
        kind = SampleKind::kNoNormal;
        chosen = closest();
      } else {
        nrm /= nlen;
        // Both directions: the closest hit wins; on a tie the one in front.
        std::optional<SurfacePoint> best = input.intersect(x, nrm, 0.0);
        std::optional<SurfacePoint> back = input.intersect(x, -nrm, 0.0);
        if (back && (!best || back->distance < best->distance)) best = back;
        if (best) {
          const Vec3 fn = domain::face_normal(mesh, best->face);
          if (best->distance > slack &&
              best->distance > options.wrong_sheet_factor * closest().distance + slack) {
            chosen = closest();
            kind = SampleKind::kWrongSheetFar;
          } else if (fn.dot(nrm) < options.min_normal_dot) {
            kind = SampleKind::kWrongSheetFacing;
            chosen = closest();
          } else {
            chosen = *best;
          }
        } else {
          // Paper: intersect the line with the plane of the closest input face.
          chosen = closest();
          const Vec3 fn = domain::face_normal(mesh, cp.face);
          const double denom = fn.dot(nrm);
          bool plane_ok = false;
          if (std::abs(denom) > 1e-6) {
            const double t = fn.dot(cp.position - x) / denom;
            const Vec3 q = x + t * nrm;
            const SurfacePoint qc = input.closest_point(q);
            plane_offset[s] = qc.distance;
            if (q.allFinite() && qc.distance <= max_plane) {
              chosen = qc;
              chosen.position = q;
              chosen.distance = qc.distance;
              plane_ok = true;
            }
          } else {
            plane_offset[s] = std::numeric_limits<double>::infinity();
          }
          kind = plane_ok ? SampleKind::kPlaneFallback : SampleKind::kClosestFallback;
        }
      }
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
  rep.num_samples = static_cast<int>(n);
  rep.diagonal = diag;
  rep.colors_transferred = colors;
  double sum_shift = 0.0;
  for (size_t s = 0; s < static_cast<size_t>(n); ++s) {
    switch (res.kinds[s]) {
      case SampleKind::kHit: ++rep.num_hits; break;
      case SampleKind::kWrongSheetFar: ++rep.num_wrong_sheet_far; break;
      case SampleKind::kWrongSheetFacing: ++rep.num_wrong_sheet_facing; break;
      case SampleKind::kPlaneFallback: ++rep.num_plane_fallbacks; break;
      case SampleKind::kClosestFallback: ++rep.num_closest_fallbacks; break;
      case SampleKind::kNoNormal: ++rep.num_no_normal; break;
      case SampleKind::kParametric: ++rep.num_parametric; break;
    }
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
  if (n > 0 && rep.num_guards() > n / 20) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "resample: %d of %d samples (%.1f %%) needed a wrong-sheet guard; the base "
                  "domain is far from the surface in places",
                  rep.num_guards(), rep.num_samples, 100.0 * rep.num_guards() / rep.num_samples);
    rep.warnings.push_back(buf);
  }
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return res;
}

}  // namespace semireg::multires
