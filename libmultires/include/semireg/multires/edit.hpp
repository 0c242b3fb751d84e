#pragma once
//! \file edit.hpp
//! Whole-hierarchy edits behind `semireg edit` (docs/editing.md): replace a level by an edited
//! control mesh (checked against the level's connectivity), scale details (the multiresolution
//! filter), move the hierarchy by a similarity, copy another hierarchy's details. Each edit
//! leaves `control` re-synthesised from base positions + details.
#include <Eigen/Core>
#include <string>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/multires/hierarchy.hpp"

namespace semireg::multires {

//! The control points of `level` taken from `mesh` (a level mesh as Hierarchy::level_mesh /
//! `semireg levels` wrote it, vertices moved). The vertex count, face count and every face
//! (up to a cyclic rotation of its corners) must match the level's connectivity.
//! \throws InvalidInput "<what>: <first mismatch>", InvalidOptions for a level out of range.
Eigen::MatrixX3d level_control_from_mesh(const Hierarchy& hierarchy, int level,
                                         const domain::TriMesh& mesh, const std::string& what);

//! Multiplies the details of `level` (1..L-1; -1: every level) by `gain` and re-synthesises:
//! 0 smooths them away, > 1 exaggerates. \throws InvalidOptions (level out of range, gain not
//! finite).
void scale_details(Hierarchy* hierarchy, int level, double gain);

//! x -> scale * rotation * x + translation, with scale > 0 and rotation a proper rotation.
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  //! \throws InvalidOptions naming the field and the rule.
  void validate() const;
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const {
    return scale * (rotation * x) + translation;
  }
  //! `this` after `first` (first applied first).
  Similarity after(const Similarity& first) const;
};

//! The similarity of a 4x4 homogeneous matrix (column vectors: x' = M [x; 1]). The last row must be
//! 0 0 0 1 and the upper 3x3 block s R with s > 0 and R a proper rotation (to 1e-9 relative):
//! details live in orthonormal frames, so a shear, a non-uniform scale or a mirror has no exact
//! meaning for them. \throws InvalidOptions naming `what` and the failed rule.
Similarity similarity_from_matrix(const Eigen::Matrix4d& matrix, const std::string& what);

//! The rotation by `degrees` about `axis` (any non-zero length). \throws InvalidOptions for a zero
//! axis.
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double degrees);

//! Moves the whole hierarchy: level 0 by `motion`, the details scaled by motion.scale (the
//! frames are orthonormal and follow the rotation), then synthesis. Exact up to rounding:
//! every level equals `motion` applied to the old level.
void transform_hierarchy(Hierarchy* hierarchy, const Similarity& motion);

//! Replaces the details of levels first..last of `target` by those of `source`, which must have
//! the same base connectivity and at least last + 1 levels; base positions are kept.
//! \throws InvalidInput (different base connectivity, too few levels), InvalidOptions (range).
void transfer_details(Hierarchy* target, const Hierarchy& source, int first, int last,
                      const std::string& source_name);

}  // namespace semireg::multires
