#pragma once
//! \file surface_query.hpp
//! Ray shooting and closest-point queries against a triangle mesh (Embree 3 behind the scenes).
//! Built once, read-only afterwards, safe for concurrent queries from many threads.
//! Embree traverses in single precision; every returned point is recomputed in double precision
//! from the hit face and its barycentric coordinates, so it lies on the input triangle exactly.
#include <limits>
#include <memory>
#include <optional>

#include "semireg/domain/mesh.hpp"

namespace semireg::domain {

//! A point on the surface: face, barycentric coordinates (of vertices 0, 1, 2), position.
struct SurfacePoint {
  int face = -1;
  Vec3 barycentric = Vec3::Zero();
  Vec3 position = Vec3::Zero();
  double distance = std::numeric_limits<double>::infinity();  //!< from the query point / origin
};

class SurfaceQuery {
 public:
  //! Copies what it needs from `mesh`; the mesh need not outlive the query object.
  //! \throw InvalidInput if the mesh has no faces.
  explicit SurfaceQuery(const TriMesh& mesh);
  ~SurfaceQuery();
  SurfaceQuery(SurfaceQuery&&) noexcept;
  SurfaceQuery& operator=(SurfaceQuery&&) noexcept;
  SurfaceQuery(const SurfaceQuery&) = delete;
  SurfaceQuery& operator=(const SurfaceQuery&) = delete;

  //! Closest point on the surface to `p` within `max_distance` (face = -1 if none).
  SurfacePoint closest_point(const Vec3& p,
                             double max_distance = std::numeric_limits<double>::infinity()) const;

  //! First intersection of the ray origin + t * direction with t in [t_min, t_max]
  //! (direction need not be unit; distance = t * |direction|). Back faces are hit too.
  std::optional<SurfacePoint> intersect(const Vec3& origin, const Vec3& direction,
                                        double t_min = 0.0,
                                        double t_max = std::numeric_limits<double>::infinity()) const;

  const TriMesh& mesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semireg::domain
