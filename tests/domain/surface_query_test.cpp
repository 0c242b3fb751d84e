// SurfaceQuery against brute force on a procedural torus: closest points, rays in both
// directions, points exactly on their triangles, batch == single, thread-count independence.
#include "semireg/domain/query/surface_query.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The brute-force reference and the query both work in double on the same triangles; only the
// summation order differs, so they agree to a few ulps of the coordinates (|p| <= ~3).
constexpr double kDistanceTolerance = 1e-12;
// Ray hits: Embree traverses in float, the answer is recomputed in double on the hit face. Two
// faces sharing the hit edge give the same t up to the double recomputation.
constexpr double kRayTolerance = 1e-9;
// A recomputed point lies on its face's plane up to rounding of the barycentric combination.
constexpr double kOnPlaneTolerance = 1e-13;

// Independent reference: project onto the plane; inside -> plane distance, else nearest edge.
double brute_point_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 n = (b - a).cross(c - a);
  double n2 = n.squaredNorm();
  auto seg = [&](const Vec3& s, const Vec3& e) {
    Vec3 d = e - s;
    double t = d.squaredNorm() > 0 ? std::clamp((p - s).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (s + t * d)).norm();
  };
  double best = std::min({seg(a, b), seg(b, c), seg(c, a)});
  if (n2 > 0) {
    Vec3 q = p - n * ((p - a).dot(n) / n2);
    double wa = (c - b).cross(q - b).dot(n), wb = (a - c).cross(q - c).dot(n),
           wc = (b - a).cross(q - a).dot(n);
    if (wa >= 0 && wb >= 0 && wc >= 0) best = std::min(best, (p - q).norm());
  }
  return best;
}

double brute_closest(const TriMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : m.faces)
    best = std::min(
        best, brute_point_triangle(p, m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]));
  return best;
}

// Nearest ray parameter in [t_min, t_max] over all faces (double Möller–Trumbore).
double brute_ray(const TriMesh& m, const Vec3& o, const Vec3& d, double t_min, double t_max) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : m.faces) {
    const Vec3 &a = m.positions[f[0]], &b = m.positions[f[1]], &c = m.positions[f[2]];
    Vec3 e1 = b - a, e2 = c - a, pv = d.cross(e2);
    double det = e1.dot(pv);
    if (det == 0) continue;
    Vec3 tv = o - a;
    double u = tv.dot(pv) / det;
    Vec3 qv = tv.cross(e1);
    double v = d.dot(qv) / det, t = e2.dot(qv) / det;
    if (u < 0 || v < 0 || u + v > 1 || t < t_min || t > t_max) continue;
    best = std::min(best, t);
  }
  return best;
}

void expect_on_face(const TriMesh& m, const SurfacePoint& sp) {
  ASSERT_GE(sp.face, 0);
  ASSERT_LT(sp.face, m.num_faces());
  const Face& f = m.faces[sp.face];
  EXPECT_NEAR(sp.barycentric.sum(), 1.0, 1e-15);
  EXPECT_GE(sp.barycentric.minCoeff(), 0.0);
  Vec3 n = face_normal(m, sp.face);
  EXPECT_NEAR((sp.position - m.positions[f[0]]).dot(n), 0.0, kOnPlaneTolerance);
  Vec3 from_bary = sp.barycentric[0] * m.positions[f[0]] + sp.barycentric[1] * m.positions[f[1]] +
                   sp.barycentric[2] * m.positions[f[2]];
  EXPECT_EQ(from_bary, sp.position);  // exactly the barycentric combination of the face
}

class SurfaceQueryTest : public ::testing::Test {
 protected:
  void SetUp() override { set_progress_enabled(false); }
  TriMesh torus_ = test::torus(48, 24, 1.0, 0.35);
};

TEST_F(SurfaceQueryTest, ClosestPointMatchesBruteForce) {
  SurfaceQuery q(torus_);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> box(-1.8, 1.8);
  for (int i = 0; i < 1500; ++i) {
    Vec3 p(box(rng), box(rng), box(rng) * 0.6);
    if (i % 3 == 0) {  // points very near the surface, where precision matters most
      const Face& f = torus_.faces[rng() % torus_.faces.size()];
      p = (torus_.positions[f[0]] + torus_.positions[f[1]] + 2 * torus_.positions[f[2]]) / 4 +
          Vec3(box(rng), box(rng), box(rng)) * 1e-7;
    }
    SurfacePoint sp = q.closest_point(p);
    ASSERT_NEAR(sp.distance, brute_closest(torus_, p), kDistanceTolerance) << "point " << i;
    EXPECT_DOUBLE_EQ((p - sp.position).norm(), sp.distance);
    expect_on_face(torus_, sp);
  }
}

TEST_F(SurfaceQueryTest, PointOnSurfaceHasZeroDistance) {
  SurfaceQuery q(torus_);
  for (int f = 0; f < torus_.num_faces(); f += 37) {
    const Face& t = torus_.faces[f];
    Vec3 p =
        0.2 * torus_.positions[t[0]] + 0.3 * torus_.positions[t[1]] + 0.5 * torus_.positions[t[2]];
    EXPECT_LT(q.closest_point(p).distance, 1e-14) << "face " << f;
  }
}

TEST_F(SurfaceQueryTest, MaxDistanceLimitsTheSearch) {
  SurfaceQuery q(torus_);
  Vec3 p(0, 0, 3);  // above the hole: the torus is at distance sqrt(1 + 9) - 0.35 or so
  double d = brute_closest(torus_, p);
  EXPECT_EQ(q.closest_point(p, d * 0.99).face, -1);
  EXPECT_TRUE(std::isinf(q.closest_point(p, d * 0.99).distance));
  EXPECT_NEAR(q.closest_point(p, d * 1.01).distance, d, kDistanceTolerance);
}

TEST_F(SurfaceQueryTest, BatchEqualsSingleWhateverTheThreadCount) {
  SurfaceQuery q(torus_);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> box(-1.5, 1.5);
  std::vector<Vec3> pts(20000);
  for (Vec3& p : pts) p = Vec3(box(rng), box(rng), box(rng) * 0.5);
  std::vector<SurfacePoint> batch = q.closest_points(pts);
  std::vector<double> dist = q.distances(pts);
  std::vector<SurfacePoint> single_thread;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    single_thread = q.closest_points(pts);
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    SurfacePoint s = q.closest_point(pts[i]);
    ASSERT_EQ(batch[i].face, s.face) << i;
    ASSERT_EQ(batch[i].distance, s.distance) << i;
    ASSERT_EQ(batch[i].position, s.position) << i;
    ASSERT_EQ(dist[i], s.distance) << i;
    ASSERT_EQ(single_thread[i].face, s.face) << i;
    ASSERT_EQ(single_thread[i].distance, s.distance) << i;
  }
}

TEST_F(SurfaceQueryTest, RaysFromInsideHitBackFacesInBothDirections) {
  SurfaceQuery q(torus_);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss;
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    double u = 2 * kPi * (i + 0.5) / 400;
    Vec3 o(std::cos(u), std::sin(u), 0.0);  // tube centre circle: inside the torus
    Vec3 d(gauss(rng), gauss(rng), gauss(rng));
    d *= 0.5 + (i % 5);  // directions need not be unit
    auto fwd = q.intersect(o, d);
    auto bwd = q.intersect(o, -d);
    double t_f = brute_ray(torus_, o, d, 0, 1e30), t_b = brute_ray(torus_, o, -d, 0, 1e30);
    ASSERT_TRUE(fwd.has_value()) << i;  // from inside, every direction leaves the tube
    ASSERT_TRUE(bwd.has_value()) << i;
    EXPECT_NEAR(fwd->distance, t_f * d.norm(), kRayTolerance) << i;
    EXPECT_NEAR(bwd->distance, t_b * d.norm(), kRayTolerance) << i;
    expect_on_face(torus_, *fwd);
    expect_on_face(torus_, *bwd);
    // Hit from inside: the ray meets the face from its back (outward normals).
    EXPECT_GT(face_normal(torus_, fwd->face).dot(d), 0.0) << i;
    // A segment starting behind the origin finds the backward hit first, at negative t.
    // (The segment starts 3 units behind: Embree sees a float origin there, ~1e-7 off.)
    const double t_lo = -3.0 / d.norm();
    auto behind = q.intersect(o, d, t_lo, 1e3);
    ASSERT_TRUE(behind.has_value());
    double t_line = brute_ray(torus_, o, d, t_lo, 1e3);
    EXPECT_NEAR(behind->distance, t_line * d.norm(), 1e-6) << i;
    EXPECT_LT(behind->distance, 0.0);
    // Nearest in either direction.
    auto both = q.intersect_both_ways(o, d);
    ASSERT_TRUE(both.has_value());
    EXPECT_NEAR(std::abs(both->distance), std::min(t_f, t_b) * d.norm(), kRayTolerance) << i;
    ++hits;
  }
  EXPECT_EQ(hits, 400);
}

TEST_F(SurfaceQueryTest, RaysFromOutsideMatchBruteForceAndCanMiss) {
  SurfaceQuery q(torus_);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> box(-1.5, 1.5);
  int misses = 0, hits = 0;
  std::vector<Vec3> origins, dirs;
  for (int i = 0; i < 500; ++i) {
    Vec3 o(box(rng), box(rng), 2.0);
    Vec3 d(box(rng) * 0.2, box(rng) * 0.2, -1.0);
    origins.push_back(o);
    dirs.push_back(d);
  }
  auto all = q.intersect_all(origins, dirs, 0.0, 10.0);
  for (size_t i = 0; i < origins.size(); ++i) {
    double t = brute_ray(torus_, origins[i], dirs[i], 0.0, 10.0);
    auto hit = q.intersect(origins[i], dirs[i], 0.0, 10.0);
    ASSERT_EQ(all[i].has_value(), hit.has_value());
    if (!std::isfinite(t)) {
      // Brute force misses; Embree's robust mode may only disagree within ~1e-6 of an edge.
      EXPECT_FALSE(hit.has_value()) << i;
      ++misses;
      continue;
    }
    ASSERT_TRUE(hit.has_value()) << i;
    EXPECT_NEAR(hit->distance, t * dirs[i].norm(), kRayTolerance) << i;
    EXPECT_EQ(all[i]->distance, hit->distance);
    expect_on_face(torus_, *hit);
    ++hits;
  }
  EXPECT_GT(misses, 20);  // the hole and the outside
  EXPECT_GT(hits, 100);
  // t range excludes the hit.
  EXPECT_FALSE(q.intersect(Vec3(1, 0, 2), Vec3(0, 0, -1), 0.0, 1.0).has_value());
  EXPECT_TRUE(q.intersect(Vec3(1, 0, 2), Vec3(0, 0, -1), 0.0, 1.7).has_value());
  EXPECT_FALSE(q.intersect(Vec3(1, 0, 2), Vec3(0, 0, 0)).has_value());
  // The whole line (t in [-inf, inf]): the first hit is the farthest one behind the origin.
  const Vec3 o(1, 0, 0), d(1, 0.01, 0.02);
  auto line = q.intersect(o, d, -std::numeric_limits<double>::infinity());
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(line->distance, brute_ray(torus_, o, d, -1e30, 1e30) * d.norm(), 1e-6);
  EXPECT_LT(line->distance, -2.0);  // the far side of the ring, near x = -1.35
}

TEST_F(SurfaceQueryTest, BadMeshesAreInvalidInput) {
  EXPECT_THROW(SurfaceQuery(TriMesh{}), InvalidInput);
  TriMesh bad = torus_;
  bad.faces[5][1] = bad.num_vertices();
  EXPECT_THROW(SurfaceQuery{bad}, InvalidInput);
  bad = torus_;
  bad.faces[5][1] = -1;
  EXPECT_THROW(SurfaceQuery{bad}, InvalidInput);
  bad = torus_;
  bad.positions[3].x() = std::nan("");
  EXPECT_THROW(SurfaceQuery{bad}, InvalidInput);
}

TEST_F(SurfaceQueryTest, DegenerateFacesAreHandled) {
  TriMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0)};
  m.faces = {{0, 1, 2}, {0, 2, 3}};  // face 0 has zero area (collinear)
  SurfaceQuery q(m);
  SurfacePoint sp = q.closest_point(Vec3(1, -1, 0));
  EXPECT_NEAR(sp.distance, 1.0, 1e-15);
  EXPECT_TRUE(std::isfinite(sp.position.norm()));
  EXPECT_NEAR(q.closest_point(Vec3(1, 0.5, 3)).distance, 3.0, 1e-15);
}

TEST_F(SurfaceQueryTest, MovedQueryStillWorks) {
  SurfaceQuery a(torus_);
  SurfaceQuery b = std::move(a);
  // The 48 x 24 torus's tube is a 24-gon: its inscribed radius is 0.35 cos(pi / 24).
  EXPECT_NEAR(b.closest_point(Vec3(1, 0, 0)).distance, 0.35 * std::cos(kPi / 24), 1e-3);
  EXPECT_EQ(b.mesh().num_faces(), torus_.num_faces());
}

// Issue 16 item 12: the mushroom moved by 1e7 got 0 of 1241 ray hits (float traversal in world
// coordinates, where the float ulp is the size of the mesh). Rays and closest points must give
// the same answers, to 1e-6 of the diagonal, up to offsets of 1e9 diagonals.
TEST(SurfaceQueryFrame, FarFromTheOriginAnswersAsAtTheOrigin) {
  const TriMesh mesh = load_mesh(test::mesh_path("mushroom.off"));
  const double diag = bbox_diagonal(mesh);
  const double tol = 1e-6 * diag;
  // Rays shot back at every face's centroid from 2 % of the diagonal along its normal, and
  // points scattered within 5 % of the diagonal around the centroids.
  std::vector<Vec3> origins, directions, points;
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Face& t = mesh.faces[f];
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    const Vec3 n = face_normal(mesh, f);
    origins.push_back(c + 0.02 * diag * n);
    directions.push_back(-n);
    points.push_back(c + 0.05 * diag * Vec3(unit(rng), unit(rng), unit(rng)));
  }
  const SurfaceQuery at_origin(mesh);
  const auto hits0 = at_origin.intersect_all(origins, directions);
  const auto near0 = at_origin.closest_points(points);
  int num_hits0 = 0;
  for (const auto& h : hits0) num_hits0 += h.has_value();
  EXPECT_EQ(num_hits0, mesh.num_faces());

  for (const Vec3& offset : {Vec3(1e7, 1e7, 1e7), Vec3(1e9 * diag, -1e9 * diag, 0.5e9 * diag)}) {
    SCOPED_TRACE("offset " + std::to_string(offset.x()));
    TriMesh moved = mesh;
    for (Vec3& p : moved.positions) p += offset;
    std::vector<Vec3> o = origins, q = points;
    for (Vec3& p : o) p += offset;
    for (Vec3& p : q) p += offset;
    const SurfaceQuery far(moved);
    const auto hits = far.intersect_all(o, directions);
    int num_hits = 0, num_off = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (!hits[i]) continue;
      ++num_hits;
      if (!hits0[i]) continue;
      const double d = (hits[i]->position - offset - hits0[i]->position).norm();
      worst = std::max(worst, std::max(d, std::abs(hits[i]->distance - hits0[i]->distance)));
      num_off += d > tol;
    }
    EXPECT_EQ(num_hits, num_hits0);
    EXPECT_EQ(num_off, 0) << "worst " << worst / diag << " of the diagonal";
    const auto near = far.closest_points(q);
    // Where two faces are within rounding of the same distance (the moved input itself is rounded
    // by 1e-7), either may win: the far answer must then be an equally close point of the surface.
    double worst_distance = 0.0, worst_alternative = 0.0;
    int num_same = 0;
    for (std::size_t i = 0; i < near.size(); ++i) {
      ASSERT_GE(near[i].face, 0);
      worst_distance = std::max(worst_distance, std::abs(near[i].distance - near0[i].distance));
      const Vec3 back = near[i].position - offset;
      if ((back - near0[i].position).norm() <= tol) {
        ++num_same;
        continue;
      }
      worst_alternative =
          std::max({worst_alternative, std::abs((points[i] - back).norm() - near0[i].distance),
                    at_origin.closest_point(back).distance});
    }
    EXPECT_LE(worst_distance, tol) << worst_distance / diag << " of the diagonal";
    EXPECT_LE(worst_alternative, tol) << worst_alternative / diag << " of the diagonal";
    EXPECT_GE(num_same, 0.99 * mesh.num_faces());
  }
}

// The float frame also rescales: a torus of size 1e-40 (below float's normal range) or 1e36 (its
// squares overflow float) answers as the unit torus, scaled.
TEST(SurfaceQueryFrame, TinyAndHugeMeshesAnswerAsTheUnitOne) {
  const TriMesh unit = test::torus(48, 24, 1.0, 0.35);
  const SurfaceQuery q1(unit);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Vec3> points(200), dirs(200);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = Vec3(u(rng), u(rng), u(rng) / 3);
    dirs[i] = Vec3(u(rng), u(rng), u(rng));
  }
  for (double scale : {1e-40, 1e36}) {
    SCOPED_TRACE("scale " + std::to_string(scale));
    TriMesh m = unit;
    for (Vec3& p : m.positions) p *= scale;
    const SurfaceQuery qs(m);
    int num_hits = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_NEAR(qs.closest_point(points[i] * scale).distance / scale,
                  q1.closest_point(points[i]).distance, 1e-12);
      const auto h1 = q1.intersect(points[i], dirs[i]);
      const auto hs = qs.intersect(points[i] * scale, dirs[i] * scale);
      ASSERT_EQ(h1.has_value(), hs.has_value()) << "ray " << i;
      if (!h1) continue;
      ++num_hits;
      EXPECT_NEAR((hs->position / scale - h1->position).norm(), 0.0, 1e-9) << "ray " << i;
    }
    EXPECT_GT(num_hits, 50);
  }
  TriMesh wide = unit;
  for (Vec3& p : wide.positions) p *= 1e200;
  EXPECT_THROW(SurfaceQuery{wide}, InvalidInput);  // squared distances would overflow
}

TEST_F(SurfaceQueryTest, Throughput) {
  TriMesh fine = test::torus(512, 128, 1.0, 0.35);  // 131k faces
  Timer build;
  SurfaceQuery q(fine);
  double build_s = build.seconds();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Vec3> near(200000), far(20000);
  for (Vec3& p : near) {  // on-surface-ish samples, as the Metro distance and resampling issue
    const Face& f = fine.faces[rng() % fine.faces.size()];
    p = (fine.positions[f[0]] + fine.positions[f[1]] + fine.positions[f[2]]) / 3 +
        Vec3(unit(rng), unit(rng), unit(rng)) * 1e-3;
  }
  for (Vec3& p : far) p = Vec3(unit(rng) * 3 - 1.5, unit(rng) * 3 - 1.5, unit(rng) - 0.5);
  // Wall time and process CPU time (the machine is shared: CPU time is the steadier number).
  Timer t1;
  std::clock_t c1 = std::clock();
  auto d1 = q.distances(near);
  double near_s = t1.seconds(), near_cpu = double(std::clock() - c1) / CLOCKS_PER_SEC;
  Timer t2;
  auto d2 = q.distances(far);
  double far_s = t2.seconds();
  std::vector<Vec3> o(200000), dir(200000);
  for (size_t i = 0; i < o.size(); ++i) {
    double u = 2 * kPi * unit(rng);
    o[i] = Vec3(std::cos(u), std::sin(u), 0);
    dir[i] = Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
  }
  Timer t3;
  std::clock_t c3 = std::clock();
  auto hits = q.intersect_all(o, dir);
  double ray_s = t3.seconds(), ray_cpu = double(std::clock() - c3) / CLOCKS_PER_SEC;
  std::printf(
      "[throughput] torus %d faces: build %.3f s; closest point near surface %.2f M/s "
      "(%.2f M per CPU-s), random in box %.2f M/s; rays %.2f M/s (%.2f M per CPU-s)\n",
      fine.num_faces(), build_s, near.size() / near_s / 1e6, near.size() / near_cpu / 1e6,
      far.size() / far_s / 1e6, o.size() / ray_s / 1e6, o.size() / ray_cpu / 1e6);
  // The timed answers themselves, against brute force on a spread subset (every 2000th query):
  // the bounds the construction guarantees (distance < 2e-3, a hit from inside the tube) would
  // pass with wrong closest points or wrong hits.
  ASSERT_EQ(d1.size(), near.size());
  ASSERT_EQ(d2.size(), far.size());
  for (size_t i = 0; i < near.size(); i += 2000)
    ASSERT_NEAR(d1[i], brute_closest(fine, near[i]), kDistanceTolerance) << "near query " << i;
  for (size_t i = 0; i < far.size(); i += 200)
    ASSERT_NEAR(d2[i], brute_closest(fine, far[i]), kDistanceTolerance) << "far query " << i;
  for (size_t i = 0; i < o.size(); i += 2000) {
    ASSERT_TRUE(hits[i].has_value()) << "ray " << i;
    const double t = brute_ray(fine, o[i], dir[i], 0, 1e30);
    ASSERT_NEAR(hits[i]->distance, t * dir[i].norm(), kRayTolerance) << "ray " << i;
  }
}

}  // namespace
}  // namespace semireg::domain
