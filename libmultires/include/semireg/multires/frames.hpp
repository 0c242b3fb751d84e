#pragma once
//! \file frames.hpp
//! Local frames for multiresolution details (paper §4). Convention (docs/format.md):
//! local coordinates are (tangent, bitangent, normal) = (t, b, n), a right-handed orthonormal
//! frame with n the unit limit normal of the subdivided coarser level at the vertex, t the unit
//! projection of a reference edge (vertex -> its first neighbour in that level) onto the tangent
//! plane, and b = n x t. Both inputs rotate with the coarse mesh, so the details do too.
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::multires {

using domain::Vec3;

struct Frame {
  Vec3 tangent = Vec3::UnitX();
  Vec3 bitangent = Vec3::UnitY();
  Vec3 normal = Vec3::UnitZ();

  //! World vector -> (t, b, n) coordinates.
  Vec3 to_local(const Vec3& world) const {
    return Vec3(tangent.dot(world), bitangent.dot(world), normal.dot(world));
  }
  //! (t, b, n) coordinates -> world vector.
  Vec3 to_world(const Vec3& local) const {
    return local.x() * tangent + local.y() * bitangent + local.z() * normal;
  }
};

//! The frame for unit-or-not `normal` and `reference` direction (see the file comment).
//! A zero normal falls back to +z; a reference parallel to the normal falls back to the
//! coordinate axis least aligned with the normal, so the result is always orthonormal.
Frame make_frame(const Vec3& normal, const Vec3& reference);

}  // namespace semireg::multires
