// The conversion pipeline: level counts, samples on the surface, approximation error, report.
// The bunny quality check of issue 4 is convert_quality_test.cpp (default suite since issue 18).
#include "semireg/multires/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/simplify.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "support/paths.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;
using domain::Vec3;

constexpr double kOnSurface = 1e-6;  // samples vs input, relative to the diagonal

bool is_fallback(SampleKind k) {
  return k == SampleKind::kPlaneFallback || k == SampleKind::kClosestFallback;
}

// Largest distance of a non-fallback finest-level vertex to the input, relative.
double max_sample_distance(const TriMesh& input, const ConvertResult& r) {
  domain::SurfaceQuery q(input);
  double mx = 0.0;
  const Eigen::MatrixX3d& fin = r.hierarchy.finest();
  for (Eigen::Index i = 0; i < fin.rows(); ++i) {
    if (is_fallback(r.samples.kinds[static_cast<size_t>(i)])) continue;
    mx = std::max(mx, q.closest_point(fin.row(i).transpose()).distance);
  }
  return mx / domain::bbox_diagonal(input);
}

TEST(Convert, DefaultsAreValid) { EXPECT_NO_THROW(ConvertOptions{}.validate()); }

TEST(Convert, BadOptions) {
  ConvertOptions o;
  o.num_levels = 0;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o = {};
  o.base_faces = 2;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_THROW(convert(TriMesh{}), InvalidInput);
  // One range for L, the refiner's [1, 8], checked by validate() (before the base is built).
  o = {};
  o.num_levels = kMaxLoopLevels;
  EXPECT_NO_THROW(o.validate());
  o.num_levels = kMaxLoopLevels + 1;
  EXPECT_THROW(o.validate(), InvalidOptions);
  o.num_levels = 10;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

// mushroom on a 120-face QEM base, 3 levels, no reshoot pass, no error measures: each base
// vertex's finest sample is where the ray from its limit point meets the input.
ConvertOptions mushroom_qem120_options() {
  ConvertOptions o;
  o.num_levels = 3;
  o.domain = BaseDomain::simplify;
  o.base_faces = 120;
  o.reshoot_passes = 0;
  o.level_errors = LevelErrors::none;
  return o;
}

// Base interpolation (docs/convert.md step 2): the base's limit surface passes through the base
// vertices. Base vertices keep their index at every level and the finest level's vertex v < V_0
// is the limit point of base vertex v; with no reshoot pass its sample is where the ray from that
// limit point meets the input, i.e. the base vertex itself (an input vertex: QEM keeps vertex
// positions) when the limit passes through it. Without the iterations the limit shrinks away.
TEST(Convert, BaseLimitSurfacePassesThroughTheBaseVertices) {
  const TriMesh input = domain::load_mesh(test::mesh_path("mushroom.off"));
  domain::SimplifyOptions so;
  so.target_faces = 120;
  const TriMesh base = domain::simplify_mesh(input, so);  // the base convert builds
  auto worst_offset = [&](int iterations, ConvertReport* rep) {
    ConvertOptions o = mushroom_qem120_options();
    o.base_interpolation_iterations = iterations;
    o.base_interpolation_tangent = 0.0;  // the plain interpolation (the cap: the next test)
    const ConvertResult r = convert(input, o, rep);
    EXPECT_EQ(rep->base_vertices, base.num_vertices());
    double worst = 0.0;
    for (int v = 0; v < base.num_vertices(); ++v)
      worst = std::max(
          worst, (r.hierarchy.finest().row(v).transpose() - base.positions[size_t(v)]).norm());
    return worst / rep->diagonal;
  };
  ConvertReport with, without;
  const double on = worst_offset(30, &with), off = worst_offset(0, &without);
  std::printf("base vertex -> its finest sample: %.3g (30 iterations, residual %.3g), %.3g (off)\n",
              on, with.base_interpolation_residual / with.diagonal, off);
  // Measured (mushroom, 120-face QEM base, 30 iterations): residual |b - Lim(p)| 4.6e-6 of the
  // diagonal (the 1e-9 early stop is not reached), each base vertex's sample 3.2e-5 from it;
  // without the iterations 6.8 %. docs/convert.md states these.
  EXPECT_LT(with.base_interpolation_residual / with.diagonal, 1e-5);
  EXPECT_LT(on, 1e-4);
  EXPECT_GT(off, 1e-2);
}

// The tangential cap (base_interpolation.hpp): interior base vertices move along their normals
// and at most C x their edge length across; the open rim is interpolated in full. mushroom (an
// open cap: one 64-edge boundary loop) with a 120-face QEM base, no reshoot pass, so each base
// vertex's finest sample is where the ray from its limit point meets the input.
TEST(Convert, BaseInterpolationTangentCapKeepsTheRimAndUnfoldsTheCages) {
  const TriMesh input = domain::load_mesh(test::mesh_path("mushroom.off"));
  domain::SimplifyOptions so;
  so.target_faces = 120;
  const TriMesh base = domain::simplify_mesh(input, so);
  std::vector<int> rim_vertices;  // the base's boundary vertices
  {
    std::map<std::pair<int, int>, int> ef;
    for (const domain::Face& f : base.faces)
      for (size_t k = 0; k < 3; ++k) ++ef[std::minmax(f[k], f[(k + 1) % 3])];
    std::set<int> rim;
    for (const auto& [e, n] : ef)
      if (n == 1) rim.insert({e.first, e.second});
    rim_vertices.assign(rim.begin(), rim.end());
  }
  ASSERT_GT(rim_vertices.size(), 3u);
  auto run = [&](double cap, ConvertReport* rep,
                 double tip = ConvertOptions{}.base_interpolation_tip, double* worst = nullptr) {
    ConvertOptions o = mushroom_qem120_options();
    o.base_interpolation_tip = tip;
    o.base_interpolation_tangent = cap;
    const ConvertResult r = convert(input, o, rep);
    double rim = 0.0;  // worst rim vertex -> its finest sample
    for (const int v : rim_vertices)
      rim = std::max(rim,
                     (r.hierarchy.finest().row(v).transpose() - base.positions[size_t(v)]).norm());
    if (worst) {  // worst base vertex -> its finest sample
      *worst = 0.0;
      for (int v = 0; v < base.num_vertices(); ++v)
        *worst = std::max(
            *worst, (r.hierarchy.finest().row(v).transpose() - base.positions[size_t(v)]).norm() /
                        rep->diagonal);
    }
    return rim / rep->diagonal;
  };
  ConvertReport plain, capped, normal_only;
  const double rim_plain = run(0.0, &plain), rim_capped = run(0.3, &capped);
  const double rim_normal = run(1e-3, &normal_only);
  auto folds = [](const ConvertReport& r) {
    int n = 0;
    for (const LevelStats& l : r.levels) n += l.control_quality.folds_120;
    return n;
  };
  std::printf(
      "rim sample offsets %.3g / %.3g / %.3g; capped vertices %d / %d of %d; folds of "
      "all levels %d / %d / %d (plain / cap 0.3 / cap 0.001)\n",
      rim_plain, rim_capped, rim_normal, capped.base_interpolation_capped,
      normal_only.base_interpolation_capped, plain.base_vertices, folds(plain), folds(capped),
      folds(normal_only));
  EXPECT_EQ(plain.base_interpolation_capped, 0);
  EXPECT_GT(capped.base_interpolation_capped, 0);
  EXPECT_GE(normal_only.base_interpolation_capped, capped.base_interpolation_capped);
  // The rim is not capped: its samples stay at the base vertices with or without the cap.
  EXPECT_LT(rim_plain, 1e-4);
  EXPECT_LT(rim_capped, 1e-4);
  EXPECT_LT(rim_normal, 1e-4);
  // Measured: see the printf; the cap removes most of the plain interpolation's folds.
  EXPECT_LT(folds(capped), folds(plain));
  // The pull-back: capped moves that turn a control face against its base face are halved.
  std::printf("pulled back %d / %d; base faces turned %d / %d / %d (plain / cap 0.3 / 0.001)\n",
              capped.base_interpolation_pulled_back, normal_only.base_interpolation_pulled_back,
              plain.base_interpolation_turned, capped.base_interpolation_turned,
              normal_only.base_interpolation_turned);
  EXPECT_EQ(plain.base_interpolation_pulled_back, 0);
  EXPECT_GT(capped.base_interpolation_pulled_back, 0);                           // measured 4
  EXPECT_LT(capped.base_interpolation_turned, plain.base_interpolation_turned);  // 7 vs 24
  // The tips (first gap > tip x edge length) are freed, and the base vertices get closer to
  // their samples than with every interior vertex capped.
  ConvertReport no_tips, tips;
  double worst_no_tips = 0.0, worst_tips = 0.0;
  run(0.3, &no_tips, 0.0, &worst_no_tips);
  run(0.3, &tips, 0.2, &worst_tips);
  std::printf("tips %d / %d; worst base vertex -> sample %.3g / %.3g (tip 0 / 0.2)\n",
              no_tips.base_interpolation_tips, tips.base_interpolation_tips, worst_no_tips,
              worst_tips);
  EXPECT_EQ(no_tips.base_interpolation_tips, 0);
  EXPECT_GT(tips.base_interpolation_tips, 0);
  EXPECT_LT(worst_tips, worst_no_tips);
}

TEST(Convert, AutomaticBaseSize) {
  EXPECT_EQ(automatic_base_faces(75408, 5), 1031);  // 3.5 F / 4^(L-1)
  EXPECT_EQ(automatic_base_faces(75408, 6), 400);   // the floor, not 258
  EXPECT_EQ(automatic_base_faces(75408, 8), 400);
  EXPECT_EQ(automatic_base_faces(2918, 6), 365);  // head: F / 8
  EXPECT_EQ(automatic_base_faces(100, 6), 20);
  EXPECT_EQ(automatic_base_faces(4608, 4), 400);
  EXPECT_EQ(automatic_base_faces(4000000, 3), 20000);
}

TEST(Convert, MushroomQuick) {
  TriMesh input = domain::load_mesh(test::mesh_path("mushroom.off"));
  ConvertOptions o;
  o.num_levels = 4;
  o.domain = BaseDomain::simplify;
  o.base_faces = 120;
  o.error_samples = 20000;
  o.repair.iterations = 4;  // the samples stay on the surface (checked below)
  ConvertReport rep;
  ConvertResult r = convert(input, o, &rep);
  const Hierarchy& h = r.hierarchy;
  ASSERT_EQ(h.num_levels, 4);
  EXPECT_LE(rep.repair.bad_faces_after, rep.repair.bad_faces_before);
  EXPECT_EQ(rep.repair.coincident_after, 0);
  EXPECT_GE(rep.repair.iterations, rep.repair.bad_faces_before > 0 ? 1 : 0);
  EXPECT_LE(rep.base_faces, 120);
  EXPECT_EQ(rep.levels.size(), 4u);
  const domain::Topology ti = domain::analyze_topology(input);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(rep.levels[j].num_faces, rep.base_faces << (2 * j));
    domain::Topology tj = domain::analyze_topology(h.level_mesh(j));
    EXPECT_EQ(tj.euler_characteristic, ti.euler_characteristic) << j;
    EXPECT_EQ(tj.num_boundary_loops, ti.num_boundary_loops) << j;
    EXPECT_TRUE(rep.levels[j].limit.measured);
  }
  EXPECT_EQ(rep.resample.num_samples, h.finest().rows());
  EXPECT_LE(max_sample_distance(input, r), kOnSurface);
  EXPECT_LE(rep.max_sample_distance / rep.diagonal, kOnSurface);
  // A fine enough hierarchy approximates the input: finest limit surface within 1 % (Hausdorff).
  EXPECT_LT(rep.levels.back().limit.hausdorff / rep.diagonal, 0.01);
  // Coarser levels are (weakly) worse than the finest.
  EXPECT_GE(rep.levels[0].limit.rms_to_input, rep.levels.back().limit.rms_to_input);
  // The report is valid JSON with the documented keys.
  nlohmann::json j = nlohmann::json::parse(rep.to_json());
  EXPECT_EQ(j["levels"].size(), 4u);
  EXPECT_EQ(j["base"]["faces"], rep.base_faces);
  EXPECT_TRUE(j["levels"][3]["limit_error"]["remesh_to_input"].contains("mean"));
  EXPECT_TRUE(j["seconds"].contains("analysis"));
  EXPECT_EQ(j["repair"]["samples_moved"].get<int>(), rep.repair.num_repaired);
  // Fold statistics of every level's control mesh, as domain::measure_mesh_quality measures it.
  for (int l = 0; l < 4; ++l) {
    const LevelStats& s = rep.levels[static_cast<size_t>(l)];
    ASSERT_TRUE(s.quality_measured) << l;
    const domain::MeshQuality q = domain::measure_mesh_quality(h.level_mesh(l));
    EXPECT_EQ(s.control_quality.num_faces, rep.levels[l].num_faces) << l;
    EXPECT_EQ(s.control_quality.folds_120, q.folds_120) << l;
    EXPECT_EQ(s.control_quality.interior_edges, q.interior_edges) << l;
    EXPECT_EQ(s.control_quality.coincident_vertices, q.coincident_vertices) << l;
    EXPECT_GE(s.control_quality.faces_opposing_reference, 0) << l;
    EXPECT_EQ(j["levels"][l]["control_quality"]["folds"]["over_120"].get<int>(), q.folds_120);
  }
  EXPECT_EQ(rep.levels[3].limit_quality.num_faces, rep.levels[3].num_faces);
  EXPECT_TRUE(j["levels"][3].contains("limit_quality"));
  EXPECT_FALSE(j["levels"][0].contains("limit_quality"));
  // Within the 1 % Hausdorff above: no far-from-input warning at the default threshold.
  auto far_warning = [](const ConvertReport& report) {
    for (const std::string& w : report.warnings)
      if (w.find("out of reach") != std::string::npos) return true;
    return false;
  };
  EXPECT_FALSE(far_warning(rep));
  // The same hierarchy measured against a threshold below its Hausdorff distance warns.
  o.warn_hausdorff_percent = 0.5 * 100.0 * rep.levels.back().limit.hausdorff / rep.diagonal;
  ConvertReport strict;
  convert(input, o, &strict);
  EXPECT_TRUE(far_warning(strict));
  o.warn_hausdorff_percent = 0.0;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

TEST(Convert, DecompositionBaseWithParametricResampling) {
  TriMesh input = domain::load_mesh(test::mesh_path("mushroom.off"));
  ConvertOptions o;
  o.num_levels = 3;
  ASSERT_EQ(o.domain, BaseDomain::decompose);  // the default
  o.resample_mode = ResampleMode::param;
  o.level_errors = LevelErrors::finest;
  o.error_samples = 20000;
  ConvertReport rep;
  ConvertResult r = convert(input, o, &rep);
  EXPECT_EQ(rep.domain, "decompose");
  EXPECT_FALSE(rep.decomposition_json.empty());
  EXPECT_EQ(rep.levels[2].num_faces, rep.base_faces * 16);
  // Every sample placed through p^-1, exactly on the input, no rays.
  EXPECT_EQ(rep.resample.num_parametric, rep.resample.num_samples);
  EXPECT_EQ(rep.resample.num_hits, 0);
  for (SampleKind k : r.samples.kinds) ASSERT_EQ(k, SampleKind::kParametric);
  EXPECT_LE(max_sample_distance(input, r), kOnSurface);
  // The faces reported for the samples are the input faces they lie on.
  for (size_t i = 0; i < r.samples.faces.size(); i += 97) {
    const int f = r.samples.faces[i];
    ASSERT_GE(f, 0);
    ASSERT_LT(f, input.num_faces());
    const auto& t = input.faces[static_cast<size_t>(f)];
    const Vec3 p = r.hierarchy.finest().row(static_cast<Eigen::Index>(i)).transpose();
    const Vec3 n = (input.positions[t[1]] - input.positions[t[0]])
                       .cross(input.positions[t[2]] - input.positions[t[0]]);
    EXPECT_LE(std::abs(n.normalized().dot(p - input.positions[t[0]])), 1e-9 * rep.diagonal) << i;
  }
  // Parametric resampling needs the decomposition's parametric triangles.
  o.domain = BaseDomain::simplify;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_EQ(parse_base_domain("decompose"), BaseDomain::decompose);
  EXPECT_THROW(parse_base_domain("voronoi"), InvalidOptions);
  EXPECT_THROW(parse_resample_mode("rays"), InvalidOptions);
}

}  // namespace
}  // namespace semireg::multires
