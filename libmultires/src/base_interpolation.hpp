#pragma once
// Private to convert.cpp: the base interpolation (docs/convert.md step 2), the control points
// whose limit surface is the first shooting surface.
#include <Eigen/Core>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::multires {

class LoopRefiner;

struct BaseInterpolationOptions {
  int iterations = 30;       //!< ConvertOptions::base_interpolation_iterations
  double tangent_cap = 0.0;  //!< ConvertOptions::base_interpolation_tangent (0: no cap)
  double tip_gap = 0.0;      //!< ConvertOptions::base_interpolation_tip (0: no tips)
};

struct BaseInterpolationReport {
  double residual = 0;  //!< max |b - Lim(p)| after the last iteration, absolute
  int capped = 0;       //!< vertices whose tangential displacement is at the cap at the end
  int free = 0;         //!< boundary and crease vertices and tips (no cap)
  int tips = 0;         //!< interior vertices freed as tips
  int pulled_back = 0;  //!< interior vertices whose move turned a control face (last step)
  int turned = 0;       //!< faces whose control normal opposes their base normal at the end
};

//! Fixed-point iterations p += b - Lim(p) from p = b (the base vertices, rows of `target`),
//! at most `iterations`, stopping once max |b - Lim(p)| <= tol. With `options.tangent_cap` > 0 each
//! interior vertex's displacement p - b keeps its part along the base's vertex normal but its
//! tangential part is at most tangent_cap x the vertex's mean incident edge length: the
//! tangential swings of the plain interpolation (ill-conditioned on thin base triangles) are what
//! folds the first shooting surface's samples, the normal part is what reaches the input (ear
//! tips). Boundary vertices are not capped: their limit shrinks along the boundary curve, i.e.
//! tangentially, and a capped rim leaves a band of the input unsampled (mushroom's open rim at
//! 0 iterations: 1.7 % of the diagonal). Nor are the vertices of the base's creases, for the same
//! reason (their limit is the crease curve's B-spline; capped, fandisk's finest limit surface
//! was 0.26 % of the diagonal from a 90-degree edge, free 0.19 %); its coarse levels then fold a
//! little more than with capped crease vertices (L = 5 decomposition level 1: 5.03 against
//! 4.70 %, simplify level 2: 0.50 against 0.29 %) but less than without the cap (5.69, 0.91 %).
//! Nor are the tips (`tip_gap` > 0): vertices whose
//! first gap |b - Lim(b)| exceeds tip_gap x their mean edge length, where the limit shrinks the
//! most and not along the normal (horn and ear tips: capped, bull's horn went 3.2 % of the diagonal
//! from its finest limit). After the cap every capped vertex (not the tips, not the rim) whose move
//! turns one of its control faces against the base face (normals more than 90 degrees apart)
//! gets its tangential part halved until none is turned (at most 8 times; kept where that does
//! not help): a free tip with short edges (bunny00's base vertex 96) next to capped neighbours
//! turned their faces and gave bunny00's finest level 155 self-intersecting pairs after the
//! fold repair.
//! tangent_cap 0 = the plain interpolation.
//! `base` gives the connectivity.
Eigen::MatrixX3d interpolate_base(const LoopRefiner& refiner, const domain::TriMesh& base,
                                  const Eigen::MatrixX3d& target,
                                  const BaseInterpolationOptions& options, double tol,
                                  BaseInterpolationReport* report);

}  // namespace semireg::multires
