// Stage 1's halfedge lookup (cut.cpp, per-vertex CSR since issue 6): which malformed face is
// reported first, and vertices of high degree (the lookup switches from a scan to a binary search).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/cut.hpp"

namespace semireg::domain {
namespace {

// Two triangles of the unit square plus an unused vertex 4.
TriMesh square() {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

std::string cut_error(const TriMesh& m) {
  try {
    cut_along_edges(m, {});
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "no error";
}

TEST(CutConnectivity, reports_the_first_malformed_face_in_face_order) {
  TriMesh m = square();
  m.faces.push_back({0, 1, 4});  // face 2 reuses directed edge (0, 1) of face 0
  EXPECT_NE(cut_error(m).find("directed edge (0, 1) is used by faces 0 and 2"), std::string::npos)
      << cut_error(m);
  m = square();
  m.faces.push_back({0, 1, 9});
  EXPECT_NE(cut_error(m).find("face 2 has vertex index 9 out of range"), std::string::npos);
  m = square();
  m.faces.push_back({0, 0, 4});
  EXPECT_NE(cut_error(m).find("face 2 repeats a vertex"), std::string::npos);
  // A bad face before the reuse wins; a reuse before a bad face wins.
  m = square();
  m.faces = {{0, 1, 2}, {1, 4, 4}, {0, 1, 3}};
  EXPECT_NE(cut_error(m).find("face 1 repeats a vertex"), std::string::npos) << cut_error(m);
  m = square();
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {7, 1, 2}};
  EXPECT_NE(cut_error(m).find("used by faces 0 and 2"), std::string::npos) << cut_error(m);
  // Several reuses: the earliest reusing face is named, with the face it collides with.
  m = square();
  m.faces = {{0, 1, 2}, {0, 2, 3}, {3, 2, 1}, {0, 2, 4}, {0, 1, 3}};
  EXPECT_NE(cut_error(m).find("directed edge (0, 2) is used by faces 1 and 3"), std::string::npos)
      << cut_error(m);
  EXPECT_THROW(cut_along_edges(square(), {{0, 9}}), InvalidInput);
  EXPECT_THROW(cut_along_edges(square(), {{-1, 2}}), InvalidInput);
  EXPECT_NO_THROW(cut_along_edges(square(), {{0, 1}}));  // a real boundary edge: nothing to cut
}

// A closed bipyramid with n vertices around the equator: both apexes have degree n.
TriMesh bipyramid(int n) {
  TriMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.positions.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  m.positions.emplace_back(0, 0, 1);   // n
  m.positions.emplace_back(0, 0, -1);  // n + 1
  for (int i = 0; i < n; ++i) {
    m.faces.push_back({i, (i + 1) % n, n});
    m.faces.push_back({(i + 1) % n, i, n + 1});
  }
  return m;
}

TEST(CutConnectivity, high_degree_vertices_cut_to_a_disk) {
  for (int n : {5, 16, 17, 40, 200}) {
    SCOPED_TRACE("bipyramid " + std::to_string(n));
    const TriMesh m = bipyramid(n);
    CutReport r;
    const CutMesh cut = cut_to_disk(m, {}, &r);
    EXPECT_EQ(check_cut_mesh(cut), "");
    EXPECT_EQ(r.genus, 0);
    EXPECT_EQ(cut.mesh.num_faces(), m.num_faces());
    // Cutting the apex's whole star open along two spokes through it gives a disk too.
    const CutMesh spokes = cut_along_edges(m, {{0, n}, {n, n / 2}});
    EXPECT_EQ(check_cut_mesh(spokes), "");
    EXPECT_EQ(spokes.num_boundary_edges(), 4);
  }
  // A reused edge at a high-degree apex is found by the sorted lookup.
  TriMesh m = bipyramid(40);
  m.faces.push_back({7, 8, 40});
  EXPECT_NE(cut_error(m).find("directed edge (7, 8) is used by faces 14 and 80"), std::string::npos)
      << cut_error(m);
}

}  // namespace
}  // namespace semireg::domain
