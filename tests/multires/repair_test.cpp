// Fold repair of the finest samples (issue 11 item 2): folded, collapsed and coincident faces are
// untangled on the input surface, counted, and samples never leave the surface.
#include "semireg/multires/repair.hpp"

#include <gtest/gtest.h>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;

// The grid's own vertices as samples of the grid (a plane patch), each on its closest face.
ResampleResult samples_of(const TriMesh& input, const domain::SurfaceQuery& q,
                          const Eigen::MatrixX3d& p) {
  ResampleResult r;
  r.reset(static_cast<int>(p.rows()), SampleKind::kHit, false);
  r.positions = p;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    r.faces[size_t(i)] = q.closest_point(p.row(i).transpose()).face;
  (void)input;
  return r;
}

TEST(Repair, UntanglesFoldedAndCoincidentSamplesOnTheSurface) {
  const int n = 12;
  const TriMesh input =
      test::bumped(test::grid(n - 1, n - 1));  // a bumpy patch: "on the surface" is not just z = 0
  const domain::SurfaceQuery q(input);
  Eigen::MatrixX3d p = test::positions(input);
  // Fold: swap two interior samples of one row (their faces turn over); collapse: put a third
  // sample exactly on its neighbour.
  const int a = 5 * n + 5, b = 5 * n + 6, c = 8 * n + 3;
  p.row(a).swap(p.row(b));
  p.row(c) = p.row(c + 1);
  ResampleResult s = samples_of(input, q, p);
  domain::TriMesh before = input;
  for (int i = 0; i < p.rows(); ++i) before.positions[size_t(i)] = p.row(i).transpose();
  ASSERT_GT(domain::measure_mesh_quality(before).folds_150, 0);
  RepairReport rep;
  repair_folds(input, q, input.faces, RepairOptions{}, &s, &rep);
  EXPECT_GT(rep.folded_before, 0);
  EXPECT_EQ(rep.coincident_before, 1);
  EXPECT_GT(rep.collapsed_before, 0);
  EXPECT_EQ(rep.bad_faces_after, 0) << rep.brief();
  EXPECT_EQ(rep.coincident_after, 0);
  EXPECT_GT(rep.num_repaired, 2);
  // Every sample on the input, the boundary untouched, no fold left.
  for (Eigen::Index i = 0; i < s.positions.rows(); ++i) {
    EXPECT_LE(q.closest_point(s.positions.row(i).transpose()).distance, 1e-12) << i;
    const int x = int(i) % n, y = int(i) / n;
    if (x == 0 || y == 0 || x == n - 1 || y == n - 1) {
      EXPECT_EQ(s.positions.row(i), p.row(i)) << i;
    }
  }
  domain::TriMesh after = input;
  for (int i = 0; i < p.rows(); ++i) after.positions[size_t(i)] = s.positions.row(i).transpose();
  const domain::MeshQuality qa = domain::measure_mesh_quality(after);
  EXPECT_EQ(qa.folds_90, 0);
  EXPECT_EQ(qa.zero_area_faces, 0);
  EXPECT_EQ(qa.coincident_vertices, 0);
  EXPECT_EQ(qa.self_intersecting_pairs, 0);
}

// A finest level on a bumpy plane whose faces cross where one sample was pushed across its
// neighbours (folded and self-intersecting): the repair counts the crossing pairs with CGAL and
// removes them; samples named in `keep` never move, and without the crossing search the counts
// are -1.
TEST(Repair, RemovesSelfIntersectingPairsAndKeepsTheKeptSamples) {
  const int n = 14;
  const TriMesh input = test::bumped(test::grid(n - 1, n - 1));
  const domain::SurfaceQuery q(input);
  Eigen::MatrixX3d p = test::positions(input);
  const int a = 6 * n + 6, keep = 3 * n + 9;
  p.row(a) = p.row(a + 2);  // two columns over: its faces cover their neighbours'
  p.row(a) += 0.3 * (p.row(a + 1) - p.row(a + 2));
  p.row(a) = q.closest_point(p.row(a).transpose()).position.transpose();
  const ResampleResult start = samples_of(input, q, p);
  domain::TriMesh before = input;
  for (int i = 0; i < p.rows(); ++i) before.positions[size_t(i)] = p.row(i).transpose();
  const long pairs_before = domain::measure_mesh_quality(before).self_intersecting_pairs;
  ASSERT_GT(pairs_before, 0);
  ResampleResult s = start;
  RepairReport rep;
  repair_folds(input, q, input.faces, RepairOptions{}, &s, &rep, {keep});
  EXPECT_EQ(rep.crossings_before, pairs_before) << rep.brief();
  EXPECT_EQ(rep.crossings_after, 0) << rep.brief();
  EXPECT_EQ(rep.bad_faces_after, 0) << rep.brief();
  EXPECT_EQ(s.positions.row(keep), p.row(keep));
  domain::TriMesh after = input;
  for (int i = 0; i < p.rows(); ++i) after.positions[size_t(i)] = s.positions.row(i).transpose();
  EXPECT_EQ(domain::measure_mesh_quality(after).self_intersecting_pairs, 0);
  for (Eigen::Index i = 0; i < s.positions.rows(); ++i)
    EXPECT_LE(q.closest_point(s.positions.row(i).transpose()).distance, 1e-12) << i;
  RepairOptions no_search;
  no_search.crossings = false;
  ResampleResult s2 = start;
  repair_folds(input, q, input.faces, no_search, &s2, &rep);
  EXPECT_EQ(rep.crossings_before, -1);
  EXPECT_EQ(rep.crossings_after, -1);
  EXPECT_THROW(repair_folds(input, q, input.faces, RepairOptions{}, &s2, &rep, {int(p.rows())}),
               InvalidInput);
}

// The reference rounds: a sample pushed three columns over, with no untangling round, goes back
// to its p^-1 reference (here the grid vertex itself) with the samples of its crossing faces;
// without references the crossings stay.
TEST(Repair, ReferenceRoundsPutCrossingSamplesAtTheirReferences) {
  const int n = 14;
  const TriMesh input = test::bumped(test::grid(n - 1, n - 1));
  const domain::SurfaceQuery q(input);
  const Eigen::MatrixX3d grid = test::positions(input);
  Eigen::MatrixX3d p = grid;
  const int a = 6 * n + 5;
  p.row(a) =
      q.closest_point((grid.row(a + 3) + 0.2 * (grid.row(a + 4) - grid.row(a + 3))).transpose())
          .position.transpose();
  const ResampleResult start = samples_of(input, q, p);
  std::vector<domain::SurfacePoint> references;
  for (Eigen::Index i = 0; i < grid.rows(); ++i)
    references.push_back(q.closest_point(grid.row(i).transpose()));
  RepairOptions options;
  options.iterations = 0;
  ResampleResult s = start;
  RepairReport rep;
  repair_folds(input, q, input.faces, options, &s, &rep, {}, {});
  ASSERT_GT(rep.crossings_before, 0);
  EXPECT_EQ(rep.crossings_after, rep.crossings_before) << rep.brief();
  s = start;
  repair_folds(input, q, input.faces, options, &s, &rep, {}, references);
  EXPECT_EQ(rep.crossings_after, 0) << rep.brief();
  EXPECT_GT(rep.from_reference, 0);
  EXPECT_GE(rep.reference_rounds, 1);
  EXPECT_LE((s.positions.row(a) - grid.row(a)).norm(), 1e-12);
  std::vector<domain::SurfacePoint> wrong_size(3);
  EXPECT_THROW(repair_folds(input, q, input.faces, options, &s, &rep, {}, wrong_size),
               InvalidInput);
}

// A boundary sample pushed along the boundary past its two neighbours (its faces cross theirs)
// slides back between its boundary neighbours, on the input's boundary.
TEST(Repair, BoundarySamplesSlideAlongTheBoundary) {
  const int n = 12;
  const TriMesh input = test::bumped(test::grid(n - 1, n - 1));
  const domain::SurfaceQuery q(input);
  Eigen::MatrixX3d p = test::positions(input);
  const int a = 5;  // bottom row
  const Eigen::RowVector3d target = p.row(a + 2) + 0.4 * (p.row(a + 3) - p.row(a + 2));
  p.row(a) = target;
  ResampleResult s = samples_of(input, q, p);
  RepairReport rep;
  repair_folds(input, q, input.faces, RepairOptions{}, &s, &rep);
  ASSERT_GT(rep.bad_faces_before, 0);
  EXPECT_EQ(rep.bad_faces_after, 0) << rep.brief();
  EXPECT_EQ(rep.crossings_after, 0) << rep.brief();
  const Eigen::RowVector3d moved = s.positions.row(a);
  EXPECT_NE(moved, target);
  // On the bottom boundary edge chain (y of the row), between the neighbours' x.
  EXPECT_NEAR(moved.y(), p(a - 1, 1), 1e-12);
  EXPECT_GT(moved.x(), p(a - 1, 0));
  EXPECT_LT(moved.x(), p(a + 1, 0));
}

TEST(Repair, CleanSamplesStayAndBadArgumentsThrow) {
  const TriMesh input = test::bumped(test::grid(5, 5));
  const domain::SurfaceQuery q(input);
  ResampleResult s = samples_of(input, q, test::positions(input));
  const Eigen::MatrixX3d p = s.positions;
  RepairReport rep;
  repair_folds(input, q, input.faces, RepairOptions{}, &s, &rep);
  EXPECT_EQ(rep.bad_faces_before, 0);
  EXPECT_EQ(rep.num_repaired, 0);
  EXPECT_EQ(s.positions, p);
  RepairOptions bad;
  bad.iterations = -1;
  EXPECT_THROW(repair_folds(input, q, input.faces, bad, &s), InvalidOptions);
  std::vector<domain::Face> out_of_range = input.faces;
  out_of_range[0][0] = 1000;
  EXPECT_THROW(repair_folds(input, q, out_of_range, RepairOptions{}, &s), InvalidInput);
}

}  // namespace
}  // namespace semireg::multires
