#pragma once
// Small fixtures for the cut / parameterize / shape-image tests: a minimal OFF reader (so these
// tests depend only on their stages) and procedural meshes with known answers.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "semireg/domain/mesh/mesh.hpp"
#include "support/paths.hpp"

namespace semireg::test {

//! Reads a triangle/polygon OFF file (polygons fan-triangulated). Throws std::runtime_error.
inline domain::TriMesh read_off_mesh(const std::string& name) {
  std::ifstream file(mesh_path(name));
  if (!file) throw std::runtime_error("cannot open " + mesh_path(name));
  std::stringstream in;  // the file without '#' comments
  for (std::string line; std::getline(file, line);) in << line.substr(0, line.find('#')) << '\n';
  std::string header;
  in >> header;
  if (header != "OFF") throw std::runtime_error(name + ": not a plain OFF file");
  int nv = 0, nf = 0, ne = 0;
  in >> nv >> nf >> ne;
  domain::TriMesh m;
  m.positions.resize(nv);
  for (auto& p : m.positions) in >> p.x() >> p.y() >> p.z();
  for (int f = 0; f < nf; ++f) {
    int n = 0;
    in >> n;
    std::vector<int> idx(n);
    for (int& i : idx) in >> i;
    std::string rest;
    std::getline(in, rest);
    for (int k = 1; k + 1 < n; ++k) m.faces.push_back({idx[0], idx[k], idx[k + 1]});
  }
  if (!in) throw std::runtime_error(name + ": truncated");
  return m;
}

//! A flat (nx+1) x (ny+1) vertex grid of the rectangle [0, sx] x [0, sy] in the plane z = 0,
//! counter-clockwise seen from +z.
inline domain::TriMesh flat_grid(int nx, int ny, double sx = 1.0, double sy = 1.0) {
  domain::TriMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.emplace_back(sx * i / nx, sy * j / ny, 0.0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

//! Icosahedron subdivided `levels` times, projected on the sphere of radius `radius`.
inline domain::TriMesh icosphere(int levels, double radius = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  domain::TriMesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto k = std::minmax(a, b);
      auto it = mid.find(k);
      if (it != mid.end()) return it->second;
      m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
      return mid[k] = m.num_vertices() - 1;
    };
    std::vector<domain::Face> next;
    for (const auto& f : m.faces) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    m.faces = std::move(next);
  }
  for (auto& p : m.positions) p = radius * p.normalized();
  return m;
}

//! A torus (genus 1), n x m quads split in two, outward orientation.
inline domain::TriMesh torus(int n, int m, double big = 2.0, double small = 0.5) {
  domain::TriMesh t;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      t.positions.emplace_back((big + small * std::cos(v)) * std::cos(u),
                               (big + small * std::cos(v)) * std::sin(u), small * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

}  // namespace semireg::test
