#pragma once
// Procedural base meshes for the libmultires tests: closed genus 0, open with corners, genus 1.
#include <Eigen/Core>
#include <cmath>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::multires::test_shapes {

using domain::TriMesh;

inline TriMesh icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

// n x n vertices on [0,1]^2, z = small bump so positions are not all planar when asked.
inline TriMesh grid(int n, bool bump = false) {
  TriMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x = double(i) / (n - 1), y = double(j) / (n - 1);
      m.positions.emplace_back(x, y, bump ? 0.1 * std::sin(3 * x) * std::cos(2 * y) : 0.0);
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  return m;
}

inline TriMesh torus(int nu, int nv) {
  TriMesh m;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.positions.emplace_back((2 + 0.7 * std::cos(v)) * std::cos(u),
                               (2 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((j + nv) % nv) * nu + (i + nu) % nu; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

inline Eigen::MatrixX3d positions(const TriMesh& m) {
  Eigen::MatrixX3d x(m.num_vertices(), 3);
  for (int i = 0; i < m.num_vertices(); ++i) x.row(i) = m.positions[size_t(i)].transpose();
  return x;
}

}  // namespace semireg::multires::test_shapes
