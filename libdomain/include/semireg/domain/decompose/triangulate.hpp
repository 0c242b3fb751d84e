#pragma once
//! \file triangulate.hpp
//! Paper §3.5, §3.6: constrained Delaunay triangulation of the simplified polylines in uv (CGAL
//! behind this header), faces outside the domain removed, Steiner points at approximate
//! maximal-ball centres of each region, and a quality pass against folds and slivers in 3D.
#include <array>
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/simplify_curves.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct TriangulateOptions {
  //! Steiner points go in while the largest minimum 3D distance of a region vertex to the
  //! region's simplified boundary and earlier Steiner points is at least this many times the
  //! simplification tolerance epsilon; > 0 (large values: fewer Steiner points). Default 5
  //! (docs/decomposition.md: with the flatness skip below, bunny00 370 faces within 3.7 % of the
  //! diagonal, mushroom --clusters 6 86 faces).
  double steiner_distance_factor = 5.0;
  //! A Steiner candidate whose 3D distance to the current lifted triangulation (the plane of the
  //! face over it in uv) is below this many epsilons is skipped: the base already follows the
  //! surface there. >= 0; 0 = the paper's rule alone. Default 1.5 (docs/decomposition.md).
  double steiner_flat_factor = 1.5;
  int max_steiner_per_region = 64;  //!< cap per region; >= 0 (0 = no Steiner points)
  //! Fidelity pass: while the M1 vertex inside a face lies farther than this many epsilons from
  //! the plane of the lifted face, it is inserted (the farthest one per face and round). Catches
  //! long faces spanning a concavity, which the region-wise maximal-ball rule misses (femur: base
  //! 23 % of the diagonal from the input without it). >= 0; 0 = off.
  double fidelity_factor = 3.0;
  int max_fidelity_rounds = 6;  //!< rounds of the fidelity pass; >= 0
  //! Area pass (issue 12): a face whose 3D area exceeds this many times the mean face area gets
  //! a Steiner point (the M1 vertex most central in it in uv). Every base face gets the same
  //! number of finest-level samples, so the largest faces bound the finest mean error. 0 = off,
  //! else > 1.
  double area_factor = 0.0;
  int max_area_rounds = 4;  //!< rounds of the area pass; >= 0
  //! Quality pass: a face whose smallest 3D angle is below this (degrees) gets a Steiner point
  //! inside it (an M1 vertex there) when one repairs it: the faces the point creates neither
  //! fold nor stay below this angle (else the point is removed again); in [0, 30).
  double min_angle_deg = 2.0;
  //! A face folds when its 3D normal is more than this angle (degrees) away from the input
  //! normal over its footprint (area-weighted normal of the M1 faces whose uv centroid lies in
  //! the face); it then gets a Steiner point inside it, under the same repair test; in (0, 180].
  double fold_angle_deg = 90.0;
  int max_quality_rounds = 8;  //!< rounds of the quality pass; >= 0
  void validate() const;       //!< throws InvalidOptions naming the field, value and rule
};

struct TriangulateReport {
  int num_constraint_vertices = 0;
  int num_constraints = 0;       //!< constrained segments inserted
  int num_steiner = 0;           //!< maximal-ball Steiner points (§3.6)
  int num_quality_steiner = 0;   //!< Steiner points added against folds / small angles
  int num_fidelity_steiner = 0;  //!< Steiner points added by the fidelity pass
  int num_area_steiner = 0;      //!< Steiner points added by the area pass
  double max_deviation = 0.0;    //!< largest M1-vertex distance to its lifted face (absolute)
  int num_triangles = 0;
  int num_removed_outside = 0;  //!< CDT faces outside the domain
  int num_bad_angle_faces = 0;  //!< faces left with a 3D angle below min_angle_deg
  int num_folded_faces = 0;     //!< faces left folded (see fold_angle_deg)
  double min_angle_deg = 0.0;   //!< smallest 3D angle of the output
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! A triangulation of the flat domain; vertices carry their lifted 3D position.
struct PlanarTriangulation {
  std::vector<SimplifiedVertex>
      vertices;                      //!< network vertices first (same indices), then Steiner points
  std::vector<char> steiner;         //!< #vertices: 1 for Steiner points
  std::vector<Face> triangles;       //!< counter-clockwise in uv = oriented like M1
  std::vector<int> triangle_region;  //!< #triangles region id (-1 if unknown)
  std::vector<std::array<int, 2>> constraints;  //!< constrained edges (vertex pairs, as inserted)
};

//! Triangulate the simplified network in uv (paper §3.5) and add Steiner points (§3.6).
//! \param uv           #V(M1) uv coordinates (Parameterization::uv, positive orientation)
//! \param face_region  #F(M1) region per M1 face (RegionMap::face_region)
//! \param num_regions  number of regions
//! \pre the network's segments do not cross (simplify_curves' postcondition) and include the
//!      whole domain boundary as a closed polygon.
//! \throw InvalidInput on size mismatches; ProcessingError if constraints intersect, two
//!        vertices coincide in uv or the result is empty.
PlanarTriangulation triangulate(const SimplifiedNetwork& network, const CutMesh& cut,
                                const std::vector<Vec2>& uv, const std::vector<int>& face_region,
                                int num_regions, const TriangulateOptions& options = {},
                                TriangulateReport* report = nullptr);

//! Smallest interior angle (degrees) of the 3D triangle abc; 0 for a degenerate one.
double min_triangle_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace semireg::domain
