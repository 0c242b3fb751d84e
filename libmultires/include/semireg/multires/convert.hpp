#pragma once
//! \file convert.hpp
//! The conversion pipeline (paper §4 on a base domain): input mesh -> base domain -> Loop
//! refinement -> resampling of the input at the finest level's limit points -> analysis
//! (eq. 1) -> hierarchy, with per-level approximation errors. docs/convert.md describes the
//! defaults and the measured quality.
#include <memory>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/query/compare.hpp"
#include "semireg/domain/query/creases.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/domain/query/simplify.hpp"
#include "semireg/multires/analysis.hpp"
#include "semireg/multires/hierarchy.hpp"
#include "semireg/multires/repair.hpp"
#include "semireg/multires/resample.hpp"

// The decomposition's headers (every §3 stage) are not included here: users of convert.hpp need
// only its options, which travel as a pointer to the forward-declared DecomposeOptions; the
// decomposition itself runs in convert_base.cpp.
namespace semireg::domain {
struct DecomposeOptions;
}

namespace semireg::multires {

//! How the base domain K^0 is obtained.
enum class BaseDomain {
  //! The image-space domain decomposition (paper §3, semireg::domain::decompose); the default.
  //! A decomposition failure is an error (ProcessingError naming the stage and suggesting
  //! `--domain simplify`), never a silent fallback to another base.
  decompose,
  simplify,  //!< QEM simplification of the input to base_faces faces (paper Figure 7 (f), (g))
};

//! "decompose" or "simplify".
std::string to_string(BaseDomain d);
//! Inverse of to_string. \throw InvalidOptions for another name.
BaseDomain parse_base_domain(const std::string& name);

//! How the finest-level samples are placed on the input.
enum class ResampleMode {
  shoot,  //!< rays along the limit normals of the base (then of a fit), with guards (paper §4)
  //! Only with BaseDomain::decompose: p^-1 of the dyadic points of each base face's parametric
  //! triangle (BaseMesh::face_uv) -- exact surface points, no rays, no wrong sheets.
  param,
};
std::string to_string(ResampleMode m);
ResampleMode parse_resample_mode(const std::string& name);  //!< \throw InvalidOptions

//! Which levels get an approximation error (Metro distance of their limit surface vs the input).
enum class LevelErrors { none, finest, all };

//! The decomposition options convert() uses when ConvertOptions::decompose is null (and the
//! `semireg convert` defaults): domain::DecomposeOptions{} with the triangulation's fidelity pass
//! at 1 epsilon instead of 3, so every input vertex lies within epsilon of its base face's plane.
//! Normal shooting from a base farther off folds the finest level over bulges the base cuts
//! across (bunny00's feet, L = 6: Hausdorff 1.75 % of the diagonal at 3 epsilon, 0.05 % at 1;
//! docs/convert.md). The decomposition alone keeps 3 epsilon: the coarser base of the paper.
domain::DecomposeOptions hierarchy_decompose_defaults();

//! The analysis options convert() starts from: AnalysisOptions{} with fairness 0.05 (fair cages;
//! chosen on the eight-mesh set of docs/convert.md, L = 5, both domains, against 0.1 and the
//! plain fit: fewer level-0 folds, limit RMS within ~10 % of the plain fit's).
AnalysisOptions hierarchy_analysis_defaults();

struct ConvertOptions {
  int num_levels = 5;  //!< L; level 0 is the base, level L-1 the finest; [1, kMaxLoopLevels = 8]
  BaseDomain domain = BaseDomain::decompose;  //!< base-domain method
  //! Options of the decomposition (`decompose`: clusters, curve tolerance, parameterization,
  //! dump folder of the Figure 5 panels, ...); null = hierarchy_decompose_defaults() (include
  //! semireg/domain/decompose.hpp to build one).
  std::shared_ptr<const domain::DecomposeOptions> decompose;
  //! Base size. `simplify`: the QEM target; 0 = automatic: round(3.5 * #F_input / 4^(L-1)) (the
  //! finest level then has about 3.5 times the input's faces, enough samples to resolve it), but
  //! at least min(round(#F_input / 8), 400) (a base that keeps the shape whatever L; bunny00:
  //! 1031 at L = 5, 400 at L = 6), clamped to [20, 20000].
  //! `decompose`: if > 0, overrides DecomposeOptions::base_faces (epsilon searched for about this
  //! many faces, within 10 %); 0 = the size follows from epsilon. >= 0; 1..3 invalid.
  int base_faces = 0;
  domain::SimplifyOptions simplify;  //!< target_faces is overwritten by base_faces
  //! Sharp features for both domains (`--creases`, `--crease-angle`): the decomposition aligns
  //! the base with them (replacing decompose->creases), QEM never collapses across them; the
  //! base mesh carries them as crease / corner tags.
  domain::CreaseOptions creases;
  //! Interim crease tags (issue 12, until the domains tag their own crease curves): > 0 tags
  //! the base's edges as tag_base_creases (crease_tags.hpp) does with this angle in degrees;
  //! 0 = off (the default): the base keeps the tags its domain gave it. [0, 180).
  double base_crease_angle = 0.0;
  //! Move the base control points so that the limit surface of the base passes through the base
  //! vertices (which lie on the input): fixed-point iterations p += b - Lim(p). Without it the
  //! Loop limit shrinks away from the input (about 1 % of the diagonal on bunny00 with 262
  //! faces), and thin parts (ear tips) are out of reach of the rays. [0, 1000] iterations.
  int base_interpolation_iterations = 30;
  //! The interpolation's tangential cap (base_interpolation.hpp): each interior base vertex
  //! moves freely along its normal but at most this factor x its mean incident edge length
  //! across it; boundary vertices are not capped. 0 = the plain interpolation. [0, 100].
  //! Default 0.3 (docs/convert.md "The base interpolation's tangential cap"): with the
  //! pull-back of capped vertices that turn a control face, BooleanUnion.bunny00's repaired
  //! finest level has 0 self-intersecting pairs (155 with the cap alone).
  double base_interpolation_tangent = 0.3;
  //! Interior base vertices whose first gap |b - Lim(b)| exceeds this factor x their mean edge
  //! length are tips: no tangential cap. [0, 100] (0: no tips).
  double base_interpolation_tip = 0.35;
  ResampleMode resample_mode = ResampleMode::shoot;
  ResampleOptions resample;
  //! Extra resampling passes: fit level `reshoot_level` to the samples, and shoot again from
  //! the limit surface of that fit (closer to the input than the base's limit surface, so fewer
  //! wrong-sheet hits and a better spread of samples on thin parts). [0, 5].
  int reshoot_passes = 2;
  //! The same after `--resample param` (0: the samples stay exact p^-1 points, no rays). [0, 5].
  int param_reshoot_passes = 0;
  int reshoot_level = 2;  //!< level fitted for a reshoot pass; [0, L-2] (clamped to L-2)
  //! Guided shooting (issue 11, resample.hpp SampleGuide), `--resample shoot` on a decomposition
  //! base only: every pass restricts each sample's hit to the input around p^-1 of its dyadic
  //! point (the right sheet, in the domain's order); ignored for other bases.
  bool guide_samples = false;
  //! The sheet patch's radius: this factor x the largest distance from the sample's reference
  //! point to its finest-level neighbours' references; [0.5, 100].
  double guide_radius = 3.0;
  //! ... and at least this factor x the distance from the limit point to its reference; [0, 100].
  double guide_shift = 1.0;
  //! Tangential relaxation of the final samples on the input (resample.hpp, relax_samples).
  RelaxOptions relax;
  //! Fold repair of the final samples, before the fit (repair.hpp): folded, collapsed and
  //! coincident finest faces untangled on the input. Off by default (iterations 0): on the
  //! eight-mesh set it removes most finest folds but raises some levels' limit RMS by more than
  //! 10 % (cow, femur: docs/convert.md); `semireg convert --fold-repair N` turns it on.
  RepairOptions repair{0};
  //! Order repair of the final samples (resample.hpp reorder_samples), decomposition base with
  //! `--resample shoot` only: reversed finest faces walk their samples towards their p^-1
  //! references in this many steps; 0 = off (the default; docs/finest_table.md section 8).
  int order_repair_steps = 0;
  AnalysisOptions analysis = hierarchy_analysis_defaults();
  LevelErrors level_errors = LevelErrors::all;
  //! Area samples per surface and direction for the level errors (plus all vertices for the max);
  //! [1000, 1e8].
  long error_samples = 30000;
  //! With level errors: also measure the finest control mesh itself (ConvertReport::finest_control,
  //! the remesh as a triangle mesh; one more comparison of the finest size, ~0.35 s on bunny00 at
  //! L = 6). `semireg convert` turns it off when no --report is written (it prints the limit's).
  bool measure_finest_control = true;
  //! Fold statistics (domain::measure_mesh_quality) of every level's control mesh, against the
  //! limit normals of that level, and of the finest limit surface: ConvertReport::levels.
  //! `semireg convert` measures them only when a --report is written.
  bool measure_quality = true;
  domain::MeshQualityOptions quality;  //!< self-intersections searched up to 1M faces
  //! Also measure the unfitted hierarchy (level j = the samples at its vertices, no fit), to show
  //! the gain of the fit. Costs one more comparison per measured level.
  bool compare_unfitted = false;
  //! Warn when the finest level's limit surface is farther than this from the input (Hausdorff,
  //! percent of the diagonal; needs level errors). > 0.
  double warn_hausdorff_percent = 1.0;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

//! Both directions of a Metro comparison, absolute units (see compare.hpp).
struct LevelError {
  double mean_to_input = 0, rms_to_input = 0, max_to_input = 0;        //!< remesh -> input
  double mean_from_input = 0, rms_from_input = 0, max_from_input = 0;  //!< input -> remesh
  double hausdorff = 0;
  bool measured = false;
};

struct LevelStats {
  int level = 0;
  int num_vertices = 0;
  int num_faces = 0;
  LevelError limit;             //!< limit surface of the fitted level j vs the input
  LevelError limit_unfitted;    //!< the same without the fit (compare_unfitted)
  double fit_rms_residual = 0;  //!< RMS of p^{L-1} - S_j p^j (analysis), absolute
  //! measure_quality: the control mesh of level j (reference: the level's limit normals at the
  //! face corners, summed) and, on the finest level only, its limit surface.
  bool quality_measured = false;
  domain::MeshQuality control_quality, limit_quality;
};

struct ConvertReport {
  std::string input_name;
  int input_vertices = 0, input_faces = 0;
  bool input_has_colors = false;
  double diagonal = 0;        //!< input bounding-box diagonal: the unit of every percentage
  std::string domain;         //!< "decompose" or "simplify"
  std::string resample_mode;  //!< "shoot" or "param"
  int base_faces_requested = 0;
  int base_vertices = 0, base_faces = 0;
  double base_interpolation_residual = 0;  //!< max |b - Lim(p)| after the iterations, absolute
  int base_interpolation_capped = 0;       //!< interior base vertices at the tangential cap
  int base_interpolation_tips = 0;         //!< interior base vertices freed as tips
  int base_interpolation_pulled_back = 0;  //!< capped run: vertices pulled back (a face turned)
  int base_interpolation_turned = 0;  //!< base faces turned against the base by the interpolation
  int num_levels = 0;
  domain::SimplifyReport simplify;  //!< domain == simplify
  //! domain == decompose: domain::DecomposeReport::brief() and to_json() of the decomposition.
  std::string decomposition_brief, decomposition_json;
  int base_regions = 0;           //!< decompose: regions of the quantized shape image
  ResampleReport resample;        //!< the last resampling pass
  ResampleReport resample_first;  //!< the first pass (from the base's limit surface)
  RelaxReport relax;              //!< the relaxation of the final samples
  RepairReport repair;            //!< the fold repair of the final samples
  AnalysisReport analysis;
  std::vector<LevelStats> levels;
  LevelError finest_control;       //!< the finest control mesh (the remesh itself) vs the input
  double max_sample_distance = 0;  //!< largest distance of a non-fallback sample to the input
  // Per-stage wall times, seconds.
  double base_seconds = 0, refine_seconds = 0, query_seconds = 0, resample_seconds = 0,
         analysis_seconds = 0, error_seconds = 0, seconds = 0;
  std::vector<std::string> warnings;  //!< all stages' warnings that put the result at risk
  //! Warnings of the kind that explain a bad result (wrong-sheet guards, folded base faces, the
  //! K-means cap), moved here when the finest level was measured within warn_hausdorff_percent.
  std::vector<std::string> notes;
  std::string brief() const;
  std::string to_json() const;  //!< machine-readable report (docs/convert.md lists the keys)
};

struct ConvertResult {
  Hierarchy hierarchy;     //!< colours set when the input had colours
  ResampleResult samples;  //!< the finest-level samples and what happened to each
};

//! Converts `input` (a validated mesh: load_mesh) into an L-level Loop hierarchy.
//! \throw InvalidOptions for bad options, InvalidInput for an empty input or a base domain the
//!        Loop refiner rejects, ProcessingError / SolverFailure when a stage fails.
ConvertResult convert(const domain::TriMesh& input, const ConvertOptions& options = {},
                      ConvertReport* report = nullptr);

//! The automatic base size of ConvertOptions::base_faces for an input of `input_faces` faces.
int automatic_base_faces(int input_faces, int num_levels);

//! Limit surface of level `level` of `control` sampled at the finest level's vertices, as a mesh
//! on the finest connectivity (used for the level errors and the tests).
domain::TriMesh level_limit_mesh(const LoopRefiner& refiner, int level,
                                 const Eigen::MatrixX3d& control);

}  // namespace semireg::multires
