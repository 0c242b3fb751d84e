// Differential tests of LoopRefiner against an independently built OpenSubdiv refiner, plus the
// topological invariants of uniform Loop refinement and the rejection of bad base meshes.
#include "semireg/multires/loop_refiner.hpp"

#include <gtest/gtest.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using domain::TriMesh;
using domain::Vec3;

constexpr double kRelTol = 1e-12;  // differential tolerance, relative to the control-point scale

// The independent reference: OpenSubdiv set up the way stack-facts.md documents.
struct P3 {
  double v[3];
  // OpenSubdiv's primvar interface fixes these two names.
  // NOLINTNEXTLINE(readability-identifier-naming)
  void Clear(void* = nullptr) { v[0] = v[1] = v[2] = 0; }
  // NOLINTNEXTLINE(readability-identifier-naming)
  void AddWithWeight(const P3& s, double w) {
    for (int c = 0; c < 3; ++c) v[c] += w * s.v[c];
  }
};

std::unique_ptr<Far::TopologyRefiner> reference_refiner(const TriMesh& m, int max_level,
                                                        std::vector<int>* storage,
                                                        std::vector<int>* nverts,
                                                        std::vector<int>* corners,
                                                        std::vector<float>* cw) {
  std::map<int, int> valence;
  std::map<std::pair<int, int>, int> edge_use;
  for (auto& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      ++valence[f[k]];
      auto e = std::minmax(f[k], f[(k + 1) % 3]);
      ++edge_use[{e.first, e.second}];
    }
  std::set<int> on_boundary;
  for (auto& [e, n] : edge_use)
    if (n == 1) on_boundary.insert({e.first, e.second});
  for (int v : on_boundary)
    if (valence[v] == 1) corners->push_back(v);
  cw->assign(corners->size(), Sdc::Crease::SHARPNESS_INFINITE);
  for (auto& f : m.faces) storage->insert(storage->end(), f.begin(), f.end());
  nverts->assign(m.faces.size(), 3);
  Far::TopologyDescriptor d;
  d.numVertices = m.num_vertices();
  d.numFaces = m.num_faces();
  d.numVertsPerFace = nverts->data();
  d.vertIndicesPerFace = storage->data();
  d.numCorners = int(corners->size());
  d.cornerVertexIndices = corners->data();
  d.cornerWeights = cw->data();
  Sdc::Options o;
  o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using F = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> r(F::Create(d, F::Options(Sdc::SCHEME_LOOP, o)));
  Far::TopologyRefiner::UniformOptions uo(max_level);
  uo.fullTopologyInLastLevel = true;
  r->RefineUniform(uo);
  return r;
}

double scale(const Eigen::MatrixX3d& x) { return std::max(1.0, x.cwiseAbs().maxCoeff()); }

struct Case {
  const char* name;
  TriMesh mesh;
  int levels;
};

std::vector<Case> cases() {
  return {{"icosahedron", test::icosahedron(), 5},
          {"grid", test::bumped(test::grid(4, 4)), 4},
          {"torus", test::torus(8, 6, 2.0, 0.7), 4}};
}

TEST(LoopRefiner, counts_and_euler_characteristic_per_level) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    ASSERT_EQ(r.num_levels(), c.levels);
    const int euler0 = c.mesh.num_vertices() - domain::count_edges(c.mesh) + c.mesh.num_faces();
    for (int l = 0; l < c.levels; ++l) {
      EXPECT_EQ(r.num_faces(l), c.mesh.num_faces() << (2 * l));
      EXPECT_EQ(int(r.faces(l).size()), r.num_faces(l));
      TriMesh lm = r.mesh(l, Eigen::MatrixX3d::Zero(r.num_vertices(l), 3));
      EXPECT_EQ(domain::count_edges(lm), r.num_edges(l));
      EXPECT_EQ(r.num_vertices(l) - r.num_edges(l) + r.num_faces(l), euler0) << "level " << l;
      if (l + 1 < c.levels) {
        EXPECT_EQ(r.num_vertices(l + 1), r.num_vertices(l) + r.num_edges(l));
      }
    }
  }
}

TEST(LoopRefiner, numbering_matches_opensubdiv_topology_levels) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    std::vector<int> s, nv, co;
    std::vector<float> cw;
    auto ref = reference_refiner(c.mesh, c.levels - 1, &s, &nv, &co, &cw);
    EXPECT_EQ(co, r.pinned_corners());
    for (int l = 0; l + 1 < c.levels; ++l) {
      const Far::TopologyLevel& tl = ref->GetLevel(l);
      for (int v = 0; v < tl.GetNumVertices(); ++v) ASSERT_EQ(tl.GetVertexChildVertex(v), v);
      for (int e = 0; e < tl.GetNumEdges(); ++e)
        ASSERT_EQ(tl.GetEdgeChildVertex(e), tl.GetNumVertices() + e);
      for (int f = 0; f < tl.GetNumFaces(); ++f) {
        Far::ConstIndexArray ch = tl.GetFaceChildFaces(f);
        ASSERT_EQ(ch.size(), 4);
        for (int k = 0; k < 4; ++k) ASSERT_EQ(ch[k], 4 * f + k);
      }
    }
    for (int l = 0; l < c.levels; ++l) {
      const Far::TopologyLevel& tl = ref->GetLevel(l);
      for (int f = 0; f < tl.GetNumFaces(); ++f) {
        Far::ConstIndexArray fv = tl.GetFaceVertices(f);
        const auto& mine = r.faces(l)[size_t(f)];
        ASSERT_TRUE(fv[0] == mine[0] && fv[1] == mine[1] && fv[2] == mine[2]);
      }
    }
  }
}

TEST(LoopRefiner, refinement_equals_opensubdiv_primvar_refiner) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    std::vector<int> s, nv, co;
    std::vector<float> cw;
    auto ref = reference_refiner(c.mesh, c.levels - 1, &s, &nv, &co, &cw);
    Eigen::MatrixX3d x = test::positions(c.mesh);
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      for (int k = 0; k < 3; ++k) x(i, k) += noise(rng);
    // Reference: level by level with Far::PrimvarRefinerReal<double>.
    std::vector<P3> cur(size_t(x.rows()));
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      for (int k = 0; k < 3; ++k) cur[size_t(i)].v[k] = x(i, k);
    Far::PrimvarRefinerReal<double> pr(*ref);
    Eigen::MatrixX3d mine = x;
    for (int l = 1; l < c.levels; ++l) {
      std::vector<P3> next(size_t(ref->GetLevel(l).GetNumVertices()));
      P3* out = next.data();
      pr.Interpolate(l, cur.data(), out);
      cur.swap(next);
      mine = r.refine(l - 1, mine);
      Eigen::MatrixX3d direct = r.refine_to(0, l, x);
      ASSERT_EQ(mine.rows(), Eigen::Index(cur.size()));
      double err = 0, err_direct = 0;
      for (Eigen::Index i = 0; i < mine.rows(); ++i)
        for (int k = 0; k < 3; ++k) {
          err = std::max(err, std::abs(mine(i, k) - cur[size_t(i)].v[k]));
          err_direct = std::max(err_direct, std::abs(direct(i, k) - cur[size_t(i)].v[k]));
        }
      EXPECT_LE(err, kRelTol * scale(x)) << "level " << l;
      EXPECT_LE(err_direct, kRelTol * scale(x)) << "level " << l;
    }
    // Limit at the finest level against the reference Limit().
    std::vector<P3> lp(cur.size()), t1(cur.size()), t2(cur.size());
    P3 *o1 = lp.data(), *o2 = t1.data(), *o3 = t2.data();
    pr.Limit(cur.data(), o1, o2, o3);
    Eigen::MatrixX3d pos, nrm;
    r.limit(mine, &pos, &nrm);
    double err = 0, nerr = 0;
    for (Eigen::Index i = 0; i < pos.rows(); ++i) {
      Vec3 n = Vec3(t1[size_t(i)].v[0], t1[size_t(i)].v[1], t1[size_t(i)].v[2])
                   .cross(Vec3(t2[size_t(i)].v[0], t2[size_t(i)].v[1], t2[size_t(i)].v[2]))
                   .normalized();
      nerr = std::max(nerr, (n - nrm.row(i).transpose()).norm());
      for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(pos(i, k) - lp[size_t(i)].v[k]));
    }
    EXPECT_LE(err, kRelTol * scale(x));
    EXPECT_LE(nerr, 1e-10);
  }
}

TEST(LoopRefiner, subdivision_matrices_equal_level_by_level_refinement) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    const int top = r.finest_level();
    for (int j = 0; j <= top; ++j) {
      Eigen::MatrixX3d xj(r.num_vertices(j), 3);
      for (Eigen::Index i = 0; i < xj.rows(); ++i)
        for (int k = 0; k < 3; ++k) xj(i, k) = u(rng);
      const auto& s = r.subdivision_matrix(j);
      ASSERT_EQ(s.rows(), r.num_vertices(top));
      ASSERT_EQ(s.cols(), r.num_vertices(j));
      Eigen::MatrixX3d a = s * xj, b = r.refine_to(j, top, xj);
      EXPECT_LE((a - b).cwiseAbs().maxCoeff(), kRelTol) << "from level " << j;
      // Affine invariance: rows sum to one.
      Eigen::VectorXd ones = s * Eigen::VectorXd::Ones(s.cols());
      EXPECT_LE((ones.array() - 1.0).abs().maxCoeff(), kRelTol);
      if (j < top) {
        Eigen::MatrixX3d step = r.step_matrix(j) * xj;
        EXPECT_LE((step - r.refine(j, xj)).cwiseAbs().maxCoeff(), kRelTol);
      }
    }
  }
}

TEST(LoopRefiner, boundary_corners_are_pinned_and_limit_is_consistent) {
  TriMesh g = test::bumped(test::grid(4, 4));
  LoopRefiner r(g, {4});
  // Corners with one incident face in this triangulation: (n-1, 0) and (0, n-1).
  ASSERT_EQ(r.pinned_corners(), (std::vector<int>{4, 20}));
  Eigen::MatrixX3d x = test::positions(g);
  Eigen::MatrixX3d fine = r.refine_to(0, 3, x), pos, nrm;
  r.limit(fine, &pos, &nrm);
  for (int v : r.pinned_corners()) {
    EXPECT_LE((fine.row(v) - x.row(v)).norm(), kRelTol);
    EXPECT_LE((pos.row(v) - x.row(v)).norm(), kRelTol);
  }
  // Planar grid: limit normals are exactly +z everywhere (CCW faces seen from +z).
  TriMesh flat = test::grid(4, 4);
  LoopRefiner rf(flat, {3});
  Eigen::MatrixX3d ff = rf.refine_to(0, 2, test::positions(flat));
  rf.limit(ff, &pos, &nrm);
  for (Eigen::Index i = 0; i < nrm.rows(); ++i) EXPECT_NEAR(nrm(i, 2), 1.0, 1e-12);
}

TEST(LoopRefiner, limit_at_coarse_level_equals_limit_of_its_refinement) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    LoopRefiner r(c.mesh, {c.levels});
    const int top = r.finest_level();
    for (int j = 0; j < top; ++j) {
      Eigen::MatrixX3d xj = r.refine_to(0, j, test::positions(c.mesh));
      Eigen::MatrixX3d pj, nj, pf, nf;
      r.limit_at(j, xj, &pj, &nj);
      r.limit(r.refine_to(j, top, xj), &pf, &nf);
      // Parent vertices keep their index, and refinement does not change the limit surface.
      EXPECT_LE((pj - pf.topRows(pj.rows())).cwiseAbs().maxCoeff(), kRelTol * scale(xj));
      EXPECT_LE((nj - nf.topRows(nj.rows())).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
  // Icosahedron: limit normals point outward.
  LoopRefiner r(test::icosahedron(), {3});
  Eigen::MatrixX3d p, n;
  r.limit(r.refine_to(0, 2, test::positions(test::icosahedron())), &p, &n);
  for (Eigen::Index i = 0; i < p.rows(); ++i) EXPECT_GT(n.row(i).dot(p.row(i).normalized()), 0.99);
}

TEST(LoopRefiner, first_neighbor_is_adjacent) {
  LoopRefiner r(test::torus(8, 6, 2.0, 0.7), {3});
  for (int l = 0; l < 3; ++l) {
    std::set<std::pair<int, int>> edges;
    for (auto& f : r.faces(l))
      for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
    for (int v = 0; v < r.num_vertices(l); ++v) {
      int w = r.first_neighbor(l, v);
      EXPECT_TRUE(edges.count(std::minmax(v, w))) << "level " << l << " vertex " << v;
    }
  }
}

TEST(LoopRefiner, rejects_bad_base_meshes_with_a_clear_error) {
  auto expect_invalid = [](const TriMesh& m, const std::string& needle) {
    try {
      LoopRefiner r(m, {2});
      ADD_FAILURE() << "accepted a bad mesh; expected: " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  TriMesh empty;
  expect_invalid(empty, "no faces");
  TriMesh fin = test::grid(2, 2);
  fin.positions.emplace_back(5, 5, 5);
  fin.faces.push_back({0, 1, 9});
  fin.faces.push_back({1, 0, 9});  // a third face on edge (0,1)
  expect_invalid(fin, "non-manifold");
  TriMesh bow;  // two triangles sharing only vertex 0
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  bow.faces = {{0, 1, 2}, {0, 3, 4}};
  expect_invalid(bow, "vertex 0 is non-manifold");
  TriMesh flipped = test::grid(2, 2);
  std::swap(flipped.faces[1][1], flipped.faces[1][2]);
  expect_invalid(flipped, "orientation");
  TriMesh oob = test::grid(2, 2);
  oob.faces[2][0] = 42;
  expect_invalid(oob, "face 2 has vertex index 42");
  TriMesh unused = test::grid(2, 2);
  unused.positions.emplace_back(1, 2, 3);
  expect_invalid(unused, "vertex 9 is used by no face");
  TriMesh degenerate = test::grid(2, 2);
  degenerate.faces[0][1] = degenerate.faces[0][0];
  expect_invalid(degenerate, "face 0 repeats a vertex");
  EXPECT_THROW(LoopRefiner(test::grid(2, 2), {0}), InvalidOptions);
  EXPECT_THROW(LoopRefiner(test::grid(2, 2), {9}), InvalidOptions);
}

}  // namespace
}  // namespace semireg::multires
