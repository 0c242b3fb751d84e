// Issue 4's quality check of the conversion: bunny00.off, L = 6, with the decomposition base (the
// default), a QEM base of 262 faces (the paper's bunny base size) and a QEM base of 524 faces;
// samples on the surface, mean distance and Hausdorff, colour transfer. In the default run since
// issue 18 (~5-25 s per configuration, one per process). docs/convert.md has the measured table;
// the bounds below sit close to today's figures (about 1.1-1.4x) so that a regression fails
// well before issue 4's own bounds (0.0015 %, 0.5 %) would.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "semireg/multires/convert.hpp"
#include "support/paths.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;
using domain::Vec3;

constexpr double kOnSurface = 1e-6;       // samples vs input, relative to the diagonal
constexpr double kMeanPercent = 0.0015;   // issue 4 (the paper's bound), % of the diagonal
constexpr long kErrorSamples = 200000;    // per direction, as docs/convert.md's table
constexpr double kColorTolerance = 1e-4;  // float colours

bool is_fallback(SampleKind k) {
  return k == SampleKind::kPlaneFallback || k == SampleKind::kClosestFallback;
}

// One conversion of bunny00 (L = 6) per configuration, shared by the tests of that configuration.
struct ConvertRun {
  ConvertReport report;
  ConvertResult result;
};
enum class Config { decompose, simplify262, simplify524 };

const TriMesh& bunny() {
  static const TriMesh* m = [] {
    auto* t = new TriMesh(domain::load_mesh(test::mesh_path("bunny00.off")));
    // Colours from the normals, for the colour-transfer check.
    for (const Vec3& v : domain::vertex_normals(*t))
      t->colors.push_back({static_cast<float>(0.5 * (v.x() + 1)),
                           static_cast<float>(0.5 * (v.y() + 1)),
                           static_cast<float>(0.5 * (v.z() + 1))});
    return t;
  }();
  return *m;
}

const ConvertRun& run(Config c) {
  static std::map<Config, ConvertRun*> runs;
  auto it = runs.find(c);
  if (it != runs.end()) return *it->second;
  ConvertOptions o;
  o.num_levels = 6;
  o.error_samples = kErrorSamples;
  o.level_errors = LevelErrors::finest;
  if (c != Config::decompose) {
    o.domain = BaseDomain::simplify;
    o.base_faces = c == Config::simplify262 ? 262 : 524;
  }
  auto* r = new ConvertRun;
  r->result = convert(bunny(), o, &r->report);
  const double d = r->report.diagonal;
  const LevelError& fin = r->report.finest_control;
  const LevelError& lim = r->report.levels.back().limit;
  std::cout << "bunny00 L=6 " << r->report.domain << " base " << r->report.base_faces << " faces, "
            << r->report.resample.num_samples << " samples: finest control mesh mean remesh->input "
            << 100 * fin.mean_to_input / d << " %, input->remesh " << 100 * fin.mean_from_input / d
            << " %, Hausdorff " << 100 * fin.hausdorff / d << " %; finest limit surface mean "
            << 100 * lim.mean_to_input / d << " %, Hausdorff " << 100 * lim.hausdorff / d << " %\n";
  runs[c] = r;
  return *r;
}

void expect_samples_on_surface(const ConvertRun& r) {
  EXPECT_EQ(r.result.hierarchy.finest().rows(), r.report.resample.num_samples);
  domain::SurfaceQuery q(bunny());
  const Eigen::MatrixX3d& fin = r.result.hierarchy.finest();
  double worst = 0.0;
  int fallbacks = 0;
  for (Eigen::Index i = 0; i < fin.rows(); ++i) {
    if (is_fallback(r.result.samples.kinds[static_cast<size_t>(i)])) {
      ++fallbacks;
      continue;
    }
    worst = std::max(worst, q.closest_point(fin.row(i).transpose()).distance);
  }
  EXPECT_EQ(fallbacks, r.report.resample.num_fallbacks());
  EXPECT_LE(worst / r.report.diagonal, kOnSurface);
  std::cout << r.report.resample.brief() << "\n";
}

void expect_colours_match(const ConvertResult& res) {
  const auto& colors = res.hierarchy.colors;
  ASSERT_EQ(colors.size(), static_cast<size_t>(res.hierarchy.finest().rows()));
  // Expected: barycentric interpolation of the input colours at the sample, computed here from
  // the face the sample lies on.
  const TriMesh& in = bunny();
  double worst = 0.0;
  for (size_t i = 0; i < colors.size(); ++i) {
    const int f = res.samples.faces[i];
    ASSERT_GE(f, 0);
    const auto& t = in.faces[static_cast<size_t>(f)];
    const Vec3 p = res.hierarchy.finest().row(static_cast<Eigen::Index>(i)).transpose();
    const Vec3 a = in.positions[t[0]], b = in.positions[t[1]], c = in.positions[t[2]];
    // Barycentric coordinates of p in triangle abc.
    const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0),
                 d21 = v2.dot(v1);
    const double den = d00 * d11 - d01 * d01;
    const double wb = (d11 * d20 - d01 * d21) / den, wc = (d00 * d21 - d01 * d20) / den,
                 wa = 1 - wb - wc;
    for (int ch = 0; ch < 3; ++ch) {
      double e = wa * in.colors[t[0]][ch] + wb * in.colors[t[1]][ch] + wc * in.colors[t[2]][ch];
      worst = std::max(worst, std::abs(e - colors[i][ch]));
    }
  }
  EXPECT_LT(worst, kColorTolerance);
}

double percent(const ConvertRun& r, double d) { return 100 * d / r.report.diagonal; }

// The errors were computed (a LevelError left at its defaults would pass every bound).
void expect_measured(const ConvertRun& r) {
  ASSERT_TRUE(r.report.finest_control.measured);
  ASSERT_FALSE(r.report.levels.empty());
  ASSERT_TRUE(r.report.levels.back().limit.measured);
  EXPECT_GT(r.report.finest_control.hausdorff, 0.0);
  EXPECT_GT(r.report.levels.back().limit.mean_to_input, 0.0);
}

// --- The decomposition base (the default; the configuration issue 4 names once it has landed).
// (CTest runs every TEST in its own process: one TEST per configuration, one conversion each.)
TEST(BunnyQuality, Decomposition) {
  expect_samples_on_surface(run(Config::decompose));
  expect_colours_match(run(Config::decompose).result);
  // Issue 4's bounds with this base. Measured (0ade51e, zoom lens on, the hierarchy's fidelity
  // pass at 1 epsilon, 200000 error samples): 498 base faces, 254978 samples; finest control
  // mesh mean remesh->input 0.00133 %, input->remesh 0.00133 %, Hausdorff 0.071 %; finest limit
  // surface mean 0.00325 %, Hausdorff 0.092 %. At the decomposition's own 3 epsilon (384 faces)
  // the base cut across the feet and the finest level folded there: Hausdorff 1.75 %.
  const ConvertRun& r = run(Config::decompose);
  expect_measured(r);
  EXPECT_NEAR(r.report.base_faces, 498, 8);
  // The solver real runs use: levels 3 and 4 (15938, 63746 control points) by CG, converged.
  EXPECT_EQ(r.report.analysis.level_solver,
            (std::vector<std::string>{"cholmod", "cholmod", "cholmod", "cg", "cg"}));
  const LevelError& fin = r.report.finest_control;
  const LevelError& lim = r.report.levels.back().limit;
  EXPECT_LT(percent(r, fin.mean_to_input), kMeanPercent);
  EXPECT_LT(percent(r, fin.mean_from_input), kMeanPercent);
  EXPECT_LT(percent(r, fin.hausdorff), 0.1);
  EXPECT_LT(percent(r, lim.mean_to_input), 0.004);
  EXPECT_LT(percent(r, lim.hausdorff), 0.12);
}

// --- QEM base of 262 faces (the paper's bunny base size; issue 4's fallback configuration).
TEST(BunnyQuality, Simplify262) {
  // GAP: mean remesh->input is 0.0020 % (bound 0.0015 %). It is the chord error of the remesh:
  // the 134146 samples lie on the input (< 1e-6), and the mean falls as h^2 with the sample
  // spacing h (L = 7: 0.0006 %; 524 base faces at L = 6: 0.0010 %, see below). Local tangential
  // relaxation of the samples did not change it (the spread follows the base's face sizes).
  // Measured (0ade51e): mean 0.00201 % / 0.00202 %, Hausdorff 0.087 %; limit 0.0050 %, 0.125 %.
  const ConvertRun& r = run(Config::simplify262);
  expect_measured(r);
  EXPECT_LE(r.report.base_faces, 262);
  EXPECT_GE(r.report.base_faces, 260);
  EXPECT_EQ(r.report.resample.num_samples, 134146);
  expect_samples_on_surface(r);
  expect_colours_match(r.result);
  const LevelError& fin = r.report.finest_control;
  EXPECT_LT(percent(r, fin.mean_to_input), 0.0025);
  EXPECT_LT(percent(r, fin.mean_from_input), 0.0025);
  EXPECT_LT(percent(r, fin.hausdorff), 0.12);
  EXPECT_LT(percent(r, r.report.levels.back().limit.hausdorff), 0.16);
}

// --- QEM base of 524 faces: the decomposition's sample count with a QEM base; meets issue 4.
TEST(BunnyQuality, Simplify524) {
  // Measured (0ade51e): mean 0.00103 %, Hausdorff 0.047 %; limit 0.0025 %, 0.080 %.
  const ConvertRun& r = run(Config::simplify524);
  expect_measured(r);
  EXPECT_LE(r.report.base_faces, 524);
  EXPECT_GE(r.report.base_faces, 522);
  expect_samples_on_surface(r);
  const LevelError& fin = r.report.finest_control;
  EXPECT_LT(percent(r, fin.mean_to_input), kMeanPercent);
  EXPECT_LT(percent(r, fin.hausdorff), 0.07);
  EXPECT_LT(percent(r, r.report.levels.back().limit.hausdorff), 0.11);
}

// docs/convert.md, Errors: femur (genus 2) at the convert defaults (L = 5, decomposition base)
// is far from the input, and a QEM base of the same size less so; both say it with
// convert.far-from-input. Measured (8f4fbd0): decomposition base 424 faces, finest limit
// Hausdorff 3.60 %; QEM base of 424 faces 2.15 % (3 s and 5 s).
struct FemurRun {
  ConvertReport report;
  double hausdorff_percent = 0;
  int far_warnings = 0;
};

FemurRun convert_femur(const ConvertOptions& o) {
  const TriMesh m = domain::load_mesh(test::mesh_path("femur.off"));
  FemurRun r;
  (void)convert(m, o, &r.report);
  const LevelError& lim = r.report.levels.back().limit;
  EXPECT_TRUE(lim.measured);
  r.hausdorff_percent = 100.0 * lim.hausdorff / r.report.diagonal;
  for (const std::string& w : r.report.warnings)
    r.far_warnings += warning_code(w) == "convert.far-from-input";
  std::cout << "femur " << r.report.domain << " base " << r.report.base_faces
            << " faces: finest limit Hausdorff " << r.hausdorff_percent << " %\n";
  return r;
}

TEST(FemurFarFromInput, BothBasesWarnAndTheQemBaseIsCloser) {
  ConvertOptions deco;  // the convert defaults
  const FemurRun d = convert_femur(deco);
  EXPECT_EQ(d.report.domain, "decompose");
  EXPECT_GT(d.report.base_faces, 380);
  EXPECT_LT(d.report.base_faces, 470);
  EXPECT_GT(d.hausdorff_percent, deco.warn_hausdorff_percent);
  EXPECT_GT(d.hausdorff_percent, 3.0);
  EXPECT_LT(d.hausdorff_percent, 4.5);
  EXPECT_EQ(d.far_warnings, 1);

  ConvertOptions qem;
  qem.domain = BaseDomain::simplify;
  qem.base_faces = d.report.base_faces;
  const FemurRun q = convert_femur(qem);
  EXPECT_LE(q.report.base_faces, qem.base_faces);
  EXPECT_GE(q.report.base_faces, qem.base_faces - 2);
  EXPECT_GT(q.hausdorff_percent, qem.warn_hausdorff_percent);
  EXPECT_LT(q.hausdorff_percent, 2.7);
  EXPECT_LT(q.hausdorff_percent, d.hausdorff_percent);
  EXPECT_EQ(q.far_warnings, 1);
}

// Issue 11 item 2: cow.off's finest level at the convert defaults (L = 5) had 3 pairs of
// distinct vertices at exactly one position (guards that took the closest point, all at one
// input vertex of a leg or a horn); welded, the level was not the input's sphere (chi 7).
// The resampler now moves such samples apart (ResampleOptions::separate_coincident).
int finest_coincident(const ConvertOptions& o, ConvertReport* rep) {
  const TriMesh m = domain::load_mesh(test::mesh_path("cow.off"));
  ConvertOptions run = o;
  run.level_errors = LevelErrors::none;
  (void)convert(m, run, rep);
  EXPECT_TRUE(rep->levels.back().quality_measured);
  return rep->levels.back().control_quality.coincident_vertices;
}

TEST(CowFinestLevel, HasNoCoincidentVertices) {
  ConvertReport plain_report, report;
  ConvertOptions plain;
  plain.resample.separate_coincident = false;
  // The tangential cap of the base interpolation (default since 2026-12-24) happens to avoid
  // cow's three pairs; without it they come back, and the separation is what removes them.
  plain.base_interpolation_tangent = 0.0;
  EXPECT_GT(finest_coincident(plain, &plain_report), 0);  // 3 on main at 36da220
  EXPECT_EQ(finest_coincident(ConvertOptions{}, &report), 0);
  EXPECT_EQ(report.resample.num_coincident_left, 0);
}

}  // namespace
}  // namespace semireg::multires
