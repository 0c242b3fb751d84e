// The whole decomposition (paper §3) end to end: every qualifying catalog mesh gives a correct
// base mesh or a clean ProcessingError, never a wrong mesh (issue 3, "Done when").
#include "semireg/domain/decompose/decompose.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/topology.hpp"
#include "semireg/domain/query/surface_query.hpp"
#if SEMIREG_DECOMPOSE_CATALOG
#include "semireg/multires/convert.hpp"  // hierarchy_decompose_defaults()
#endif
#include "support/mesh_catalog.hpp"
#include "support/paths.hpp"

namespace semireg::domain {
namespace {

using test::CatalogMesh;

// The meshes issue 3 covers: one component, closed genus 0 or one boundary loop, >= 100 faces,
// and no defect left after validation (manifold, oriented, no zero-area faces). Computed from the
// catalog's validation reports, not listed by hand.
[[maybe_unused]] bool in_scope(const CatalogMesh& m) {
  const Topology& t = m.report.topology;
  return t.num_components == 1 && t.genus == 0 && t.num_boundary_loops <= 1 && t.is_manifold() &&
         t.oriented && m.report.num_zero_area_faces == 0 && m.mesh.num_faces() >= 100;
}

double signed_volume(const TriMesh& m) {
  double v = 0.0;
  for (const Face& f : m.faces)
    v += m.positions[f[0]].dot(m.positions[f[1]].cross(m.positions[f[2]]));
  return v / 6.0;
}

// Every property "Done when" asks of a base mesh; returns "" or what failed.
std::string check_base(const TriMesh& input, const BaseMesh& base) {
  const Topology in = analyze_topology(input);
  const Topology bt = analyze_topology(base.mesh);
  if (!bt.is_manifold()) return "not a 2-manifold";
  if (!bt.oriented) return "not consistently oriented";
  if (bt.num_components != 1) return std::to_string(bt.num_components) + " components";
  if (bt.euler_characteristic != in.euler_characteristic)
    return "Euler characteristic " + std::to_string(bt.euler_characteristic) +
           " != " + std::to_string(in.euler_characteristic);
  if (bt.num_boundary_loops != in.num_boundary_loops)
    return std::to_string(bt.num_boundary_loops) +
           " boundary loops != " + std::to_string(in.num_boundary_loops);
  if (base.face_region.size() != base.mesh.faces.size() ||
      base.face_uv.size() != base.mesh.faces.size())
    return "face_region / face_uv sizes";
  const double diag = bbox_diagonal(input);
  SurfaceQuery q(input);
  const std::vector<double> d = q.distances(base.mesh.positions);
  for (size_t v = 0; v < d.size(); ++v)
    if (!(d[v] <= 1e-6 * diag))
      return "base vertex " + std::to_string(v) + " is " + std::to_string(d[v] / diag) +
             " diagonals off the input surface";
  // Orientation against the input: closed meshes by the signed volume, open ones by the
  // area-weighted agreement of each base face's normal with the input normal under its centroid.
  if (in.num_boundary_loops == 0) {
    if (signed_volume(input) * signed_volume(base.mesh) <= 0.0)
      return "orientation flipped (volume)";
  } else {
    double agree = 0.0;
    for (const Face& f : base.mesh.faces) {
      const Vec3 &a = base.mesh.positions[f[0]], &b = base.mesh.positions[f[1]],
                 &c = base.mesh.positions[f[2]];
      SurfacePoint p = q.closest_point((a + b + c) / 3.0);
      if (p.face < 0) continue;
      const Face& g = input.faces[p.face];
      Vec3 n = (input.positions[g[1]] - input.positions[g[0]])
                   .cross(input.positions[g[2]] - input.positions[g[0]]);
      if (n.norm() > 0) agree += (b - a).cross(c - a).dot(n.normalized());
    }
    if (!(agree > 0.0)) return "orientation flipped (normals)";
  }
  for (size_t f = 0; f < base.mesh.faces.size(); ++f) {
    const Face& t = base.mesh.faces[f];
    double ang = min_triangle_angle_deg(base.mesh.positions[t[0]], base.mesh.positions[t[1]],
                                        base.mesh.positions[t[2]]);
    if (!(ang >= 2.0))
      return "face " + std::to_string(f) + " has a " + std::to_string(ang) + " degree angle";
  }
  return "";
}

struct Outcome {
  bool ok = false;        // a base mesh that passed every check
  bool rejected = false;  // a clean ProcessingError
  std::string what;       // failed check or error message
  int faces = 0;
  double seconds = 0.0;
  bool lens = false;           // the zoom lens was applied to the base
  bool lens_fallback = false;  // a lens was found but the base was built without it
};

Outcome run(const TriMesh& input, const DecomposeOptions& o = {}) {
  Outcome out;
  auto t0 = std::chrono::steady_clock::now();
  try {
    DecomposeReport rep;
    BaseMesh base = decompose(input, o, &rep);
    out.faces = base.mesh.num_faces();
    out.lens = rep.zoom_applied;
    for (const std::string& w : rep.warnings)
      out.lens_fallback |= w.rfind("zoom_lens: not applied", 0) == 0;
    out.what = check_base(input, base);
    out.ok = out.what.empty();
  } catch (const ProcessingError& e) {
    out.rejected = true;
    out.what = e.what();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

#if !SEMIREG_DECOMPOSE_CATALOG
// The fast tests load mushroom alone (the catalog loads all of data/meshes in every process).
const TriMesh& mushroom() {
  static const TriMesh m = load_mesh(test::mesh_path("mushroom.off"));
  return m;
}

TEST(Decompose, MushroomDefaultsGiveACorrectBase) {
  Outcome o = run(mushroom());
  EXPECT_TRUE(o.ok) << o.what;
  EXPECT_GE(o.faces, 20);
}

TEST(Decompose, MushroomSixClustersGivesTensOfFaces) {
  DecomposeOptions opt;
  opt.quantize.num_clusters = 6;
  DecomposeReport rep;
  BaseMesh base = decompose(mushroom(), opt, &rep);
  EXPECT_EQ(check_base(mushroom(), base), "");
  EXPECT_GE(base.mesh.num_faces(), 10);
  EXPECT_LT(base.mesh.num_faces(), 100);
  EXPECT_GE(rep.quantize.num_regions, 2);  // at least cap and stem
}

TEST(Decompose, LargerEpsilonNeverGivesMoreFacesOnMushroom) {
  int previous = -1;
  for (double eps : {1.0, 2.0, 4.0}) {
    DecomposeOptions opt;
    opt.simplify.epsilon_percent = eps;
    BaseMesh base = decompose(mushroom(), opt);
    EXPECT_EQ(check_base(mushroom(), base), "") << "epsilon " << eps;
    if (previous >= 0) {
      EXPECT_LE(base.mesh.num_faces(), previous) << "epsilon " << eps;
    }
    previous = base.mesh.num_faces();
  }
}

#else
// The whole catalog (default run since issue 18; ~20-35 s per configuration on a quiet machine,
// one configuration per process so ctest -j2 runs them side by side): a correct base or a clean
// ProcessingError for every mesh in scope, and the exact outcome docs/decomposition.md and
// docs/any_topology.md state for the pinned Debian catalog.
constexpr int kInScope = 54;  // meshes in scope in data/meshes (docs/decomposition.md, "The sweep")

void sweep(const DecomposeOptions& options, const char* label,
           const std::set<std::string>& expect_rejected, int expect_lenses) {
  std::vector<const CatalogMesh*> meshes;
  for (const CatalogMesh& m : test::catalog().all())
    if (in_scope(m)) meshes.push_back(&m);
  EXPECT_EQ(static_cast<int>(meshes.size()), kInScope) << "meshes in scope (pinned catalog)";
  std::set<std::string> rejected, wrong, lens_fallbacks;
  int lenses = 0;
  for (const CatalogMesh* m : meshes) {
    Outcome o = run(m->mesh, options);
    std::printf("decompose[%s] %-28s %6d faces  %-9s %4d base faces  %6.2f s  %s\n", label,
                m->name.c_str(), m->mesh.num_faces(),
                o.ok ? "ok" : (o.rejected ? "rejected" : "WRONG"), o.faces, o.seconds,
                o.what.c_str());
    std::fflush(stdout);
    EXPECT_TRUE(o.ok || o.rejected) << m->name << ": wrong base mesh: " << o.what;
    EXPECT_LT(o.seconds, 60.0) << m->name;
    if (o.rejected) rejected.insert(m->name);
    if (o.lens_fallback) lens_fallbacks.insert(m->name);
    lenses += o.lens;
    if (!o.ok && !o.rejected) wrong.insert(m->name);
  }
  EXPECT_EQ(rejected, expect_rejected) << "the meshes that give a ProcessingError";
  EXPECT_TRUE(wrong.empty());
  std::printf("decompose[%s]: %d bases with a zoom lens, %zu lens fallbacks\n", label, lenses,
              lens_fallbacks.size());
  EXPECT_EQ(lenses, expect_lenses) << "bases built with a zoom lens";
  EXPECT_TRUE(lens_fallbacks.empty()) << "a lens fell back on " << *lens_fallbacks.begin();
}

// The decomposition's own defaults (semireg decompose): 54 correct, 0 rejected, 0 wrong; the zoom
// lens applied on 17, none falls back (docs/any_topology.md, "Catalog"). It was 22 before the
// sharp features (issue 12): a component with sharp curves to follow gets no lens.
TEST(DecomposeCatalog, DecompositionDefaults) { sweep(DecomposeOptions{}, "decompose", {}, 17); }

// The configuration semireg convert uses (fidelity 1 epsilon): 54 correct too, the lens on 17
// (22 before the sharp features: components with sharp curves get no lens).
TEST(DecomposeCatalog, HierarchyDefaults) {
  sweep(multires::hierarchy_decompose_defaults(), "hierarchy", {}, 17);
}
#endif

}  // namespace
}  // namespace semireg::domain
