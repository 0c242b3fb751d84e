// Stage 2 (paper §3.1): parameterize, bijectivity check, fallback, distortion measures.
#include "semireg/domain/decompose/parameterize.hpp"

#include <gtest/gtest.h>

#include "param_fixtures.hpp"
#include "semireg/domain/core/error.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

constexpr double kStretchTol = 1e-9;  // stretch of exactly known maps
constexpr double kUvTol = 1e-12;

void expect_unit_square(const Parameterization& p) {
  Vec2 lo = p.uv[0], hi = p.uv[0];
  for (const Vec2& q : p.uv) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  EXPECT_NEAR(lo.x(), 0.0, kUvTol);
  EXPECT_NEAR(lo.y(), 0.0, kUvTol);
  EXPECT_NEAR(std::max(hi.x(), hi.y()), 1.0, kUvTol);
  EXPECT_NEAR((hi - p.extent).norm(), 0.0, kUvTol);
}

class MushroomParam : public ::testing::TestWithParam<ParamMethod> {};

TEST_P(MushroomParam, bijective_normalised_and_measured) {
  static const CutMesh cut = cut_to_disk(test::read_off_mesh("mushroom.off"));
  ParameterizeOptions o;
  o.method = GetParam();
  ParameterizeReport r;
  const Parameterization p = parameterize(cut, o, &r);
  SCOPED_TRACE(to_string(o.method));
  ASSERT_EQ(p.uv.size(), cut.mesh.positions.size());
  expect_unit_square(p);
  const Distortion d = measure_distortion(cut.mesh, p.uv, cut.boundary);
  EXPECT_TRUE(d.bijective());
  EXPECT_EQ(d.num_flipped, 0);
  if (is_fixed_boundary(o.method)) {
    EXPECT_EQ(r.num_flipped, 0);  // a convex border never flips
    EXPECT_FALSE(r.fell_back);
    EXPECT_EQ(r.method_used, o.method);
  }
  EXPECT_GE(r.stretch_l2, 1.0 - 1e-9);
  EXPECT_GE(r.stretch_linf, r.stretch_l2 - 1e-9);
  EXPECT_GE(r.area_distortion, 1.0);
  EXPECT_LT(r.stretch_l2, 10.0);
  EXPECT_NEAR(r.stretch_l2, d.stretch_l2, 1e-12);
  EXPECT_FALSE(r.brief().empty());
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, MushroomParam,
    ::testing::Values(ParamMethod::tutte_square, ParamMethod::mean_value_circle,
                      ParamMethod::discrete_conformal, ParamMethod::lscm, ParamMethod::arap),
    [](const ::testing::TestParamInfo<ParamMethod>& method) { return to_string(method.param); });

TEST(Parameterize, free_boundary_reproduces_a_flat_grid) {
  // LSCM of a flat mesh is a similarity: stretch 1, area distortion 1.
  const CutMesh cut = cut_to_disk(test::grid(10, 5, {0, 2.0, 0, 1.0}));
  ParameterizeOptions o;
  o.method = ParamMethod::lscm;
  ParameterizeReport r;
  const Parameterization p = parameterize(cut, o, &r);
  EXPECT_FALSE(r.fell_back);
  EXPECT_NEAR(r.stretch_l2, 1.0, 1e-6);
  EXPECT_NEAR(r.stretch_linf, 1.0, 1e-6);
  EXPECT_NEAR(r.area_distortion, 1.0, 1e-6);
  // a similarity (LSCM may rotate): the sides keep their 2:1 ratio
  const double bottom = (p.uv[10] - p.uv[0]).norm(), left = (p.uv[5 * 11] - p.uv[0]).norm();
  EXPECT_NEAR(bottom / left, 2.0, 1e-6);
}

TEST(Distortion, identity_and_scaling_are_isometric) {
  const TriMesh grid = test::grid(7, 3, {0, 3.0, 0, 1.0});
  std::vector<Vec2> uv;
  for (const Vec3& q : grid.positions) uv.emplace_back(0.1 * q.x(), 0.1 * q.y());
  const Distortion d = measure_distortion(grid, uv);
  EXPECT_NEAR(d.stretch_l2, 1.0, kStretchTol);
  EXPECT_NEAR(d.stretch_linf, 1.0, kStretchTol);
  EXPECT_NEAR(d.area_distortion, 1.0, kStretchTol);
  EXPECT_TRUE(d.bijective());
}

TEST(Distortion, anisotropic_scaling_has_the_known_stretch) {
  // uv = (x, y/2): singular values of d(3D)/d(uv) are 1 and 2, uv/3D area ratio 1/2, so
  // L2 = sqrt((1 + 4) / 2) * sqrt(1/2) = sqrt(5)/2 and Linf = 2 * sqrt(1/2); areas stay uniform.
  const TriMesh grid = test::grid(4, 4);
  std::vector<Vec2> uv;
  for (const Vec3& q : grid.positions) uv.emplace_back(q.x(), 0.5 * q.y());
  const Distortion d = measure_distortion(grid, uv);
  EXPECT_NEAR(d.stretch_l2, std::sqrt(5.0) / 2.0, kStretchTol);
  EXPECT_NEAR(d.stretch_linf, std::sqrt(2.0), kStretchTol);
  EXPECT_NEAR(d.area_distortion, 1.0, kStretchTol);
}

TEST(Distortion, counts_flips_degenerate_faces_and_boundary_crossings) {
  const TriMesh grid = test::grid(4, 4);
  std::vector<Vec2> uv;
  for (const Vec3& q : grid.positions) uv.emplace_back(q.x(), q.y());
  std::vector<Vec2> flipped = uv;
  flipped[6] = Vec2(0.6, 0.6);  // interior vertex (1,1) pushed over its neighbours
  const Distortion f = measure_distortion(grid, flipped);
  EXPECT_GT(f.num_flipped, 0);
  EXPECT_FALSE(f.bijective());
  std::vector<Vec2> flat = uv;
  flat[6] = flat[5];  // edge 5-6 collapsed: its two faces have zero area
  EXPECT_GT(measure_distortion(grid, flat).num_degenerate, 0);
  const std::vector<int> bowtie = {0, 1, 2, 3};
  std::vector<Vec2> b = {Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)};
  TriMesh quad;
  quad.positions.assign(4, Vec3::Zero());
  EXPECT_FALSE(measure_distortion(quad, b, bowtie).boundary_simple);
  std::vector<Vec2> sq = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  EXPECT_TRUE(measure_distortion(quad, sq, bowtie).boundary_simple);
}

TEST(Parameterize, flipping_method_falls_back_to_a_fixed_boundary) {
  // LSCM flips about a thousand triangles of lion-head (docs/parameterization.md).
  const CutMesh cut = cut_to_disk(test::read_off_mesh("lion-head.off"));
  ParameterizeOptions o;
  o.method = ParamMethod::lscm;
  ParameterizeReport r;
  const Parameterization p = parameterize(cut, o, &r);
  EXPECT_GT(r.num_flipped, 0);
  EXPECT_TRUE(r.fell_back);
  EXPECT_EQ(r.method_used, ParamMethod::mean_value_circle);
  EXPECT_EQ(p.method, ParamMethod::mean_value_circle);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("fell back"), std::string::npos);
  EXPECT_TRUE(measure_distortion(cut.mesh, p.uv, cut.boundary).bijective());
  o.allow_fallback = false;
  EXPECT_THROW(parameterize(cut, o), SolverFailure);
}

TEST(Parameterize, rejects_a_non_disk_and_bad_options) {
  CutMesh broken = cut_to_disk(test::grid(3, 3));
  broken.boundary.pop_back();
  EXPECT_THROW(parameterize(broken), InvalidInput);
  ParameterizeOptions o;
  EXPECT_NO_THROW(o.validate());
  o.fallback_method = ParamMethod::lscm;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.arap_iterations = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_EQ(parse_param_method("abf"), ParamMethod::abf);
  EXPECT_THROW(parse_param_method("abf++"), InvalidOptions);
  for (const std::string& name : param_method_names())
    EXPECT_EQ(to_string(parse_param_method(name)), name);
}

}  // namespace
}  // namespace semireg::domain
