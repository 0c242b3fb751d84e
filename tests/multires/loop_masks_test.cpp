// Loop's masks written out by hand, as an oracle independent of OpenSubdiv (issue 18 item 3):
// the differential test in loop_refiner_test.cpp compares LoopRefiner with OpenSubdiv set up the
// same way, so a rule wrong in both would pass there. Here every row of the first refinement
// step and every limit position of level 0 is compared with the textbook rule (Loop 1987, as
// OpenSubdiv documents it in sdc/loopScheme.h):
//   interior edge   3/8, 3/8 (ends), 1/8, 1/8 (opposite vertices)
//   interior vertex (1 - n b) v + b sum(neighbours),  b = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n
//                   (b = 1/16 at n = 6, 3/16 at n = 3)
//   boundary edge   1/2, 1/2;   boundary vertex 1/8, 3/4, 1/8 (boundary neighbours only)
//   corner (a boundary vertex of one face) pinned: weight 1
//   limit masks     interior: x = 1 / (n + 3 / (8 b)) per neighbour, 1 - n x for the vertex
//                   (1/12 and 1/2 at n = 6); boundary 1/6, 2/3, 1/6; corner 1.
#include "support/loop_masks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "semireg/multires/loop_refiner.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;
using Mask = test::LoopMask;
using test::Combinatorics;
using test::Edge;
using test::edge_mask;
using test::limit_mask;
using test::loop_beta;
using test::vertex_mask;

constexpr double kTol = 1e-14;

Mask row_of(const Eigen::SparseMatrix<double>& s, int r) {
  Mask m;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows(s);
  for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, r); it; ++it)
    if (it.value() != 0.0) m[static_cast<int>(it.col())] = it.value();
  return m;
}

bool same(const Mask& a, const Mask& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [k, w] : a) {
    auto it = b.find(k);
    if (it == b.end() || std::abs(it->second - w) > kTol) return false;
  }
  return true;
}

std::string show(const Mask& m) {
  std::string s;
  for (const auto& [k, w] : m) s += std::to_string(k) + ":" + std::to_string(w) + " ";
  return s;
}

Eigen::MatrixX3d random_points(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixX3d x(n, 3);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) x(i, c) = u(rng);
  return x;
}

Eigen::RowVector3d weigh(const Mask& m, const Eigen::MatrixX3d& x) {
  Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
  for (const auto& [k, w] : m) p += w * x.row(k);
  return p;
}

// Every row of the first step, and refine() itself, against the hand masks; every vertex's limit
// position at level 0 against the hand limit masks.
void expect_hand_masks(const TriMesh& base) {
  const Combinatorics c(base);
  LoopOptions o;
  o.num_levels = 2;
  const LoopRefiner r(base, o);
  const int nv = base.num_vertices();
  const Eigen::SparseMatrix<double>& s = r.step_matrix(0);
  ASSERT_EQ(s.rows(), nv + static_cast<int>(c.opposite.size()));
  ASSERT_EQ(s.cols(), nv);
  const Eigen::MatrixX3d x = random_points(nv);
  const Eigen::MatrixX3d fine = r.refine(0, x);
  ASSERT_EQ(fine.rows(), s.rows());
  for (int v = 0; v < nv; ++v) {
    const Mask want = vertex_mask(c, v);
    EXPECT_TRUE(same(row_of(s, v), want))
        << "vertex " << v << ": " << show(row_of(s, v)) << "want " << show(want);
    EXPECT_LT((fine.row(v) - weigh(want, x)).norm(), 1e-13) << "refine(), vertex " << v;
  }
  // Edge vertices come in OpenSubdiv's edge order, which this test does not assume: each row
  // must equal the hand mask of exactly one edge, and every edge must be matched once.
  std::map<Edge, int> matched;
  for (int row = nv; row < s.rows(); ++row) {
    const Mask got = row_of(s, row);
    int hits = 0;
    for (const auto& [e, opp] : c.opposite)
      if (same(got, edge_mask(c, e))) {
        ++hits;
        ++matched[e];
        EXPECT_LT((fine.row(row) - weigh(edge_mask(c, e), x)).norm(), 1e-13)
            << "refine(), row " << row;
      }
    EXPECT_EQ(hits, 1) << "edge-vertex row " << row << " (" << show(got) << ") matches " << hits
                       << " edge masks";
  }
  EXPECT_EQ(matched.size(), c.opposite.size());
  Eigen::MatrixX3d lim;
  r.limit_at(0, x, &lim, nullptr);
  for (int v = 0; v < nv; ++v)
    EXPECT_LT((lim.row(v) - weigh(limit_mask(c, v), x)).norm(), 1e-13) << "limit at vertex " << v;
}

TEST(LoopMasks, beta_has_the_textbook_values) {
  EXPECT_NEAR(loop_beta(6), 1.0 / 16, 1e-16);
  EXPECT_NEAR(loop_beta(3), 3.0 / 16, 1e-16);
  // and the regular limit mask 1/2, 1/12 x 6
  EXPECT_NEAR(1.0 / (6 + 3.0 / (8.0 * loop_beta(6))), 1.0 / 12, 1e-16);
}

// Valence 3, 4, 5: extraordinary interior vertices, closed meshes.
TEST(LoopMasks, tetrahedron_valence_3) { expect_hand_masks(test::tetrahedron()); }
TEST(LoopMasks, octahedron_valence_4) { expect_hand_masks(test::octahedron()); }
TEST(LoopMasks, icosahedron_valence_5) { expect_hand_masks(test::icosahedron()); }
// Regular interior vertices (valence 6), closed.
TEST(LoopMasks, torus_regular_interior) { expect_hand_masks(test::torus(6, 5, 2.0, 0.7)); }
// Regular interior vertices, boundary curve rule, and two pinned corners ((n-1, 0) and (0, n-1)
// have one face each).
TEST(LoopMasks, grid_boundary_and_corners) {
  const TriMesh g = test::bumped(test::grid(4, 4));
  const Combinatorics c(g);
  ASSERT_TRUE(c.corner(4));
  ASSERT_TRUE(c.corner(20));
  ASSERT_FALSE(c.on_boundary(12));
  ASSERT_EQ(c.neighbours[12].size(), 6u);
  expect_hand_masks(g);
}

}  // namespace
}  // namespace semireg::multires
