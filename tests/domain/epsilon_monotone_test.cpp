// Issue 3: a larger epsilon never gives more base faces. The fast part checks one of the two
// causes that broke it on fandisk on its own: the crossing refinement of simplify_curves (a
// shortcut that crosses another curve's own chain is the one refined, at a point that clears it).
// Then fandisk and part (CAD meshes with sharp features) are decomposed over coarse-to-fine
// epsilons, which also covers the other cause, the quality pass of triangulate adding points
// that could not repair their faces (about 2 s per mesh).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/simplify_curves.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/paths.hpp"

namespace semireg::domain {
namespace {

// A: a bump in uv (up to y = 0.2) that is flat in 3D, so 3D Douglas-Peucker keeps only its
// chord y = 0; it is the longer curve, so it is simplified first. B: a straight chain of many
// points from (0.5, 0.1) down to (0.5, -0.3), which crosses A's chord but not A. Refining B cannot
// clear the crossing (B's own chain crosses A's chord); A has to take a point above y = 0.1.
TEST(EpsilonMonotone, ShortcutCrossingAnotherCurvesChainIsTheOneRefined) {
  CutMesh cut;
  CurveToSimplify a;
  const int n = 100;
  for (int i = 0; i <= n; ++i) {
    const double x = double(i) / n;
    a.uv.emplace_back(x, 0.2 * std::sin(M_PI * x));
    a.position.emplace_back(x, 0.0, 0.0);
  }
  a.from_node = 0;
  a.to_node = 1;
  CurveToSimplify b;
  const int m = 60;
  for (int i = 0; i <= m; ++i) {
    const double y = 0.1 - 0.4 * double(i) / m;
    b.uv.emplace_back(0.5, y);
    b.position.emplace_back(0.5, y, 1.0);
  }
  b.from_node = 2;
  b.to_node = 3;
  SimplifyCurvesOptions o;
  o.epsilon_percent = 1.0;
  for (int order = 0; order < 2; ++order) {
    const std::vector<CurveToSimplify> curves =
        order ? std::vector<CurveToSimplify>{b, a} : std::vector<CurveToSimplify>{a, b};
    SimplifyCurvesReport rep;
    SimplifiedNetwork net = simplify_curves(curves, cut, 1.0, o, &rep);
    const SimplifiedCurve& sa = net.curves[order ? 1 : 0];
    const SimplifiedCurve& sb = net.curves[order ? 0 : 1];
    // One point on A clears B; B stays one segment (it was refined down its chain before).
    EXPECT_EQ(rep.num_conflict_refinements, 1) << "order " << order;
    EXPECT_EQ(sb.vertices.size(), 2u) << "order " << order;
    ASSERT_EQ(sa.vertices.size(), 3u) << "order " << order;
    EXPECT_GT(net.vertices[sa.vertices[1]].uv.y(), 0.1) << "order " << order;
  }
}

int base_faces(const TriMesh& mesh, double eps, std::string* what) {
  DecomposeOptions o;
  o.simplify.epsilon_percent = eps;
  DecomposeReport rep;
  try {
    BaseMesh base = decompose(mesh, o, &rep);
    return base.mesh.num_faces();
  } catch (const ProcessingError& e) {
    *what = e.what();
    return -1;
  }
}

// Coarse to fine: the face count never drops as epsilon shrinks. Measured before the fix
// (fandisk, 6 / 4 / 3 / 2 / 1.5 %): 166 / 140 / 134 / 158 / 172 base faces.
void expect_monotone(const std::string& name) {
  const TriMesh mesh = load_mesh(test::mesh_path(name));
  int previous = -1;
  double previous_eps = 0.0;
  for (double eps : {6.0, 4.0, 3.0, 2.0, 1.5}) {
    std::string what;
    const int faces = base_faces(mesh, eps, &what);
    std::printf("%s epsilon %.1f %%: %d base faces\n", name.c_str(), eps, faces);
    ASSERT_GT(faces, 0) << name << " epsilon " << eps << ": " << what;
    if (previous >= 0) {
      EXPECT_GE(faces, previous) << name << ": epsilon " << eps << " % gives fewer faces than "
                                 << previous_eps << " %";
    }
    previous = faces;
    previous_eps = eps;
  }
}

TEST(EpsilonMonotoneMeshes, Fandisk) { expect_monotone("fandisk.off"); }
TEST(EpsilonMonotoneMeshes, Part) { expect_monotone("part.off"); }

}  // namespace
}  // namespace semireg::domain
