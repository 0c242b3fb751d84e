#include "semireg/multires/frames.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace semireg::multires {
namespace {

constexpr double kTol = 1e-12;

void expect_orthonormal_right_handed(const Frame& f) {
  EXPECT_NEAR(f.tangent.norm(), 1.0, kTol);
  EXPECT_NEAR(f.bitangent.norm(), 1.0, kTol);
  EXPECT_NEAR(f.normal.norm(), 1.0, kTol);
  EXPECT_NEAR(f.tangent.dot(f.bitangent), 0.0, kTol);
  EXPECT_NEAR(f.tangent.dot(f.normal), 0.0, kTol);
  EXPECT_NEAR(f.tangent.cross(f.bitangent).dot(f.normal), 1.0, kTol);
}

TEST(Frames, local_world_round_trip) {
  Frame f = make_frame(Vec3(0.3, -0.2, 0.9), Vec3(1.0, 0.5, 0.0));
  expect_orthonormal_right_handed(f);
  Vec3 v(0.7, -1.3, 2.5);
  EXPECT_NEAR((f.to_world(f.to_local(v)) - v).norm(), 0.0, kTol);
  EXPECT_NEAR(f.to_local(f.normal).z(), 1.0, kTol);
}

TEST(Frames, rotate_with_their_inputs) {
  Vec3 n(0.1, 0.2, 0.97), r(1.0, 0.0, 0.1);
  Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Frame f = make_frame(n, r), g = make_frame(R * n, R * r);
  Vec3 local(0.4, -0.6, 0.2);
  EXPECT_NEAR((R * f.to_world(local) - g.to_world(local)).norm(), 0.0, kTol);
}

TEST(Frames, degenerate_inputs_still_give_a_frame) {
  expect_orthonormal_right_handed(make_frame(Vec3::Zero(), Vec3::UnitX()));
  expect_orthonormal_right_handed(make_frame(Vec3::UnitX(), Vec3::UnitX() * 3.0));
  expect_orthonormal_right_handed(make_frame(Vec3(0, 0, 2), Vec3::Zero()));
}

}  // namespace
}  // namespace semireg::multires
