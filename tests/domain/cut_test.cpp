// Stage 1 (paper §3.1): cut_to_disk / cut_along_edges.
#include "semireg/domain/decompose/cut.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <vector>

#include "param_fixtures.hpp"
#include "semireg/domain/core/error.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

using test::icosphere;
using test::read_off_mesh;

// V - E + F of an indexed mesh.
int euler_characteristic(const TriMesh& m) {
  std::set<std::pair<int, int>> edges;
  std::set<int> verts;
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      verts.insert(f[k]);
      edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
    }
  return static_cast<int>(verts.size()) - static_cast<int>(edges.size()) + m.num_faces();
}

// The invariants every cut must satisfy, checked independently of check_cut_mesh.
void expect_consistent(const TriMesh& input, const CutMesh& cut) {
  EXPECT_EQ(check_cut_mesh(cut), "");
  ASSERT_EQ(cut.mesh.num_faces(), input.num_faces());
  ASSERT_EQ(static_cast<int>(cut.input_face.size()), input.num_faces());
  ASSERT_EQ(cut.input_vertex.size(), cut.mesh.positions.size());
  for (int f = 0; f < cut.mesh.num_faces(); ++f) {
    const Face& in = input.faces[cut.input_face[f]];
    for (int k = 0; k < 3; ++k) {
      const int v = cut.mesh.faces[f][k];
      EXPECT_EQ(cut.input_vertex[v], in[k]) << "face " << f;
      EXPECT_EQ(cut.mesh.positions[v], input.positions[in[k]]);
    }
  }
  EXPECT_EQ(euler_characteristic(cut.mesh), 1);
  EXPECT_EQ(cut.boundary_seam.size(), cut.boundary.size());
}

TEST(Cut, disk_is_used_as_is) {
  const TriMesh grid = test::grid(6, 4);
  CutReport report;
  const CutMesh cut = cut_to_disk(grid, {}, &report);
  expect_consistent(grid, cut);
  EXPECT_EQ(cut.mesh.positions, grid.positions);
  EXPECT_EQ(cut.mesh.faces, grid.faces);
  for (int v = 0; v < grid.num_vertices(); ++v) EXPECT_EQ(cut.input_vertex[v], v);
  EXPECT_TRUE(cut.seams.empty());
  EXPECT_EQ(cut.boundary.size(), 2u * (6 + 4));
  for (int s : cut.boundary_seam) EXPECT_EQ(s, -1);
  EXPECT_EQ(report.num_boundary_loops, 1);
  EXPECT_EQ(report.num_cut_edges, 0);
  // counter-clockwise: the signed area of the boundary polygon (in xy) is positive
  double area2 = 0;
  for (int i = 0; i < cut.num_boundary_edges(); ++i) {
    const auto e = cut.boundary_edge(i);
    const Vec3 &a = cut.mesh.positions[e[0]], &b = cut.mesh.positions[e[1]];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(area2, 2.0, 1e-12);
}

TEST(Cut, mushroom_disk_is_untouched) {
  const TriMesh m = read_off_mesh("mushroom.off");
  const CutMesh cut = cut_to_disk(m);
  expect_consistent(m, cut);
  EXPECT_EQ(cut.mesh.faces, m.faces);
  EXPECT_TRUE(cut.seams.empty());
}

void expect_closed_cut(const TriMesh& m) {
  CutReport report;
  const CutMesh cut = cut_to_disk(m, {}, &report);
  expect_consistent(m, cut);
  EXPECT_EQ(report.num_boundary_loops, 0);
  EXPECT_EQ(report.genus, 0);
  ASSERT_EQ(cut.seams.size(), 1u);
  const Seam& seam = cut.seams[0];
  const int k = static_cast<int>(seam.input_vertices.size());
  EXPECT_EQ(k - 1, report.num_cut_edges);
  EXPECT_GE(k, 3);
  // Both sides copy the same input vertices; the path's ends are not duplicated, its interior is.
  for (int i = 0; i < k; ++i) {
    EXPECT_EQ(cut.input_vertex[seam.sides[0][i]], seam.input_vertices[i]);
    EXPECT_EQ(cut.input_vertex[seam.sides[1][i]], seam.input_vertices[i]);
    if (i == 0 || i == k - 1) {
      EXPECT_EQ(seam.sides[0][i], seam.sides[1][i]);
    } else {
      EXPECT_NE(seam.sides[0][i], seam.sides[1][i]);
    }
  }
  EXPECT_EQ(cut.mesh.num_vertices(), m.num_vertices() + (k - 2));
  // The whole boundary is the seam, twice.
  EXPECT_EQ(cut.num_boundary_edges(), 2 * (k - 1));
  for (int i = 0; i < cut.num_boundary_edges(); ++i) {
    EXPECT_EQ(cut.boundary_seam[i], 0);
    EXPECT_NE(cut.boundary_seam_side[i], -1);
  }
  // The cut runs between far-apart vertices: at least the distance of the closest-to-diameter
  // pair we can see cheaply, i.e. a good fraction of the bounding-box diagonal.
  const Vec3 ends =
      m.positions[seam.input_vertices.front()] - m.positions[seam.input_vertices.back()];
  EXPECT_GT(ends.norm(), 0.5 * bbox_diagonal(m));
}

TEST(Cut, closed_icosphere_becomes_a_disk) { expect_closed_cut(icosphere(3)); }
TEST(Cut, closed_sphere966_becomes_a_disk) { expect_closed_cut(read_off_mesh("sphere966.off")); }
TEST(Cut, closed_bunny00_becomes_a_disk) { expect_closed_cut(read_off_mesh("bunny00.off")); }

TEST(Cut, tiny_closed_mesh_gets_a_two_edge_cut) {
  // An octahedron's diameter is one edge... no: opposite vertices are two edges apart. A
  // tetrahedron's diameter is one edge, which is extended to two.
  TriMesh tet;
  tet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const CutMesh cut = cut_to_disk(tet);
  expect_consistent(tet, cut);
  EXPECT_EQ(cut.seams.size(), 1u);
  EXPECT_EQ(cut.seams[0].input_vertices.size(), 3u);
}

// Every seam is copied twice on the disk boundary, through the same input vertices.
void expect_seams_pair_up(const CutMesh& cut) {
  for (const Seam& seam : cut.seams)
    for (int sd = 0; sd < 2; ++sd)
      for (size_t i = 0; i < seam.input_vertices.size(); ++i)
        EXPECT_EQ(cut.input_vertex[seam.sides[sd][i]], seam.input_vertices[i]);
}

TEST(Cut, torus_is_cut_by_the_tree_cotree_graph) {
  const TriMesh torus = test::torus(12, 8);
  CutReport report;
  const CutMesh cut = cut_to_disk(torus, {}, &report);
  expect_consistent(torus, cut);
  expect_seams_pair_up(cut);
  EXPECT_EQ(report.genus, 1);
  EXPECT_EQ(report.num_boundary_loops, 0);
  EXPECT_GE(report.num_seams, 2);  // two loops through the root (each a seam, or split at nodes)
  EXPECT_GT(report.cut_length, 0.0);
}

TEST(Cut, augmentation_adds_a_slit_and_stays_a_disk) {
  const TriMesh sphere = icosphere(3);
  const CutMesh cut = cut_to_disk(sphere);
  std::set<int> on_cut;
  for (int b : cut.boundary) on_cut.insert(cut.input_vertex[b]);
  int from = -1;
  for (int v = 0; v < sphere.num_vertices() && from < 0; ++v)
    if (!on_cut.count(v)) from = v;
  ASSERT_GE(from, 0);
  double length = 0.0;
  const CutMesh more = augment_cut(sphere, cut, from, &length);
  expect_consistent(sphere, more);
  expect_seams_pair_up(more);
  // The slit is a shortest edge path from `from` to the old cut: its length is the graph
  // distance, computed here by a plain Bellman-Ford over the edges (independent of the cut's
  // Dijkstra), and the disk boundary grows by both sides of it.
  std::vector<double> dist(sphere.positions.size(), std::numeric_limits<double>::infinity());
  for (int v : on_cut) dist[v] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (const Face& f : sphere.faces)
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3];
        const double w = (sphere.positions[a] - sphere.positions[b]).norm();
        if (dist[a] + w < dist[b] - 1e-15) dist[b] = dist[a] + w, changed = true;
        if (dist[b] + w < dist[a] - 1e-15) dist[a] = dist[b] + w, changed = true;
      }
  }
  EXPECT_GT(length, 0.0);
  EXPECT_NEAR(length, dist[from], 1e-12);
  auto boundary_length = [](const CutMesh& c) {
    double l = 0.0;
    for (size_t i = 0; i < c.boundary.size(); ++i)
      l += (c.mesh.positions[c.boundary[i]] -
            c.mesh.positions[c.boundary[(i + 1) % c.boundary.size()]])
               .norm();
    return l;
  };
  EXPECT_NEAR(boundary_length(more), boundary_length(cut) + 2.0 * length, 1e-12);
  bool reached = false;
  for (int b : more.boundary) reached |= more.input_vertex[b] == from;
  EXPECT_TRUE(reached);
  EXPECT_THROW(augment_cut(sphere, cut, cut.input_vertex[cut.boundary[0]]), InvalidInput);
  EXPECT_THROW(augment_cut(sphere, cut, -1), InvalidInput);
}

TEST(Cut, several_boundary_loops_are_joined) {
  // A grid with three square holes: four boundary loops, genus 0.
  TriMesh grid = test::grid(9, 9);
  std::set<int> drop;
  for (int h = 0; h < 3; ++h) drop.insert(2 * (9 * (2 + 2 * h) + 4));  // one quad's two faces
  TriMesh holed;
  holed.positions = grid.positions;
  for (int f = 0; f < grid.num_faces(); ++f)
    if (!drop.count(f) && !drop.count(f - 1)) holed.faces.push_back(grid.faces[f]);
  CutReport report;
  const CutMesh cut = cut_to_disk(holed, {}, &report);
  expect_consistent(holed, cut);
  expect_seams_pair_up(cut);
  EXPECT_EQ(report.genus, 0);
  EXPECT_EQ(report.num_boundary_loops, 4);
  EXPECT_GE(report.num_seams, 3);
  int real = 0;
  for (int s : cut.boundary_seam) real += s < 0;
  EXPECT_GT(real, 0);  // the real boundary stays on the disk boundary
}

TEST(Cut, several_components_are_rejected) {
  TriMesh two = test::grid(2, 2);
  const TriMesh other = test::grid(2, 2);
  const int off = two.num_vertices();
  for (const auto& p : other.positions) two.positions.push_back(p + Vec3(5, 0, 0));
  for (const auto& f : other.faces) two.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  EXPECT_THROW(cut_to_disk(two), InvalidInput);
}

TEST(Cut, misoriented_mesh_is_rejected) {
  TriMesh m = test::grid(2, 2);
  std::swap(m.faces[0][1], m.faces[0][2]);
  EXPECT_THROW(cut_to_disk(m), InvalidInput);
  EXPECT_THROW(cut_to_disk(TriMesh{}), InvalidInput);
}

TEST(Cut, cut_along_edges_rejects_bad_graphs) {
  const TriMesh sphere = icosphere(1);
  EXPECT_THROW(cut_along_edges(sphere, {{0, 0}}), InvalidInput);
  // A closed loop (the link of vertex 0) separates the sphere: not a disk.
  std::vector<std::array<int, 2>> loop;
  for (const Face& f : sphere.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] == 0) loop.push_back({f[(k + 1) % 3], f[(k + 2) % 3]});
  EXPECT_THROW(cut_along_edges(sphere, loop), ProcessingError);
}

TEST(Cut, cut_graph_with_a_branch_gives_three_seams) {
  // A Y-shaped cut graph on a closed sphere: the centre has degree 3, so three seams meet there.
  const TriMesh sphere = icosphere(2);
  // Vertex 0 and three of its neighbours' onward edges (picked from the faces around vertex 0).
  std::vector<int> ring;
  for (const Face& f : sphere.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] == 0) ring.push_back(f[(k + 1) % 3]);
  ASSERT_GE(ring.size(), 5u);
  const std::vector<std::array<int, 2>> y = {{0, ring[0]}, {0, ring[2]}, {0, ring[4]}};
  const CutMesh cut = cut_along_edges(sphere, y);
  expect_consistent(sphere, cut);
  EXPECT_EQ(cut.seams.size(), 3u);
  EXPECT_EQ(cut.num_boundary_edges(), 6);
  EXPECT_EQ(cut.mesh.num_vertices(), sphere.num_vertices() + 2);  // centre split into 3 wedges
}

TEST(Cut, options_validate) {
  CutOptions o;
  EXPECT_NO_THROW(o.validate());
  o.num_diameter_sweeps = 1;
  EXPECT_THROW(o.validate(), InvalidOptions);
}

}  // namespace
}  // namespace semireg::domain
