#pragma once
//! \file repair.hpp
//! A fold-free finest level: the samples must lie on the input in the same order as
//! their faces on the domain. A finest face is bad when it folds (its normal has a non-positive
//! dot product with the input's normals at its three samples, summed), collapses (area at most
//! `min_area_relative` x diagonal^2) or has a sample at exactly the position of another sample;
//! both faces of an interior edge turning by more than 120 degrees are bad too (a spike whose
//! faces each still agree with the input's normal at their samples), and so are the faces of
//! self-intersecting pairs (CGAL's self_intersections, searched once per round: most pairs are
//! between faces that are each unfolded).
//! Repair, in rounds: round r takes the samples of the bad faces and r + 1 rings around them, and
//! moves each, in 10 Jacobi sweeps, to the closest input point of the centroid of its one-ring
//! (within the one-ring's radius: not another sheet), the samples outside the patch fixed -- a
//! Tutte-like untangling on the surface that never leaves it. A round that does not reduce the
//! bad faces is undone. Boundary samples slide along the input's boundary instead (to the
//! closest boundary point of the midpoint of their two boundary neighbours; before, they never
//! moved, and mushroom's last self-intersecting pairs all had a boundary sample); off-surface
//! plane points and kept samples never move.
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/multires/resample.hpp"

namespace semireg::multires {

struct RepairOptions {
  int iterations = 4;  //!< rounds (each grows the patch by a ring); 0 disables; [0, 100]
  double min_area_relative = 1e-12;  //!< collapsed: area <= this x diagonal^2; [0, 1e-3]
  //! Faces of self-intersecting pairs (CGAL's self_intersections on the finest level, once per
  //! round) are bad too, on levels of at most crossing_max_faces faces; >= 0.
  bool crossings = true;
  long crossing_max_faces = 1000000;
  //! With references (p^-1 points of a decomposition base): rounds after the untangling rounds
  //! that move the samples of faces still in self-intersecting pairs, and r + 1 rings around
  //! them in round r, to their references (see repair_folds); [0, 100], 0 disables.
  int reference_rounds = 8;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct RepairReport {
  //! folded, collapsed or with a coincident sample, plus the fold edges
  int bad_faces_before = 0, bad_faces_after = 0;
  int folded_before = 0, folded_after = 0;          //!< normal against the input's
  int collapsed_before = 0, collapsed_after = 0;    //!< near-zero area
  int coincident_before = 0, coincident_after = 0;  //!< samples sharing a position (#V - #distinct)
  int fold_edges_before = 0, fold_edges_after = 0;  //!< interior edges turning by > 120 degrees
  int crossings_before = -1, crossings_after = -1;  //!< self-intersecting pairs; -1 not searched
  int num_repaired = 0;                             //!< samples moved
  int iterations = 0;        //!< rounds run (stops early when nothing is bad)
  int reference_rounds = 0;  //!< reference rounds run (stops when no pair is left)
  int from_reference = 0;    //!< samples the reference rounds moved
  double seconds = 0.0;
  std::string brief() const;
};

//! Repairs `samples` (the finest control points on `faces`, each on input face samples->faces[i])
//! on `input` through `query` (built from `input`; colours re-interpolated at moved samples).
//! `keep`: samples that never move (crease samples on the input's sharp curves, which the crease
//! snapping places again afterwards). `references`: empty, or one surface point per sample (face
//! -1: none), the p^-1 points of a decomposition base (SampleGuide::reference). When given, the
//! untangling rounds are followed by up to `reference_rounds` rounds for the faces still in
//! self-intersecting pairs (after the untangling they are few: mushroom 268 pairs of 59 samples,
//! almost all next to a facing-guard sample, a third touching the boundary): round r moves their
//! samples and r + 1 rings around them (boundary samples too, not the kept ones nor plane points)
//! to their references, in connected pieces (one CGAL search per round); a piece is kept only if
//! fewer of its faces are in pairs and fewer are in pairs, folded, collapsed or on fold edges
//! than before (a fold may replace a crossing: the untangling rounds after it remove folds), a
//! round only if the pair count and the bad faces fall. Up to 4 passes of (reference rounds,
//! untangling rounds) run while the pair count falls. \throw InvalidOptions for bad options,
//! InvalidInput for a face or sample index out of range or a reference count that is not the sample
//! count.
void repair_folds(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                  const std::vector<domain::Face>& faces, const RepairOptions& options,
                  ResampleResult* samples, RepairReport* report = nullptr,
                  const std::vector<int>& keep = {},
                  const std::vector<domain::SurfacePoint>& references = {});

}  // namespace semireg::multires
