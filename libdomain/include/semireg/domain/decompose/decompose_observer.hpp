#pragma once
//! \file decompose_observer.hpp
//! What the decomposition stages made, reported as it is made. The stages compute and never
//! draw: the `--dump-dir` panels (decomposition_dumps.hpp) are one implementation of this
//! interface, set by the caller (DecomposeOptions::observer, or DecomposeOptions::dump_dir for
//! the dump writer). Every method has an empty default; the references are valid during the call.
//! With several components each component's stages are reported in turn.

namespace semireg::domain {

struct BaseMesh;
struct CurveNetwork;
struct FlatDomain;
struct PlanarTriangulation;
struct RegionMap;
struct ShapeImage;
struct ZoomLensResult;

class DecomposeObserver {
 public:
  virtual ~DecomposeObserver() = default;
  //! Stages 1-2: M1 and its parameterization (after the cut augmentation).
  virtual void flattened(const FlatDomain& /*domain*/) {}
  //! Stage 3.
  virtual void shape_image(const ShapeImage& /*image*/) {}
  //! Stage 4: the regions of `domain`'s shape image.
  virtual void regions(const FlatDomain& /*domain*/, const RegionMap& /*regions*/) {}
  //! Stage 4b: the stretch map, mask and lenses (also when no lens qualified).
  virtual void zoom_lens(const ShapeImage& /*image*/, const ZoomLensResult& /*zoom*/) {}
  //! Stage 5: the curves the base is built from (the merged ones when the lens was applied),
  //! reported once the triangulation has succeeded.
  virtual void curves(const FlatDomain& /*domain*/, const ShapeImage& /*image*/,
                      const RegionMap& /*regions*/, const CurveNetwork& /*network*/) {}
  //! Stages 6-7.
  virtual void triangulation(const PlanarTriangulation& /*tri*/) {}
  //! Stage 8.
  virtual void base_mesh(const BaseMesh& /*base*/) {}
};

}  // namespace semireg::domain
