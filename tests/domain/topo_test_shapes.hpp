#pragma once
// Procedural shapes of known topology for the cut-graph, ABF++ and components tests.
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::test {

//! Torus, n x m quads split into triangles; genus 1, closed.
inline domain::TriMesh make_torus(int n, int m, double big = 1.0, double small = 0.35) {
  domain::TriMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.positions.emplace_back((big + small * std::cos(v)) * std::cos(u),
                               (big + small * std::cos(v)) * std::sin(u), small * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

//! Open cylinder (tube) of n x m quads: genus 0, two boundary loops.
inline domain::TriMesh make_cylinder(int n, int m) {
  domain::TriMesh t;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n;
      t.positions.emplace_back(std::cos(u), std::sin(u), 2.0 * j / m);
    }
  auto id = [&](int i, int j) { return j * n + (i + n) % n; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

//! Planar n x n grid of unit-square cells in [0, n]^2 (z = 0), counter-clockwise seen from +z,
//! with the listed cells left out (holes). Each removed cell must be interior and the removed
//! cells pairwise non-adjacent (no pinches).
inline domain::TriMesh make_grid(int n, const std::set<std::pair<int, int>>& holes = {},
                                 double spacing = 1.0) {
  domain::TriMesh t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) t.positions.emplace_back(spacing * i, spacing * j, 0.0);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (holes.count({i, j})) continue;
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

//! Surface of a union of unit voxels (outward-oriented, welded); the voxels must not touch
//! along an edge or vertex only (keeps it manifold).
inline domain::TriMesh make_voxels(const std::vector<std::array<int, 3>>& voxels) {
  std::set<std::array<int, 3>> solid(voxels.begin(), voxels.end());
  std::map<std::array<int, 3>, int> index;
  domain::TriMesh t;
  auto vid = [&](std::array<int, 3> p) {
    auto [it, inserted] = index.emplace(p, t.num_vertices());
    if (inserted) t.positions.emplace_back(p[0], p[1], p[2]);
    return it->second;
  };
  for (const auto& v : voxels)
    for (int d = 0; d < 3; ++d)
      for (int s = -1; s <= 1; s += 2) {
        std::array<int, 3> nb = v;
        nb[d] += s;
        if (solid.count(nb)) continue;
        const int u = (d + 1) % 3, w = (d + 2) % 3;
        std::array<int, 3> c0 = v;
        if (s > 0) c0[d] += 1;
        std::array<int, 3> c1 = c0, c2 = c0, c3 = c0;
        c1[u] += 1;
        c2[u] += 1;
        c2[w] += 1;
        c3[w] += 1;
        std::array<int, 4> q = {vid(c0), vid(c1), vid(c2), vid(c3)};
        if (s < 0) std::swap(q[1], q[3]);
        t.faces.push_back({q[0], q[1], q[2]});
        t.faces.push_back({q[0], q[2], q[3]});
      }
  return t;
}

//! A 3 x (2g+1) x 1 slab of voxels with g square holes: closed genus g.
inline domain::TriMesh make_holed_slab(int genus) {
  std::vector<std::array<int, 3>> vox;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2 * genus + 1; ++j)
      if (!(i == 1 && j % 2 == 1)) vox.push_back({i, j, 0});
  return make_voxels(vox);
}

//! UV sphere: closed genus 0.
inline domain::TriMesh make_sphere(int n, int m, domain::Vec3 centre = domain::Vec3::Zero(),
                                   double radius = 1.0) {
  domain::TriMesh t;
  t.positions.push_back(centre + domain::Vec3(0, 0, radius));
  for (int j = 1; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double th = M_PI * j / m, ph = 2 * M_PI * i / n;
      t.positions.push_back(centre + radius * domain::Vec3(std::sin(th) * std::cos(ph),
                                                           std::sin(th) * std::sin(ph),
                                                           std::cos(th)));
    }
  t.positions.push_back(centre + domain::Vec3(0, 0, -radius));
  const int south = t.num_vertices() - 1;
  auto id = [&](int i, int j) { return 1 + (j - 1) * n + (i + n) % n; };
  for (int i = 0; i < n; ++i) t.faces.push_back({0, id(i, 1), id(i + 1, 1)});
  for (int j = 1; j + 1 < m; ++j)
    for (int i = 0; i < n; ++i) {
      t.faces.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  for (int i = 0; i < n; ++i) t.faces.push_back({south, id(i + 1, m - 1), id(i, m - 1)});
  return t;
}

}  // namespace semireg::test
