#include "semireg/multires/crease_tags.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <unordered_map>
#include <vector>

namespace semireg::multires {

namespace {

using EdgeFaces = std::map<std::pair<int, int>, std::vector<int>>;

EdgeFaces edge_faces(const domain::TriMesh& m) {
  EdgeFaces ef;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces[size_t(f)][k], b = m.faces[size_t(f)][(k + 1) % 3];
      ef[std::minmax(a, b)].push_back(f);
    }
  return ef;
}

// Exact position key (QEM keeps input positions bit for bit; -0 and +0 are the same).
std::string position_key(const domain::Vec3& p) {
  std::string k(24, '\0');
  for (int c = 0; c < 3; ++c) {
    const double x = p[c] == 0.0 ? 0.0 : p[c];
    std::memcpy(&k[8 * size_t(c)], &x, 8);
  }
  return k;
}

}  // namespace

std::string CreaseTagReport::brief() const {
  return std::to_string(creases) + " crease edges, " + std::to_string(corners) + " corners (" +
         std::to_string(input_sharp_edges) + " sharp input edges, " +
         std::to_string(matched_vertices) + " base vertices at input vertices)";
}

std::vector<domain::CreaseEdge> sharp_edges(const domain::TriMesh& m, double angle_degrees) {
  const double cos_limit = std::cos(angle_degrees * M_PI / 180.0);
  std::vector<domain::CreaseEdge> out;
  for (const auto& [e, fs] : edge_faces(m)) {
    if (fs.size() != 2) continue;
    const domain::Vec3 n0 = domain::face_normal(m, fs[0]), n1 = domain::face_normal(m, fs[1]);
    if (n0.isZero() || n1.isZero()) continue;
    if (n0.dot(n1) < cos_limit) out.push_back({e.first, e.second, domain::kInfiniteSharpness});
  }
  return out;
}

CreaseTagReport tag_base_creases(const domain::TriMesh& input, double angle_degrees,
                                 domain::TriMesh* base) {
  CreaseTagReport rep;
  const std::vector<domain::CreaseEdge> sharp_in = sharp_edges(input, angle_degrees);
  rep.input_sharp_edges = static_cast<int>(sharp_in.size());
  std::vector<char> on_feature(size_t(input.num_vertices()), 0);
  for (const auto& e : sharp_in) on_feature[size_t(e.v0)] = on_feature[size_t(e.v1)] = 1;
  std::unordered_map<std::string, int> at;
  for (int v = 0; v < input.num_vertices(); ++v)
    at.emplace(position_key(input.positions[size_t(v)]), v);
  std::vector<char> feature(size_t(base->num_vertices()), 0);
  for (int v = 0; v < base->num_vertices(); ++v) {
    auto it = at.find(position_key(base->positions[size_t(v)]));
    if (it == at.end()) continue;
    ++rep.matched_vertices;
    feature[size_t(v)] = on_feature[size_t(it->second)];
  }
  base->creases.clear();
  base->corners.clear();
  std::vector<int> valence(size_t(base->num_vertices()), 0);
  for (const auto& e : sharp_edges(*base, angle_degrees)) {
    if (!feature[size_t(e.v0)] || !feature[size_t(e.v1)]) continue;
    base->creases.push_back(e);
    ++valence[size_t(e.v0)];
    ++valence[size_t(e.v1)];
  }
  for (int v = 0; v < base->num_vertices(); ++v)
    if (valence[size_t(v)] == 1 || valence[size_t(v)] >= 3)
      base->corners.push_back({v, domain::kInfiniteSharpness});
  rep.creases = static_cast<int>(base->creases.size());
  rep.corners = static_cast<int>(base->corners.size());
  return rep;
}

std::string SnapReport::brief() const {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%d crease samples moved onto input feature edges (%d to ends or junctions), %d "
                "out of reach, largest move %.3g",
                snapped, corners, too_far, max_move);
  return buf;
}

namespace {

domain::Vec3 closest_on_segment(const domain::Vec3& p, const domain::Vec3& a,
                                const domain::Vec3& b) {
  const domain::Vec3 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

}  // namespace

SnapReport snap_crease_samples(const domain::TriMesh& input,
                               const std::vector<domain::CreaseEdge>& features,
                               const std::vector<domain::CreaseEdge>& creases,
                               const std::vector<domain::CornerVertex>& corners, double max_move,
                               ResampleResult* samples) {
  SnapReport rep;
  if (features.empty() || (creases.empty() && corners.empty())) return rep;
  const EdgeFaces ef = edge_faces(input);
  std::vector<int> feature_valence(size_t(input.num_vertices()), 0);
  for (const auto& e : features) ++feature_valence[size_t(e.v0)], ++feature_valence[size_t(e.v1)];
  std::vector<int> junctions;
  for (int v = 0; v < input.num_vertices(); ++v)
    if (feature_valence[size_t(v)] != 0 && feature_valence[size_t(v)] != 2) junctions.push_back(v);
  const int n = static_cast<int>(samples->positions.rows());
  std::vector<int> valence(size_t(n), 0);
  for (const auto& c : creases)
    if (c.v0 < n && c.v1 < n) ++valence[size_t(c.v0)], ++valence[size_t(c.v1)];
  for (const auto& c : corners)
    if (c.v < n) valence[size_t(c.v)] = std::max(valence[size_t(c.v)], 3);
  for (int v = 0; v < n; ++v) {
    if (valence[size_t(v)] == 0) continue;
    const domain::Vec3 p = samples->positions.row(v).transpose();
    double best = max_move * max_move;
    domain::Vec3 to = p;
    int face = -1;
    const bool corner = valence[size_t(v)] != 2;
    if (corner)
      for (int j : junctions) {
        const double d2 = (input.positions[size_t(j)] - p).squaredNorm();
        if (d2 < best) best = d2, to = input.positions[size_t(j)], face = -2 - j;
      }
    if (face == -1)
      for (const auto& e : features) {
        const domain::Vec3 q =
            closest_on_segment(p, input.positions[size_t(e.v0)], input.positions[size_t(e.v1)]);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best) {
          best = d2, to = q;
          const auto it = ef.find(std::minmax(e.v0, e.v1));
          face = it != ef.end() && !it->second.empty() ? it->second.front() : -1;
        }
      }
    if (to == p && face == -1) {
      ++rep.too_far;
      continue;
    }
    if (face <= -2) {  // a junction: any face of the vertex
      const int j = -2 - face;
      face = -1;
      for (int f = 0; f < input.num_faces() && face < 0; ++f)
        for (int k = 0; k < 3; ++k)
          if (input.faces[size_t(f)][k] == j) face = f;
      ++rep.corners;
    }
    rep.max_move = std::max(rep.max_move, (to - p).norm());
    samples->positions.row(v) = to.transpose();
    if (face >= 0 && v < static_cast<int>(samples->faces.size())) samples->faces[size_t(v)] = face;
    if (v < static_cast<int>(samples->surface_distance.size()))
      samples->surface_distance[size_t(v)] = 0.0;
    ++rep.snapped;
  }
  return rep;
}

}  // namespace semireg::multires
