#pragma once
//! \file crease_tags.hpp
//! Interim crease tags for a base mesh whose vertices are input vertices (the `--domain
//! simplify` base: QEM collapses keep vertex positions), from the input's dihedral angles: the
//! end-to-end path for creases until the domains tag their own crease curves (issue 12).
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/multires/resample.hpp"

namespace semireg::multires {

struct CreaseTagReport {
  int input_sharp_edges = 0;  //!< input edges whose dihedral angle exceeds the threshold
  int matched_vertices = 0;   //!< base vertices at exactly the position of an input vertex
  int creases = 0;            //!< base edges tagged (infinitely sharp)
  int corners = 0;            //!< base vertices tagged (ends and junctions of crease curves)
  std::string brief() const;
};

//! Replaces `base`'s crease and corner tags: a base edge becomes an infinitely sharp crease when
//! its dihedral angle exceeds `angle_degrees` and both its ends are input vertices (matched by
//! exact position) that lie on an input edge sharper than `angle_degrees`; a base vertex where
//! one or three or more crease edges meet becomes an infinitely sharp corner (OpenSubdiv's rule
//! for the ends and junctions of crease curves). \pre 0 < angle_degrees < 180.
CreaseTagReport tag_base_creases(const domain::TriMesh& input, double angle_degrees,
                                 domain::TriMesh* base);

//! The dihedral angle of every manifold interior edge of `mesh` above `angle_degrees`, as
//! crease edges (sharpness kInfiniteSharpness); used by tag_base_creases and the tests.
std::vector<domain::CreaseEdge> sharp_edges(const domain::TriMesh& mesh, double angle_degrees);

struct SnapReport {
  int snapped = 0;        //!< samples moved onto an input feature edge (finest crease vertices)
  int on_paths = 0;       //!< of those, placed along the feature path of their base edge
  int corners = 0;        //!< of those, moved onto an input feature end or junction
  int too_far = 0;        //!< crease samples left where they were: no feature within reach
  double max_move = 0.0;  //!< largest move, absolute units
  std::string brief() const;
};

//! Moves the finest-level samples of crease vertices onto the input's feature edges
//! (`features`: input edges, e.g. sharp_edges(input, angle) and the input's own tags): a vertex
//! on two crease edges of `creases` (the finest level's, LoopRefiner::creases) to the closest
//! point of a feature edge, one where one or three or more meet or a tagged corner to the
//! closest feature end or junction. Rays along the limit normals land beside a sharp edge, not
//! on it, and the limit crease would follow them; samples farther than `max_move` stay.
SnapReport snap_crease_samples(const domain::TriMesh& input,
                               const std::vector<domain::CreaseEdge>& features,
                               const std::vector<domain::CreaseEdge>& creases,
                               const std::vector<domain::CornerVertex>& corners, double max_move,
                               ResampleResult* samples);

//! Places the finest-level samples of crease vertices ON the input's crease polylines, spaced
//! as the subdivision spaces them: each base crease edge (a, b) (its end positions
//! `base_positions[a]`, `[b]`, the base before any interpolation, which lie on a feature curve)
//! maps to the path of feature edges between the closest feature points of its ends (a shortest
//! path, accepted when at most `max_path_ratio` times the chord plus 2 max_move), and the
//! 2^(L-1) - 1 finest vertices its crease children form are put at equal arc-length steps along
//! it; the ends at the path's ends (a corner: the closest feature end or junction). Rays along
//! the limit normals land beside a sharp edge, and the closest point of the nearest feature edge
//! can be on the wrong curve where two run close: the path follows the curve the base edge
//! stands for. Crease vertices whose base edge has no such path fall back to
//! snap_crease_samples' closest point (counted in SnapReport::too_far when out of reach).
//! `creases`/`corners`: the finest level's (LoopRefiner::creases(L-1)); vertices
//! < base_positions.size() are the base vertices (OpenSubdiv keeps their indices).
SnapReport place_crease_samples(const domain::TriMesh& input,
                                const std::vector<domain::CreaseEdge>& features,
                                const std::vector<domain::Vec3>& base_positions,
                                const std::vector<domain::CreaseEdge>& creases,
                                const std::vector<domain::CornerVertex>& corners, double max_move,
                                ResampleResult* samples, double max_path_ratio = 2.0);

struct CreaseLimitReport {
  int num_vertices = 0;       //!< crease samples moved (two infinitely sharp crease edges, no
                              //!< corner, not on the boundary)
  int num_iterations = 0;     //!< Jacobi sweeps run
  double max_offset = 0.0;    //!< largest move off the placed position, absolute units
  double max_residual = 0.0;  //!< largest |limit - placed| left, absolute units
  std::string brief() const;  //!< one line for progress output
};

//! Moves the finest crease control points so that their LIMIT positions, not the control points,
//! are the placed samples (on the input's crease polyline): the Loop limit of a vertex on an
//! infinitely sharp crease is (1/6, 2/3, 1/6) of itself and its two crease neighbours (the
//! cubic B-spline of the crease polygon), which cuts the corners of a curved crease by the
//! curvature times the sample spacing squared. Jacobi sweeps of c += q - Lim(c) on the vertices
//! with exactly two infinitely sharp crease edges of `creases`, not in `corners` and not on a
//! boundary edge of `faces` (the finest level's); the others keep their positions (a corner's
//! limit is itself). Converges geometrically (the error shrinks by at least 2/3 per sweep).
CreaseLimitReport interpolate_crease_limit(const std::vector<domain::CreaseEdge>& creases,
                                           const std::vector<domain::CornerVertex>& corners,
                                           const std::vector<domain::Face>& faces,
                                           ResampleResult* samples, int max_iterations = 60);

}  // namespace semireg::multires
