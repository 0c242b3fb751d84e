#pragma once
//! \file zoom_lens.hpp
//! Paper §5, layered parameterization ("zoom lens"): regions of the flat domain that the
//! parameterization compresses severely (the bunny's ears) are found on a stretch image, cut out
//! as submeshes, flattened, imaged, quantized and turned into edge curves on their own, and their
//! curves are merged into the global curve network (in the global uv) before simplification and
//! triangulation.
//!
//! The seam between a lens and the rest is exact: it is the lens submesh's boundary edge loop
//! (M1 vertices), not a raster outline. Global curves that ended on the lens (at the raster
//! boundary of the lens pixels) are trimmed to the loop and end on its nearest vertex; the lens's
//! own curves end on loop vertices by construction (they are its boundary nodes). The loop is
//! split at all those nodes into region curves whose points are all M1 vertices.
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/edge_curves.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct ZoomLensOptions {
  //! A pixel is severely compressed when its face's uv/3D area ratio is below the
  //! (3D-area-weighted) median ratio divided by this factor, after smoothing the stretch image.
  //! 0 = no zoom lens; else in [2, 1e6]. Default 8 (docs/any_topology.md: bunny00's left ear,
  //! 5.2 % of the area in 0.03 % of the uv area). (`--zoom-lens`)
  double compression = 8.0;
  double blur_sigma_px = 2.0;  //!< smoothing of the log-compression image; in [0, 20]
  double min_area_fraction =
      0.005;           //!< lenses below this fraction of the 3D area are dropped; [0, 0.5)
  int max_lenses = 4;  //!< the largest lenses (3D area) are kept; in [1, 64]
  //! Lens faces keep this far (pixels of the global image, in uv) from the domain boundary, so
  //! a lens never meets the cut or a real boundary; in [1, 100].
  double margin_px = 4.0;
  //! Shape image of each lens: pixels along its longest uv side (at most the global size). A lens
  //! covered tens of global pixels; 256 gives it thousands at a quarter of the global K-means cost.
  int image_size = 256;
  //! Parameterization of each lens (natural-boundary LSCM by default: a lens is an elongated
  //! flap, which a circle-border map would compress at its tip again).
  ParamMethod param_method = ParamMethod::abf;
  //! Lenses with more faces are flattened with `large_param_method` instead when param_method is
  //! ABF++ (its time grows faster than linearly: 7 s for bunny-1.2M's 100k-face ear against
  //! 0.1 s for bunny00's 6k). >= 0.
  int abf_max_faces = 20000;
  ParamMethod large_param_method = ParamMethod::discrete_conformal;
  //! Test seam, not on the command line: no real input provokes the two fallbacks today
  //! (docs/any_topology.md §6), so a test can make the merge fail (`merge`: a ProcessingError
  //! after the lenses were decomposed) or hand simplify_curves a malformed merged curve
  //! (`malformed_curve`: one lens loop piece cut to a single point, which it reports).
  enum class Fault { none, merge, malformed_curve };
  Fault fault = Fault::none;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

//! One lens: a topological disk of M1 faces decomposed on its own.
struct ZoomLensInfo {
  int num_faces = 0;                   //!< M1 faces in the lens
  double area_fraction = 0.0;          //!< 3D area / area of M1
  double uv_area_fraction = 0.0;       //!< global uv area / uv area of M1
  double compression = 0.0;            //!< (3D fraction / uv fraction) / median face ratio
  int num_loop_vertices = 0;           //!< vertices of the exact lens boundary loop
  int num_regions = 0;                 //!< regions of the lens's own quantization
  int num_lens_curves = 0;             //!< lens region curves merged into the global network
  int num_global_curves_attached = 0;  //!< global curves re-attached to the loop
  int num_loop_curves = 0;             //!< pieces of the loop between nodes
  std::string param_brief;             //!< the lens's parameterization report
};

struct ZoomLensReport {
  double median_ratio = 0.0;     //!< 3D-area-weighted median of (uv area / 3D area), normalised
  double max_compression = 0.0;  //!< largest face compression (median ratio / face ratio)
  int num_masked_pixels = 0;     //!< pixels above the threshold after smoothing
  int num_candidates = 0;        //!< face components of the mask before filtering
  std::vector<ZoomLensInfo> lenses;
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! What the lenses add, and what the dumps show.
struct ZoomLensResult {
  bool applied = false;  //!< at least one lens was merged
  //! The global regions with the lens pixels relabelled (one id per lens, for the dumps) and
  //! face_region / num_regions covering the lens regions too (what triangulate takes).
  RegionMap regions;
  CurveNetwork network;                //!< the merged network, in the global uv
  EdgeCurvesReport curves_report;      //!< of the global extraction with the lens pixels taken out
  std::vector<float> log_compression;  //!< #pixels smoothed log2 compression (0 on background)
  std::vector<char> mask;              //!< #pixels 1 = above the threshold
  std::vector<int> lens_of_face;       //!< #F(M1) lens index, -1 = none
  struct Lens {
    TriMesh mesh;              //!< the lens submesh (3D, M1 positions)
    std::vector<int> m1_face;  //!< #F(lens) -> M1 face
    ShapeImage image;
    RegionMap regions;
    CurveNetwork network;  //!< in the lens's own uv
  };
  std::vector<Lens> lenses;
};

struct DecomposeOptions;
struct FlatDomain;

//! Stage 4b (paper §5): find the severely compressed parts of `domain` (options.zoom), run each
//! through the same image-space stages as the main path (decompose_flat with the parent
//! `options`, except: its own parameterization, options.zoom.param_method falling back like
//! options.param; a shape image of at most options.zoom.image_size pixels; the smallest region
//! keeping the same 3D area as globally; no lens of its own), and merge them with the global
//! edge curves of `regions` (extracted here, the lens pixels taken out).
//! Returns applied = false (and the reason in the warnings) when no lens qualifies.
//! \throw InvalidOptions; a lens whose own stages fail is dropped with a warning, not thrown.
ZoomLensResult apply_zoom_lens(const FlatDomain& domain, const ShapeImage& image,
                               const RegionMap& regions, const DecomposeOptions& options,
                               ZoomLensReport* report = nullptr);

}  // namespace semireg::domain
