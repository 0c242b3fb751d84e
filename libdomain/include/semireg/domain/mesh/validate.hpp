#pragma once
//! \file validate.hpp
//! The validation stage every command runs on its input: checks a TriMesh, repairs what does not
//! change the surface, rejects what later stages cannot handle, and reports the topology.
#include <string>
#include <vector>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/mesh/topology.hpp"

namespace semireg::domain {

struct ValidateOptions {
  bool weld_coincident_vertices = true;  //!< merge vertices with bit-identical positions
  bool remove_duplicate_faces = true;    //!< drop faces repeating an earlier face's vertex set
  bool remove_isolated_vertices = true;  //!< drop vertices no face references
  bool split_pinched_vertices = true;    //!< give each fan of a non-manifold vertex its own copy
  bool fix_orientation = true;           //!< flip faces so each component is consistently oriented
  //! A face is counted as zero-area when area <= zero_area_tolerance * bbox_diagonal^2; >= 0.
  double zero_area_tolerance = 1e-14;
  //! Throws InvalidOptions naming the field, the value and the rule.
  void validate() const;
};

struct ValidationReport {
  std::string name;  //!< the file (or name) the mesh came from
  ReadReport read;   //!< filled by load_mesh

  // What came in.
  int num_input_vertices = 0;
  int num_input_faces = 0;
  int num_input_components = 0;  //!< face components before any repair (boeing.off: 122)

  // Problems found (before repair). Those marked * are errors, the rest are repaired or reported.
  int num_nonfinite_coordinates = 0;     //!< * vertices with a NaN or infinite coordinate
  int num_out_of_range_indices = 0;      //!< * face corners outside [0, #V)
  int num_repeated_vertex_faces = 0;     //!< * faces naming one vertex twice
  int num_nonmanifold_edges = 0;         //!< * edges with more than two faces (after welding)
  int num_nonmanifold_vertices = 0;      //!< pinched vertices (several fans); split
  int num_coincident_vertices = 0;       //!< vertices welded into an earlier identical position
  int num_duplicate_faces = 0;           //!< faces with the vertex set of an earlier face; removed
  int num_isolated_vertices = 0;         //!< vertices in no face; removed
  int num_flipped_faces = 0;             //!< faces flipped to make the orientation consistent
  int num_nonorientable_components = 0;  //!< * components that admit no consistent orientation
  int num_zero_area_faces = 0;           //!< kept (docs/io.md), reported as a warning
  int num_vertices_added_by_split = 0;   //!< new vertices made by splitting pinched vertices

  //! The repaired mesh (all zero when an error stopped validation).
  Topology topology;

  std::vector<std::string> repairs;   //!< one line per repair done, with its count
  std::vector<std::string> warnings;  //!< usable but suspicious (zero-area faces, ignored content)
  std::vector<std::string> errors;    //!< why the mesh was rejected (validate_and_repair threw)
  double seconds = 0.0;

  //! One line: "name: V vertices, F faces, C components, ... ; repairs: ...".
  std::string brief() const;
  //! Machine-readable report (docs/cli.md lists the keys).
  std::string to_json() const;
  //! Several lines for `semireg info`.
  std::string to_text() const;
};

//! Repairs what does not change the surface (weld bit-identical vertices, drop isolated
//! vertices and duplicate faces, split pinched vertices, make each component consistently
//! oriented keeping the majority's orientation) and records it in `report`.
//! \post the result is a non-empty, edge- and vertex-manifold, consistently oriented triangle
//!       mesh with finite coordinates and no isolated vertex. Colours follow their vertices.
//! \throw InvalidInput "<name>: <problem> (first: ...)" for what later stages cannot handle:
//!        no faces, no surface (all faces collapse when welded, or all have zero area),
//!        non-finite coordinates, out-of-range indices, a face repeating a vertex,
//!        non-manifold edges, non-orientable components, colours not matching the vertices.
//!        `report` (if given) is filled as far as validation got, with the message in `errors`.
TriMesh validate_and_repair(TriMesh mesh, const std::string& name,
                            const ValidateOptions& options = {},
                            ValidationReport* report = nullptr);

//! read_mesh + validate_and_repair: what every command uses to load its input.
//! \throw InvalidInput as read_mesh and validate_and_repair.
TriMesh load_mesh(const std::string& path, const ReadOptions& read_options,
                  ValidationReport* report = nullptr);
//! load_mesh with the default ReadOptions.
TriMesh load_mesh(const std::string& path, ValidationReport* report = nullptr);

}  // namespace semireg::domain
