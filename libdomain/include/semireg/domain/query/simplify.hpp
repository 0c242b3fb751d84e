#pragma once
//! \file simplify.hpp
//! Quadric-error (QEM) simplification of a triangle mesh by halfedge collapses (OpenMesh's
//! decimater behind the scenes). Used for the `--domain simplify` base mesh of the Loop
//! hierarchy (paper Figure 7 (f), (g)) and for the simplified copy the decomposition works on.
//!
//! The collapses keep the topology: OpenMesh's link condition, plus these rules
//! - a boundary vertex only collapses onto a boundary neighbour along a boundary edge, so the
//!   boundary is simplified along itself (forbidding every collapse that touches a boundary
//!   vertex stalls mushroom.off at a flat disc of 62 faces);
//! - no boundary loop drops below 3 edges, so the number of boundary loops is kept;
//! - no face normal turns by more than `max_normal_deviation_deg` (no fold-overs);
//! - no new face has a smallest angle below `min_angle_deg` unless the faces it replaces were
//!   already worse (Loop subdivision of slivers gives poor limit surfaces and bad normals).
//! Boundary edges carry extra quadrics (planes through the edge, perpendicular to its face), so
//! the boundary curve keeps its shape. Vertices stay at input vertex positions (halfedge
//! collapse, no new points), so every base vertex lies on the input surface.
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct SimplifyOptions {
  int target_faces = 262;       //!< stop at this many faces or fewer; >= 4
  double min_angle_deg = 15.0;  //!< smallest angle allowed in a new face, degrees; [0, 60)
  double max_normal_deviation_deg = 75.0;  //!< largest turn of a face normal per collapse; (0, 180)
  double boundary_weight = 100.0;          //!< weight of the boundary-edge quadrics; >= 0
  //! When the constraints stall the decimation above the target, relax min_angle_deg (halving it,
  //! then 0) and max_normal_deviation_deg (towards 90, then 120) and continue; a warning says so.
  bool relax_when_stalled = true;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct SimplifyReport {
  int input_faces = 0;
  int input_vertices = 0;
  int output_faces = 0;
  int output_vertices = 0;
  int num_collapses = 0;
  int num_relaxations = 0;           //!< how often the quality constraints were relaxed
  double final_min_angle_deg = 0.0;  //!< min_angle_deg in force at the end
  double min_angle_deg = 0.0;        //!< smallest angle of the output, degrees
  double mean_min_angle_deg = 0.0;   //!< mean over faces of each face's smallest angle
  int euler_characteristic_in = 0, euler_characteristic_out = 0;
  int boundary_loops_in = 0, boundary_loops_out = 0;
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! Simplify `mesh` to about `options.target_faces` faces (a boundary collapse removes one face,
//! an interior one two, so the result can be one below the target; it is above the target only
//! if the topology or the constraints allow no further collapse, with a warning).
//! The output has no colours and no unreferenced vertices; orientation follows the input.
//! \pre `mesh` is an oriented 2-manifold (with or without boundary).
//! \throw InvalidInput if the mesh is empty or not an oriented manifold (names the first face
//!        that could not be added), InvalidOptions for bad options, ProcessingError if the
//!        topology changed anyway (a bug guard; should not happen).
TriMesh simplify_mesh(const TriMesh& mesh, const SimplifyOptions& options = {},
                      SimplifyReport* report = nullptr);

}  // namespace semireg::domain
