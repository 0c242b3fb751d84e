#pragma once
// Internal: the adjacency toolbox of an indexed triangle mesh (edge keys, union-find, edge table,
// corner fans), shared by topology.cpp, validate.cpp and the decomposition stages. Halfedge
// h = 3 f + k runs from faces[f][k] to faces[f][(k + 1) % 3]; the corner 3 f + k is vertex
// faces[f][k] in face f.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain::detail {

//! Packed (a, b) of a directed edge a -> b, for hash maps.
inline std::uint64_t directed_edge_key(int a, int b) {
  return static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32 |
         static_cast<std::uint32_t>(b);
}
//! The same key for a -> b and b -> a.
inline std::uint64_t undirected_edge_key(int a, int b) {
  return a < b ? directed_edge_key(a, b) : directed_edge_key(b, a);
}

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;  // smaller index wins: roots are deterministic
  }

 private:
  std::vector<int> parent_;
};

struct EdgeTable {
  std::vector<int> edge_of;    // per halfedge (3F): its undirected edge
  std::vector<int> v0, v1;     // per edge: endpoints, v0 < v1
  std::vector<int> start;      // per edge + 1: range in `halfedges`
  std::vector<int> halfedges;  // halfedges grouped by edge, ascending within an edge
  int num_edges() const { return static_cast<int>(v0.size()); }
  int num_faces(int e) const { return start[e + 1] - start[e]; }
};

//! The (undirected edge key, halfedge) pairs of the faces not in `skip`, in ascending order
//! (what std::sort of them gives: the pairs are distinct), by a counting sort on the smaller
//! vertex and a sort of each vertex's few entries: a full sort of 3F pairs was a few per cent of
//! a convert (validation, the decomposition and the crease detection each build tables). An
//! index out of range takes the full sort.
inline std::vector<std::pair<std::uint64_t, int>> sorted_edge_keys(const TriMesh& mesh,
                                                                   const std::vector<char>& skip) {
  using Key = std::pair<std::uint64_t, int>;
  const std::size_t nv = mesh.positions.size();
  auto used = [&](std::size_t f) { return skip.empty() || !skip[f]; };
  auto key = [&](std::size_t f, int k) {
    std::uint64_t a = static_cast<std::uint32_t>(mesh.faces[f][k]),
                  b = static_cast<std::uint32_t>(mesh.faces[f][(k + 1) % 3]);
    if (a > b) std::swap(a, b);
    return Key(a << 32 | b, static_cast<int>(3 * f + k));
  };
  std::vector<int> start(nv + 1, 0);
  bool in_range = true;
  for (std::size_t f = 0; f < mesh.faces.size() && in_range; ++f)
    if (used(f))
      for (int v : mesh.faces[f]) in_range = in_range && v >= 0 && static_cast<std::size_t>(v) < nv;
  std::vector<Key> keys;
  if (!in_range) {
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      if (used(f))
        for (int k = 0; k < 3; ++k) keys.push_back(key(f, k));
    std::sort(keys.begin(), keys.end());
    return keys;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (used(f))
      for (int k = 0; k < 3; ++k) ++start[(key(f, k).first >> 32) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  keys.resize(static_cast<std::size_t>(start[nv]));
  std::vector<int> next(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (used(f))
      for (int k = 0; k < 3; ++k) {
        const Key q = key(f, k);
        keys[static_cast<std::size_t>(next[q.first >> 32]++)] = q;
      }
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = keys.begin() + start[v], last = keys.begin() + start[v + 1];
    if (last - first > 24) {
      std::sort(first, last);
      continue;
    }
    for (auto i = first; i != last; ++i)  // insertion sort: a vertex has a handful of edges
      for (auto j = i; j != first && *j < *(j - 1); --j) std::iter_swap(j, j - 1);
  }
  return keys;
}

//! \pre every index valid. Faces listed in `skip` (may be empty) are left out (edge_of = -1).
inline EdgeTable build_edge_table(const TriMesh& mesh, const std::vector<char>& skip = {}) {
  EdgeTable t;
  const std::size_t nh = mesh.faces.size() * 3;
  const std::vector<std::pair<std::uint64_t, int>> keys = sorted_edge_keys(mesh, skip);
  t.edge_of.assign(nh, -1);
  t.halfedges.reserve(keys.size());
  t.start.push_back(0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (i == 0 || keys[i].first != keys[i - 1].first) {
      if (i > 0) t.start.push_back(static_cast<int>(i));
      t.v0.push_back(static_cast<int>(keys[i].first >> 32));
      t.v1.push_back(static_cast<int>(keys[i].first & 0xffffffffu));
    }
    t.edge_of[keys[i].second] = static_cast<int>(t.v0.size()) - 1;
    t.halfedges.push_back(keys[i].second);
  }
  if (!keys.empty()) t.start.push_back(static_cast<int>(keys.size()));
  return t;
}

inline int halfedge_from(const TriMesh& m, int h) { return m.faces[h / 3][h % 3]; }
inline int corner_of(const TriMesh& m, int f, int v) {
  const Face& t = m.faces[f];
  return 3 * f + (t[0] == v ? 0 : t[1] == v ? 1 : 2);
}

//! Union-find over corners: two corners of one vertex are joined when their faces share an edge
//! at that vertex. Each class is one fan; a vertex with several fans is pinched (non-manifold).
inline UnionFind corner_fans(const TriMesh& m, const EdgeTable& t) {
  UnionFind uf(m.faces.size() * 3);
  for (int e = 0; e < t.num_edges(); ++e) {
    const int b = t.start[e], n = t.num_faces(e);
    if (n < 2) continue;
    const int f0 = t.halfedges[b] / 3;
    for (int i = 1; i < n; ++i) {
      const int fi = t.halfedges[b + i] / 3;
      uf.unite(corner_of(m, f0, t.v0[e]), corner_of(m, fi, t.v0[e]));
      uf.unite(corner_of(m, f0, t.v1[e]), corner_of(m, fi, t.v1[e]));
    }
  }
  return uf;
}

}  // namespace semireg::domain::detail
