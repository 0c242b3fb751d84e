#pragma once
//! \file decompose.hpp
//! Paper §3: the whole image-space domain decomposition, input mesh -> base mesh:
//! cut -> parameterize -> shape image -> quantize -> edge curves -> simplify curves ->
//! triangulate (+ Steiner points) -> base mesh. Per-stage options, reports and times; optional
//! dump folder with the paper's Figure 5 panels.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "semireg/domain/decompose/base_mesh.hpp"
#include "semireg/domain/decompose/base_shape.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/decompose_observer.hpp"
#include "semireg/domain/decompose/edge_curves.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/decompose/simplify_curves.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/decompose/zoom_lens.hpp"
#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/query/creases.hpp"

namespace semireg::domain {

struct DecomposeOptions {
  CutOptions cut;                  //!< stage 1
  ParameterizeOptions param;       //!< stage 2 (`--param`)
  ShapeImageOptions image;         //!< stage 3 (`--image-size`, `--shape`)
  QuantizeOptions quantize;        //!< stage 4 (`--clusters`)
  EdgeCurvesOptions curves;        //!< stage 5
  SimplifyCurvesOptions simplify;  //!< stage 6 (`--epsilon`)
  ZoomLensOptions zoom;            //!< stage 4b, §5 layered parameterization (`--zoom-lens`)
  TriangulateOptions triangulate;  //!< stage 7
  BaseMeshOptions base;            //!< stage 8
  BaseShapeOptions shape;          //!< stage 8b: flips and on-surface moves (issue 12)
  //! Sharp features (`--creases`, `--crease-angle`): the sharp curves of each component (and
  //! the input's crease tags) are region boundaries; base edges along them are creases
  //! (BaseMesh::mesh.creases / corners).
  CreaseOptions creases;
  //! If not empty: write param.png, shape.png, quantized.png, regions.png, curves.png,
  //! triangulation.png, base.obj, wireframe.obj and partition.ply there (created if missing);
  //! with the zoom lens also stretch.png, zoom_mask.png and per lens k lens_k_shape.png,
  //! lens_k_regions.png, lens_k_curves.png and lens_k.obj (the lens submesh in 3D).
  std::string dump_dir;
  //! If not null: told what every stage made (decompose_observer.hpp), as the dump writer is.
  //! Not owned; must outlive the call.
  DecomposeObserver* observer = nullptr;
  //! Several components: each is decomposed on its own and the bases merged. A
  //! component with fewer faces than this is its own base mesh (cut and flattened for its
  //! parametric triangles, not simplified): the §3 pipeline needs a few hundred faces to form
  //! regions of several pixels and curves of several points. In [0, 1e6]; 0 = always decompose.
  //! (`--min-component-faces`)
  int min_component_faces = 100;
  //! §5: a component with more faces than this is QEM-simplified (simplify.hpp) to about this
  //! many faces and the decomposition runs on that copy; base vertices not on an input vertex and
  //! p^-1 are projected onto the full input (closest point). 0 = off (the default; see
  //! docs/any_topology.md for the measured effect of the paper's ~1,700). In [0, 1e7], != 1..99.
  //! (`--decompose-faces`)
  int decompose_faces = 0;
  //! Cut augmentation (Gu, Gortler, Hoppe 2002): up to this many times, add a
  //! cut path from the vertex of worst stretch (largest per-face L2 stretch) to the cut and
  //! re-flatten, kept while the L2 stretch of the map decreases. In [0, 32]; 0 = off (default).
  //! (`--augment-cut`)
  int augment_cut_iterations = 0;
  //! Base size control (issue 12): if > 0, the curve tolerance simplify.epsilon_percent is
  //! searched (bracketing, then bisection in log epsilon) so that the base has about this many
  //! faces (within base_faces_tolerance); simplify.epsilon_percent is the first try. The whole
  //! pipeline runs once per try. 0 = off: the size follows from epsilon. 0 or in [4, 1e6].
  //! (`--base-faces`)
  int base_faces = 0;
  //! Accepted relative distance |faces - base_faces| / base_faces; in (0, 1).
  double base_faces_tolerance = 0.1;
  //! At most this many decompositions in the search; in [2, 64].
  int base_faces_max_tries = 14;
  //! The epsilon range of the search (percent of the diagonal); 0 < min < max <= 50.
  double base_faces_min_epsilon = 0.1;
  double base_faces_max_epsilon = 20.0;
  void validate() const;  //!< validates every stage's options (InvalidOptions)
};

//! One decomposition of the base-size search.
struct BaseSizeTry {
  double epsilon_percent = 0.0;
  int base_faces = 0;   //!< 0 when the decomposition failed
  std::string failure;  //!< the error of a failed try (empty on success)
};

struct DecomposeReport {
  CutReport cut;
  ParameterizeReport param;
  ShapeImageReport image;
  QuantizeReport quantize;
  ZoomLensReport zoom;
  //! The zoom lens was applied to the base (false when off, when no lens qualified, or when the
  //! simplification / triangulation of the merged curves failed and the run fell back without it).
  bool zoom_applied = false;
  EdgeCurvesReport curves;
  SimplifyCurvesReport simplify;
  TriangulateReport triangulate;
  BaseMeshReport base;
  BaseShapeReport shape;
  CreaseReport creases;  //!< counts summed over the components
  double dump_seconds = 0.0;
  double seconds = 0.0;                   //!< whole pipeline, dumps included
  std::vector<std::string> dumped_files;  //!< files written to dump_dir
  std::vector<std::string> warnings;      //!< all stages' warnings, prefixed with the stage
                                          //!< (and "component c: " with several components)
  // Several components: the stage reports above are those of the largest component; `base`
  // describes the merged base mesh; times are the whole run's.
  int num_components = 1;
  int num_components_as_is = 0;               //!< components below min_component_faces
  std::vector<std::string> component_briefs;  //!< per component: "N faces -> M base faces"
  int decompose_copy_faces = 0;               //!< faces of the simplified copy of the largest
                                              //!< component (0 = decomposed on the input itself)
  double copy_seconds = 0.0;                  //!< QEM simplification + projection, all components
  int num_cut_augmentations = 0;              //!< accepted augmentation paths (largest component)
  double stretch_before_augmentation = 0.0;   //!< L2 stretch of the first flattening
  double augmentation_seconds = 0.0;
  //! Base size control (DecomposeOptions::base_faces): the target (0 = off), the epsilon the
  //! result was built with, and every try in order.
  int base_faces_target = 0;
  double epsilon_used = 0.0;
  std::vector<BaseSizeTry> size_tries;
  double size_search_seconds = 0.0;  //!< all tries (the result's own run included)
  std::string brief() const;
  //! {"stages": {"cut": {...seconds...}, ...}, "base": {...}, "seconds": ..., "warnings": [...]}
  std::string to_json() const;
};

//! p^-1 of the decomposition's flat domain: uv in the frame of BaseMesh::face_uv -> a point of
//! the input surface (SurfacePoint::face a face of the input; on_boundary_map set where uv was
//! outside every flat triangle). Self-contained (shares the built point-location grids, not the
//! input), read-only and safe for concurrent calls.
using InverseParameterization = std::function<SurfacePoint(const Vec2& uv)>;

//! Several components: BaseMesh::face_uv of component c's faces is shifted by
//! (component_uv_offset * c, 0) (each component's domain lies in [0, 1]^2), so one uv frame
//! holds them all; uv_component(uv) gives c back (the nearest shifted unit square).
inline constexpr double component_uv_offset = 2.0;
inline int uv_component(const Vec2& uv) {
  return static_cast<int>(std::floor((uv.x() + 0.5 * component_uv_offset) / component_uv_offset));
}

//! Decompose `input` into a base mesh (paper §3): every connected component on its own (see
//! DecomposeOptions::min_component_faces), the bases merged in component order (vertices, faces,
//! regions renumbered to be unique, BaseMesh::face_component set).
//! \param inverse if not null, receives p^-1 of the flat domain the base was triangulated in.
//! \pre `input` is a validated mesh (load_mesh / validate_and_repair).
//! Any genus and number of boundary loops (tree-cotree cut graph, cut.hpp / cut_graph.hpp).
//! The merged base has the input's Euler characteristic, boundary count and component count.
//! \throw InvalidOptions for bad options; ProcessingError when the input is not an oriented
//!        2-manifold, or when a stage cannot produce a correct result (never a wrong mesh);
//!        IoError for dumps (with several components: dump_dir/component_<c>/).
BaseMesh decompose(const TriMesh& input, const DecomposeOptions& options = {},
                   DecomposeReport* report = nullptr, InverseParameterization* inverse = nullptr);

}  // namespace semireg::domain
