#pragma once
//! \file surface_query.hpp
//! Ray shooting and closest-point queries against a triangle mesh (Embree 3 behind the scenes).
//! Built once, read-only afterwards, safe for concurrent queries from many threads.
//! Embree traverses in single precision; every returned point is recomputed in double precision
//! from the hit face and its barycentric coordinates, so it lies on the input triangle exactly.
//! Embree sees the mesh recentred and scaled to [-1, 1]^3, so answers do not depend on where the
//! mesh lies or how large it is (to 1e-6 of the diagonal up to offsets of 1e9 diagonals).
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/mesh/surface_point.hpp"

namespace semireg::domain {

class SurfaceQuery {
 public:
  //! Copies what it needs from `mesh`; the mesh need not outlive the query object.
  //! \throw InvalidInput if the mesh has no faces, a face index is out of range or a vertex
  //! coordinate is not finite, or the mesh is wider than 1e150. \throw ProcessingError if
  //! Embree reports an error (its device error callback is translated into the exception).
  explicit SurfaceQuery(const TriMesh& mesh);
  ~SurfaceQuery();
  SurfaceQuery(SurfaceQuery&&) noexcept;
  SurfaceQuery& operator=(SurfaceQuery&&) noexcept;
  SurfaceQuery(const SurfaceQuery&) = delete;
  SurfaceQuery& operator=(const SurfaceQuery&) = delete;

  //! Closest point on the surface to `p` within `max_distance` (face = -1 if none).
  //! The distance is the exact minimum over all faces of the double-precision point-triangle
  //! distance (Embree's single-precision culling is padded so it never drops the closest face);
  //! among faces at exactly the same distance the lowest face index wins, so the result is a
  //! pure function of (p, mesh). Degenerate (zero-area) faces are handled as segments/points.
  SurfacePoint closest_point(const Vec3& p,
                             double max_distance = std::numeric_limits<double>::infinity()) const;

  //! closest_point for every point, in parallel (TBB). Identical to calling closest_point one
  //! by one (same faces, same distances) whatever the thread count. Points that are close
  //! to their predecessor in the array are answered faster (the previous answer bounds the
  //! search radius), so pass samples in spatially coherent order when you can.
  std::vector<SurfacePoint> closest_points(
      const std::vector<Vec3>& points,
      double max_distance = std::numeric_limits<double>::infinity()) const;

  //! Distances only: closest_points(points, max_distance)[i].distance (infinity where no face
  //! lies within max_distance), without the per-point SurfacePoint storage.
  std::vector<double> distances(
      const std::vector<Vec3>& points,
      double max_distance = std::numeric_limits<double>::infinity()) const;

  //! First intersection of the ray origin + t * direction with t in [t_min, t_max]
  //! (direction need not be unit; distance = t * |direction|). Back faces are hit too.
  //! t_min may be negative (the segment then starts behind the origin; distance is negative
  //! for hits behind it). Traversal is Embree's (single precision, robust mode); the returned
  //! t, barycentric coordinates and position are recomputed in double on the hit face, so the
  //! position lies on that triangle. nullopt for a zero direction or an empty t range.
  std::optional<SurfacePoint> intersect(
      const Vec3& origin, const Vec3& direction, double t_min = 0.0,
      double t_max = std::numeric_limits<double>::infinity()) const;

  //! The hit with the smallest |t| on the line origin + t * direction, |t| <= max_abs_t
  //! (normal shooting in both directions). On a tie the hit in front (t >= 0) wins.
  std::optional<SurfacePoint> intersect_both_ways(
      const Vec3& origin, const Vec3& direction,
      double max_abs_t = std::numeric_limits<double>::infinity()) const;

  //! intersect() for many rays in parallel (TBB); origins and directions have the same size.
  //! \throw InvalidInput if the sizes differ.
  std::vector<std::optional<SurfacePoint>> intersect_all(
      const std::vector<Vec3>& origins, const std::vector<Vec3>& directions, double t_min = 0.0,
      double t_max = std::numeric_limits<double>::infinity()) const;

  const TriMesh& mesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semireg::domain
