#include "support/shapes.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace semireg::test {

using domain::Face;
using domain::TriMesh;
using domain::Vec3;

TriMesh icosphere(int subdiv, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& p : m.positions) p = p.normalized() * radius;
  for (int s = 0; s < subdiv; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back((m.positions[a] + m.positions[b]).normalized() * radius);
      const int id = static_cast<int>(m.positions.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<Face> next;
    next.reserve(m.faces.size() * 4);
    for (const Face& f : m.faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.faces = std::move(next);
  }
  return m;
}

TriMesh torus(int n, int m, double major_radius, double minor_radius) {
  if (n < 3 || m < 3) throw std::invalid_argument("torus: n and m must be >= 3");
  TriMesh t;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      t.positions.emplace_back((major_radius + minor_radius * std::cos(v)) * std::cos(u),
                               (major_radius + minor_radius * std::cos(v)) * std::sin(u),
                               minor_radius * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      // Outward: u then v is counter-clockwise seen from outside.
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

TriMesh grid_patch(int nx, int ny) {
  TriMesh g;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) g.positions.emplace_back(i, j, 0.0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      g.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return g;
}

TriMesh box(int n, double sx, double sy, double sz) {
  if (n < 1) throw std::invalid_argument("box: n must be >= 1");
  TriMesh b;
  std::map<std::tuple<int, int, int>, int> index;
  auto vertex = [&](int x, int y, int z) {
    auto key = std::make_tuple(x, y, z);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    b.positions.emplace_back(sx * x / n, sy * y / n, sz * z / n);
    const int id = static_cast<int>(b.positions.size()) - 1;
    index.emplace(key, id);
    return id;
  };
  // Each side: a fixed axis at 0 or n, two free axes (a, c) with a x c = outward normal.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      int a = (axis + 1) % 3, c = (axis + 2) % 3;
      if (side == 0) std::swap(a, c);  // flip so the normal points to -axis
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto at = [&](int u, int v) {
            int p[3];
            p[axis] = side * n;
            p[a] = u;
            p[c] = v;
            return vertex(p[0], p[1], p[2]);
          };
          b.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          b.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
  return b;
}

}  // namespace semireg::test
