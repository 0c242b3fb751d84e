#pragma once
//! \file parameterize.hpp
//! Paper §3.1, stage 2: the parameterization p : M1 -> D in the plane (own sparse solves for the
//! fixed-border methods, CGAL Surface_mesh_parameterization for LSCM/ARAP, both behind this
//! CGAL-free header), its bijectivity check and distortion measures.
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

enum class ParamMethod {
  tutte_square,        //!< fixed boundary, uniform (Tutte barycentric) weights, border on a square
  mean_value_circle,   //!< fixed boundary, Floater mean-value weights, border on a circle
  discrete_conformal,  //!< fixed boundary (circle), discrete conformal map (cotangent weights)
  lscm,                //!< natural boundary, least-squares conformal (two pinned vertices)
  arap,                //!< natural boundary, as-rigid-as-possible (Liu et al. 2008), LSCM start
  abf,  //!< natural boundary, ABF++ (Sheffer et al. 2005; abf.hpp), the paper's choice
};

//! "tutte", "mvc", "dcm", "lscm", "arap", "abf".
std::string to_string(ParamMethod method);
//! Inverse of to_string. \throw InvalidOptions naming `--param` and the accepted names.
ParamMethod parse_param_method(const std::string& name);
//! All accepted names, in enum order.
std::vector<std::string> param_method_names();
//! True for the methods whose border is fixed on a convex polygon (they never flip).
bool is_fixed_boundary(ParamMethod method);

struct ParameterizeOptions {
  ParamMethod method =
      ParamMethod::discrete_conformal;  //!< see docs/parameterization.md for the default
  bool allow_fallback = true;           //!< on a non-bijective result, redo with `fallback_method`
  ParamMethod fallback_method = ParamMethod::mean_value_circle;  //!< must be fixed-boundary
  double arap_lambda = 1000.0;  //!< ARAP shape/angle trade-off (CGAL's lambda); >= 0
  int arap_iterations = 50;     //!< ARAP local/global iterations cap; in [1, 1000]
  int abf_iterations = 30;      //!< ABF++ Lagrange-Newton iterations cap; in [1, 1000]
  void validate() const;        //!< throws InvalidOptions naming the field, value and rule
};

//! The flat domain: one uv per cut vertex, normalised to the unit square (min corner 0,
//! longest side 1, aspect kept), oriented like M1 (positive signed uv area for every face).
struct Parameterization {
  std::vector<Vec2> uv;        //!< #V(M1)
  Vec2 extent = Vec2::Ones();  //!< max corner of the uv bounding box (one coordinate is 1)
  ParamMethod method = ParamMethod::discrete_conformal;  //!< the method that produced uv
};

//! Distortion of a uv map against the 3D triangles (Sander, Snyder, Gortler, Hoppe 2001).
//! Stretch is normalised by sqrt(total uv area / total 3D area), so 1 = isometric up to one
//! global scale. Faces with |signed uv area| <= degenerate tolerance are counted, not measured.
struct Distortion {
  double stretch_l2 = 1.0;    //!< sqrt(sum_T A3(T) L2(T)^2 / sum_T A3(T)), >= 1
  double stretch_linf = 1.0;  //!< max_T Gamma(T) (largest singular value of d(3D)/d(uv))
  double area_distortion =
      1.0;              //!< sum_T A3(T) max(r, 1/r) / sum_T A3(T), r = normalised area ratio; >= 1
  int num_flipped = 0;  //!< faces with negative signed uv area
  int num_degenerate = 0;       //!< faces with (near) zero uv area
  bool boundary_simple = true;  //!< the uv boundary polygon does not self-intersect
  bool bijective() const { return num_flipped == 0 && num_degenerate == 0 && boundary_simple; }
};

//! Distortion of `uv` (#V(mesh)) on `mesh`. `boundary` (a loop of vertex indices, may be empty)
//! is checked for self-intersection.
Distortion measure_distortion(const TriMesh& mesh, const std::vector<Vec2>& uv,
                              const std::vector<int>& boundary = {});

//! Per-face normalised L2 stretch (#F; 0 for degenerate faces): the stretch map.
std::vector<double> face_stretch(const TriMesh& mesh, const std::vector<Vec2>& uv);

struct ParameterizeReport {
  ParamMethod method_requested = ParamMethod::discrete_conformal;
  ParamMethod method_used = ParamMethod::discrete_conformal;
  bool fell_back = false;
  int num_flipped = 0;           //!< of the requested method's result (before any fallback)
  int num_degenerate = 0;        //!< ditto
  double stretch_l2 = 1.0;       //!< of the returned map
  double stretch_linf = 1.0;     //!< of the returned map
  double area_distortion = 1.0;  //!< of the returned map
  Distortion requested;  //!< full measures of the requested method's own result (before fallback)
  double seconds = 0.0;
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! Stage 2 (paper §3.1): flatten the disk `cut` with `options.method`, orient and normalise the
//! result, check bijectivity (no flipped or degenerate face, simple boundary); if that fails and
//! fallback is allowed, redo with the fixed-boundary fallback method (which is bijective on a
//! convex border) and warn.
//! \pre `cut` is a topological disk (check_cut_mesh passes).
//! \throw InvalidOptions for bad options; InvalidInput if `cut` is not a disk;
//!        SolverFailure if a solve (CHOLMOD, SparseLU, CGAL) fails or no bijective map was found.
Parameterization parameterize(const CutMesh& cut, const ParameterizeOptions& options = {},
                              ParameterizeReport* report = nullptr);

namespace detail {
//! The raw (un-normalised, un-oriented) uv of a fixed-border method (tutte, mvc, dcm) as
//! parameterize() computes it: CGAL's border placement and weights, the border moved to the
//! right-hand side, one CHOLMOD factorisation (tutte, dcm) or SparseLU (mvc) for u and v.
//! \throw InvalidOptions for another method; SolverFailure if the factorisation fails.
std::vector<Vec2> flatten_fixed_border(const CutMesh& cut, ParamMethod method);
//! The same map solved by CGAL's Fixed_border_parameterizer_3 (BiCGSTAB + ILUT on the full
//! system; slow): the reference of the differential test.
std::vector<Vec2> flatten_with_cgal(const CutMesh& cut, ParamMethod method);
}  // namespace detail

}  // namespace semireg::domain
