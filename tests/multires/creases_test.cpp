// Sharp features (OpenSubdiv crease and corner tags on the base) through the refiner and the
// hierarchy: differential against an independently built OpenSubdiv refiner with the same tags,
// inherited tags per level, a creased cube whose limit stays the cube, analysis -> synthesis
// and the .smr round trip with creases, and the rejection of bad tags.
#include <gtest/gtest.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/multires/crease_tags.hpp"
#include "semireg/multires/hierarchy.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "semireg/multires/loop_refiner.hpp"
#include "semireg/multires/usd_writer.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

namespace semireg::multires {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using domain::CornerVertex;
using domain::CreaseEdge;
using domain::TriMesh;
using domain::Vec3;

constexpr double kTol = 1e-12;

// The cube [-1, 1]^3 as 12 triangles, counter-clockwise seen from outside; its 12 cube edges
// infinitely sharp (the face diagonals smooth) and its 8 vertices corners when asked.
TriMesh creased_cube(bool with_corners, double sharpness = domain::kInfiniteSharpness) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  m.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
      if (!(a & bit)) m.creases.push_back({a, a | bit, sharpness});
  if (with_corners)
    for (int v = 0; v < 8; ++v) m.corners.push_back({v, sharpness});
  return m;
}

// A torus with a ring of infinitely sharp edges, a semi-sharp ring (2.5) and semi-sharp
// corners (1.5 and 4): every kind of tag OpenSubdiv has.
TriMesh tagged_torus() {
  TriMesh m = test::torus(8, 6, 2.0, 0.7);
  auto v = [](int i, int j) { return i * 6 + j; };  // i around the axis, j around the tube
  for (int i = 0; i < 8; ++i) {
    m.creases.push_back({v(i, 0), v((i + 1) % 8, 0), domain::kInfiniteSharpness});  // ring j = 0
    m.creases.push_back({v(i, 3), v((i + 1) % 8, 3), 2.5});                         // ring j = 3
  }
  m.corners = {{v(1, 2), 1.5}, {v(4, 5), 4.0}};
  return m;
}

// A grid (open, pinned corners) with a semi-sharp diagonal path and one boundary edge tagged.
TriMesh tagged_grid() {
  TriMesh m = test::bumped(test::grid(4, 4));
  for (int k = 0; k + 1 < 5; ++k) m.creases.push_back({k * 5 + k, (k + 1) * 5 + k + 1, 3.0});
  m.creases.push_back({0, 1, domain::kInfiniteSharpness});  // boundary: sharp anyway
  m.corners = {{4, 2.0}, {12, 0.5}};                        // a pinned corner and an interior
  return m;
}

struct P3 {
  double v[3];
  // OpenSubdiv's primvar interface names these.
  void Clear(void* = nullptr) { v[0] = v[1] = v[2] = 0; }  // NOLINT(readability-identifier-naming)
  void AddWithWeight(const P3& s, double w) {              // NOLINT(readability-identifier-naming)
    for (int c = 0; c < 3; ++c) v[c] += w * s.v[c];
  }
};

// The reference, written from OpenSubdiv's documentation: tags straight from the TriMesh
// (OpenSubdiv itself resolves duplicates and boundary edges), pinned one-face corners.
struct Reference {
  std::vector<int> nverts, indices, pairs, corners;
  std::vector<float> crease_w, corner_w;
  std::unique_ptr<Far::TopologyRefiner> refiner;
  Reference(const TriMesh& m, int max_level) {
    std::map<int, int> valence;
    std::map<std::pair<int, int>, int> use;
    for (auto& f : m.faces)
      for (int k = 0; k < 3; ++k) {
        ++valence[f[k]];
        ++use[std::minmax(f[k], f[(k + 1) % 3])];
      }
    std::map<int, float> cs;
    for (auto& [e, n] : use)
      if (n == 1)
        for (int v : {e.first, e.second})
          if (valence[v] == 1) cs[v] = Sdc::Crease::SHARPNESS_INFINITE;
    for (const CornerVertex& c : m.corners) cs[c.v] = std::max(cs[c.v], float(c.sharpness));
    for (auto [v, s] : cs) corners.push_back(v), corner_w.push_back(s);
    for (const CreaseEdge& c : m.creases) {
      pairs.insert(pairs.end(), {c.v0, c.v1});
      crease_w.push_back(float(c.sharpness));
    }
    for (auto& f : m.faces) indices.insert(indices.end(), f.begin(), f.end());
    nverts.assign(m.faces.size(), 3);
    Far::TopologyDescriptor d;
    d.numVertices = m.num_vertices();
    d.numFaces = m.num_faces();
    d.numVertsPerFace = nverts.data();
    d.vertIndicesPerFace = indices.data();
    d.numCorners = int(corners.size());
    d.cornerVertexIndices = corners.data();
    d.cornerWeights = corner_w.data();
    d.numCreases = int(crease_w.size());
    d.creaseVertexIndexPairs = pairs.data();
    d.creaseWeights = crease_w.data();
    Sdc::Options o;
    o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    o.SetCreasingMethod(Sdc::Options::CREASE_UNIFORM);
    using F = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    refiner.reset(F::Create(d, F::Options(Sdc::SCHEME_LOOP, o)));
    Far::TopologyRefiner::UniformOptions uo(max_level);
    uo.fullTopologyInLastLevel = true;
    refiner->RefineUniform(uo);
  }
};

std::vector<P3> to_p3(const Eigen::MatrixX3d& x) {
  std::vector<P3> p(size_t(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (int k = 0; k < 3; ++k) p[size_t(i)].v[k] = x(i, k);
  return p;
}
double max_diff(const Eigen::MatrixX3d& a, const std::vector<P3>& b) {
  double e = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(a(i, k) - b[size_t(i)].v[k]));
  return e;
}

struct Case {
  const char* name;
  TriMesh mesh;
  int levels;
};
std::vector<Case> cases() {
  return {{"cube", creased_cube(true), 5},
          {"cube_semisharp", creased_cube(false, 2.0), 4},
          {"torus", tagged_torus(), 4},
          {"grid", tagged_grid(), 4}};
}

TEST(Creases, refinement_limit_and_matrices_equal_opensubdiv_with_the_same_tags) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    ASSERT_TRUE(r.has_creases());
    Reference ref(c.mesh, c.levels - 1);
    Eigen::MatrixX3d x = test::positions(c.mesh);
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      for (int k = 0; k < 3; ++k) x(i, k) += noise(rng);
    Far::PrimvarRefinerReal<double> pr(*ref.refiner);
    std::vector<P3> cur = to_p3(x);
    Eigen::MatrixX3d mine = x;
    for (int l = 1; l < c.levels; ++l) {
      std::vector<P3> next(size_t(ref.refiner->GetLevel(l).GetNumVertices()));
      P3* out = next.data();
      pr.Interpolate(l, cur.data(), out);
      cur.swap(next);
      mine = r.refine(l - 1, mine);
      ASSERT_EQ(mine.rows(), Eigen::Index(cur.size()));
      EXPECT_LE(max_diff(mine, cur), kTol) << "level " << l;
      if (l + 1 < c.levels) continue;
      EXPECT_LE(max_diff(r.subdivision_matrix(0) * x, cur), kTol);
    }
    std::vector<P3> lp(cur.size()), t1(cur.size()), t2(cur.size());
    P3 *o1 = lp.data(), *o2 = t1.data(), *o3 = t2.data();
    pr.Limit(cur.data(), o1, o2, o3);
    Eigen::MatrixX3d pos, nrm;
    r.limit(mine, &pos, &nrm);
    EXPECT_LE(max_diff(pos, lp), kTol);
    double nerr = 0;
    for (Eigen::Index i = 0; i < pos.rows(); ++i) {
      const Vec3 n = Vec3(t1[size_t(i)].v[0], t1[size_t(i)].v[1], t1[size_t(i)].v[2])
                         .cross(Vec3(t2[size_t(i)].v[0], t2[size_t(i)].v[1], t2[size_t(i)].v[2]));
      if (n.norm() > 1e-300)
        nerr = std::max(nerr, (n.normalized() - nrm.row(i).transpose()).norm());
    }
    EXPECT_LE(nerr, 1e-10);
    // The creases change the surface: the untagged refinement differs.
    TriMesh plain = c.mesh;
    plain.creases.clear();
    plain.corners.clear();
    LoopRefiner smooth(plain, {c.levels});
    EXPECT_GT((smooth.refine_to(0, c.levels - 1, x) - mine).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(Creases, every_level_lists_the_tags_opensubdiv_inherited) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    Reference ref(c.mesh, c.levels - 1);
    for (int l = 0; l < c.levels; ++l) {
      const Far::TopologyLevel& tl = ref.refiner->GetLevel(l);
      std::map<std::pair<int, int>, double> expected;
      for (int e = 0; e < tl.GetNumEdges(); ++e)
        if (tl.GetEdgeSharpness(e) > 0 && tl.GetEdgeFaces(e).size() == 2) {
          Far::ConstIndexArray ev = tl.GetEdgeVertices(e);
          expected[std::minmax(ev[0], ev[1])] = tl.GetEdgeSharpness(e);
        }
      std::map<std::pair<int, int>, double> got;
      for (const CreaseEdge& e : r.creases(l)) got[std::minmax(e.v0, e.v1)] = e.sharpness;
      EXPECT_EQ(got, expected) << "level " << l;
      // The mesh of a level carries them for the writers.
      EXPECT_EQ(r.mesh(l, Eigen::MatrixX3d::Zero(r.num_vertices(l), 3)).creases.size(),
                r.creases(l).size());
    }
  }
  // Infinitely sharp: each crease edge splits in two per level; semi-sharp: 1 less per level.
  LoopRefiner cube(creased_cube(true), {4});
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(int(cube.creases(l).size()), 12 << l);
    EXPECT_EQ(int(cube.corners(l).size()), 8);
  }
  LoopRefiner semi(creased_cube(false, 2.0), {4});
  EXPECT_EQ(semi.creases(1).size(), 24u);
  for (const CreaseEdge& e : semi.creases(1)) EXPECT_DOUBLE_EQ(e.sharpness, 1.0);
  EXPECT_TRUE(semi.creases(2).empty());
  LoopRefiner grid_r(tagged_grid(), {3});
  EXPECT_EQ(grid_r.creases(0).size(), 4u);  // the boundary edge is sharp by the boundary rule
  // Corner 4 is a pinned boundary corner too (infinitely sharp: max); 12's 0.5 is gone at level 1.
  ASSERT_EQ(grid_r.corners(0).size(), 2u);
  EXPECT_DOUBLE_EQ(grid_r.corners(0)[0].sharpness, domain::kInfiniteSharpness);
  EXPECT_DOUBLE_EQ(grid_r.corners(0)[1].sharpness, 0.5);
  ASSERT_EQ(grid_r.corners(1).size(), 1u);
  EXPECT_EQ(grid_r.corners(1)[0].v, 4);
  LoopRefiner torus_r(tagged_torus(), {4});
  ASSERT_EQ(torus_r.corners(2).size(), 1u);       // 1.5 -> 0.5 -> gone; 4 -> 3 -> 2
  EXPECT_EQ(torus_r.corners(2)[0].v, 4 * 6 + 5);  // vertex (4, 5) of tagged_torus
  EXPECT_DOUBLE_EQ(torus_r.corners(2)[0].sharpness, 2.0);
}

// Every point of the limit surface lies on the surface of the cube [-1, 1]^3 (some |coordinate|
// is 1, none exceeds it); returns the largest violation.
double off_cube(const Eigen::MatrixX3d& p) {
  double worst = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double m = p.row(i).cwiseAbs().maxCoeff();
    worst = std::max(worst, std::abs(m - 1.0));
  }
  return worst;
}

TEST(Creases, limit_of_a_creased_cube_base_is_the_cube) {
  const TriMesh cube = creased_cube(true);
  LoopRefiner r(cube, {5});
  Eigen::MatrixX3d fine = r.refine_to(0, 4, test::positions(cube)), pos, nrm;
  EXPECT_LE(off_cube(fine), kTol);
  r.limit(fine, &pos, &nrm);
  EXPECT_LE(off_cube(pos), kTol);
  // Face interiors keep the face normal.
  for (Eigen::Index i = 0; i < pos.rows(); ++i) {
    const Vec3 p = pos.row(i).transpose();
    int on = 0, axis = 0;
    for (int k = 0; k < 3; ++k)
      if (std::abs(std::abs(p[k]) - 1.0) < 1e-9) ++on, axis = k;
    if (on != 1) continue;
    EXPECT_NEAR(std::abs(nrm(i, axis)), 1.0, 1e-9) << "vertex " << i;
  }
  // Without the tags, Loop rounds the cube off by far more.
  TriMesh plain = cube;
  plain.creases.clear();
  plain.corners.clear();
  LoopRefiner smooth(plain, {5});
  smooth.limit(smooth.refine_to(0, 4, test::positions(plain)), &pos, nullptr);
  EXPECT_GT(off_cube(pos), 0.2);
  // Without corner tags too: three crease edges meeting make a corner by OpenSubdiv's rule.
  TriMesh no_corners = creased_cube(false);
  LoopRefiner rc(no_corners, {5});
  rc.limit(rc.refine_to(0, 4, test::positions(no_corners)), &pos, nullptr);
  EXPECT_LE(off_cube(pos), kTol);
  // Semi-sharp (2): the box is rounded a little, far less than without tags.
  TriMesh semi = creased_cube(false, 2.0);
  LoopRefiner rs(semi, {5});
  rs.limit(rs.refine_to(0, 4, test::positions(semi)), &pos, nullptr);
  EXPECT_GT(off_cube(pos), 1e-3);
  EXPECT_LT(off_cube(pos), 0.2);
}

// Crease samples go ON the input's crease polyline of their own base edge, spaced as the
// subdivision spaces them. A thin slab (the creased cube flattened to 0.1 in z): every finest
// crease sample pushed 0.07 up, so the bottom edges' samples are closer to the top edges (0.03)
// than to their own (0.07); snap_crease_samples takes the nearest feature and lands on the
// wrong curve, place_crease_samples puts each back on its base edge at i / 8 of its length.
TEST(Creases, crease_samples_are_placed_on_their_own_curve_at_subdivision_spacing) {
  TriMesh slab = creased_cube(true);
  for (Vec3& p : slab.positions) p.z() *= 0.05;
  const int levels = 4, n_seg = 1 << (levels - 1);
  LoopRefiner r(slab, {levels});
  Eigen::MatrixX3d pos;
  r.limit(r.refine_to(0, levels - 1, test::positions(slab)), &pos, nullptr);
  ResampleResult samples;
  samples.reset(static_cast<int>(pos.rows()), SampleKind::kHit, false);
  samples.positions = pos;
  std::set<int> crease_vertices;
  for (const CreaseEdge& c : r.creases(levels - 1)) crease_vertices.insert({c.v0, c.v1});
  for (int v : crease_vertices) samples.positions(v, 2) += 0.07;
  ResampleResult nearest = samples;
  snap_crease_samples(slab, slab.creases, r.creases(levels - 1), r.corners(levels - 1), 1.0,
                      &nearest);
  const SnapReport rep =
      place_crease_samples(slab, slab.creases, slab.positions, r.creases(levels - 1),
                           r.corners(levels - 1), 1.0, &samples);
  EXPECT_EQ(rep.snapped, static_cast<int>(crease_vertices.size()));
  EXPECT_EQ(rep.on_paths, rep.snapped);
  EXPECT_EQ(rep.corners, 8);
  EXPECT_EQ(rep.too_far, 0);
  // The finest crease chains from base vertex a to base vertex b: vertex i of the chain at
  // a + i / 8 (b - a), exactly (the refined crease polygon of a straight edge is uniform).
  std::map<int, std::vector<int>> nbrs;
  for (const CreaseEdge& c : r.creases(levels - 1))
    nbrs[c.v0].push_back(c.v1), nbrs[c.v1].push_back(c.v0);
  int chains = 0, wrong_nearest = 0;
  for (int a = 0; a < 8; ++a)
    for (int w : nbrs[a]) {
      std::vector<int> chain{a};
      for (int prev = a; w >= 8;) {
        chain.push_back(w);
        const int next = nbrs[w][0] == prev ? nbrs[w][1] : nbrs[w][0];
        prev = w, w = next;
      }
      chain.push_back(w);
      ASSERT_EQ(static_cast<int>(chain.size()), n_seg + 1);
      const Vec3 pa = slab.positions[a], pb = slab.positions[w];
      for (int i = 0; i <= n_seg; ++i) {
        const int v = chain[i];
        const Vec3 want = pa + (pb - pa) * (static_cast<double>(i) / n_seg);
        EXPECT_LE((samples.positions.row(v).transpose() - want).norm(), kTol) << "vertex " << v;
        wrong_nearest += (nearest.positions.row(v).transpose() - want).norm() > 0.05;
      }
      ++chains;
    }
  EXPECT_EQ(chains, 24);        // each of the 12 edges from both ends
  EXPECT_GT(wrong_nearest, 0);  // the nearest feature edge is the other curve's for some
}

// interpolate_crease_limit makes OpenSubdiv's limit of the infinitely sharp ring of a torus
// pass through given points on the crease (here: the refined, unlimited ring, which the
// B-spline limit would pull inwards), leaving every other sample alone.
TEST(Creases, crease_limit_interpolates_the_placed_crease_samples) {
  const TriMesh m = tagged_torus();
  const int levels = 4;
  LoopRefiner r(m, {levels});
  const Eigen::MatrixX3d fine = r.refine_to(0, levels - 1, test::positions(m));
  ResampleResult samples;
  samples.reset(static_cast<int>(fine.rows()), SampleKind::kHit, false);
  samples.positions = fine;
  Eigen::MatrixX3d before;
  r.limit(fine, &before, nullptr);
  const CreaseLimitReport rep = interpolate_crease_limit(
      r.creases(levels - 1), r.corners(levels - 1), r.faces(levels - 1), &samples);
  EXPECT_EQ(rep.num_vertices, 8 << (levels - 1));  // the sharp ring's vertices at the finest
  EXPECT_LE(rep.max_residual, kTol);
  EXPECT_GT(rep.max_offset, 1e-3);
  Eigen::MatrixX3d after;
  r.limit(samples.positions, &after, nullptr);
  std::set<int> ring;
  for (const CreaseEdge& c : r.creases(levels - 1))
    if (c.sharpness >= domain::kInfiniteSharpness) ring.insert({c.v0, c.v1});
  double worst_before = 0, worst_after = 0;
  for (int v : ring) {
    worst_before = std::max(worst_before, (before.row(v) - fine.row(v)).norm());
    worst_after = std::max(worst_after, (after.row(v) - fine.row(v)).norm());
  }
  EXPECT_GT(worst_before, 1e-3);
  EXPECT_LE(worst_after, 1e-9);
  for (Eigen::Index v = 0; v < fine.rows(); ++v)
    if (!ring.count(static_cast<int>(v))) {
      EXPECT_EQ(samples.positions.row(v), fine.row(v));
    }
}

Hierarchy noisy_hierarchy(const TriMesh& base, int levels, unsigned seed) {
  auto r = std::make_shared<const LoopRefiner>(base, LoopOptions{levels});
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 0.02);
  Eigen::MatrixX3d finest = r->refine_to(0, levels - 1, test::positions(base));
  for (Eigen::Index i = 0; i < finest.rows(); ++i)
    for (int k = 0; k < 3; ++k) finest(i, k) += n(rng);
  return build_hierarchy_from_samples(r, base, finest);
}

TEST(Creases, analysis_then_synthesis_is_exact_and_the_smr_keeps_the_tags) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Hierarchy h = noisy_hierarchy(c.mesh, c.levels, 9);
    ASSERT_EQ(h.base.creases.size(), c.mesh.creases.size());
    ASSERT_EQ(h.base.corners.size(), c.mesh.corners.size());
    const Hierarchy s = hierarchy_from_details(h.base, h.num_levels, h.details);
    for (int j = 0; j < h.num_levels; ++j) {
      const double sc = std::max(1.0, h.control[size_t(j)].cwiseAbs().maxCoeff());
      EXPECT_LE((s.control[size_t(j)] - h.control[size_t(j)]).cwiseAbs().maxCoeff(), 1e-9 * sc)
          << "level " << j;
    }
    // Level meshes carry each level's inherited tags.
    EXPECT_EQ(h.level_mesh(1).creases.size(), h.refiner->creases(1).size());

    test::TempDir dir;
    const std::string path = dir.path("creased.smr");
    write_hierarchy(h, path);
    const Hierarchy back = read_hierarchy(path);
    ASSERT_EQ(back.base.creases.size(), h.base.creases.size());
    for (size_t i = 0; i < h.base.creases.size(); ++i) {
      EXPECT_EQ(back.base.creases[i].v0, h.base.creases[i].v0);
      EXPECT_EQ(back.base.creases[i].v1, h.base.creases[i].v1);
      EXPECT_EQ(back.base.creases[i].sharpness, h.base.creases[i].sharpness);
    }
    ASSERT_EQ(back.base.corners.size(), h.base.corners.size());
    for (size_t i = 0; i < h.base.corners.size(); ++i) {
      EXPECT_EQ(back.base.corners[i].v, h.base.corners[i].v);
      EXPECT_EQ(back.base.corners[i].sharpness, h.base.corners[i].sharpness);
    }
    for (int j = 0; j < h.num_levels; ++j) {
      EXPECT_TRUE(back.control[size_t(j)] == h.control[size_t(j)]) << "control " << j;
      EXPECT_TRUE(back.details[size_t(j)] == h.details[size_t(j)]) << "details " << j;
    }
    // Synthesis of what was read (the refiner rebuilt from the stored tags) is exact too.
    Hierarchy again = back;
    again.resynthesize();
    EXPECT_LE((again.finest() - h.finest()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// tests/data/smr_v1_open_cube_L3.smr: written by the version-1 writer (before creases; the
// fuzz seed of the same name). It still reads, synthesises to its stored control points, and
// writes back as version 2 with an empty crease section.
TEST(Creases, a_version_1_smr_still_reads) {
  const std::string old = std::string(SEMIREG_TEST_DATA_DIR) + "/smr_v1_open_cube_L3.smr";
  const Hierarchy h = read_hierarchy(old);
  EXPECT_EQ(h.num_levels, 3);
  EXPECT_FALSE(h.base.has_creases());
  EXPECT_FALSE(h.refiner->has_creases());
  Hierarchy s = h;
  s.resynthesize();
  for (int j = 0; j < h.num_levels; ++j)
    EXPECT_LE((s.control[size_t(j)] - h.control[size_t(j)]).cwiseAbs().maxCoeff(), 1e-9);
  test::TempDir dir;
  write_hierarchy(h, dir.path("v2.smr"));
  const Hierarchy back = read_hierarchy(dir.path("v2.smr"));
  for (int j = 0; j < h.num_levels; ++j)
    EXPECT_TRUE(back.control[size_t(j)] == h.control[size_t(j)]) << "control " << j;
  std::ifstream in(dir.path("v2.smr"), std::ios::binary);
  char head[12];
  in.read(head, 12);
  EXPECT_EQ(head[8], 2);  // version 2
}

// A hostile crease section (valid checksum): counts beyond the file, bad indices, NaN.
TEST(Creases, a_damaged_crease_section_is_refused_before_it_sizes_anything) {
  test::TempDir dir;
  const Hierarchy h = noisy_hierarchy(creased_cube(true), 2, 3);
  write_hierarchy(h, dir.path("c.smr"));
  std::ifstream in(dir.path("c.smr"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // magic, 9 u32, 2 x L u32 counts, faces, positions: then the crease count.
  const size_t at = 8 + 9 * 4 + 2 * 2 * 4 + 12 * 12 + 8 * 24;
  auto patched = [&](size_t pos, const void* v, size_t n) {
    std::string b = bytes;
    std::memcpy(&b[pos], v, n);
    const uint64_t sum = fnv1a64(b.data(), b.size() - 8);
    for (int k = 0; k < 8; ++k) b[b.size() - 8 + size_t(k)] = char((sum >> (8 * k)) & 0xff);
    return dir.write("bad.smr", b);
  };
  auto expect_invalid = [](const std::string& path, const std::string& needle) {
    try {
      read_hierarchy(path);
      ADD_FAILURE() << "accepted; expected: " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  uint32_t n;
  std::memcpy(&n, &bytes[at], 4);
  ASSERT_EQ(n, 12u);
  const uint32_t huge = 0xfffffff0u, nine = 9;
  expect_invalid(patched(at, &huge, 4), "truncated: creases needs");
  expect_invalid(patched(at + 4 + 4, &nine, 4), "crease 0 (0, 9) does not name two distinct");
  const double nan = std::nan("");
  expect_invalid(patched(at + 4 + 8, &nan, 8), "crease 0 has sharpness that is not finite");
  const uint32_t diag = 7;  // crease 0 = (0, 1) -> (0, 7): not an edge of the base
  expect_invalid(patched(at + 4 + 4, &diag, 4), "is not an edge of the mesh");
}

// The USD arrays of each level are that level's inherited tags; none for an untagged base.
TEST(Creases, usda_has_each_levels_crease_and_corner_arrays) {
  const Hierarchy h = noisy_hierarchy(tagged_torus(), 3, 4);
  for (int j = 0; j < 3; ++j) {
    std::ostringstream out;
    UsdExportOptions o;
    o.level = j;
    const UsdExportReport rep = write_usda(h, out, o);
    const std::string t = out.str();
    EXPECT_EQ(rep.creases, int(h.refiner->creases(j).size()));
    EXPECT_EQ(rep.corners, int(h.refiner->corners(j).size()));
    const auto count = [&](const std::string& name) {
      const size_t at = t.find(name + " = [");
      if (at == std::string::npos) return -1;
      const size_t end = t.find(']', at + name.size() + 3);
      int n = 1;
      for (size_t i = at; i < end; ++i) n += t[i] == ',';
      return n;
    };
    EXPECT_EQ(count("int[] creaseIndices"), 2 * rep.creases) << "level " << j;
    EXPECT_EQ(count("int[] creaseLengths"), rep.creases);
    EXPECT_EQ(count("float[] creaseSharpnesses"), rep.creases);
    if (rep.corners > 0) {
      EXPECT_EQ(count("int[] cornerIndices"), rep.corners);
    } else {
      EXPECT_EQ(count("int[] cornerIndices"), -1);
    }
  }
  // Level 0: the semi-sharp ring's 2.5 and the corners' 1.5 and 4 as written.
  std::ostringstream out;
  UsdExportOptions o;
  o.level = 0;
  write_usda(h, out, o);
  EXPECT_NE(out.str().find("float[] cornerSharpnesses = [1.5, 4]"), std::string::npos);
  EXPECT_NE(out.str().find("2.5"), std::string::npos);
  std::ostringstream plain;
  write_usda(noisy_hierarchy(test::torus(8, 6, 2.0, 0.7), 2, 4), plain, {});
  EXPECT_EQ(plain.str().find("crease"), std::string::npos);
}

TEST(Creases, bad_tags_are_refused_naming_the_tag) {
  auto expect_invalid = [](const TriMesh& m, const std::string& needle) {
    try {
      LoopRefiner r(m, {2});
      ADD_FAILURE() << "accepted; expected: " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  TriMesh m = creased_cube(true);
  m.creases.push_back({0, 7, 1.0});  // the cube's space diagonal: no edge
  expect_invalid(m, "crease 12 (0, 7) is not an edge");
  m = creased_cube(true);
  m.creases[3].sharpness = std::nan("");
  expect_invalid(m, "crease 3");
  m = creased_cube(true);
  m.creases[0].sharpness = -1;
  expect_invalid(m, "must be finite and >= 0");
  m = creased_cube(true);
  m.creases[2].v1 = 99;
  expect_invalid(m, "crease 2");
  m = creased_cube(true);
  m.corners[5].v = 8;
  expect_invalid(m, "corner 5 (vertex 8) is outside [0, 8)");
  m = creased_cube(true);
  m.corners[1].sharpness = INFINITY;
  expect_invalid(m, "corner 1");
  // Sharpness above 10 is infinite; 0 is smooth (no tag).
  TriMesh big = creased_cube(true, 25.0), inf = creased_cube(true);
  LoopRefiner rb(big, {3}), ri(inf, {3});
  EXPECT_LE((rb.refine_to(0, 2, test::positions(big)) - ri.refine_to(0, 2, test::positions(inf)))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  LoopRefiner zero(creased_cube(true, 0.0), {2});
  EXPECT_FALSE(zero.has_creases());
}

}  // namespace
}  // namespace semireg::multires
