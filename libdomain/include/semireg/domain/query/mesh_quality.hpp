#pragma once
//! \file mesh_quality.hpp
//! Fold statistics of a triangle mesh: how usable it is as a cage to edit, as input to
//! a boolean tool, as a surface to render. Per interior edge, the turning angle between its two
//! faces' normals (a "fold" turns by more than 120 degrees); faces touching a fold; zero-area
//! faces; coincident vertices (distinct vertices at exactly the same position); self-intersecting
//! face pairs (CGAL Polygon_mesh_processing::self_intersections, up to a size limit); and, where a
//! reference normal per face is known (the limit normal of a hierarchy level), the faces whose
//! normal opposes it. `semireg info` and the convert report measure inputs and levels alike.
#include <string>
#include <utility>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct MeshQualityOptions {
  //! A face is zero-area when its area is at most this times the squared bounding-box diagonal.
  //! In [0, 1e-3].
  double zero_area_relative = 1e-12;
  //! Self-intersections are searched only on meshes of at most this many faces (the search is
  //! O(F log F) but with a large constant: ~1 s per 100k faces); 0 disables it. >= 0.
  long self_intersection_max_faces = 1000000;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct MeshQuality {
  int num_faces = 0;
  int interior_edges = 0;     //!< edges with exactly two faces
  int boundary_edges = 0;     //!< edges with one face
  int nonmanifold_edges = 0;  //!< edges with three or more faces (not measured for folds)
  int folds_90 = 0, folds_120 = 0, folds_150 = 0;  //!< interior edges turning by more than that
  int faces_touching_fold = 0;  //!< faces with an edge turning by more than 120 degrees
  int zero_area_faces = 0;
  int coincident_vertices = 0;  //!< #V - #distinct positions (exact equality)
  //! Intersecting pairs of faces that share no vertex, or share one and overlap elsewhere (CGAL's
  //! definition); -1 when not searched (too many faces, or not a manifold oriented mesh).
  long self_intersecting_pairs = -1;
  //! Faces whose normal has a negative dot product with their reference normal; -1 without one.
  int faces_opposing_reference = -1;
  std::vector<std::string> warnings;  //!< why a measure was skipped

  //! Folds (> 120 degrees) in percent of the interior edges.
  double fold_percent() const {
    return interior_edges > 0 ? 100.0 * folds_120 / interior_edges : 0.0;
  }
  std::string brief() const;    //!< one line: folds, zero-area faces, coincident vertices, ...
  std::string to_json() const;  //!< an object; docs/cli.md lists the keys
};

//! Measures `mesh`. `reference_normals` (null or #F vectors, need not be unit) gives the faces
//! whose normal opposes it. \throw InvalidOptions for bad options, InvalidInput when
//! `reference_normals` has the wrong size or a face index is out of range.
MeshQuality measure_mesh_quality(const TriMesh& mesh, const MeshQualityOptions& options = {},
                                 const std::vector<Vec3>* reference_normals = nullptr);

//! The self-intersecting face pairs of `mesh` (CGAL's definition, the pairs measure_mesh_quality
//! counts) as face indices of `mesh`, each pair once. False (and no pairs) when the faces do not
//! form a manifold oriented polygon mesh. \throw InvalidInput when a face index is out of range.
bool find_self_intersections(const TriMesh& mesh, std::vector<std::pair<int, int>>* pairs);

}  // namespace semireg::domain
