#pragma once
//! \file synthesis.hpp
//! Synthesis (paper §4): control points of level j are p^j = S p^{j-1} + F_j(S p^{j-1}) d^j,
//! with S one Loop step and F_j the local frames (docs/format.md, "Frames") of the predicted
//! control mesh q^j = S p^{j-1} at level j:
//!   normal    = unit limit normal of the control mesh q^j on the level-j connectivity
//!               (LoopRefiner::limit_at(j, q^j)),
//!   tangent   = q^j[first_neighbor(j, v)] - q^j[v] projected onto the tangent plane, unit,
//!   bitangent = normal x tangent.
//! Frames depend on q^j only, so synthesis inverts the analysis exactly and details follow
//! any rigid motion (or edit) of the coarser levels.
#include <Eigen/Core>
#include <vector>

#include "semireg/multires/frames.hpp"
#include "semireg/multires/loop_refiner.hpp"

namespace semireg::multires {

//! The frames of level j (>= 1) for the predicted control points `predicted` = S p^{j-1}
//! (#V_j x 3). Deterministic; parallel over vertices.
std::vector<Frame> detail_frames(const LoopRefiner& refiner, int level,
                                 const Eigen::MatrixX3d& predicted);

//! Local details of level j: F_j(S p^{j-1})^T (p^j - S p^{j-1}), #V_j x 3 in (t, b, n).
Eigen::MatrixX3d encode_details(const LoopRefiner& refiner, int level,
                                const Eigen::MatrixX3d& coarser, const Eigen::MatrixX3d& control);

//! One synthesis step: p^j from p^{j-1} and local details d^j (#V_j x 3).
Eigen::MatrixX3d decode_level(const LoopRefiner& refiner, int level,
                              const Eigen::MatrixX3d& coarser, const Eigen::MatrixX3d& details);

//! Control points of levels 0..to_level (to_level = -1: the finest) from level-0 control
//! points and details[j] for j = 1..to_level (details[0] is ignored).
//! \throws InvalidInput when a matrix has the wrong row count.
std::vector<Eigen::MatrixX3d> synthesize(const LoopRefiner& refiner, const Eigen::MatrixX3d& level0,
                                         const std::vector<Eigen::MatrixX3d>& details,
                                         int to_level = -1);

}  // namespace semireg::multires
