#pragma once
//! \file resample.hpp
//! Resampling the input surface over the smooth domain (paper §4): for every finest-level vertex,
//! the line through its limit position along its limit normal is intersected with the input in
//! both directions and the closest hit is kept. With guards (method-notes.md, "Resampling and
//! analysis"), per sample:
//!  1. hit, accepted                       -> the hit point (on the surface);
//!  2. hit farther than `wrong_sheet_factor` x the closest-point distance + `wrong_sheet_slack`
//!     (wrong sheet of a thin part: ear rims, legs, tails)          -> the closest point;
//!  3. hit face facing against the limit normal (dot < `min_normal_dot`) -> the closest point;
//!  4. no hit (near open boundaries): the paper's fallback, the line meets the plane of the
//!     closest input face. That plane point is kept if it lies within `max_plane_offset` of the
//!     surface; otherwise (it lies beyond the boundary, off the surface) the closest point.
//! Closest points collapse every query in an input vertex's Voronoi cone onto that vertex; such
//! exactly coincident samples are moved apart on the input (`separate_coincident`).
//! Every case is counted in ResampleReport. Hits and closest points lie on an input triangle by
//! construction (SurfaceQuery recomputes them in double precision on the face); plane points lie
//! off the surface by their recorded offset.
//! Colours: where the input has vertex colours, each sample gets the barycentric interpolation
//! of the colours of the face it lies on (for plane points: at their closest surface point).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/mesh/surface_point.hpp"

// Only used by reference here: include semireg/domain/surface_query.hpp to build one.
namespace semireg::domain {
class SurfaceQuery;
}

namespace semireg::multires {

struct ResampleOptions {
  //! A hit is the wrong sheet if its distance exceeds this factor times the closest-point
  //! distance (plus the slack below); > 1.
  double wrong_sheet_factor = 3.0;
  //! Additive slack of that test, relative to the input's bounding-box diagonal; >= 0.
  double wrong_sheet_slack = 1e-3;
  //! A hit whose face normal has a dot product below this with the limit normal faces the
  //! other way (a back sheet); in [-1, 1]. -1 disables the test.
  double min_normal_dot = 0.0;
  //! No-hit fallback: the plane point is kept only within this distance of the surface,
  //! relative to the diagonal; >= 0. Larger plane offsets use the closest point instead.
  //! A very large value (e.g. 1e30) gives the paper's plain plane fallback.
  double max_plane_offset = 1e-6;
  bool transfer_colors = true;  //!< interpolate input vertex colours at the samples
  //! Samples that took a closest point and landed at exactly the position of another sample (an
  //! input vertex's Voronoi cone or an edge's wedge maps many queries to one point) are moved to
  //! the closest point of their limit position projected on the input's tangent plane there.
  //! false: the paper's plain guards (coincident samples weld into pinches).
  bool separate_coincident = true;
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

//! What happened to one sample.
enum class SampleKind : std::uint8_t {
  kHit = 0,               //!< normal shooting hit, accepted
  kWrongSheetFar = 1,     //!< hit too far compared with the closest point -> closest point
  kWrongSheetFacing = 2,  //!< hit face oriented against the limit normal -> closest point
  kPlaneFallback = 3,     //!< no hit; point on the plane of the closest face (paper)
  kClosestFallback = 4,   //!< no hit and the plane point was off the surface -> closest point
  kNoNormal = 5,          //!< degenerate limit normal -> closest point
  kParametric = 6,        //!< `--resample param`: p^-1 of a dyadic point of the base face's
                          //!< parametric triangle (exact surface point, no ray)
  kOffSheet = 7,          //!< guided: every hit lies outside the sample's sheet patch -> the
                          //!< closest point if it lies in the patch, else the reference point
};

//! Where each sample belongs on the input, for guided shooting (`--sample-guide param`): a
//! reference surface point per sample (for decomposition bases p^-1 of the sample's dyadic point
//! in its base face's parametric triangle, which lies on the right sheet and in the domain's
//! order) and a radius. The sample's sheet patch is the set of input faces reached from the
//! reference's face across shared vertices without leaving the ball of that radius around the
//! reference (a face is inside when its bounding sphere meets the ball): the opposite sheet of a
//! thin part is not reached as long as the radius is below its thickness plus the way round
//! its rim. A hit is accepted only on a patch face; otherwise the next hits along the line are
//! tried (up to `max_hits` each way), then the closest point if it lies in the patch, then the
//! reference itself. Patches larger than `max_patch_faces` are not built (the sample is shot
//! unguided, as without a guide).
struct SampleGuide {
  std::vector<domain::SurfacePoint> reference;  //!< #samples; face -1: no reference (unguided)
  std::vector<double> radius;                   //!< #samples, absolute units, > 0
  //! The patch radius is at least this factor x the distance from the limit point to the
  //! reference (a domain far from the input meets it farther from the reference); >= 0.
  double shift_factor = 1.0;
  int max_hits = 4;            //!< hits tried along the line each way; [1, 64]
  int max_patch_faces = 4096;  //!< larger patches: unguided; >= 1
};

struct ResampleResult {
  Eigen::MatrixX3d positions;         //!< #samples x 3, the finest-level control points
  std::vector<domain::Color> colors;  //!< #samples, or empty when the input has no colours
  std::vector<SampleKind> kinds;      //!< #samples
  std::vector<int> faces;             //!< #samples, the input face each sample lies on / nearest
  //! #samples: 0 for points placed on an input face, the measured offset for plane points.
  std::vector<double> surface_distance;
  std::vector<double> shift;  //!< #samples, distance from the limit position to the sample
  //! `n` samples of `kind`, no face, zero distances; black colours when `with_colors`.
  void reset(int n, SampleKind kind, bool with_colors);
};

//! Order of the finest faces on the input (issue 11 item 2): each face's three samples against
//! their SampleGuide references (p^-1 points, which lie in the domain's order). Both triangles
//! are projected on the input normal at the reference (the sum of the three reference faces'
//! normals); a face is *reversed* when the two signed areas have opposite signs, *wrong-sheet*
//! when a sample lies farther from its reference than the guide radius, and *folds* when one of
//! its interior edges turns by more than 120 degrees (the mesh_quality fold measure).
struct OrderReport {
  bool measured = false;  //!< false: no guide (not a decomposition base, or `--resample param`)
  int faces = 0;          //!< finest faces
  int reversed = 0;       //!< all reversed faces
  int wrong_sheet = 0;    //!< all faces with a wrong-sheet sample
  int reference_degenerate = 0;  //!< reference triangle of (near) zero projected area: not classed
  int fold_faces = 0;            //!< faces touching a fold (> 120 degrees)
  int fold_reversed = 0;         //!< of those: reversed, right sheet
  int fold_wrong_sheet = 0;      //!< wrong sheet, not reversed
  int fold_both = 0;             //!< reversed and wrong sheet
  int fold_neither = 0;  //!< right order, right sheet (the fold is elsewhere: shape, creases)
  //! reorder_samples(): faces reordered, samples moved, faces still reversed after it.
  int reordered_faces = 0, moved_samples = 0, reversed_after = 0;
  std::string brief() const;
};

struct ResampleReport {
  int num_samples = 0;
  int num_hits = 0;                //!< accepted normal-shooting hits
  int num_wrong_sheet_far = 0;     //!< guard: hit too far -> closest point
  int num_wrong_sheet_facing = 0;  //!< guard: hit facing away -> closest point
  int num_plane_fallbacks = 0;     //!< no hit -> plane point (kept, within max_plane_offset)
  int num_closest_fallbacks = 0;   //!< no hit -> closest point (plane point was off-surface)
  int num_no_normal = 0;           //!< degenerate limit normal -> closest point
  int num_parametric = 0;          //!< `--resample param`: samples placed through p^-1
  int num_boundary_map = 0;        //!< of those, uv outside the flat mesh (boundary map pi)
  int num_misses = 0;              //!< rays without any hit = plane + closest fallbacks
  int num_guided = 0;              //!< samples shot against their sheet patch (SampleGuide)
  int num_off_sheet = 0;           //!< guided: no hit on the patch -> closest point / reference
  int num_reference_points = 0;    //!< guided: placed at the reference point (patch had no closer)
  int num_later_hits = 0;          //!< guided: accepted hit was not the first one along the line
  int num_patch_too_big = 0;       //!< guided: patch over max_patch_faces -> shot unguided
  int num_coincident_moved = 0;    //!< closest-point samples moved off another sample's position
  int num_coincident_left = 0;     //!< samples still sharing their position with another one
  double max_plane_offset = 0.0;   //!< largest off-surface distance of the paper's plane points
                                   //!< (all misses, kept or not), absolute units
  double max_surface_distance = 0.0;               //!< largest sample-to-surface distance, absolute
  double max_surface_distance_non_fallback = 0.0;  //!< the same over hits and guards only
  double mean_shift = 0.0, max_shift = 0.0;        //!< limit position -> sample distance, absolute
  double diagonal = 0.0;  //!< the input's bounding-box diagonal (the unit of the options)
  bool colors_transferred = false;
  OrderReport order;  //!< of the final samples (convert fills it after every pass)
  std::vector<std::string> warnings;
  double seconds = 0.0;
  int num_guards() const {
    return num_wrong_sheet_far + num_wrong_sheet_facing + num_no_normal + num_off_sheet;
  }
  int num_fallbacks() const { return num_plane_fallbacks + num_closest_fallbacks; }
  std::string brief() const;
};

//! Resample `input` (through `query`, built from `input`; its colours, if any, are transferred)
//! at the limit points `limit_positions` with unit limit normals `limit_normals` (both
//! #samples x 3, e.g. LoopRefiner::limit of the finest level). Parallel (TBB) and
//! deterministic: the result does not depend on the thread count.
//! With `guide` (its sizes = #samples), each hit is restricted to the sample's sheet patch
//! (SampleGuide); the far / facing guards then fall back to the patch point, not the global
//! closest point.
//! \throw InvalidInput if the sizes differ, a limit position is not finite or `query` does not
//!        match `input` (face count); InvalidOptions for bad options.
ResampleResult resample(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                        const Eigen::MatrixX3d& limit_positions,
                        const Eigen::MatrixX3d& limit_normals, const ResampleOptions& options = {},
                        ResampleReport* report = nullptr, const SampleGuide* guide = nullptr);

//! Classify every finest face (`faces`, on the samples' positions) as above.
//! \throw InvalidInput if the guide's size is not the sample count.
OrderReport measure_order(const domain::TriMesh& input, const std::vector<domain::Face>& faces,
                          const ResampleResult& samples, const SampleGuide& guide);

//! Order repair (`--order-repair N`, off by default): every reversed face moves its samples
//! towards their references on the input, in N steps (the point at t along the segment hit ->
//! reference, projected back with the closest point; t = 1 is the reference itself, in the right
//! order) until the face is in the right order, accepting a step only if fewer faces around the
//! moved samples are reversed than before and no more of their edges fold (> 120 degrees). Serial
//! over the reversed faces in index order (deterministic). Fills `report`'s reorder counts.
void reorder_samples(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                     const std::vector<domain::Face>& faces, const SampleGuide& guide, int steps,
                     ResampleResult* samples, OrderReport* report);

//! Tangential relaxation of the resampled finest level (an addition to paper §4). Normal
//! shooting from a coarse smooth domain bunches samples where the domain is far from the input
//! (guards take the closest point, which piles up on ridges) and leaves thin tips (bunny ears)
//! under-covered. Each iteration moves every interior sample part of the way to the area-weighted
//! centroid of its one-ring, within the tangent plane of the finest mesh there, and projects it
//! back onto the input: samples stay exact surface points, the connectivity is unchanged, and
//! the finest faces even out, so the fit sees the whole input. A move is rejected if it flips an
//! incident face or if the projection lands farther than the move itself (another sheet).

struct RelaxOptions {
  int iterations = 0;     //!< 0 disables; in [0, 100]
  double step = 0.5;      //!< fraction of the way to the one-ring centroid; in (0, 1]
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct RelaxReport {
  int iterations = 0;
  int num_moved = 0;       //!< samples moved in the last iteration
  int num_rejected = 0;    //!< moves rejected in the last iteration (flip or far projection)
  int num_fixed = 0;       //!< boundary samples and off-surface plane points, never moved
  double mean_move = 0.0;  //!< mean distance a sample moved over all iterations (absolute)
  double max_move = 0.0;
  double area_ratio_before = 0.0;  //!< largest / median finest face area, before
  double area_ratio_after = 0.0;   //!< the same, after
  double seconds = 0.0;
  std::string brief() const;
};

//! Relax `samples` (the finest control points, `faces` their triangles) on the input surface
//! `query` (built from `input`, whose colours are re-interpolated at the moved samples).
//! Deterministic (Jacobi sweeps, parallel over samples).
void relax_samples(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                   const std::vector<domain::Face>& faces, const RelaxOptions& options,
                   ResampleResult* samples, RelaxReport* report = nullptr);

}  // namespace semireg::multires
