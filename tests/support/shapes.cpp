#include "support/shapes.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace semireg::test {

using domain::Face;
using domain::TriMesh;
using domain::Vec3;

TriMesh icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

TriMesh icosphere(int subdiv, double radius) {
  TriMesh m = icosahedron();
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

TriMesh octahedron() {
  TriMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

TriMesh tetrahedron() {
  TriMesh m;
  m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return m;
}

TriMesh uv_sphere(int n, int m, const Vec3& centre, double radius) {
  if (n < 3 || m < 2) throw std::invalid_argument("uv_sphere: n must be >= 3 and m >= 2");
  const double pi = std::acos(-1.0);
  TriMesh t;
  t.positions.push_back(centre + Vec3(0, 0, radius));
  for (int j = 1; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double th = pi * j / m, ph = 2 * pi * i / n;
      t.positions.push_back(centre + radius * Vec3(std::sin(th) * std::cos(ph),
                                                   std::sin(th) * std::sin(ph), std::cos(th)));
    }
  t.positions.push_back(centre + Vec3(0, 0, -radius));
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

TriMesh cylinder(int n, int m) {
  if (n < 3 || m < 1) throw std::invalid_argument("cylinder: n must be >= 3 and m >= 1");
  const double pi = std::acos(-1.0);
  TriMesh t;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * pi * i / n;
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

TriMesh grid(int nx, int ny, const Rect& rect, double z,
             const std::set<std::pair<int, int>>& holes) {
  if (nx < 1 || ny < 1) throw std::invalid_argument("grid: nx and ny must be >= 1");
  TriMesh g;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      g.positions.emplace_back(rect.x0 + (rect.x1 - rect.x0) * i / nx,
                               rect.y0 + (rect.y1 - rect.y0) * j / ny, z);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (holes.count({i, j})) continue;
      g.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return g;
}

TriMesh bumped(TriMesh mesh) {
  for (Vec3& p : mesh.positions) p.z() += 0.1 * std::sin(3 * p.x()) * std::cos(2 * p.y());
  return mesh;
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

TriMesh voxels(const std::vector<std::array<int, 3>>& cells) {
  const std::set<std::array<int, 3>> solid(cells.begin(), cells.end());
  std::map<std::array<int, 3>, int> index;
  TriMesh t;
  auto vid = [&](std::array<int, 3> p) {
    auto [it, inserted] = index.emplace(p, t.num_vertices());
    if (inserted) t.positions.emplace_back(p[0], p[1], p[2]);
    return it->second;
  };
  for (const auto& v : cells)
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

TriMesh holed_slab(int genus) {
  std::vector<std::array<int, 3>> cells;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2 * genus + 1; ++j)
      if (!(i == 1 && j % 2 == 1)) cells.push_back({i, j, 0});
  return voxels(cells);
}

Eigen::MatrixX3d positions(const TriMesh& mesh) {
  Eigen::MatrixX3d x(mesh.num_vertices(), 3);
  for (int i = 0; i < mesh.num_vertices(); ++i) x.row(i) = mesh.positions[size_t(i)].transpose();
  return x;
}

}  // namespace semireg::test
