#pragma once
// Small fixtures for the cut / parameterize / shape-image tests: a minimal OFF reader (so these
// tests depend only on their stages). The procedural meshes are support/shapes.hpp's.
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

}  // namespace semireg::test
