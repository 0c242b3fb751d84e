// Stage 4 (paper §3.2): K-means quantization and region cleanup on synthetic shape images.
#include "semireg/domain/decompose/quantize.hpp"

#include <gtest/gtest.h>

#include <set>

#include "domain/region_fixtures.hpp"
#include "semireg/domain/core/error.hpp"

namespace semireg::test {
namespace {

using domain::QuantizeOptions;
using domain::QuantizeReport;
using domain::RegionMap;

constexpr double kAreaTol = 1e-9;  // relative, sums of pixel areas vs. exact areas

Vec3 flat(const Vec2& p) { return Vec3(p.x(), p.y(), 0.0); }

int label_at(const RegionMap& r, const domain::ShapeImage& im, const Vec2& uv) {
  Vec2 px = im.uv_to_pixel(uv);
  return r.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
}

TEST(Quantize, DefaultsAreValid) { EXPECT_NO_THROW(QuantizeOptions{}.validate()); }

TEST(Quantize, RejectsBadOptions) {
  QuantizeOptions o;
  o.num_clusters = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.blur_sigma_px = -1;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.min_region_area_fraction = 0.7;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

TEST(Quantize, CubeDirectionsAreTheFourteenUnitSeeds) {
  auto d = domain::cube_directions();
  ASSERT_EQ(d.size(), 14u);
  for (const Vec3& v : d) EXPECT_NEAR(v.norm(), 1.0, 1e-15);
  EXPECT_NEAR(d[0].x(), 1.0, 1e-15);
  EXPECT_NEAR(d[6].x(), 1.0 / std::sqrt(3.0), 1e-15);
}

// Four quadrants with known normals (slightly perturbed): K-means must find exactly four
// clusters whose centres are the quadrant normals, and four regions.
TEST(Quantize, FindsKnownClusters) {
  const Vec3 q[4] = {Vec3(1, 0.1, 0).normalized(), Vec3(0, 1, 0.2).normalized(),
                     Vec3(0.2, 0, -1).normalized(), Vec3(-0.6, -0.6, 0.5).normalized()};
  auto quadrant = [](const Vec2& p) { return (p.x() >= 0.5 ? 1 : 0) + (p.y() >= 0.5 ? 2 : 0); };
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, 64, [&](const Vec2& p) {
    // a small deterministic wobble, well below the cluster separation
    return Vec3(q[quadrant(p)] + 0.02 * Vec3(std::sin(40 * p.x()), std::cos(37 * p.y()), 0));
  });
  for (int k : {14, 4}) {
    SCOPED_TRACE(k);
    QuantizeOptions o;
    o.num_clusters = k;
    o.blur_sigma_px = 0.0;
    o.min_region_area_fraction = 0.0;
    QuantizeReport rep;
    RegionMap r = domain::quantize(im, g.cut, g.uv, o, &rep);
    EXPECT_TRUE(rep.converged);
    if (k == 4) {
      EXPECT_EQ(rep.num_clusters_used, 4);  // k-means++ puts one seed per quadrant
    }
    EXPECT_EQ(r.num_regions, 4);
    // every pixel of a quadrant carries one label, and the four labels differ
    std::set<int> labels;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        int i = im.index(x, y);
        if (im.face[i] < 0) {
          EXPECT_EQ(r.label[i], -1);
          continue;
        }
        int expect = label_at(r, im,
                              Vec2(quadrant(im.pixel_center(x, y)) % 2 ? 0.75 : 0.25,
                                   quadrant(im.pixel_center(x, y)) / 2 ? 0.75 : 0.25));
        EXPECT_EQ(r.label[i], expect);
        labels.insert(r.label[i]);
      }
    EXPECT_EQ(labels.size(), 4u);
    for (int reg = 0; reg < r.num_regions; ++reg) {
      Vec3 c = r.cluster_centers[r.region_cluster[reg]].normalized();
      double best = -1;
      for (const Vec3& n : q) best = std::max(best, c.dot(n));
      EXPECT_GT(best, 0.999);
      EXPECT_NEAR(r.area_3d[reg], 0.25, 0.02);  // each quadrant is a quarter of the square
    }
    EXPECT_NEAR(rep.total_area_3d, 1.0, 1e-2);
  }
}

// A smooth normal field needs several K-means iterations and must end with no pixel changing;
// a cap of one iteration is reported as not converged.
TEST(Quantize, IteratesUntilNoPixelChanges) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, 64, [](const Vec2& p) {
    double a = 3.0 * p.x(), b = 2.0 * p.y();
    return Vec3(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
  });
  QuantizeOptions o;
  QuantizeReport rep;
  domain::quantize(im, g.cut, g.uv, o, &rep);
  EXPECT_TRUE(rep.converged);
  EXPECT_GT(rep.iterations, 1);
  EXPECT_LT(rep.iterations, o.max_iterations);
  EXPECT_TRUE(rep.warnings.empty());
  o.max_iterations = 1;
  domain::quantize(im, g.cut, g.uv, o, &rep);
  EXPECT_FALSE(rep.converged);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_FALSE(rep.warnings.empty());
}

// Plain Lloyd as the paper states it: every pixel to its nearest centre (lowest index on a
// tie), centres the means of their pixels (sums updated by the moved pixels in pixel order, an
// empty cluster keeps its centre), until no pixel changes or the cap.
struct LloydResult {
  std::vector<int> assign;
  std::vector<Vec3> centers;
  int iterations = 0;
  bool converged = false;
};
LloydResult brute_force_lloyd(const std::vector<Vec3>& points, std::vector<Vec3> centers,
                              int max_iterations) {
  const int k = static_cast<int>(centers.size());
  LloydResult r;
  r.assign.assign(points.size(), -1);
  std::vector<Vec3> sum(k, Vec3::Zero());
  std::vector<int> count(k, 0);
  while (r.iterations < max_iterations) {
    ++r.iterations;
    bool changed = false;
    for (size_t i = 0; i < points.size(); ++i) {
      int best = 0;
      double d1 = (points[i] - centers[0]).squaredNorm();
      for (int c = 1; c < k; ++c) {
        double d = (points[i] - centers[c]).squaredNorm();
        if (d < d1) {
          d1 = d;
          best = c;
        }
      }
      if (best == r.assign[i]) continue;
      changed = true;
      if (r.assign[i] >= 0) {
        sum[r.assign[i]] -= points[i];
        --count[r.assign[i]];
      }
      sum[best] += points[i];
      ++count[best];
      r.assign[i] = best;
    }
    if (!changed) {
      r.converged = true;
      break;
    }
    for (int c = 0; c < k; ++c)
      if (count[c] > 0) centers[c] = sum[c] / count[c];
  }
  r.centers = centers;
  return r;
}

// The K-means skips pixels that provably keep their centre; the assignments must still be those
// of brute-force Lloyd after every iteration. A smooth field whose clusters drift slowly over
// many iterations, each cap from 1 to convergence compared with the reference.
TEST(Quantize, KMeansMatchesBruteForceLloydEveryIteration) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, 96, [](const Vec2& p) {
    double a = 2.6 * p.x() + 0.4 * std::sin(7 * p.y()), b = 1.9 * p.y() - 0.8;
    return Vec3(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
  });
  std::vector<Vec3> points;  // blur_sigma_px = 0: the unit normals of the valid pixels
  std::vector<int> pixel;
  for (size_t i = 0; i < im.face.size(); ++i)
    if (im.face[i] >= 0) {
      Vec3 v(im.values[i][0], im.values[i][1], im.values[i][2]);
      points.push_back(v / v.norm());
      pixel.push_back(static_cast<int>(i));
    }
  QuantizeOptions o;
  o.blur_sigma_px = 0.0;
  o.min_region_area_fraction = 0.0;
  LloydResult full = brute_force_lloyd(points, domain::cube_directions(), o.max_iterations);
  ASSERT_TRUE(full.converged);
  ASSERT_GT(full.iterations, 20);  // a slow drift, not a one-step partition
  for (int cap = 1; cap <= full.iterations; ++cap) {
    SCOPED_TRACE(cap);
    LloydResult ref = brute_force_lloyd(points, domain::cube_directions(), cap);
    o.max_iterations = cap;
    QuantizeReport rep;
    RegionMap r = domain::quantize(im, g.cut, g.uv, o, &rep);
    EXPECT_EQ(rep.iterations, ref.iterations);
    EXPECT_EQ(rep.converged, ref.converged);
    int mismatches = 0;
    for (size_t k = 0; k < points.size(); ++k) mismatches += r.cluster[pixel[k]] != ref.assign[k];
    EXPECT_EQ(mismatches, 0);
    ASSERT_EQ(r.cluster_centers.size(), ref.centers.size());
    for (size_t c = 0; c < ref.centers.size(); ++c) EXPECT_EQ(r.cluster_centers[c], ref.centers[c]);
  }
}

// Two blobs of equal pixel size: one where the parameterization compresses the surface 20x
// (large in 3D), one where it does not (small in 3D). Only the second is merged away.
TEST(Quantize, MergesSmallRegionsBy3DArea) {
  // x in 3D: 20 u on [0, 0.25], then 5 + (u - 0.25); total 3D area 5.75
  auto embed = [](const Vec2& p) {
    double x = p.x() <= 0.25 ? 20.0 * p.x() : 5.0 + (p.x() - 0.25);
    return Vec3(x, p.y(), 0.0);
  };
  GridDomain g = make_grid(8, embed);
  auto in_box = [](const Vec2& p, double x0, double y0) {
    return p.x() >= x0 && p.x() < x0 + 4.0 / 64 && p.y() >= y0 && p.y() < y0 + 4.0 / 64;
  };
  auto im = rasterize(g, 64, [&](const Vec2& p) {
    if (in_box(p, 0.125, 0.5) || in_box(p, 0.625, 0.5)) return Vec3(0, 1, 0);
    return Vec3(0, 0, 1);
  });
  QuantizeOptions o;
  o.blur_sigma_px = 0.0;
  o.min_region_area_fraction = 0.01;
  QuantizeReport rep;
  RegionMap r = domain::quantize(im, g.cut, g.uv, o, &rep);
  EXPECT_EQ(rep.num_components_before_merge, 3);
  EXPECT_EQ(r.num_regions, 2);
  int compressed = label_at(r, im, Vec2(0.125 + 2.0 / 64, 0.5 + 2.0 / 64));
  int plain = label_at(r, im, Vec2(0.625 + 2.0 / 64, 0.5 + 2.0 / 64));
  int ground = label_at(r, im, Vec2(0.9, 0.1));
  EXPECT_NE(compressed, ground);  // 16 px * 20 / 5.75 / 4096 = 1.4 % of the area: kept
  EXPECT_EQ(plain, ground);       // 16 px * 1 / 5.75 / 4096 = 0.07 %: merged
  EXPECT_NEAR(r.area_3d[compressed], 16.0 / 4096 * 20.0, kAreaTol);
  EXPECT_NEAR(rep.total_area_3d, 5.75, 5.75 * kAreaTol);
  // the merged region's normal stays the ground's (area-weighted)
  EXPECT_GT(r.mean_normal[ground].dot(Vec3(0, 0, 1)), 0.99);
}

// Left and right strips share a normal and meet across the seam of an open cylinder: they are
// one region on the surface. Without the seam they stay two.
TEST(Quantize, JoinsRegionsAcrossSeams) {
  auto normal = [](const Vec2& p) {
    return (p.x() < 0.25 || p.x() > 0.75) ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
  };
  QuantizeOptions o;
  o.blur_sigma_px = 0.0;
  o.min_region_area_fraction = 0.0;
  for (bool seam : {false, true}) {
    SCOPED_TRACE(seam);
    GridDomain g = make_grid(8, flat, seam);
    auto im = rasterize(g, 64, normal);
    QuantizeReport rep;
    RegionMap r = domain::quantize(im, g.cut, g.uv, o, &rep);
    int left = label_at(r, im, Vec2(0.1, 0.5)), right = label_at(r, im, Vec2(0.9, 0.5));
    EXPECT_EQ(r.num_regions, seam ? 2 : 3);
    EXPECT_EQ(left == right, seam);
    // face regions agree with the pixels at the face centroids
    EXPECT_EQ(r.face_region[0], label_at(r, im, Vec2(0.1, 0.05)));
  }
}

TEST(Quantize, IsDeterministic) {
  GridDomain g = make_grid(8, flat);
  auto im = rasterize(g, 64, [](const Vec2& p) {
    return Vec3(std::cos(5 * p.x()), std::sin(4 * p.y()), 0.3 + p.x() * p.y());
  });
  for (int k : {14, 5}) {
    QuantizeOptions o;
    o.num_clusters = k;
    RegionMap a = domain::quantize(im, g.cut, g.uv, o);
    RegionMap b = domain::quantize(im, g.cut, g.uv, o);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.cluster, b.cluster);
    EXPECT_EQ(a.face_region, b.face_region);
  }
}

// Blurring over valid pixels only: a constant normal field stays exactly that normal at the
// domain border (the background does not bleed in).
TEST(Quantize, BlurIgnoresBackground) {
  GridDomain g = make_grid(4, flat);
  auto im = rasterize(
      g, 32, [](const Vec2&) { return Vec3(0, 0.6, 0.8); }, 6);
  QuantizeOptions o;
  o.blur_sigma_px = 3.0;
  o.num_clusters = 14;
  RegionMap r = domain::quantize(im, g.cut, g.uv, o);
  EXPECT_EQ(r.num_regions, 1);
  Vec3 c = r.cluster_centers[r.region_cluster[0]];
  constexpr double kFloatTol = 1e-5;  // the blur runs in float
  EXPECT_NEAR(c.x(), 0.0, kFloatTol);
  EXPECT_NEAR(c.y(), 0.6, kFloatTol);
  EXPECT_NEAR(c.z(), 0.8, kFloatTol);
}

TEST(Quantize, RejectsEmptyImage) {
  GridDomain g = make_grid(2, flat);
  domain::ShapeImage im;
  EXPECT_THROW(domain::quantize(im, g.cut, g.uv), InvalidInput);
  im = rasterize(g, 8, [](const Vec2&) { return Vec3(0, 0, 1); });
  std::fill(im.face.begin(), im.face.end(), -1);
  EXPECT_THROW(domain::quantize(im, g.cut, g.uv), InvalidInput);
}

}  // namespace
}  // namespace semireg::test
