#pragma once
//! \file abf.hpp
//! ABF++ (Sheffer, Lévy, Mogilnitsky, Bogomyakov 2005; the angle-based
//! flattening of Sheffer & de Sturler 2001 that the paper used) on a cut mesh (a disk).
//! Eigen only (no CGAL): the angle optimisation solves its Newton systems with the ABF++ block
//! reduction and Eigen's SimplicialLDLT; the uv come from the angles by a sparse least-squares
//! solve. See docs/any_topology.md for the equations and the measured comparison.
#include <string>
#include <utility>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/parameterize.hpp"

namespace semireg::domain {

struct AbfOptions {
  int max_iterations = 30;     //!< cap on the Lagrange-Newton iterations; in [1, 1000]
  double tolerance = 1e-9;     //!< stop when the largest constraint residual (radians; the
                               //!< wheel condition as a log-sine sum) is below this; (0, 1e-2]
  double min_angle_deg = 0.5;  //!< optimal angles beta are clamped to [this, 180 - this]
                               //!< (degenerate 3D triangles); degrees, (0, 10]
  void validate() const;       //!< throws InvalidOptions naming the field, value and rule
};

struct AbfReport {
  int num_angles = 0;                 //!< 3 #F(M1)
  int num_interior_vertices = 0;      //!< vertices with a 2 pi and a wheel constraint
  int iterations = 0;                 //!< Newton iterations done
  double initial_residual = 0.0;      //!< largest constraint residual at the 3D angles (radians)
  double final_residual = 0.0;        //!< largest constraint residual of the final angles
  bool converged = false;             //!< final_residual < tolerance
  double mean_angle_error_deg = 0.0;  //!< mean |uv angle - 3D angle| over all corners, degrees
  double max_angle_error_deg = 0.0;   //!< largest such difference, degrees
  double reconstruction_rms = 0.0;    //!< RMS residual of the angle-to-uv least squares (uv units)
  int num_flipped = 0;                //!< uv faces with negative signed area
  int num_degenerate = 0;             //!< uv faces with (near) zero area
  bool boundary_simple = true;        //!< uv boundary polygon without self-intersection
  double stretch_l2 = 1.0;       //!< Sander et al. L2 stretch of the result (measure_distortion)
  double stretch_linf = 1.0;     //!< L-infinity stretch
  double area_distortion = 1.0;  //!< area distortion
  double solve_seconds = 0.0;    //!< angle optimisation
  double seconds = 0.0;          //!< total
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! Mean and largest |uv angle - 3D angle| over all corners of `mesh`, in degrees; uv corners of
//! degenerate or flipped faces count as they are (their unsigned angles).
std::pair<double, double> angle_error_deg(const TriMesh& mesh, const std::vector<Vec2>& uv);

//! Flattens the disk `cut` with ABF++: minimises sum_c (alpha_c - beta_c)^2 / beta_c^2 over the
//! corner angles alpha subject to: every triangle sums to pi, every interior vertex to 2 pi, and
//! the wheel (sine) condition at every interior vertex; beta are the 3D angles, scaled at interior
//! vertices to sum to 2 pi. Then uv from the angles by least squares (two boundary vertices
//! pinned), oriented like M1 and normalised to the unit square as parameterize() does.
//! No fallback here: a non-bijective result is returned with num_flipped / num_degenerate /
//! boundary_simple set and a warning (parameterize()'s fallback policy applies when wired in).
//! `Parameterization::method` is ParamMethod::abf; parameterize() with method abf calls this and
//! applies its bijectivity check / fallback policy.
//! \pre check_cut_mesh(cut) is empty.
//! \throw InvalidOptions for bad options; InvalidInput if `cut` is not a disk;
//!        SolverFailure if a linear solve fails or produces non-finite values.
Parameterization parameterize_abf(const CutMesh& cut, const AbfOptions& options = {},
                                  AbfReport* report = nullptr);

}  // namespace semireg::domain
