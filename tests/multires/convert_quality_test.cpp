// Issue 4's quality check of the conversion (label slow): bunny00.off, L = 6, a QEM base of 262
// faces; samples on the surface, mean distance and Hausdorff bounds, colour transfer.
#include "semireg/multires/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "semireg/domain/surface_query.hpp"
#include "semireg/domain/validate.hpp"
#include "support/paths.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;
using domain::Vec3;

constexpr double kOnSurface = 1e-6;          // samples vs input, relative to the diagonal
constexpr double kMeanPercent = 0.0015;      // the paper's bound, % of the diagonal
constexpr double kHausdorffPercent = 0.5;    // issue 4
constexpr double kColorTolerance = 1e-4;     // float colours

bool is_fallback(SampleKind k) {
  return k == SampleKind::kPlaneFallback || k == SampleKind::kClosestFallback;
}

// Issue 4's quality check: bunny00, L = 6, QEM base of 262 faces.
class BunnyQuality : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    input_ = new TriMesh(domain::load_mesh(test::mesh_path("bunny00.off")));
    // Colours from the normals, for the colour-transfer check.
    std::vector<Vec3> n = domain::vertex_normals(*input_);
    for (const Vec3& v : n)
      input_->colors.push_back({static_cast<float>(0.5 * (v.x() + 1)), static_cast<float>(0.5 * (v.y() + 1)),
                                static_cast<float>(0.5 * (v.z() + 1))});
    ConvertOptions o;
    o.num_levels = 6;
    o.domain = BaseDomain::simplify;
    o.base_faces = 262;
    o.error_samples = 200000;
    report_ = new ConvertReport;
    result_ = new ConvertResult(convert(*input_, o, report_));
  }
  static void TearDownTestSuite() {
    delete input_;
    delete report_;
    delete result_;
  }
  static TriMesh* input_;
  static ConvertReport* report_;
  static ConvertResult* result_;
};
TriMesh* BunnyQuality::input_ = nullptr;
ConvertReport* BunnyQuality::report_ = nullptr;
ConvertResult* BunnyQuality::result_ = nullptr;

TEST_F(BunnyQuality, SamplesOnTheSurface) {
  EXPECT_LE(report_->base_faces, 262);
  EXPECT_GE(report_->base_faces, 260);
  EXPECT_EQ(result_->hierarchy.finest().rows(), report_->resample.num_samples);
  domain::SurfaceQuery q(*input_);
  const Eigen::MatrixX3d& fin = result_->hierarchy.finest();
  double worst = 0.0;
  int fallbacks = 0;
  for (Eigen::Index i = 0; i < fin.rows(); ++i) {
    if (is_fallback(result_->samples.kinds[static_cast<size_t>(i)])) {
      ++fallbacks;
      continue;
    }
    worst = std::max(worst, q.closest_point(fin.row(i).transpose()).distance);
  }
  EXPECT_EQ(fallbacks, report_->resample.num_fallbacks());
  EXPECT_LE(worst / report_->diagonal, kOnSurface);
  std::cout << report_->resample.brief() << "\n";
}

TEST_F(BunnyQuality, MeanDistanceAndHausdorff) {
  const double diag = report_->diagonal;
  const LevelError& fin = report_->finest_control;  // the remesh: the finest control mesh
  std::cout << "finest control mesh: mean remesh->input " << 100 * fin.mean_to_input / diag
            << " %, Hausdorff " << 100 * fin.hausdorff / diag << " %\n";
  const LevelError& lim = report_->levels.back().limit;
  std::cout << "finest limit surface: mean remesh->input " << 100 * lim.mean_to_input / diag
            << " %, Hausdorff " << 100 * lim.hausdorff / diag << " %\n";
  EXPECT_LT(100 * fin.mean_to_input / diag, kMeanPercent);
  EXPECT_LT(100 * fin.hausdorff / diag, kHausdorffPercent);
}

TEST_F(BunnyQuality, ColoursMatchTheInputAtTheSamples) {
  const auto& colors = result_->hierarchy.colors;
  ASSERT_EQ(colors.size(), static_cast<size_t>(result_->hierarchy.finest().rows()));
  // Expected: barycentric interpolation of the input colours at the sample, computed here from
  // the face the sample lies on.
  const TriMesh& in = *input_;
  double worst = 0.0;
  for (size_t i = 0; i < colors.size(); ++i) {
    const int f = result_->samples.faces[i];
    ASSERT_GE(f, 0);
    const auto& t = in.faces[static_cast<size_t>(f)];
    const Vec3 p = result_->hierarchy.finest().row(static_cast<Eigen::Index>(i)).transpose();
    const Vec3 a = in.positions[t[0]], b = in.positions[t[1]], c = in.positions[t[2]];
    // Barycentric coordinates of p in triangle abc.
    const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
    const double den = d00 * d11 - d01 * d01;
    const double wb = (d11 * d20 - d01 * d21) / den, wc = (d00 * d21 - d01 * d20) / den, wa = 1 - wb - wc;
    for (int ch = 0; ch < 3; ++ch) {
      double e = wa * in.colors[t[0]][ch] + wb * in.colors[t[1]][ch] + wc * in.colors[t[2]][ch];
      worst = std::max(worst, std::abs(e - colors[i][ch]));
    }
  }
  EXPECT_LT(worst, kColorTolerance);
}

}  // namespace
}  // namespace semireg::multires
