#pragma once
//! \file loop_refiner.hpp
//! Uniform Loop refinement of a base triangle mesh (paper §4), backed by OpenSubdiv's Far
//! TopologyRefiner with Sdc::SCHEME_LOOP in double precision. Boundary rule: the boundary is a
//! cubic B-spline curve (VTX_BOUNDARY_EDGE_AND_CORNER) and every boundary vertex with exactly one
//! incident face is pinned (an infinitely sharp corner). The base's sharp-feature tags
//! (TriMesh::creases, TriMesh::corners: OpenSubdiv crease and corner sharpness, creasing method
//! CREASE_UNIFORM) go into the refinement, so every level, the limit, the stencils and the
//! subdivision matrices are creased as OpenSubdiv defines; each level's inherited tags are
//! exposed for the writers. The analysis, synthesis, tests and the
//! level dumps all use these operators, so they agree with OpenSubdiv exactly.
//!
//! Numbering (checked against OpenSubdiv's TopologyLevel in loop_refiner_test): at every level
//! the vertices of the coarser level keep their indices, then come the edge vertices in the
//! coarser level's edge order; the children of face f are faces 4f..4f+3.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::multires {

//! The most levels a refiner (and so a hierarchy, `semireg convert --levels`) has: 4^7 times the
//! base faces at the finest level; beyond that memory, not precision, ends.
constexpr int kMaxLoopLevels = 8;

struct LoopOptions {
  //! L, the number of levels: level 0 is the base mesh, level L-1 the finest. Range [1,
  //! kMaxLoopLevels].
  int num_levels = 5;
  //! Throws InvalidOptions naming the field, the value and the rule.
  void validate() const;
};

//! A base mesh refined uniformly to level L-1, with the limit evaluation and the subdivision
//! matrices of that refinement. Immutable after construction; const members are thread-safe.
class LoopRefiner {
 public:
  //! Builds and refines. Only the connectivity and the crease/corner tags of `base` are used
  //! (positions, colours ignored).
  //! \throws InvalidInput ("loop refiner: ...") for an empty mesh, a face index out of range, a
  //!   degenerate face, a vertex used by no face, a non-manifold edge or vertex, inconsistent
  //!   orientation, or any topology OpenSubdiv rejects (its error callback text is included);
  //!   a crease that is not an edge of the base, a corner out of range, or a sharpness that is
  //!   not finite and >= 0 (sharpness above kInfiniteSharpness counts as infinite).
  //! \throws InvalidOptions for bad options.
  explicit LoopRefiner(const domain::TriMesh& base, const LoopOptions& options = {});
  ~LoopRefiner();
  LoopRefiner(LoopRefiner&&) noexcept;
  LoopRefiner& operator=(LoopRefiner&&) noexcept;

  int num_levels() const;  //!< L
  int finest_level() const { return num_levels() - 1; }
  int num_vertices(int level) const;  //!< \pre 0 <= level < L
  int num_faces(int level) const;     //!< = #F_0 * 4^level
  //! The triangles of a level (orientation of the base kept); children of face f are 4f..4f+3.
  const std::vector<domain::Face>& faces(int level) const;
  //! `positions` as a mesh on the connectivity of `level` (#V_level rows), with the level's
  //! creases and corners.
  domain::TriMesh mesh(int level, const Eigen::MatrixX3d& positions) const;

  //! One Loop step: control points of `level` (#V_level x 3) -> those of level + 1.
  //! \pre 0 <= level < L-1. Throws InvalidInput if the row count is wrong.
  Eigen::MatrixX3d refine(int level, const Eigen::MatrixX3d& coarse) const;
  //! Repeated refine() from `from_level` to `to_level` (>= from_level; equal returns a copy).
  Eigen::MatrixX3d refine_to(int from_level, int to_level, const Eigen::MatrixX3d& coarse) const;

  //! Limit positions and unit limit normals of the control points `finest` of level L-1.
  void limit(const Eigen::MatrixX3d& finest, Eigen::MatrixX3d* positions,
             Eigen::MatrixX3d* normals) const;
  //! The same at any level: the limit surface of the control mesh `control` of `level`
  //! (OpenSubdiv's limit masks on a refiner whose last level is `level`; built lazily).
  //! Normals are (dP/du x dP/dv) normalised, outward for counter-clockwise faces; where the
  //! tangents are degenerate the angle-weighted normal of the control mesh is used instead.
  //! Either output pointer may be null.
  void limit_at(int level, const Eigen::MatrixX3d& control, Eigen::MatrixX3d* positions,
                Eigen::MatrixX3d* normals) const;

  //! The subdivision matrix from level j to the finest level, #V_{L-1} x #V_j, so that
  //! refine_to(j, L-1, X) == subdivision_matrix(j) * X. Built lazily from OpenSubdiv's
  //! level-to-level stencils (read through sizes/offsets) and cached. j = L-1 gives identity.
  const Eigen::SparseMatrix<double>& subdivision_matrix(int j) const;
  //! One step as a matrix, #V_{j+1} x #V_j (OpenSubdiv stencils). \pre 0 <= j < L-1.
  const Eigen::SparseMatrix<double>& step_matrix(int j) const;

  //! The first neighbour of vertex v in `level` (the other end of its first incident edge in
  //! OpenSubdiv's vertex-edge order); the reference direction of the local frames.
  int first_neighbor(int level, int v) const;
  //! Number of undirected edges of a level.
  int num_edges(int level) const;
  //! Boundary vertices of the base with exactly one incident face (pinned corners).
  const std::vector<int>& pinned_corners() const;
  //! True when the base has crease or corner tags (after dropping sharpness 0).
  bool has_creases() const;
  //! The sharp interior edges of a level with their sharpness as OpenSubdiv inherited it (level
  //! 0: the base's tags, duplicates combined by max; finer levels: each crease edge splits into
  //! two, semi-sharp ones lose 1 per level). Boundary edges are sharp by the boundary rule and
  //! not listed.
  const std::vector<domain::CreaseEdge>& creases(int level) const;
  //! The base's corner tags at a level (same vertex index; semi-sharp ones decay by 1 per
  //! level); the pinned boundary corners are not listed.
  const std::vector<domain::CornerVertex>& corners(int level) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semireg::multires
