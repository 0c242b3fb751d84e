// Cross-check: for every catalog mesh that loads, the counts `semireg info` reports (the
// validation report's topology) against counts computed independently with CGAL's own
// functions on a CGAL Surface_mesh built from the repaired mesh. The only CGAL TU of the io tests.
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "support/mesh_catalog.hpp"

namespace semireg::domain {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Counts {
  int v = 0, e = 0, f = 0, loops = 0;
};

TEST(CatalogCounts, MatchCgal) {
  const auto& cat = test::catalog();
  ASSERT_GT(cat.all().size(), 100u) << "data/meshes missing? run scripts/setup.sh";
  for (const test::CatalogMesh& m : cat.all()) {
    SCOPED_TRACE(m.name);
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> vs;
    vs.reserve(m.mesh.positions.size());
    for (const Vec3& p : m.mesh.positions)
      vs.push_back(sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
    bool all_added = true;
    for (const Face& t : m.mesh.faces)
      if (sm.add_face(vs[t[0]], vs[t[1]], vs[t[2]]) == SurfaceMesh::null_face()) all_added = false;
    // CGAL's halfedge structure accepts only oriented 2-manifolds: the repaired mesh must be one.
    ASSERT_TRUE(all_added) << "CGAL rejected a face: the repaired mesh is not an oriented manifold";
    ASSERT_TRUE(CGAL::is_valid_polygon_mesh(sm));

    auto fcc = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:cc", 0).first;
    const std::size_t ncc = PMP::connected_components(sm, fcc);
    std::vector<Counts> per(ncc);
    for (auto f : sm.faces()) per[fcc[f]].f++;
    for (auto e : sm.edges()) {
      auto h = sm.halfedge(e);
      auto f = sm.is_border(h) ? sm.face(sm.opposite(h)) : sm.face(h);
      per[fcc[f]].e++;
    }
    for (auto v : sm.vertices()) {
      auto h = sm.halfedge(v);
      auto f = sm.is_border(h) ? sm.face(sm.opposite(h)) : sm.face(h);
      per[fcc[f]].v++;
    }
    // Boundary cycles: follow next() along border halfedges.
    std::map<SurfaceMesh::Halfedge_index, bool> seen;
    for (auto h : sm.halfedges()) {
      if (!sm.is_border(h) || seen[h]) continue;
      per[fcc[sm.face(sm.opposite(h))]].loops++;
      for (auto g = h; !seen[g]; g = sm.next(g)) seen[g] = true;
    }

    const Topology& t = m.report.topology;
    EXPECT_EQ(t.num_vertices, static_cast<int>(sm.number_of_vertices()));
    EXPECT_EQ(t.num_edges, static_cast<int>(sm.number_of_edges()));
    EXPECT_EQ(t.num_faces, static_cast<int>(sm.number_of_faces()));
    ASSERT_EQ(t.num_components, static_cast<int>(ncc));
    // Components may be numbered differently: compare the sorted per-component tuples.
    std::vector<std::array<int, 5>> ours, theirs;
    int loops = 0, genus = 0;
    for (const ComponentTopology& c : t.components)
      ours.push_back({c.num_vertices, c.num_edges, c.num_faces, c.num_boundary_loops, c.genus});
    for (const Counts& c : per) {
      const int chi = c.v - c.e + c.f;
      const int g = (2 - chi - c.loops) / 2;
      theirs.push_back({c.v, c.e, c.f, c.loops, g});
      loops += c.loops;
      genus += g;
    }
    std::sort(ours.begin(), ours.end());
    std::sort(theirs.begin(), theirs.end());
    EXPECT_EQ(ours, theirs);
    EXPECT_EQ(t.num_boundary_loops, loops);
    EXPECT_EQ(t.genus, genus);
    EXPECT_EQ(t.euler_characteristic, static_cast<int>(sm.number_of_vertices()) -
                                          static_cast<int>(sm.number_of_edges()) +
                                          static_cast<int>(sm.number_of_faces()));
  }
}

TEST(CatalogCounts, GroupsAreNonEmptyAndRejectionsExplained) {
  const auto& cat = test::catalog();
  EXPECT_FALSE(cat.closed_genus0().empty());
  EXPECT_FALSE(cat.with_boundary().empty());
  EXPECT_FALSE(cat.genus_positive().empty());
  EXPECT_FALSE(cat.several_components().empty());
  EXPECT_NE(cat.find("bunny00.off"), nullptr);
  for (const test::RejectedMesh& r : cat.bad()) {
    SCOPED_TRACE(r.name);
    EXPECT_EQ(r.message.rfind(r.path + ": ", 0), 0u) << r.message;
  }
  std::printf("catalog: %zu files, %zu load, %zu rejected\n", cat.num_files(), cat.all().size(),
              cat.bad().size());
  // docs/io.md, "The CGAL catalog": of the 154 files of the pinned data, 142 load and 12 are
  // rejected, all with "no faces" (point clouds, and kitten.off).
  EXPECT_EQ(cat.num_files(), 154u);
  EXPECT_EQ(cat.all().size(), 142u);
  std::set<std::string> rejected;
  for (const test::RejectedMesh& r : cat.bad()) {
    rejected.insert(r.name);
    EXPECT_NE(r.message.find("no faces"), std::string::npos) << r.message;
  }
  EXPECT_EQ(rejected,
            (std::set<std::string>{"b9.ply", "b9_training.ply", "ball.ply", "building.ply",
                                   "circles.ply", "colors.ply", "example.ply", "hippo1.ply",
                                   "hippo2.ply", "oni.ply", "spheres.ply", "kitten.off"}));
}

}  // namespace
}  // namespace semireg::domain
