// Several connected components (issue 5, item 4): split into components and merge back.
#include "semireg/domain/mesh/components.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "semireg/domain/core/error.hpp"

namespace semireg::domain {

namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void check_indices(const TriMesh& mesh, const char* stage, int which) {
  const int nv = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
        throw InvalidInput(std::string(stage) + ": " +
                           (which >= 0 ? "mesh " + std::to_string(which) + " " : std::string()) +
                           "face " + std::to_string(f) + " has vertex index " +
                           std::to_string(mesh.faces[f][k]) + " outside [0, " + std::to_string(nv) +
                           ")");
}

}  // namespace

std::vector<Component> split_components(const TriMesh& mesh) {
  check_indices(mesh, "split_components", -1);
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Face& t : mesh.faces)
    for (int k = 1; k < 3; ++k) {
      const int a = find_root(parent, t[0]), b = find_root(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  // Component ids in the order of the first face that reaches each root.
  std::vector<int> comp_of_root(nv, -1);
  std::vector<int> face_comp(nf);
  int num = 0;
  for (int f = 0; f < nf; ++f) {
    const int r = find_root(parent, mesh.faces[f][0]);
    if (comp_of_root[r] < 0) comp_of_root[r] = num++;
    face_comp[f] = comp_of_root[r];
  }
  std::vector<Component> out(num);
  for (int f = 0; f < nf; ++f) out[face_comp[f]].face_map.push_back(f);
  std::vector<char> referenced(nv, 0);
  for (const Face& t : mesh.faces)
    for (int v : t) referenced[v] = 1;
  std::vector<int> local(nv, -1);
  for (int v = 0; v < nv; ++v) {
    if (!referenced[v]) continue;
    Component& c = out[comp_of_root[find_root(parent, v)]];
    local[v] = static_cast<int>(c.vertex_map.size());
    c.vertex_map.push_back(v);
  }
  for (Component& c : out) {
    c.mesh.positions.reserve(c.vertex_map.size());
    for (int v : c.vertex_map) {
      c.mesh.positions.push_back(mesh.positions[v]);
      if (mesh.has_colors()) c.mesh.colors.push_back(mesh.colors[v]);
    }
    c.mesh.faces.reserve(c.face_map.size());
    for (int f : c.face_map) {
      const Face& t = mesh.faces[f];
      c.mesh.faces.push_back({local[t[0]], local[t[1]], local[t[2]]});
    }
  }
  // Crease tags go with their vertices (a tag across two components names no edge: dropped).
  auto valid = [&](int v) { return v >= 0 && v < nv && local[v] >= 0; };
  auto comp_of = [&](int v) { return comp_of_root[find_root(parent, v)]; };
  for (const CreaseEdge& e : mesh.creases)
    if (valid(e.v0) && valid(e.v1) && comp_of(e.v0) == comp_of(e.v1))
      out[comp_of(e.v0)].mesh.creases.push_back({local[e.v0], local[e.v1], e.sharpness});
  for (const CornerVertex& c : mesh.corners)
    if (valid(c.v)) out[comp_of(c.v)].mesh.corners.push_back({local[c.v], c.sharpness});
  return out;
}

TriMesh merge_components(const std::vector<TriMesh>& meshes) {
  TriMesh out;
  bool colors = false, all_colors = true;
  for (size_t i = 0; i < meshes.size(); ++i) {
    check_indices(meshes[i], "merge_components", static_cast<int>(i));
    if (meshes[i].num_vertices() == 0) continue;
    colors = colors || meshes[i].has_colors();
    all_colors = all_colors && meshes[i].has_colors();
  }
  const bool keep_colors = colors && all_colors;
  for (const TriMesh& m : meshes) {
    const int offset = out.num_vertices();
    out.positions.insert(out.positions.end(), m.positions.begin(), m.positions.end());
    if (keep_colors) out.colors.insert(out.colors.end(), m.colors.begin(), m.colors.end());
    for (const Face& t : m.faces)
      out.faces.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    for (const CreaseEdge& e : m.creases)
      out.creases.push_back({e.v0 + offset, e.v1 + offset, e.sharpness});
    for (const CornerVertex& c : m.corners) out.corners.push_back({c.v + offset, c.sharpness});
  }
  return out;
}

}  // namespace semireg::domain
