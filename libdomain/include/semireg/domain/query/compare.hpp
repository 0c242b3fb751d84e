#pragma once
//! \file compare.hpp
//! The Metro distance between two triangle meshes (Cignoni, Rocchini, Scopigno, "Metro:
//! measuring error on simplified surfaces", CGF 1998), the error measure the paper reports.
//!
//! Each surface is sampled area-uniformly; every sample's distance to the closest point of the
//! other surface is measured exactly (double precision, SurfaceQuery). Per direction:
//!  - mean = (1/N) sum d_i and rms = sqrt((1/N) sum d_i^2) over the N area samples: Monte-Carlo
//!    estimates of the surface integrals (1/|S|) int d and sqrt((1/|S|) int d^2);
//!  - max = the largest distance over the area samples and (include_vertices) every vertex.
//!    Vertices enter only the max: they are not area-uniform, and the extreme points of a
//!    polyhedral surface are often vertices (a translated copy attains its offset at one).
//! Symmetric values: hausdorff = max of the two maxes; symmetric rms =
//! sqrt((ms_rt + ms_tr) / 2), the root of the mean of the two one-sided mean squares;
//! psnr = 20 log10(diagonal / symmetric rms) with diagonal = the reference's bounding-box
//! diagonal (infinity when the rms is 0).
//!
//! Sampling: N = max(samples_per_face * #F, min_samples) samples on a surface. Face f receives
//! floor(N * A(<=f) / A) - floor(N * A(<f) / A) of them (A(<f): the area of the faces before f),
//! i.e. a number proportional to its area within one, exactly N in total; each sample is a
//! uniform random point of its triangle from a counter-based generator keyed by
//! (seed, surface, face, sample index). The result therefore depends only on the meshes, the
//! options and the seed, never on the thread count or the scheduling, and sums are taken in a
//! fixed order.
#include <cstdint>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

class SurfaceQuery;

struct CompareOptions {
  int samples_per_face = 10;     //!< area samples per face on average; in [0, 10000]
  long min_samples = 200000;     //!< at least this many area samples per surface; in [1, 1e9]
  std::uint64_t seed = 1;        //!< random seed; any value
  bool include_vertices = true;  //!< vertices are extra samples for the max
  //! List this many far points per side (OneSidedDistance::worst); in [0, 1000]. Measuring
  //! only: the statistics do not depend on it.
  int worst = 0;
  void validate() const;  //!< \throw InvalidOptions naming the field, value and rule
};

//! A sample far from the other surface: where it is and what it is closest to there.
struct FarPoint {
  Vec3 point = Vec3::Zero();    //!< the sample (on the sampled surface)
  double distance = 0;          //!< its distance to the other surface
  Vec3 closest = Vec3::Zero();  //!< the closest point of the other surface
  int face = -1;                //!< face of the sampled surface it lies on; -1 for a vertex
  int vertex = -1;              //!< the vertex when it is a vertex sample, else -1
  int closest_face = -1;        //!< face of the other surface that holds `closest`
};

//! Distances from the samples of one surface to the other surface.
struct OneSidedDistance {
  double mean = 0;        //!< mean over the area samples
  double rms = 0;         //!< root mean square over the area samples
  double max = 0;         //!< max over the area samples and (include_vertices) the vertices
  long num_samples = 0;   //!< area samples
  long num_vertices = 0;  //!< vertex samples (0 without include_vertices)
  //! With CompareOptions::worst = N: the N farthest samples (area and vertex), farthest first,
  //! one per spot: a sample within 1 % of the sampled surface's bounding-box diagonal of a
  //! listed farther one is not listed (greedy, in sample order). worst[0].distance == max.
  std::vector<FarPoint> worst;
};

struct CompareResult {
  OneSidedDistance reference_to_test;  //!< samples on the reference, distances to the test
  OneSidedDistance test_to_reference;  //!< samples on the test, distances to the reference
  double hausdorff = 0;                //!< symmetric: max of the two one-sided maxes
  double rms = 0;                      //!< symmetric: sqrt((rms_rt^2 + rms_tr^2) / 2)
  double mean = 0;                     //!< symmetric: (mean_rt + mean_tr) / 2
  double diagonal = 0;  //!< bounding-box diagonal of the reference: the unit of every percentage
  double psnr = 0;      //!< 20 log10(diagonal / rms) in dB; +infinity when rms == 0
  double seconds = 0;   //!< wall time of the comparison
  //! Percentage of the diagonal (0 when the diagonal is 0).
  double percent(double distance) const { return diagonal > 0 ? 100.0 * distance / diagonal : 0.0; }
  //! One line: Hausdorff, rms, mean (absolute and % of diagonal), PSNR.
  std::string brief() const;
  //! The whole result as a JSON object (absolute values and percentages; psnr null if infinite).
  std::string to_json() const;
};

//! Metro distance between `reference` and `test` (see the file comment).
//! \throw InvalidInput if either mesh has no faces, bad indices, non-finite coordinates or zero
//! total area. \throw InvalidOptions from options.validate().
CompareResult compare_meshes(const TriMesh& reference, const TriMesh& test,
                             const CompareOptions& options = {});

//! Same, with a prebuilt query on the reference (compare many meshes against one input without
//! rebuilding its BVH). \pre reference_query was built from `reference`.
CompareResult compare_meshes(const TriMesh& reference, const SurfaceQuery& reference_query,
                             const TriMesh& test, const CompareOptions& options = {});

//! Area-uniform samples of `mesh` as used by compare_meshes (for the given surface tag), in face
//! order. Exposed for tests and for callers that want the same sampling.
std::vector<Vec3> sample_surface(const TriMesh& mesh, long num_samples, std::uint64_t seed,
                                 std::uint64_t surface_tag = 0);

}  // namespace semireg::domain
