#include "semireg/domain/mesh/topology.hpp"

#include "mesh/mesh_graph.hpp"

namespace semireg::domain {

Topology analyze_topology(const TriMesh& mesh) {
  using namespace detail;
  Topology topo;
  const int nv = mesh.num_vertices();
  std::vector<char> skip(mesh.faces.size(), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int v : mesh.faces[f])
      if (v < 0 || v >= nv) skip[f] = 1;
  const EdgeTable et = build_edge_table(mesh, skip);

  // Components: vertices joined along face edges.
  UnionFind vuf(static_cast<std::size_t>(nv));
  std::vector<char> used(static_cast<std::size_t>(nv), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (skip[f]) continue;
    const Face& t = mesh.faces[f];
    vuf.unite(t[0], t[1]);
    vuf.unite(t[1], t[2]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
    ++topo.num_faces;
  }
  std::vector<int> comp_of_root(static_cast<std::size_t>(nv), -1);
  std::vector<int> comp(static_cast<std::size_t>(nv), -1);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {  // components numbered by first face
    if (skip[f]) continue;
    const int r = vuf.find(mesh.faces[f][0]);
    if (comp_of_root[r] < 0) {
      comp_of_root[r] = static_cast<int>(topo.components.size());
      topo.components.emplace_back();
    }
    topo.components[comp_of_root[r]].num_faces++;
  }
  for (int v = 0; v < nv; ++v)
    if (used[v]) {
      comp[v] = comp_of_root[vuf.find(v)];
      topo.components[comp[v]].num_vertices++;
      topo.num_vertices++;
    }
  topo.num_components = static_cast<int>(topo.components.size());

  // Edges: counts, boundary, non-manifold, orientation.
  UnionFind buf(static_cast<std::size_t>(nv));
  std::vector<char> on_boundary(static_cast<std::size_t>(nv), 0);
  std::vector<int> boundary_edges_of(topo.components.size(), 0);
  topo.num_edges = et.num_edges();
  for (int e = 0; e < et.num_edges(); ++e) {
    const int c = comp[et.v0[e]];
    topo.components[c].num_edges++;
    const int n = et.num_faces(e);
    if (n == 1) {
      topo.num_boundary_edges++;
      boundary_edges_of[c]++;
      buf.unite(et.v0[e], et.v1[e]);
      on_boundary[et.v0[e]] = on_boundary[et.v1[e]] = 1;
    } else if (n == 2) {
      const int h0 = et.halfedges[et.start[e]], h1 = et.halfedges[et.start[e] + 1];
      if (halfedge_from(mesh, h0) == halfedge_from(mesh, h1)) topo.oriented = false;
    } else {
      topo.num_nonmanifold_edges++;
      topo.oriented = false;
    }
  }
  // Boundary loops per component: cycle rank of the boundary graph.
  std::vector<int> bverts(topo.components.size(), 0), broots(topo.components.size(), 0);
  for (int v = 0; v < nv; ++v)
    if (on_boundary[v]) {
      bverts[comp[v]]++;
      if (buf.find(v) == v) broots[comp[v]]++;
    }

  // Pinched vertices: more than one corner fan.
  UnionFind fans = corner_fans(mesh, et);
  std::vector<int> first_root(static_cast<std::size_t>(nv), -1);
  std::vector<char> pinched(static_cast<std::size_t>(nv), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (skip[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces[f][k], r = fans.find(static_cast<int>(3 * f + k));
      if (first_root[v] < 0)
        first_root[v] = r;
      else if (first_root[v] != r && !pinched[v]) {
        pinched[v] = 1;
        topo.num_nonmanifold_vertices++;
      }
    }
  }

  for (std::size_t c = 0; c < topo.components.size(); ++c) {
    ComponentTopology& ct = topo.components[c];
    ct.num_boundary_loops = boundary_edges_of[c] - bverts[c] + broots[c];
    ct.euler_characteristic = ct.num_vertices - ct.num_edges + ct.num_faces;
    ct.genus = (2 - ct.euler_characteristic - ct.num_boundary_loops) / 2;
    topo.num_boundary_loops += ct.num_boundary_loops;
    topo.genus += ct.genus;
  }
  topo.euler_characteristic = topo.num_vertices - topo.num_edges + topo.num_faces;
  return topo;
}

}  // namespace semireg::domain
