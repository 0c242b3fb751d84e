#pragma once
//! \file flat_domain.hpp
//! The flat domain of one decomposition (paper §3 after stage 2: the disk M1, its
//! parameterization p, p^-1 and the surface's size) and the image-space stages run on it,
//! shape image -> quantize -> [zoom lens] -> edge curves. The main path and every zoom lens run
//! the same `decompose_flat`; only their options differ.
#include <string>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/edge_curves.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/decompose/zoom_lens.hpp"

namespace semireg::domain {

struct DecomposeOptions;
struct DecomposeReport;
class DecomposeObserver;

//! Built once after stages 1-2 (and the cut augmentation), then read-only.
struct FlatDomain {
  CutMesh cut;             //!< M1
  Parameterization param;  //!< p, bijective onto the unit square's domain
  InverseMap inverse;      //!< p^-1 and p of `param`
  double diagonal = 0.0;   //!< bounding-box diagonal of the surface (tolerances are relative to it)
  //! Per face of the input component: its patch between sharp curves (creases.hpp), or empty
  //! (no sharp curves, or a zoom lens): quantize's regions are split by patch when set.
  std::vector<int> input_patch;
  FlatDomain(CutMesh cut, Parameterization param, double diagonal);
};

//! What the image-space stages made of a flat domain.
struct FlatDecomposition {
  ShapeImage image;
  RegionMap regions;
  ZoomLensResult zoom;   //!< zoom.applied = false without a lens (off, none qualified, failed)
  CurveNetwork network;  //!< the plain curves of `regions`; only extracted without a lens
  //! The curves (and their regions) the base is triangulated from: the merged ones with a lens.
  const CurveNetwork& curves() const { return zoom.applied ? zoom.network : network; }
  const RegionMap& curve_regions() const { return zoom.applied ? zoom.regions : regions; }
};

//! Stages 3-5 (+ 4b, the zoom lens, when options.zoom.compression > 0): fills report->image,
//! quantize, zoom and curves and appends their warnings; tells `observer` (may be null) what each
//! stage made; progress lines are prefixed with `stage`. A zoom lens that fails after its own
//! decomposition is left out with a warning (InvalidOptions are rethrown).
FlatDecomposition decompose_flat(const FlatDomain& domain, const DecomposeOptions& options,
                                 DecomposeReport& report, DecomposeObserver* observer,
                                 const std::string& stage = "decompose");

//! Drop the zoom lens from `flat` and extract the plain curves of flat.regions instead (the
//! fallback when the merged curves cannot be simplified or triangulated).
void drop_zoom_lens(const FlatDomain& domain, const DecomposeOptions& options,
                    DecomposeReport& report, FlatDecomposition& flat,
                    const std::string& stage = "decompose");

}  // namespace semireg::domain
