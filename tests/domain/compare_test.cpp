// The Metro distance: known answers (self, shifted plane, shifted sphere, shifted mushroom),
// determinism, sampling, options.
#include "semireg/domain/query/compare.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

// A minimal OFF reader (this test must not depend on the io stage): "OFF", counts, vertices,
// polygon faces fanned into triangles.
TriMesh read_off(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream text;
  std::string line;
  while (std::getline(in, line)) {
    auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    text << line << '\n';
  }
  std::string magic;
  int nv = 0, nf = 0, ne = 0;
  text >> magic >> nv >> nf >> ne;
  if (magic != "OFF") throw std::runtime_error(path + ": not a plain OFF file");
  TriMesh m;
  m.positions.resize(nv);
  for (Vec3& p : m.positions) text >> p.x() >> p.y() >> p.z();
  for (int f = 0; f < nf; ++f) {
    int n = 0;
    text >> n;
    std::vector<int> idx(n);
    for (int& i : idx) text >> i;
    std::getline(text, line);  // optional colour
    for (int k = 1; k + 1 < n; ++k) m.faces.push_back({idx[0], idx[k], idx[k + 1]});
  }
  if (!text) throw std::runtime_error(path + ": truncated");
  return m;
}

TriMesh translated(TriMesh m, const Vec3& t) {
  for (Vec3& p : m.positions) p += t;
  return m;
}

using test::icosphere;

class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override { set_progress_enabled(false); }
};

TEST_F(CompareTest, MeshAgainstItselfIsZero) {
  TriMesh sphere = icosphere(3, 2.0);
  CompareResult r = compare_meshes(sphere, sphere);
  // Samples are barycentric combinations on the very triangles queried: only rounding remains.
  const double tol = 1e-14 * r.diagonal;
  EXPECT_LT(r.hausdorff, tol);
  EXPECT_LT(r.reference_to_test.mean, tol);
  EXPECT_LT(r.test_to_reference.rms, tol);
  EXPECT_GT(r.psnr, 250.0);                            // +inf or a huge number: no error at all
  EXPECT_EQ(r.reference_to_test.num_samples, 200000);  // min_samples beats 10 x 1280 faces
  EXPECT_EQ(r.reference_to_test.num_vertices, sphere.num_vertices());
  EXPECT_NEAR(r.diagonal, 4.0 * std::sqrt(3.0), 0.1);  // bbox of a sphere of radius 2 (polyhedral)
}

TEST_F(CompareTest, PlanePatchMovedAlongItsNormal) {
  TriMesh plane = test::grid(30, 30);
  const double d = 0.0137;
  CompareResult r = compare_meshes(plane, translated(plane, Vec3(0, 0, d)));
  // Every sample projects inside the other patch: its distance is d up to rounding.
  constexpr double kTol = 1e-14;
  for (const OneSidedDistance* s : {&r.reference_to_test, &r.test_to_reference}) {
    EXPECT_NEAR(s->mean, d, kTol);
    EXPECT_NEAR(s->rms, d, kTol);
    EXPECT_NEAR(s->max, d, kTol);
  }
  EXPECT_NEAR(r.hausdorff, d, kTol);
  EXPECT_NEAR(r.rms, d, kTol);
  EXPECT_NEAR(r.psnr, 20 * std::log10(std::sqrt(2.0) / d), 1e-9);
}

TEST_F(CompareTest, SphereMovedByATenth) {
  const double radius = 10.0, shift = 0.1;
  TriMesh sphere = icosphere(6, radius);  // 81,920 faces, edge ~0.16
  CompareOptions opt;
  opt.samples_per_face = 4;  // 327,680 samples per side
  CompareResult r = compare_meshes(sphere, translated(sphere, Vec3(shift, 0, 0)), opt);

  // Exact values for two round spheres: d(theta) = |sqrt(r^2 + s^2 - 2 r s cos) - r| over the
  // uniform sphere (cos uniform in [-1, 1]), by the midpoint rule.
  double mean_exact = 0, ms_exact = 0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    double c = -1.0 + 2.0 * (i + 0.5) / steps;
    double dist =
        std::abs(std::sqrt(radius * radius + shift * shift - 2 * radius * shift * c) - radius);
    mean_exact += dist / steps;
    ms_exact += dist * dist / steps;
  }
  const double rms_exact = std::sqrt(ms_exact);
  // Tolerance: each polyhedral sphere lies within `sag` of the round one (max over the face
  // centroids, where the faces are farthest in), so every distance moves by at most 2 sag;
  // plus 4 sigma of Monte-Carlo noise (sigma(d) <= shift / 2 over N samples).
  double sag = 0;
  for (const Face& f : sphere.faces)
    sag = std::max(
        sag,
        radius - ((sphere.positions[f[0]] + sphere.positions[f[1]] + sphere.positions[f[2]]) / 3)
                     .norm());
  const double mc = 4 * (shift / 2) / std::sqrt(double(r.reference_to_test.num_samples));
  const double tol = 2 * sag + mc;
  std::printf(
      "[sphere] exact mean %.7f rms %.7f (s/sqrt3 %.7f); Metro mean %.7f / %.7f, rms "
      "%.7f / %.7f, max %.12f / %.12f; |error| mean %.2g rms %.2g; tol %.3g (sag %.3g); "
      "%.2f s\n",
      mean_exact, rms_exact, shift / std::sqrt(3.0), r.reference_to_test.mean,
      r.test_to_reference.mean, r.reference_to_test.rms, r.test_to_reference.rms,
      r.reference_to_test.max, r.test_to_reference.max,
      std::max(std::abs(r.reference_to_test.mean - mean_exact),
               std::abs(r.test_to_reference.mean - mean_exact)),
      std::max(std::abs(r.reference_to_test.rms - rms_exact),
               std::abs(r.test_to_reference.rms - rms_exact)),
      tol, sag, r.seconds);
  // The bound is rigorous but loose (both copies share one tessellation, so most of the sag
  // cancels: the printed errors are far smaller); it stays below 5 % of the 0.05 checked.
  EXPECT_LT(tol, 0.05 * 0.05);
  for (const OneSidedDistance* s : {&r.reference_to_test, &r.test_to_reference}) {
    EXPECT_NEAR(s->mean, mean_exact, tol);
    EXPECT_NEAR(s->rms, rms_exact, tol);
    // A translated copy attains the shift exactly at the extreme vertex in the shift direction
    // and never exceeds it (p -> p + t): the max is the shift up to rounding.
    EXPECT_NEAR(s->max, shift, 1e-12);
  }
  EXPECT_NEAR(mean_exact, 0.05, 1e-4);
  EXPECT_NEAR(rms_exact, shift / std::sqrt(3.0), 1e-4);
  EXPECT_NEAR(r.hausdorff, shift, 1e-12);
  EXPECT_NEAR(r.rms, rms_exact, tol);
}

TEST_F(CompareTest, MushroomMovedByOnePercentOfItsDiagonal) {
  TriMesh mushroom = read_off(test::mesh_path("mushroom.off"));
  const double diag = bbox_diagonal(mushroom);
  const Vec3 t = Vec3(1, 2, -1).normalized() * (0.01 * diag);
  CompareResult r = compare_meshes(mushroom, translated(mushroom, t));
  std::printf("[mushroom] %s\n", r.brief().c_str());
  // Same argument as for the sphere: the Hausdorff distance of a translated copy is |t|,
  // attained at a vertex. Tolerance: rounding of the coordinates (|p| ~ diag).
  EXPECT_NEAR(r.percent(r.hausdorff), 1.0, 1e-10);
  EXPECT_NEAR(r.reference_to_test.max, 0.01 * diag, 1e-12 * diag);
  EXPECT_NEAR(r.test_to_reference.max, 0.01 * diag, 1e-12 * diag);
  EXPECT_LT(r.reference_to_test.mean, 0.01 * diag);
  EXPECT_GT(r.reference_to_test.mean, 0.0);
  // Without the vertices the area samples only get close to the extreme point.
  CompareOptions no_vertices;
  no_vertices.include_vertices = false;
  CompareResult s = compare_meshes(mushroom, translated(mushroom, t), no_vertices);
  EXPECT_LE(s.hausdorff, r.hausdorff);
  EXPECT_GT(s.percent(s.hausdorff), 0.95);
  EXPECT_EQ(s.reference_to_test.num_vertices, 0);
  EXPECT_EQ(s.reference_to_test.mean, r.reference_to_test.mean);  // vertices enter only the max
}

TEST_F(CompareTest, DeterministicForASeedWhateverTheThreadCount) {
  TriMesh a = icosphere(4, 1.0);
  TriMesh b = translated(icosphere(3, 1.02), Vec3(0.01, -0.02, 0.005));
  CompareOptions opt;
  opt.min_samples = 50000;
  opt.seed = 42;
  CompareResult r1 = compare_meshes(a, b, opt);
  CompareResult r2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    r2 = compare_meshes(a, b, opt);
  }
  for (auto [x, y] : {std::pair{r1.reference_to_test, r2.reference_to_test},
                      std::pair{r1.test_to_reference, r2.test_to_reference}}) {
    EXPECT_EQ(x.mean, y.mean);
    EXPECT_EQ(x.rms, y.rms);
    EXPECT_EQ(x.max, y.max);
    EXPECT_EQ(x.num_samples, y.num_samples);
  }
  EXPECT_EQ(r1.psnr, r2.psnr);
  // Another seed: other samples, a slightly different estimate of the same quantity.
  opt.seed = 43;
  CompareResult r3 = compare_meshes(a, b, opt);
  EXPECT_NE(r3.reference_to_test.mean, r1.reference_to_test.mean);
  EXPECT_NEAR(r3.reference_to_test.mean, r1.reference_to_test.mean,
              0.02 * r1.reference_to_test.mean);
  // The prebuilt-query overload gives the very same numbers.
  opt.seed = 42;
  SurfaceQuery qa(a);
  CompareResult r4 = compare_meshes(a, qa, b, opt);
  EXPECT_EQ(r4.reference_to_test.mean, r1.reference_to_test.mean);
  EXPECT_EQ(r4.test_to_reference.rms, r1.test_to_reference.rms);
  EXPECT_EQ(r4.hausdorff, r1.hausdorff);
}

// Issue 16 item 9: samples are drawn and measured in chunks of 2^20 (memory independent of
// --samples); the statistics equal those of all samples at once, across chunk boundaries and
// inside a face whose samples span several chunks.
TEST_F(CompareTest, ChunkedSamplesGiveTheStatisticsOfAllSamples) {
  TriMesh a;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 0, 0}, {3, 3.5, 0}};
  a.faces = {{0, 1, 2}, {1, 3, 4}};  // the second face gets 7/8 of 2.5M samples: 3 chunks
  TriMesh b = a;
  for (Vec3& p : b.positions) p.z() = 0.1 * p.x() * p.x() + 0.05;
  CompareOptions opt;
  opt.min_samples = 2500000;
  opt.include_vertices = false;
  const CompareResult r = compare_meshes(a, b, opt);
  SurfaceQuery qb(b);
  const std::vector<double> d = qb.distances(sample_surface(a, opt.min_samples, opt.seed, 0));
  long double sum = 0, sum2 = 0;
  double max = 0;
  for (double x : d) {
    sum += x;
    sum2 += static_cast<long double>(x) * x;
    max = std::max(max, x);
  }
  EXPECT_EQ(r.reference_to_test.num_samples, opt.min_samples);
  EXPECT_EQ(r.reference_to_test.max, max);
  EXPECT_NEAR(r.reference_to_test.mean, static_cast<double>(sum / d.size()), 1e-13);
  EXPECT_NEAR(r.reference_to_test.rms, std::sqrt(static_cast<double>(sum2 / d.size())), 1e-13);
}

TEST_F(CompareTest, SamplesAreAreaUniformAndOnTheSurface) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 0, 0}, {3, 3.5, 0}};
  m.faces = {{0, 1, 2}, {1, 3, 4}};  // areas 0.5 and 3.5: 1 : 7, exact in binary
  std::vector<Vec3> s = sample_surface(m, 8000, 5);
  ASSERT_EQ(s.size(), 8000u);
  int first = 0;
  for (const Vec3& p : s) first += (p.x() + p.y() <= 1.0 + 1e-12 && p.x() <= 1.0) ? 1 : 0;
  EXPECT_EQ(first, 1000);  // face order, counts proportional to area (exact here)
  SurfaceQuery q(m);
  for (double d : q.distances(s)) EXPECT_LT(d, 1e-15);
  // Uniform inside a triangle: the mean of the first face's samples is its centroid.
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < 1000; ++i) mean += s[i] / 1000.0;
  EXPECT_NEAR(mean.x(), 1.0 / 3, 0.02);
  EXPECT_NEAR(mean.y(), 1.0 / 3, 0.02);
  EXPECT_EQ(sample_surface(m, 8000, 5), s);
  EXPECT_NE(sample_surface(m, 8000, 6), s);
}

TEST_F(CompareTest, JsonAndBrief) {
  TriMesh plane = test::grid(4, 4);
  CompareOptions opt;
  opt.min_samples = 1000;
  CompareResult r = compare_meshes(plane, translated(plane, Vec3(0, 0, 0.1)), opt);
  nlohmann::json j = nlohmann::json::parse(r.to_json());
  EXPECT_NEAR(j["hausdorff"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["hausdorff_percent"].get<double>(), 100 * 0.1 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(j["reference_to_test"]["num_samples"].get<long>(), 1000);
  EXPECT_NE(r.brief().find("Hausdorff 0.1 ("), std::string::npos) << r.brief();
  CompareResult self = compare_meshes(plane, plane, opt);
  EXPECT_TRUE(nlohmann::json::parse(self.to_json())["psnr_db"].is_null() ||
              nlohmann::json::parse(self.to_json())["psnr_db"].get<double>() > 250);
}

TEST_F(CompareTest, WorstListsTheFarSpotsFarthestFirstWithoutChangingTheStatistics) {
  TriMesh plane = test::grid(30, 30);  // the unit square, vertex (i, j) = 31 j + i
  TriMesh bumpy = plane;
  const int a = 31 * 10 + 5, b = 31 * 20 + 25;  // (1/6, 1/3) and (5/6, 2/3)
  bumpy.positions[a].z() = 0.05;
  bumpy.positions[b].z() = 0.045;
  CompareOptions opt;
  const CompareResult plain = compare_meshes(plane, bumpy, opt);
  opt.worst = 3;
  const CompareResult r = compare_meshes(plane, bumpy, opt);
  EXPECT_TRUE(plain.test_to_reference.worst.empty());
  for (auto [s, p] : {std::pair{&r.test_to_reference, &plain.test_to_reference},
                      std::pair{&r.reference_to_test, &plain.reference_to_test}}) {
    EXPECT_EQ(s->mean, p->mean);
    EXPECT_EQ(s->rms, p->rms);
    EXPECT_EQ(s->max, p->max);
    ASSERT_EQ(s->worst.size(), 3u);
    EXPECT_EQ(s->worst[0].distance, s->max);
    for (size_t i = 0; i < 3; ++i) {
      if (i > 0) {
        EXPECT_LE(s->worst[i].distance, s->worst[i - 1].distance);
      }
      for (size_t k = 0; k < i; ++k)
        EXPECT_GE((s->worst[i].point - s->worst[k].point).norm(), 0.01 * std::sqrt(2.0));
    }
  }
  // Test -> reference: the two bump tips (vertex samples), then a spot on the higher bump's
  // side beyond the 1 % radius (its slope falls to 0 within one cell, 2.4 radii).
  const auto& w = r.test_to_reference.worst;
  EXPECT_EQ(w[0].vertex, a);
  EXPECT_EQ(w[0].face, -1);
  EXPECT_NEAR(w[0].distance, 0.05, 1e-15);
  EXPECT_NEAR((w[0].closest - Vec3(1.0 / 6, 1.0 / 3, 0)).norm(), 0.0, 1e-15);
  EXPECT_GE(w[0].closest_face, 0);
  EXPECT_EQ(w[1].vertex, b);
  EXPECT_NEAR(w[1].distance, 0.045, 1e-15);
  EXPECT_LT(w[2].distance, 0.045);
  EXPECT_GT(w[2].distance, 0.0);
  EXPECT_LT((w[2].point - bumpy.positions[a]).norm(), 1.0 / 30 * std::sqrt(2.0) + 1e-12);
  EXPECT_EQ(w[2].vertex, -1);
  ASSERT_GE(w[2].face, 0);
  // The sample lies on its face (an area sample of the bumpy mesh's face w[2].face).
  const Face& f = bumpy.faces[static_cast<size_t>(w[2].face)];
  const Vec3 n = (bumpy.positions[f[1]] - bumpy.positions[f[0]])
                     .cross(bumpy.positions[f[2]] - bumpy.positions[f[0]])
                     .normalized();
  EXPECT_NEAR(n.dot(w[2].point - bumpy.positions[f[0]]), 0.0, 1e-14);
  // JSON: the lists appear only when asked for.
  nlohmann::json j = nlohmann::json::parse(r.to_json());
  ASSERT_EQ(j["test_to_reference"]["worst"].size(), 3u);
  EXPECT_EQ(j["test_to_reference"]["worst"][0]["vertex"].get<int>(), a);
  EXPECT_NEAR(j["test_to_reference"]["worst"][0]["distance_percent"].get<double>(), r.percent(0.05),
              1e-12);
  EXPECT_FALSE(nlohmann::json::parse(plain.to_json())["test_to_reference"].contains("worst"));
  opt.worst = 1001;
  EXPECT_THROW(opt.validate(), InvalidOptions);
}

TEST_F(CompareTest, BadOptionsAndInputs) {
  TriMesh plane = test::grid(2, 2);
  CompareOptions o;
  o.samples_per_face = -1;
  EXPECT_THROW(compare_meshes(plane, plane, o), InvalidOptions);
  o = {};
  o.min_samples = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_NO_THROW(CompareOptions{}.validate());
  EXPECT_THROW(compare_meshes(TriMesh{}, plane), InvalidInput);
  EXPECT_THROW(compare_meshes(plane, TriMesh{}), InvalidInput);
  TriMesh flat = plane;
  for (Vec3& p : flat.positions) p.y() = 0;  // every face collapses: zero area
  EXPECT_THROW(compare_meshes(plane, flat), InvalidInput);
}

}  // namespace
}  // namespace semireg::domain
