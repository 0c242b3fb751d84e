// Resampling by normal shooting (paper §4): samples on the surface, the boundary fallback, the
// wrong-sheet guards, determinism.
#include "semireg/multires/resample.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "semireg/multires/loop_refiner.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

using domain::Face;
using domain::TriMesh;
using domain::Vec3;

constexpr double kOnSurface = 1e-6;  // relative to the diagonal

Eigen::MatrixX3d to_matrix(const std::vector<Vec3>& p) {
  Eigen::MatrixX3d m(static_cast<Eigen::Index>(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return m;
}

void limit_of(const TriMesh& base, int levels, Eigen::MatrixX3d* pos, Eigen::MatrixX3d* nrm) {
  LoopOptions o;
  o.num_levels = levels;
  LoopRefiner r(base, o);
  r.limit(r.refine_to(0, levels - 1, to_matrix(base.positions)), pos, nrm);
}

TEST(Resample, DefaultsAreValid) { EXPECT_NO_THROW(ResampleOptions{}.validate()); }

TEST(Resample, BadOptionsAndSizes) {
  ResampleOptions o;
  o.wrong_sheet_factor = 0.5;
  EXPECT_THROW(o.validate(), InvalidOptions);
  TriMesh ico = test::icosphere(0);
  domain::SurfaceQuery q(ico);
  Eigen::MatrixX3d p = Eigen::MatrixX3d::Zero(3, 3), n = Eigen::MatrixX3d::Zero(2, 3);
  EXPECT_THROW(resample(ico, q, p, n), InvalidInput);
  EXPECT_THROW(resample(test::icosphere(1), q, p, p), InvalidInput);  // query of another mesh
}

TEST(Resample, SphereSamplesLieOnTheSurface) {
  TriMesh input = test::icosphere(4);  // 5120 faces
  const double diag = domain::bbox_diagonal(input);
  domain::SurfaceQuery q(input);
  TriMesh base = test::icosphere(0);
  for (auto& p : base.positions) p *= 1.2;  // limit surface off the input: real shooting
  Eigen::MatrixX3d pos, nrm;
  limit_of(base, 4, &pos, &nrm);
  ResampleReport rep;
  ResampleResult r = resample(input, q, pos, nrm, {}, &rep);
  ASSERT_EQ(r.positions.rows(), pos.rows());
  EXPECT_EQ(rep.num_samples, pos.rows());
  EXPECT_EQ(rep.num_hits, rep.num_samples);  // convex, closed: every ray hits, no guard
  EXPECT_EQ(rep.num_guards() + rep.num_fallbacks(), 0);
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i) {
    Vec3 s = r.positions.row(i).transpose();
    EXPECT_LE(q.closest_point(s).distance, kOnSurface * diag) << i;
    // The sample is on the line through the limit point along its normal.
    Vec3 d = s - Vec3(pos.row(i).transpose());
    EXPECT_LE(d.cross(Vec3(nrm.row(i).transpose())).norm(), 1e-9) << i;
  }
  EXPECT_TRUE(r.colors.empty());
}

TEST(Resample, DeterministicAcrossThreadCounts) {
  TriMesh input = test::icosphere(3);
  domain::SurfaceQuery q(input);
  Eigen::MatrixX3d pos, nrm;
  limit_of(test::icosphere(0), 4, &pos, &nrm);
  ResampleResult a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = resample(input, q, pos, nrm);
  }
  b = resample(input, q, pos, nrm);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.faces, b.faces);
}

TEST(Resample, OpenPatchBoundaryFallbackIsCounted) {
  // Input: the unit square at z = 0. Domain: a larger square above it, so rays from its outer
  // band miss the input.
  TriMesh input = test::grid(20, 20);
  const double diag = domain::bbox_diagonal(input);
  domain::SurfaceQuery q(input);
  Eigen::MatrixX3d pos, nrm;
  limit_of(test::grid(4, 4, {-0.2, 1.2, -0.2, 1.2}, 0.05), 4, &pos, &nrm);
  int outside = 0;
  for (Eigen::Index i = 0; i < pos.rows(); ++i) {
    double x = pos(i, 0), y = pos(i, 1);
    if (x < -1e-9 || x > 1 + 1e-9 || y < -1e-9 || y > 1 + 1e-9) ++outside;
  }
  ASSERT_GT(outside, 0);

  // Default: plane points off the surface are replaced by the closest point.
  ResampleReport rep;
  ResampleResult r = resample(input, q, pos, nrm, {}, &rep);
  EXPECT_EQ(rep.num_fallbacks(), outside);
  EXPECT_EQ(rep.num_closest_fallbacks, outside);
  EXPECT_EQ(rep.num_hits + rep.num_fallbacks() + rep.num_guards(), rep.num_samples);
  EXPECT_GT(rep.max_plane_offset, 0.01);
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i)
    EXPECT_LE(q.closest_point(r.positions.row(i).transpose()).distance, kOnSurface * diag);

  // The paper's plain plane fallback: the line meets the plane z = 0, off the surface.
  ResampleOptions paper;
  paper.max_plane_offset = 1e30;
  ResampleReport rep2;
  ResampleResult r2 = resample(input, q, pos, nrm, paper, &rep2);
  EXPECT_EQ(rep2.num_plane_fallbacks, outside);
  EXPECT_EQ(rep2.num_closest_fallbacks, 0);
  for (Eigen::Index i = 0; i < r2.positions.rows(); ++i) {
    EXPECT_NEAR(r2.positions(i, 2), 0.0, 1e-12);
    if (r2.kinds[static_cast<size_t>(i)] == SampleKind::kPlaneFallback) {
      EXPECT_NEAR(r2.positions(i, 0), pos(i, 0), 1e-9);  // straight down
      EXPECT_GT(r2.surface_distance[static_cast<size_t>(i)], 0.0);
    }
  }
  EXPECT_NEAR(rep2.max_surface_distance, rep2.max_plane_offset, 1e-12);
}

// #samples - #distinct positions (the mesh_quality measure of coincident vertices).
int coincident(const Eigen::MatrixX3d& x) {
  std::set<std::array<double, 3>> seen;
  for (Eigen::Index i = 0; i < x.rows(); ++i) seen.insert({x(i, 0), x(i, 1), x(i, 2)});
  return static_cast<int>(x.rows()) - static_cast<int>(seen.size());
}

TEST(Resample, ClosestPointsAtACornerAreMovedApart) {
  // Samples without a normal take the closest point; around the cube's corner (1, 1, 1) every
  // query in the corner's normal cone gets the corner itself, and along an edge every query in
  // the edge's wedge with the same coordinate along it gets one edge point.
  TriMesh cube = test::box(4);  // [0,1]^3
  const double diag = domain::bbox_diagonal(cube);
  domain::SurfaceQuery q(cube);
  const std::vector<Vec3> x = {{1.1, 1.2, 1.3},  {1.2, 1.1, 1.15}, {1.3, 1.3, 1.1},
                               {1.05, 1.4, 1.2}, {0.4, 1.2, 1.1},  {0.4, 1.1, 1.3}};
  const Eigen::MatrixX3d pos = to_matrix(x), nrm = Eigen::MatrixX3d::Zero(pos.rows(), 3);
  ResampleOptions plain;
  plain.separate_coincident = false;
  const ResampleResult before = resample(cube, q, pos, nrm, plain);
  EXPECT_EQ(coincident(before.positions), 4);  // three on the corner, one on the edge y = z = 1
  ResampleReport rep;
  const ResampleResult after = resample(cube, q, pos, nrm, {}, &rep);
  EXPECT_EQ(coincident(after.positions), 0);
  EXPECT_EQ(rep.num_coincident_moved, 4);
  EXPECT_EQ(rep.num_coincident_left, 0);
  EXPECT_EQ(rep.num_no_normal, 6);
  for (Eigen::Index i = 0; i < after.positions.rows(); ++i) {
    const Vec3 s = after.positions.row(i).transpose();
    EXPECT_LE(q.closest_point(s).distance, kOnSurface * diag) << i;
    EXPECT_LE((s - Vec3(before.positions.row(i).transpose())).norm(), 0.5) << i;  // near by
    EXPECT_NEAR(after.shift[static_cast<size_t>(i)], (s - x[static_cast<size_t>(i)]).norm(), 1e-12);
  }
  // The member nearest its limit position keeps the corner.
  EXPECT_EQ(Vec3(after.positions.row(1).transpose()), Vec3(1, 1, 1));
}

TEST(Resample, ClosestFallbacksBeyondABoundaryAreMovedApart) {
  // The open-patch setting above: the rays of the outer band miss the unit square and take the
  // closest point, so rows of samples beyond an edge share an edge point and the samples beyond
  // a corner share the corner.
  TriMesh input = test::grid(20, 20);
  const double diag = domain::bbox_diagonal(input);
  domain::SurfaceQuery q(input);
  Eigen::MatrixX3d pos, nrm;
  limit_of(test::grid(4, 4, {-0.2, 1.2, -0.2, 1.2}, 0.05), 4, &pos, &nrm);
  ResampleOptions plain;
  plain.separate_coincident = false;
  const int before = coincident(resample(input, q, pos, nrm, plain).positions);
  EXPECT_GT(before, 20);
  ResampleReport rep;
  const ResampleResult r = resample(input, q, pos, nrm, {}, &rep);
  EXPECT_EQ(coincident(r.positions), 0);
  EXPECT_EQ(rep.num_coincident_moved, before);
  EXPECT_EQ(rep.num_coincident_left, 0);
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i) {
    EXPECT_LE(q.closest_point(r.positions.row(i).transpose()).distance, kOnSurface * diag) << i;
    EXPECT_NEAR(r.positions(i, 2), 0.0, 1e-12) << i;
  }
}

TEST(Resample, WrongSheetGuardsTrigger) {
  // Two sheets: A = [0,1]^2 at z = 0, B = [0,2] x [0,1] at z = 0.3 (facing down, towards A).
  TriMesh a = test::grid(4, 4);
  TriMesh b = test::grid(4, 4, {0, 2, 0, 1}, 0.3);
  for (Face& f : b.faces) std::swap(f[1], f[2]);
  TriMesh two = a;
  const int off = a.num_vertices();
  for (const Vec3& p : b.positions) two.positions.push_back(p);
  for (Face f : b.faces) two.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  domain::SurfaceQuery q(two);

  // Sample 0: just past A's edge, normal +z: the only hit is sheet B, far away -> guard (far).
  // Sample 1: above A, normal -z (the domain is flipped there): the hit on A faces the other
  //           way -> guard (facing).
  // Sample 2: above A with normal +z: an ordinary hit on A (downwards, distance 0.01).
  Eigen::MatrixX3d pos(3, 3), nrm(3, 3);
  pos << 1.05, 0.5, 0.01, 0.5, 0.5, 0.01, 0.5, 0.5, 0.01;
  nrm << 0, 0, 1, 0, 0, -1, 0, 0, 1;
  ResampleReport rep;
  ResampleResult r = resample(two, q, pos, nrm, {}, &rep);
  EXPECT_EQ(r.kinds[0], SampleKind::kWrongSheetFar);
  EXPECT_EQ(r.kinds[1], SampleKind::kWrongSheetFacing);
  EXPECT_EQ(r.kinds[2], SampleKind::kHit);
  EXPECT_EQ(rep.num_wrong_sheet_far, 1);
  EXPECT_EQ(rep.num_wrong_sheet_facing, 1);
  EXPECT_EQ(rep.num_hits, 1);
  // Guarded samples take the closest point: on sheet A, not on B.
  EXPECT_NEAR(r.positions(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(r.positions(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.positions(1, 2), 0.0, 1e-12);

  // Without the guards (factor huge, no normal test) sample 0 lands on the wrong sheet.
  ResampleOptions off_guard;
  off_guard.wrong_sheet_factor = 1e9;
  off_guard.min_normal_dot = -1.0;
  ResampleResult r2 = resample(two, q, pos, nrm, off_guard);
  EXPECT_EQ(r2.kinds[0], SampleKind::kHit);
  EXPECT_NEAR(r2.positions(0, 2), 0.3, 1e-12);
}

// A thin slab: top sheet z = 0.05 facing +z, bottom sheet z = 0 facing -z, and a far sheet
// (x in [3, 4], z = 5, facing +z) that no ray below the slab reaches.
TriMesh thin_slab() {
  TriMesh top = test::grid(8, 8, {0, 1, 0, 1}, 0.05);
  TriMesh bottom = test::grid(8, 8, {0, 1, 0, 1}, 0.0);
  for (Face& f : bottom.faces) std::swap(f[1], f[2]);
  const TriMesh far = test::grid(2, 2, {3, 4, 0, 1}, 5.0);
  TriMesh m = top;
  const std::array<const TriMesh*, 2> parts = {&bottom, &far};
  for (const TriMesh* part : parts) {
    const int off = m.num_vertices();
    for (const Vec3& p : part->positions) m.positions.push_back(p);
    for (Face f : part->faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  }
  return m;
}

TEST(Resample, GuideKeepsTheHitOnTheReferenceSheet) {
  const TriMesh slab = thin_slab();
  domain::SurfaceQuery q(slab);
  // Both samples lie below the slab with normal +z: the first hit is the bottom sheet (facing
  // away), so the plain guards take the closest point -- on the bottom.
  Eigen::MatrixX3d pos(2, 3), nrm(2, 3);
  pos << 0.43, 0.41, -0.02, 0.61, 0.37, -0.02;
  nrm << 0, 0, 1, 0, 0, 1;
  ResampleResult plain = resample(slab, q, pos, nrm);
  EXPECT_EQ(plain.kinds[0], SampleKind::kWrongSheetFacing);
  EXPECT_NEAR(plain.positions(0, 2), 0.0, 1e-12);

  // Sample 0 belongs on the top sheet (its reference), sample 1 on the far sheet.
  SampleGuide guide;
  guide.reference.resize(2);
  guide.reference[0] = q.closest_point(Vec3(0.45, 0.40, 0.06));
  guide.reference[1] = q.closest_point(Vec3(3.5, 0.5, 5.1));
  guide.radius = {0.03, 0.03};  // below the slab's thickness: the bottom is not in the patch
  ResampleReport rep;
  ResampleResult r = resample(slab, q, pos, nrm, {}, &rep, &guide);
  // Sample 0: the second hit along the line, on the top sheet.
  EXPECT_EQ(r.kinds[0], SampleKind::kHit);
  EXPECT_NEAR(r.positions(0, 0), 0.43, 1e-12);
  EXPECT_NEAR(r.positions(0, 2), 0.05, 1e-12);
  // Sample 1: no hit and no closest point on its patch -> its reference point.
  EXPECT_EQ(r.kinds[1], SampleKind::kOffSheet);
  EXPECT_NEAR((r.positions.row(1) - guide.reference[1].position.transpose()).norm(), 0.0, 1e-12);
  EXPECT_EQ(rep.num_guided, 2);
  EXPECT_EQ(rep.num_later_hits, 1);
  EXPECT_EQ(rep.num_off_sheet, 1);
  EXPECT_EQ(rep.num_reference_points, 1);

  // A patch larger than the cap: shot unguided, as without a guide.
  guide.max_patch_faces = 1;
  ResampleReport big;
  ResampleResult u = resample(slab, q, pos, nrm, {}, &big, &guide);
  EXPECT_EQ(big.num_patch_too_big, 2);
  EXPECT_EQ((u.positions - plain.positions).cwiseAbs().maxCoeff(), 0.0);

  guide.radius.pop_back();
  EXPECT_THROW(resample(slab, q, pos, nrm, {}, nullptr, &guide), InvalidInput);
}

// Finest faces on a flat input whose references are a 3 x 3 grid: the centre sample pushed past
// its right neighbour reverses the faces on that side; order repair walks it back.
TEST(Order, ReversedFacesAreCountedAndReordered) {
  const TriMesh input = test::grid(8, 8, {-1.0, 3.0, -1.0, 3.0}, 0.0);
  domain::SurfaceQuery q(input);
  const TriMesh finest =
      test::grid(2, 2, {0.0, 2.0, 0.0, 2.0}, 0.0);  // 9 samples, 8 faces, centre 4
  SampleGuide guide;
  for (const Vec3& p : finest.positions) guide.reference.push_back(q.closest_point(p));
  guide.radius.assign(9, 5.0);
  ResampleResult samples;
  samples.reset(9, SampleKind::kHit, false);
  samples.positions = to_matrix(finest.positions);
  OrderReport right = measure_order(input, finest.faces, samples, guide);
  EXPECT_TRUE(right.measured);
  EXPECT_EQ(right.faces, 8);
  EXPECT_EQ(right.reversed, 0);
  EXPECT_EQ(right.wrong_sheet, 0);
  EXPECT_EQ(right.fold_faces, 0);

  samples.positions.row(4) << 2.6, 1.0, 0.0;  // past sample 5 at (2, 1)
  OrderReport bad = measure_order(input, finest.faces, samples, guide);
  EXPECT_GT(bad.reversed, 0);
  EXPECT_GT(bad.fold_faces, 0);  // flat: a reversed face turns by 180 degrees against the next
  EXPECT_EQ(bad.fold_faces,
            bad.fold_reversed + bad.fold_wrong_sheet + bad.fold_both + bad.fold_neither);
  EXPECT_GT(bad.fold_reversed, 0);
  EXPECT_EQ(bad.wrong_sheet, 0);
  guide.radius[4] = 0.5;  // now the centre sample is also off its sheet patch
  OrderReport both = measure_order(input, finest.faces, samples, guide);
  EXPECT_EQ(both.wrong_sheet, 6);  // the centre sample's six faces
  EXPECT_GT(both.fold_both, 0);
  guide.radius[4] = 5.0;

  reorder_samples(input, q, finest.faces, guide, 4, &samples, &bad);
  EXPECT_GT(bad.reordered_faces, 0);
  EXPECT_GE(bad.moved_samples, 1);
  EXPECT_EQ(bad.reversed_after, 0);
  EXPECT_LT(samples.positions(4, 0), 2.0);           // back on the left of its right neighbour
  EXPECT_NEAR(samples.positions(4, 2), 0.0, 1e-12);  // on the input
  EXPECT_EQ(measure_order(input, finest.faces, samples, guide).reversed, 0);

  guide.reference.pop_back();
  EXPECT_THROW(measure_order(input, finest.faces, samples, guide), InvalidInput);
  guide.reference.push_back(q.closest_point(finest.positions[8]));
  EXPECT_THROW(reorder_samples(input, q, finest.faces, guide, 0, &samples, &bad), InvalidOptions);
}

TEST(Resample, ColoursAreInterpolatedAtTheSamples) {
  TriMesh input = test::grid(10, 10);
  for (const Vec3& p : input.positions)
    input.colors.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), 0.5f});
  domain::SurfaceQuery q(input);
  Eigen::MatrixX3d pos(2, 3), nrm(2, 3);
  pos << 0.25, 0.75, 0.1, 0.6, 0.3, -0.2;
  nrm << 0, 0, 1, 0, 0, 1;
  ResampleResult r = resample(input, q, pos, nrm);
  ASSERT_EQ(r.colors.size(), 2u);
  // Colours linear in x, y: barycentric interpolation reproduces them.
  EXPECT_NEAR(r.colors[0][0], 0.25f, 1e-6);
  EXPECT_NEAR(r.colors[0][1], 0.75f, 1e-6);
  EXPECT_NEAR(r.colors[1][0], 0.6f, 1e-6);
  EXPECT_NEAR(r.colors[1][1], 0.3f, 1e-6);
  EXPECT_NEAR(r.colors[1][2], 0.5f, 1e-6);
  ResampleOptions o;
  o.transfer_colors = false;
  EXPECT_TRUE(resample(input, q, pos, nrm, o).colors.empty());
}

// Relaxation: samples bunched toward a pole of a sphere spread out, stay on the input and keep
// every face's orientation; the result does not depend on the thread count.
TEST(Relax, SpreadsBunchedSamplesOnTheSurface) {
  const TriMesh input = test::icosphere(4);
  domain::SurfaceQuery q(input);
  const TriMesh coarse = test::icosphere(2);
  const auto n = static_cast<Eigen::Index>(coarse.num_vertices());
  auto bunched = [&] {
    ResampleResult r;
    r.reset(static_cast<int>(n), SampleKind::kHit, false);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec3 d = (coarse.positions[static_cast<size_t>(i)] + Vec3(0, 0, 0.7)).normalized();
      const domain::SurfacePoint sp = q.closest_point(d);
      r.positions.row(i) = sp.position.transpose();
      r.faces[static_cast<size_t>(i)] = sp.face;
    }
    return r;
  };
  ResampleResult r = bunched();
  RelaxOptions o;
  o.iterations = 20;
  RelaxReport rep;
  relax_samples(input, q, coarse.faces, o, &r, &rep);
  EXPECT_EQ(rep.iterations, 20);
  EXPECT_EQ(rep.num_fixed, 0);  // closed mesh, no plane points
  EXPECT_GT(rep.mean_move, 0.0);
  EXPECT_LT(rep.area_ratio_after, 0.7 * rep.area_ratio_before);
  const double diag = domain::bbox_diagonal(input);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 p = r.positions.row(i).transpose();
    EXPECT_LT(q.closest_point(p).distance, kOnSurface * diag) << "sample " << i;
  }
  for (const Face& f : coarse.faces) {
    const Vec3 a = r.positions.row(f[0]).transpose(), b = r.positions.row(f[1]).transpose(),
               c = r.positions.row(f[2]).transpose();
    EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0.0);  // still facing outwards
  }
  ResampleResult serial = bunched();
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    relax_samples(input, q, coarse.faces, o, &serial);
  }
  EXPECT_EQ((serial.positions - r.positions).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Relax, RejectsBadOptionsAndFaces) {
  const TriMesh input = test::icosphere(1);
  domain::SurfaceQuery q(input);
  ResampleResult r;
  r.reset(input.num_vertices(), SampleKind::kHit, false);
  RelaxOptions o;
  o.iterations = 101;
  EXPECT_THROW(relax_samples(input, q, input.faces, o, &r), InvalidOptions);
  o.iterations = 1;
  o.step = 0.0;
  EXPECT_THROW(relax_samples(input, q, input.faces, o, &r), InvalidOptions);
  o.step = 0.5;
  std::vector<Face> bad = input.faces;
  bad[3][1] = input.num_vertices();
  EXPECT_THROW(relax_samples(input, q, bad, o, &r), InvalidInput);
}

}  // namespace
}  // namespace semireg::multires
