// ABF++ (issue 5, item 3): angle optimisation + angle-to-uv reconstruction on disks.
#include "semireg/domain/decompose/abf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/cut_graph.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

constexpr double kIsometricTol = 1e-6;  // stretch / area distortion of a flat grid
constexpr double kAngleTolDeg = 1e-6;   // angle error of a flat grid

CutMesh disk_of(const TriMesh& m) { return cut_along_edges(m, {}); }

TEST(Abf, FlatGridIsIsometric) {
  set_progress_enabled(false);
  const TriMesh grid = test::grid(10, 10);
  AbfReport rep;
  const Parameterization p = parameterize_abf(disk_of(grid), {}, &rep);
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(rep.iterations, 0);  // the 3D angles already satisfy every constraint
  EXPECT_EQ(rep.num_flipped, 0);
  EXPECT_EQ(rep.num_degenerate, 0);
  EXPECT_NEAR(rep.stretch_l2, 1.0, kIsometricTol);
  EXPECT_NEAR(rep.stretch_linf, 1.0, kIsometricTol);
  EXPECT_NEAR(rep.area_distortion, 1.0, kIsometricTol);
  EXPECT_LT(rep.max_angle_error_deg, kAngleTolDeg);
  // Normalised to the unit square: the grid is square, so both extents are 1.
  EXPECT_NEAR(p.extent.x(), 1.0, 1e-9);
  EXPECT_NEAR(p.extent.y(), 1.0, 1e-9);
  // Isometric up to one scale (the map may be rotated, which changes the normalisation).
  const double scale = (p.uv[1] - p.uv[0]).norm() / (grid.positions[1] - grid.positions[0]).norm();
  for (const Face& t : grid.faces)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR((p.uv[t[(k + 1) % 3]] - p.uv[t[k]]).norm(),
                  scale * (grid.positions[t[(k + 1) % 3]] - grid.positions[t[k]]).norm(), 1e-9);
}

TEST(Abf, CurvedDiskConvergesWithoutFlips) {
  TriMesh m = test::grid(16, 16);
  for (Vec3& q : m.positions)
    q.z() = 0.8 * ((q.x() - 0.5) * (q.x() - 0.5) - 0.6 * (q.y() - 0.5) * (q.y() - 0.5));
  AbfReport rep;
  AbfOptions opt;
  const Parameterization p = parameterize_abf(disk_of(m), opt, &rep);
  EXPECT_TRUE(rep.converged) << rep.brief();
  EXPECT_GT(rep.iterations, 0);
  EXPECT_LT(rep.final_residual, opt.tolerance);
  EXPECT_GT(rep.initial_residual, opt.tolerance);
  EXPECT_EQ(rep.num_flipped, 0);
  EXPECT_EQ(rep.num_degenerate, 0);
  EXPECT_TRUE(rep.boundary_simple);
  // Consistent angles reconstruct exactly: the least-squares residual vanishes.
  EXPECT_LT(rep.reconstruction_rms, 1e-8);
  EXPECT_LT(rep.mean_angle_error_deg, 2.0);
  const auto [mean, worst] = angle_error_deg(m, p.uv);
  EXPECT_DOUBLE_EQ(mean, rep.mean_angle_error_deg);
  EXPECT_DOUBLE_EQ(worst, rep.max_angle_error_deg);
  for (const Vec2& q : p.uv) {
    EXPECT_GE(q.minCoeff(), -1e-12);
    EXPECT_LE(q.maxCoeff(), 1.0 + 1e-12);
  }
}

TEST(Abf, AngleSumsHoldAtTheSolution) {
  // On the flattened map every interior vertex's uv angles sum to 2 pi (no folds, no cones).
  TriMesh m = test::grid(12, 12);
  for (Vec3& q : m.positions) q.z() = 0.3 * std::sin(3 * q.x()) * std::cos(2 * q.y());
  const CutMesh cut = disk_of(m);
  const Parameterization p = parameterize_abf(cut, {});
  std::vector<double> sum(m.num_vertices(), 0.0);
  std::vector<char> boundary(m.num_vertices(), 0);
  for (int v : cut.boundary) boundary[v] = 1;
  for (const Face& t : m.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = p.uv[t[(k + 1) % 3]] - p.uv[t[k]], b = p.uv[t[(k + 2) % 3]] - p.uv[t[k]];
      sum[t[k]] += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    }
  for (int v = 0; v < m.num_vertices(); ++v)
    if (!boundary[v]) {
      EXPECT_NEAR(sum[v], 2 * M_PI, 1e-9) << "vertex " << v;
    }
}

TEST(Abf, RejectsBadOptionsAndNonDisks) {
  AbfOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad = {};
  bad.tolerance = 0;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  bad = {};
  bad.min_angle_deg = 20;
  EXPECT_THROW(bad.validate(), InvalidOptions);
  EXPECT_NO_THROW(AbfOptions{}.validate());
  CutMesh broken = disk_of(test::grid(3, 3, {0, 3, 0, 3}));
  broken.boundary.pop_back();
  EXPECT_THROW(parameterize_abf(broken), InvalidInput);
}

// Disk-like real meshes: ABF++ must not flip a triangle.
class AbfRealMeshes : public ::testing::TestWithParam<const char*> {};

TEST_P(AbfRealMeshes, NoFlippedTriangles) {
  set_progress_enabled(false);
  const TriMesh mesh = load_mesh(test::mesh_path(GetParam()));
  const CutMesh cut = cut_along_edges(mesh, compute_cut_graph(mesh));
  AbfReport rep;
  parameterize_abf(cut, {}, &rep);
  std::printf("[abf] %-14s F %6d  %s\n", GetParam(), mesh.num_faces(), rep.brief().c_str());
  EXPECT_TRUE(rep.converged) << rep.brief();
  EXPECT_EQ(rep.num_flipped, 0);
  EXPECT_EQ(rep.num_degenerate, 0);
  EXPECT_TRUE(rep.boundary_simple);
}

INSTANTIATE_TEST_SUITE_P(Issue5, AbfRealMeshes,
                         ::testing::Values("mushroom.off", "head.off", "fandisk.off"));

}  // namespace
}  // namespace semireg::domain
