#pragma once
//! \file base_shape.hpp
//! Issue 12 item 3: better 3D triangle shapes of the lifted base mesh without losing its feature
//! alignment. After build_base_mesh: edge flips by 3D angle quality and vertex moves on the input
//! surface, both only where a face's smallest 3D angle is below a target.
//! - Flips keep every region-curve edge (faces of different regions on its two sides), crease
//!   edge (TriMesh::creases), seam edge (the two faces see it at different uv) and boundary edge.
//! - A vertex inside one region (no special edge) moves freely in the flat domain: its new
//!   position is p^-1 of its new uv, exactly on the input. A vertex with exactly two region-curve
//!   edges slides along its region curve (the unsimplified edge curve, between its two base
//!   neighbours on it), also through p^-1. Junctions, curve ends, seam, boundary, crease and
//!   corner vertices stay.
//! Every operation keeps the parametric triangles positive (BaseMesh::face_uv stays a valid
//! triangulation of the flat domain, with each corner's uv mapping to its vertex through p^-1),
//! turns no face normal by more than 60 degrees and raises the smallest angle of what it changes.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "semireg/domain/decompose/base_mesh.hpp"
#include "semireg/domain/decompose/edge_curves.hpp"

namespace semireg::domain {

struct BaseShapeOptions {
  //! Faces whose smallest 3D angle (degrees) is below this are improved; the rest of the base is
  //! left as it is (its faces were placed to follow the input within epsilon). In [0, 60); 0 = off.
  double target_angle_deg = 20.0;
  int max_rounds = 12;        //!< rounds of (flips, vertex moves); in [1, 100]
  bool flip_edges = true;     //!< the flips
  bool move_vertices = true;  //!< the vertex moves (interior and along curves)
  //! With move_vertices: junctions move too (curves within the curve tolerance of their edges).
  //! Off by default: it raises mushroom's and mannequin-devil's smallest angle (2.1 -> 6.9,
  //! 3.0 -> 8.2 deg) but gives bunny00's repaired finest level 67 self-intersecting face pairs
  //! (0 without), so it is `--move-junctions`, opt-in (docs/decomposition.md). It also allows
  //! the repair's junction collapses (with them on by default: 333 pairs on bunny00).
  bool move_junctions = false;
  //! Faces whose smallest 3D angle is below this (degrees) also get the operations that change
  //! the vertex and face counts: edge collapses (an interior vertex into a neighbour; a curve
  //! vertex along its region curve; with move_junctions also a junction along a short
  //! region-curve edge) and cap snaps (an interior apex onto the region curve under it). The
  //! changed faces must stay within the curve tolerance of the input (or no farther than
  //! before). In [0, 30); 0 = off. Off by default (`--shape-repair 10` turns it on): at L = 5
  //! it raises bunny00's smallest angle 4.5 -> 5.0 and elephant's 2.3 -> 2.5 deg and lowers the
  //! finest folds on 5 of 8 meshes, but fandisk's finest Hausdorff goes 1.92 -> 2.11 % and
  //! elephant's RMS +5 % (docs/decomposition.md, "Collapses and snaps").
  double repair_angle_deg = 0.0;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

//! Bins of the smallest-angle distribution: faces with smallest angle in [0, 2), [2, 5), [5, 10),
//! [10, 15), [15, 20), [20, 30), [30, 60] degrees.
inline constexpr std::array<double, 7> kAngleBinLower{0.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0};
std::array<int, 7> min_angle_histogram(const TriMesh& mesh);

//! The vertex kinds of BaseShapeReport::small_at: interior, curve and junction vertices move;
//! seam (two uv copies), boundary (boundary or crease edge), corner and other (valence < 3 or no
//! single curve) vertices stay.
inline constexpr std::array<const char*, 7> kVertexKindNames{
    "interior", "curve", "junction", "seam", "boundary", "corner", "other"};

struct BaseShapeReport {
  double min_angle_before = 0.0;  //!< smallest 3D angle of the base (degrees)
  double min_angle_after = 0.0;
  std::array<int, 7> histogram_before{};  //!< kAngleBinLower bins
  std::array<int, 7> histogram_after{};
  int num_flips = 0;
  int num_interior_moves = 0;
  int num_curve_moves = 0;
  int num_junction_moves = 0;
  int num_collapses = 0;  //!< edge collapses (each removes a vertex and two faces)
  int num_snaps = 0;      //!< cap apexes moved onto a region curve (each splits its edge)
  //! Faces below 10 degrees after the shaping by the kind of the vertex at their smallest angle
  //! (kVertexKindNames: what could move and what stays).
  std::array<int, 7> small_at{};
  int num_rounds = 0;
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! p^-1 of the flat domain the base was triangulated in: uv -> the point of the input surface.
using SurfaceOfUv = std::function<Vec3(const Vec2& uv)>;

//! Improves `base` in place (see the file comment). `curves` are the edge curves the base's
//! region curves were simplified from (their uv polylines are the paths curve vertices slide on);
//! a curve vertex moves only while every curve point between its two curve neighbours stays
//! within `curve_tolerance` (3D, absolute: the simplification's epsilon) of the new polyline.
//! Vertices that move get input_vertex -1; face_region is unchanged by moves and carried by flips.
//! \throw InvalidOptions for bad options.
void improve_base_shape(BaseMesh& base, const SurfaceOfUv& surface, const CurveNetwork& curves,
                        double curve_tolerance, const BaseShapeOptions& options = {},
                        BaseShapeReport* report = nullptr);

}  // namespace semireg::domain
