#pragma once
// Loop's masks written out by hand (Loop 1987, as OpenSubdiv documents them in sdc/loopScheme.h),
// an oracle independent of OpenSubdiv for loop_masks_test and levels_test. Computed from the
// face list alone.
#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::test {

using LoopMask = std::map<int, double>;  // coarse vertex -> weight
using Edge = std::pair<int, int>;

// Loop's beta for an interior vertex of valence n.
inline double loop_beta(int n) {
  const double c = 3.0 / 8.0 + 0.25 * std::cos(2.0 * M_PI / n);
  return (5.0 / 8.0 - c * c) / n;
}

// The mesh's combinatorics, computed here from the face list alone.
struct Combinatorics {
  std::map<Edge, std::vector<int>> opposite;  // undirected edge -> vertices opposite it
  std::vector<std::set<int>> neighbours;
  std::vector<std::set<int>> boundary_neighbours;  // along boundary edges
  std::vector<int> face_count;

  explicit Combinatorics(const domain::TriMesh& m)
      : neighbours(m.positions.size()),
        boundary_neighbours(m.positions.size()),
        face_count(m.positions.size()) {
    for (const auto& f : m.faces)
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
        opposite[std::minmax(a, b)].push_back(c);
        neighbours[a].insert(b);
        neighbours[b].insert(a);
        ++face_count[a];
      }
    for (const auto& [e, opp] : opposite)
      if (opp.size() == 1) {
        boundary_neighbours[e.first].insert(e.second);
        boundary_neighbours[e.second].insert(e.first);
      }
  }
  bool on_boundary(int v) const { return !boundary_neighbours[v].empty(); }
  bool corner(int v) const { return on_boundary(v) && face_count[v] == 1; }
};

inline LoopMask edge_mask(const Combinatorics& c, const Edge& e) {
  const std::vector<int>& opp = c.opposite.at(e);
  if (opp.size() == 1) return {{e.first, 0.5}, {e.second, 0.5}};
  return {{e.first, 3.0 / 8}, {e.second, 3.0 / 8}, {opp[0], 1.0 / 8}, {opp[1], 1.0 / 8}};
}

// A vertex mask of the usual form: pinned at a corner; on the boundary `boundary_self` for the
// vertex and (1 - boundary_self) / 2 for each boundary neighbour; inside 1 - n w for the vertex
// and w = interior_weight(n) for each neighbour.
template <typename InteriorWeight>
LoopMask point_mask(const Combinatorics& c, int v, double boundary_self,
                    InteriorWeight interior_weight) {
  if (c.corner(v)) return {{v, 1.0}};
  const bool boundary = c.on_boundary(v);
  const std::set<int>& ring = boundary ? c.boundary_neighbours[v] : c.neighbours[v];
  const int n = static_cast<int>(ring.size());
  const double w = boundary ? (1.0 - boundary_self) / 2 : interior_weight(n);
  LoopMask m{{v, boundary ? boundary_self : 1.0 - n * w}};
  for (int u : ring) m[u] = w;
  return m;
}

// Refinement: boundary 1/8, 3/4, 1/8; interior Loop's beta.
inline LoopMask vertex_mask(const Combinatorics& c, int v) {
  return point_mask(c, v, 3.0 / 4, [](int n) { return loop_beta(n); });
}

// Limit position: boundary 1/6, 2/3, 1/6; interior x = 1 / (n + 3 / (8 beta)).
inline LoopMask limit_mask(const Combinatorics& c, int v) {
  return point_mask(c, v, 2.0 / 3, [](int n) { return 1.0 / (n + 3.0 / (8.0 * loop_beta(n))); });
}

}  // namespace semireg::test
