// Creases end to end (issue 12): a `--domain simplify` base tagged from the input's dihedral
// angles (tag_base_creases), converted and measured on the finest limit surface. cube.off in
// the default run; fandisk (near-edge vs smooth error, creases on and off) labelled slow.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/compare.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/multires/convert.hpp"
#include "semireg/multires/crease_tags.hpp"
#include "support/paths.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;

struct Conversion {
  double hausdorff_percent = 0;
  Hierarchy hierarchy;
};

Conversion convert_simplified(const TriMesh& input, int levels, double crease_angle) {
  ConvertOptions o;
  o.num_levels = levels;
  o.domain = BaseDomain::simplify;
  o.base_crease_angle = crease_angle;
  o.creases.enabled = false;  // the interim --tag-base-creases path alone, not the domain's tags
  o.level_errors = LevelErrors::finest;
  o.measure_quality = false;
  ConvertReport rep;
  Conversion r;
  r.hierarchy = convert(input, o, &rep).hierarchy;
  r.hausdorff_percent = 100.0 * rep.levels.back().limit.hausdorff / rep.diagonal;
  return r;
}

[[maybe_unused]] TriMesh limit_of(const Hierarchy& h) { return h.limit_mesh(); }

#ifndef SEMIREG_CREASES_SLOW
TEST(ConvertCreases, cube_limit_is_the_cube_with_creases_and_rounded_without) {
  const TriMesh cube = domain::load_mesh(test::mesh_path("cube.off"));
  const Conversion on = convert_simplified(cube, 5, 40.0);
  const Conversion off = convert_simplified(cube, 5, 0.0);
  std::printf(
      "cube.off L=5 finest limit Hausdorff: creases %.5f %%, none %.3f %% of the diagonal\n",
      on.hausdorff_percent, off.hausdorff_percent);
  EXPECT_EQ(on.hierarchy.base.creases.size(), 12u);  // the cube's edges, not the diagonals
  EXPECT_EQ(on.hierarchy.base.corners.size(), 8u);
  EXPECT_EQ(int(on.hierarchy.refiner->creases(4).size()), 12 << 4);
  EXPECT_LE(on.hausdorff_percent, 0.01);  // issue 12: within 0.01 % of the diagonal
  EXPECT_GT(off.hausdorff_percent, 1.0);  // Loop without tags rounds the box off
  EXPECT_TRUE(off.hierarchy.base.creases.empty());
}
#endif

// Input faces touching an edge sharper than 40 degrees ("near") and the others ("smooth"), each
// measured from its own area samples to the finest limit surface (mean and max, % of diagonal).
struct NearSmooth {
  double near_mean = 0, near_max = 0, smooth_mean = 0, smooth_max = 0, hausdorff = 0;
};

[[maybe_unused]] NearSmooth near_vs_smooth(const TriMesh& input, const TriMesh& limit) {
  std::set<int> sharp_vertices;
  for (const auto& e : sharp_edges(input, 40.0)) sharp_vertices.insert({e.v0, e.v1});
  std::set<std::pair<int, int>> sharp;
  for (const auto& e : sharp_edges(input, 40.0)) sharp.insert(std::minmax(e.v0, e.v1));
  TriMesh near, smooth;
  near.positions = smooth.positions = input.positions;
  for (const auto& f : input.faces) {
    bool touches = false;
    for (int k = 0; k < 3; ++k) touches |= sharp.count(std::minmax(f[k], f[(k + 1) % 3])) > 0;
    (touches ? near : smooth).faces.push_back(f);
  }
  const double diag = domain::bbox_diagonal(input);
  NearSmooth r;
  const auto n = domain::compare_meshes(limit, near), s = domain::compare_meshes(limit, smooth);
  r.near_mean = 100 * n.test_to_reference.mean / diag;
  r.near_max = 100 * n.test_to_reference.max / diag;
  r.smooth_mean = 100 * s.test_to_reference.mean / diag;
  r.smooth_max = 100 * s.test_to_reference.max / diag;
  r.hausdorff = 100 * domain::compare_meshes(input, limit).hausdorff / diag;
  return r;
}

#ifndef SEMIREG_CREASES_SLOW
// Issue 12 on the default (decomposition) base: every sharp edge of fandisk on a base crease
// (since the snaps' folded face is flipped away) brings its finest limit within 0.2 % of the
// input and the near-edge error within 2x the smooth parts'. Measured 0.180 % and 1.14x (main
// with the 52 uncovered edges: 0.794 % and 3.7x; bench/near_edge.py). Metro's own, denser
// sampling read 0.239 % there: a fold of the limit beside input vertex 1450, where the crease
// turns by 90 deg as a dangling curve leaves, and had no corner; with the corner 0.188 %.
TEST(ConvertCreases, fandisk_decomposition_base_is_close_near_its_edges) {
  const TriMesh input = domain::load_mesh(test::mesh_path("fandisk.off"));
  ConvertOptions o;
  o.num_levels = 5;
  o.level_errors = LevelErrors::finest;
  o.measure_quality = false;
  ConvertReport rep;
  const Hierarchy h = convert(input, o, &rep).hierarchy;
  const NearSmooth m = near_vs_smooth(input, limit_of(h));
  std::printf(
      "fandisk.off decomposition L=5: Hausdorff %.4f %% (report %.4f %%), near mean %.5f, "
      "smooth mean %.5f\n",
      m.hausdorff, 100.0 * rep.levels.back().limit.hausdorff / rep.diagonal, m.near_mean,
      m.smooth_mean);
  // The report's finest limit Hausdorff (the measure, 0.151 %) and Metro of the input
  // against limit_mesh() (10 samples per face, both directions: 0.188 %).
  EXPECT_LE(100.0 * rep.levels.back().limit.hausdorff / rep.diagonal, 0.2);
  EXPECT_LE(m.hausdorff, 0.2);
  EXPECT_LE(m.near_mean, 2.0 * m.smooth_mean);
}
#endif

#ifdef SEMIREG_CREASES_SLOW
TEST(ConvertCreases, fandisk_near_edge_and_smooth_error_with_and_without_creases) {
  const TriMesh input = domain::load_mesh(test::mesh_path("fandisk.off"));
  std::printf("fandisk.off, --domain simplify, L=5, finest limit, %% of the diagonal\n");
  std::printf(
      "| creases | base creases | corners | near mean | near max | smooth mean | "
      "smooth max | Hausdorff |\n|---|---|---|---|---|---|---|---|\n");
  NearSmooth res[2];
  for (int on = 1; on >= 0; --on) {
    const Conversion r = convert_simplified(input, 5, on ? 40.0 : 0.0);
    const NearSmooth m = near_vs_smooth(input, limit_of(r.hierarchy));
    res[on] = m;
    std::printf("| %s | %zu | %zu | %.4f | %.4f | %.4f | %.4f | %.4f |\n", on ? "40 deg" : "off",
                r.hierarchy.base.creases.size(), r.hierarchy.base.corners.size(), m.near_mean,
                m.near_max, m.smooth_mean, m.smooth_max, m.hausdorff);
  }
  // The tags must help where they act: closer near the sharp edges than without them.
  EXPECT_LT(res[1].near_mean, res[0].near_mean);
}
#endif

#ifndef SEMIREG_CREASES_SLOW
// Two base crease vertices nearest to one junction were both placed on it by the path placement
// of the crease samples: one pair of coincident finest vertices on u.off and mpi_triang.off (and
// 2 on anchor.off), whose welded finest level loses a handle (the catalog weld sweep).
TEST(ConvertCreases, crease_samples_never_share_a_position) {
  for (const char* name : {"u.off", "mpi_triang.off"}) {
    const TriMesh input = domain::load_mesh(test::mesh_path(name));
    ConvertOptions o;
    o.num_levels = 5;
    o.level_errors = LevelErrors::finest;
    ConvertReport rep;
    const Hierarchy h = convert(input, o, &rep).hierarchy;
    EXPECT_FALSE(h.base.creases.empty()) << name;
    EXPECT_EQ(domain::measure_mesh_quality(h.level_mesh(h.num_levels - 1)).coincident_vertices, 0)
        << name;
  }
}
#endif

}  // namespace
}  // namespace semireg::multires
