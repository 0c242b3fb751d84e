#include "semireg/domain/mesh/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace semireg::domain {

std::pair<Vec3, Vec3> bounding_box(const TriMesh& mesh) {
  Vec3 lo = mesh.positions.at(0), hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

double bbox_diagonal(const TriMesh& mesh) {
  if (mesh.positions.empty()) return 0.0;
  auto [lo, hi] = bounding_box(mesh);
  return (hi - lo).norm();
}

Vec3 face_normal_area(const TriMesh& mesh, int f) {
  const Face& t = mesh.faces[f];
  const Vec3& a = mesh.positions[t[0]];
  return (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
}

Vec3 face_normal(const TriMesh& mesh, int f) {
  Vec3 n = face_normal_area(mesh, f);
  double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

double face_area(const TriMesh& mesh, int f) { return 0.5 * face_normal_area(mesh, f).norm(); }

double surface_area(const TriMesh& mesh) {
  double area = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) area += face_area(mesh, f);
  return area;
}

std::vector<Vec3> vertex_normals(const TriMesh& mesh) {
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Vec3 n = face_normal(mesh, f);
    const Face& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      Vec3 e1 = mesh.positions[t[(k + 1) % 3]] - mesh.positions[t[k]];
      Vec3 e2 = mesh.positions[t[(k + 2) % 3]] - mesh.positions[t[k]];
      double denom = e1.norm() * e2.norm();
      if (denom <= 0.0) continue;
      double angle = std::acos(std::clamp(e1.dot(e2) / denom, -1.0, 1.0));
      normals[t[k]] += angle * n;
    }
  }
  for (Vec3& n : normals) {
    double len = n.norm();
    if (len > 0.0) n /= len;
  }
  return normals;
}

int count_edges(const TriMesh& mesh) {
  std::vector<std::uint64_t> keys;
  keys.reserve(mesh.faces.size() * 3);
  for (const Face& t : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      std::uint64_t a = static_cast<std::uint32_t>(t[k]),
                    b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      if (a > b) std::swap(a, b);
      keys.push_back(a << 32 | b);
    }
  std::sort(keys.begin(), keys.end());
  return static_cast<int>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

}  // namespace semireg::domain
