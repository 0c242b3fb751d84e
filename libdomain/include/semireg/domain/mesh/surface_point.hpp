#pragma once
//! \file surface_point.hpp
//! The one point-on-a-mesh type: what surface queries return (closest points, ray hits), what
//! the inverse parameterizations p^-1 return, on M1 (InverseMap) or on the input
//! (InverseParameterization).
#include <limits>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

//! A point on a triangle mesh: a face, the barycentric weights of its three vertices, the 3D
//! position. Which mesh the face indexes is the producer's (the query's mesh, M1, the input).
struct SurfacePoint {
  int face = -1;                    //!< -1: no point (a query found nothing in range)
  Vec3 barycentric = Vec3::Zero();  //!< weights of faces[face][0..2], sum 1
  Vec3 position = Vec3::Zero();     //!< on that face
  //! Surface queries: distance from the query point / ray origin (infinity from p^-1).
  double distance = std::numeric_limits<double>::infinity();
  //! p^-1: uv was outside every flat triangle and the boundary map pi was used.
  bool on_boundary_map = false;
};

}  // namespace semireg::domain
