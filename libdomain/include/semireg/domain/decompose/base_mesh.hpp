#pragma once
//! \file base_mesh.hpp
//! Paper §3.5: the base mesh B_M = p^-1(T_M): the planar triangulation lifted to 3D, the two
//! copies of every seam vertex stitched into one, degenerate faces removed, and its topology
//! checked against the input.
#include <array>
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

//! The base domain of the multiresolution hierarchy.
struct BaseMesh {
  TriMesh mesh;                              //!< the coarse mesh (oriented like the input)
  std::vector<int> face_region;              //!< #F region of each base face (-1 if unknown)
  std::vector<std::array<Vec2, 3>> face_uv;  //!< #F parametric triangle (uv of the face's corners
                                             //!< in the flat domain), for parametric resampling
  std::vector<int> input_vertex;             //!< #V input vertex the base vertex sits on, or -1
                                             //!< (a region-curve point lifted with p^-1)
  std::vector<int> face_component;           //!< #F connected component of the input the face
                                             //!< belongs to (set by decompose(); empty = all 0)
};

struct BaseMeshOptions {
  //! A face is degenerate when its 3D area <= this * diagonal^2; >= 0.
  double degenerate_area_tolerance = 1e-14;
  //! Smallest 3D face angle (degrees) the base may have: faces below it are repaired by edge
  //! collapses / flips that move no vertex; if some remain, ProcessingError. In [0, 30), 0 = off.
  double min_angle_deg = 2.0;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct BaseMeshReport {
  int num_vertices = 0;
  int num_faces = 0;
  int num_stitched = 0;            //!< triangulation vertices merged into another copy (seams)
  int num_degenerate_removed = 0;  //!< faces dropped (repeated vertex or zero area)
  int num_angle_repairs = 0;       //!< edge collapses + flips against angles < min_angle_deg
  int euler_characteristic = 0;
  int num_boundary_loops = 0;
  double min_angle_deg = 0.0;  //!< smallest 3D angle
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! Lift, stitch, clean and check (paper §3.5).
//! Stitching merges triangulation vertices that copy the same input vertex (through
//! cut.input_vertex of their cut vertex): a merge of known pairs, no geometric search.
//! \param input the mesh `cut` was made from (its topology is the reference).
//! \post the result is an edge- and vertex-manifold, consistently oriented mesh with the input's
//!       Euler characteristic and number of boundary loops; a closed input's orientation
//!       (signed volume) is kept.
//! \param kept_edges triangulation vertex pairs (edges of `triangulation`) the small-angle
//!       repair keeps: never flipped, their vertices never removed, and an inner vertex of such
//!       a chain collapses only along it (the sharp curves' region boundaries, issue 12).
//! \throw ProcessingError naming the failed check, never a wrong mesh.
BaseMesh build_base_mesh(const PlanarTriangulation& triangulation, const CutMesh& cut,
                         const TriMesh& input, const BaseMeshOptions& options = {},
                         BaseMeshReport* report = nullptr,
                         const std::vector<std::array<int, 2>>& kept_edges = {});

}  // namespace semireg::domain
