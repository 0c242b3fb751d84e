// libmultires edit.hpp: the checks and exactness behind `semireg edit` (the tool test covers the
// command line; these the library contracts).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "semireg/domain/core/error.hpp"
#include "semireg/multires/edit.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

Hierarchy sample(int nu = 6, int nv = 5, double noise = 0.02) {
  domain::TriMesh base = test::torus(nu, nv, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(base, LoopOptions{3});
  Eigen::MatrixX3d finest = r->refine_to(0, 2, test::positions(base));
  for (Eigen::Index i = 0; i < finest.rows(); ++i)
    for (int k = 0; k < 3; ++k) finest(i, k) += noise * std::cos(2.3 * double(i) + k);
  return build_hierarchy_from_samples(r, base, finest);
}

TEST(Edit, level_control_from_mesh_returns_the_positions_and_names_the_first_mismatch) {
  const Hierarchy h = sample();
  domain::TriMesh m = h.level_mesh(1);
  EXPECT_EQ(level_control_from_mesh(h, 1, m, "m.obj"), h.control[1]);
  m.faces[5] = {m.faces[5][0], m.faces[5][2], m.faces[5][1]};
  try {
    level_control_from_mesh(h, 1, m, "m.obj");
    FAIL() << "a flipped face was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("m.obj: face 5 "), std::string::npos) << e.what();
  }
  m = h.level_mesh(1);
  m.faces.pop_back();
  EXPECT_THROW(level_control_from_mesh(h, 1, m, "m.obj"), InvalidInput);
  m = h.level_mesh(1);
  m.positions[3].x() = std::nan("");
  EXPECT_THROW(level_control_from_mesh(h, 1, m, "m.obj"), InvalidInput);
  EXPECT_THROW(level_control_from_mesh(h, 3, h.level_mesh(2), "m.obj"), InvalidOptions);
}

TEST(Edit, a_similarity_moves_every_level_and_details_scale_with_it) {
  Hierarchy h = sample();
  const Hierarchy before = h;
  Similarity s;
  s.scale = 0.37;
  s.rotation = axis_rotation(Eigen::Vector3d(0.2, -1, 0.4), 123.0);
  s.translation = Eigen::Vector3d(-4, 5, 0.5);
  transform_hierarchy(&h, s);
  for (int j = 0; j < h.num_levels; ++j) {
    Eigen::MatrixX3d expect =
        (s.scale * before.control[size_t(j)] * s.rotation.transpose()).rowwise() +
        s.translation.transpose();
    EXPECT_LE((h.control[size_t(j)] - expect).cwiseAbs().maxCoeff(), 1e-12) << "level " << j;
  }
  EXPECT_LE((h.details[2] - s.scale * before.details[2]).cwiseAbs().maxCoeff(), 1e-15);
  // Composition: b after a is one motion.
  Similarity a, b;
  a.rotation = axis_rotation(Eigen::Vector3d::UnitX(), 30);
  a.translation = Eigen::Vector3d(1, 0, 0);
  b.scale = 2;
  b.rotation = axis_rotation(Eigen::Vector3d::UnitZ(), -45);
  const Eigen::Vector3d x(0.3, 0.7, -1.1);
  EXPECT_LE((b.after(a).apply(x) - b.apply(a.apply(x))).norm(), 1e-14);
}

TEST(Edit, a_4x4_matrix_gives_its_similarity_and_refuses_shears_mirrors_and_projections) {
  Similarity s;
  s.scale = 1.7;
  s.rotation = axis_rotation(Eigen::Vector3d(1, -2, 0.5), 71.0);
  s.translation = Eigen::Vector3d(3, -1, 2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = s.scale * s.rotation;
  m.topRightCorner<3, 1>() = s.translation;
  const Similarity back = similarity_from_matrix(m, "m.txt");
  EXPECT_NEAR(back.scale, s.scale, 1e-14);
  EXPECT_LE((back.rotation - s.rotation).norm(), 1e-14);
  EXPECT_LE((back.translation - s.translation).norm(), 1e-14);
  Eigen::Matrix4d shear = m;
  shear(0, 1) += 0.1;
  EXPECT_THROW(similarity_from_matrix(shear, "m.txt"), InvalidOptions);
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(2, 2) = -1;
  EXPECT_THROW(similarity_from_matrix(mirror, "m.txt"), InvalidOptions);
  Eigen::Matrix4d stretch = Eigen::Matrix4d::Identity();
  stretch(0, 0) = 2;
  EXPECT_THROW(similarity_from_matrix(stretch, "m.txt"), InvalidOptions);
  Eigen::Matrix4d projective = m;
  projective(3, 0) = 0.01;
  EXPECT_THROW(similarity_from_matrix(projective, "m.txt"), InvalidOptions);
  EXPECT_THROW(similarity_from_matrix(Eigen::Matrix4d::Zero(), "m.txt"), InvalidOptions);
}

TEST(Edit, similarity_validate_refuses_reflections_and_bad_scales) {
  Similarity s;
  s.scale = 0;
  EXPECT_THROW(s.validate(), InvalidOptions);
  s.scale = 1;
  s.rotation = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_THROW(s.validate(), InvalidOptions);
  s.rotation = 1.5 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(s.validate(), InvalidOptions);
  EXPECT_THROW(axis_rotation(Eigen::Vector3d::Zero(), 10), InvalidOptions);
  s.rotation = axis_rotation(Eigen::Vector3d(1, 2, 3), 77);
  EXPECT_NO_THROW(s.validate());
}

TEST(Edit, scale_details_and_transfer_check_their_levels) {
  Hierarchy h = sample();
  const Hierarchy before = h;
  scale_details(&h, 1, 2.0);
  EXPECT_EQ(h.details[1], 2.0 * before.details[1]);
  EXPECT_EQ(h.details[2], before.details[2]);
  EXPECT_NE(h.finest(), before.finest());
  EXPECT_THROW(scale_details(&h, 0, 2.0), InvalidOptions);
  EXPECT_THROW(scale_details(&h, 3, 2.0), InvalidOptions);
  EXPECT_THROW(scale_details(&h, -1, std::nan("")), InvalidOptions);

  const Hierarchy other = sample(6, 5, 0.05);
  transfer_details(&h, other, 2, 2, "other.smr");
  EXPECT_EQ(h.details[2], other.details[2]);
  EXPECT_EQ(h.details[1], 2.0 * before.details[1]);
  EXPECT_THROW(transfer_details(&h, other, 0, 2, "other.smr"), InvalidOptions);
  EXPECT_THROW(transfer_details(&h, sample(5, 6), 1, 2, "far.smr"), InvalidInput);
  EXPECT_THROW(transfer_details(&h, sample(4, 4), 1, 2, "small.smr"), InvalidInput);
}

}  // namespace
}  // namespace semireg::multires
