#pragma once
//! \file creases.hpp
//! Sharp features (issue 12): the sharp curves of the input (dihedral angle above a threshold,
//! chained, short spurs dropped, unioned with the input's own crease tags), the patches they cut
//! the surface into, and the alignment of a base mesh with them (base edges along a sharp curve
//! become OpenSubdiv creases, their junctions corners).
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct CreaseOptions {
  //! `--creases auto|none`: false = no sharp features at all (detected or tagged).
  bool enabled = true;
  //! `--crease-angle`: an interior edge whose two face normals turn by more than this (degrees)
  //! is sharp; in (0, 180]; 180 = detect none (input tags still count).
  double angle_deg = 40.0;
  //! ... and the other (not sharp) edges of its two faces turn by at most this fraction of its
  //! angle: the turn is concentrated at the edge (CAD), not spread over a coarse organic mesh;
  //! in [0, 1], 1 = the angle alone.
  double max_smooth_ratio = 0.35;
  //! A dangling sharp chain (one end free, not on a junction or boundary) shorter than this
  //! percentage of the bounding-box diagonal is a spur and dropped; in [0, 100].
  double min_spur_percent = 5.0;
  //! A part of the surface the sharp curves enclose with less than this percentage of the area
  //! is too small to be a region (quantize merges regions below 1 %): it joins the neighbour it
  //! shares the longest sharp boundary with and the sharp edges between them are dropped (a
  //! scan's noise encloses many such parts); in [0, 100].
  double min_patch_percent = 1.0;
  //! Keep the dangling curves (sharp edges with both faces in one patch: a sharp curve that
  //! fades out inside a smooth part, as on fandisk). No region boundary of the decomposition can
  //! follow them, so it drops them (false); a QEM base keeps them as chains of crease edges whose
  //! free ends are darts, as OpenSubdiv defines a crease end (`--domain simplify` sets true).
  bool keep_dangling = false;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

//! "auto" / "none".
std::string to_string_creases(bool enabled);
//! \throw InvalidOptions naming `--creases` and the accepted names.
bool parse_creases_mode(const std::string& name);

//! The sharp curves of a mesh.
struct SharpFeatures {
  std::vector<CreaseEdge> edges;         //!< sharp edges (v0 < v1), sorted; input tags keep their
                                         //!< sharpness, detected edges are infinitely sharp
  std::vector<std::vector<int>> curves;  //!< chains of vertices between junctions / ends
  //! Vertices of the kept edges where a dropped dangling curve left (sorted): crease alignment
  //! gives a corner there when the kept curve turns (see crease_alignment.cpp).
  std::vector<int> dangling_junctions;
  //!< (closed loops repeat the first vertex last)
  bool empty() const { return edges.empty(); }
};

struct CreaseReport {
  int num_detected_edges = 0;     //!< edges above the angle before spur removal
  int num_tagged_edges = 0;       //!< input tags that are edges of the mesh
  int num_ignored_tags = 0;       //!< input tags that are no edge of the mesh (dropped)
  int num_spur_edges = 0;         //!< edges dropped as short spurs
  int num_small_patch_edges = 0;  //!< edges dropped between joined small patches
  //! Edges with both their faces in one patch: a dangling curve that separates nothing, which
  //! no region boundary (so no base edge) can follow; dropped unless keep_dangling. Input tags
  //! stay.
  int num_dangling_edges = 0;
  int num_sharp_edges = 0;      //!< result
  int num_curves = 0;           //!< chains of the result
  int num_patches = 0;          //!< parts of the surface the sharp curves separate
  int num_base_creases = 0;     //!< base edges tagged as creases
  int num_base_corners = 0;     //!< base vertices tagged as corners
  int num_snapped = 0;          //!< base vertices moved onto a sharp curve
  double max_snap = 0.0;        //!< largest such move (world units)
  int num_unsnapped = 0;        //!< base vertices between patches too far from any sharp curve
                                //!< (or whose snap turned a face over and was undone)
  int num_snap_flips = 0;       //!< base edges flipped to mend a face a snap turned over
  int num_shortcut_edges = 0;   //!< base edges between patches, both ends on the curve, whose
                                //!< middle is off it (not tagged)
  int num_unaligned_edges = 0;  //!< sharp edges that separate no patches (dangling chains):
                                //!< no region boundary follows them
  //! Sharp edges lying on a crease curve of the base (crease_coverage: both ends and the
  //! midpoint within the curve tolerance of a base crease edge); -1 = not measured.
  int num_covered_edges = -1;
  //! The smallest share of a sharp curve's edges that are covered, in [0, 1]; -1 = not measured.
  double min_curve_coverage = -1.0;
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! Find the sharp curves of `mesh` (options.angle_deg), drop short spurs, the curves between
//! parts too small for a region and the curves that separate nothing (CreaseReport counts each),
//! and union the result with mesh.creases (edges of the mesh only, always kept). Empty when
//! !options.enabled.
//! \pre `mesh` is a validated mesh.
SharpFeatures find_sharp_features(const TriMesh& mesh, const CreaseOptions& options = {},
                                  CreaseReport* report = nullptr);

//! Per face: the patch it belongs to, faces joined across every edge that is not sharp
//! (ids 0.., in the order of each patch's first face).
std::vector<int> face_patches(const TriMesh& mesh, const SharpFeatures& sharp,
                              int* num_patches = nullptr);

//! `mesh` with `sharp` as its tags: creases = sharp.edges, corners = vertices where three or more
//! sharp or boundary edges meet (OpenSubdiv's corner rule, written out).
TriMesh with_crease_tags(TriMesh mesh, const SharpFeatures& sharp);

//! How much of the sharp curves a base's crease edges cover.
struct CreaseCoverage {
  int num_edges = 0;             //!< sharp edges measured (sharp.edges)
  int num_covered = 0;           //!< ... whose ends and midpoint lie within the tolerance
                                 //!< of a crease edge of the base
  double min_curve_share = 1.0;  //!< smallest covered share over sharp.curves (1 if none)
  int num_uncovered_curves = 0;  //!< curves with no covered edge at all
};

//! Measure `base`'s crease edges (base.creases) against the sharp edges of `input`: an edge is
//! covered when its two ends and its midpoint are within `tolerance` (world units, >= 0) of some
//! base crease edge (segment distance). Brute force: O(#sharp edges x #base creases).
CreaseCoverage crease_coverage(const TriMesh& input, const SharpFeatures& sharp,
                               const TriMesh& base, double tolerance);

//! Corners of a tagged mesh: vertices with >= 3 incident crease or boundary edges.
std::vector<CornerVertex> crease_corners(const TriMesh& mesh,
                                         const std::vector<CreaseEdge>& creases);

}  // namespace semireg::domain
