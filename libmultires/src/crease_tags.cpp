#include "semireg/multires/crease_tags.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <queue>
#include <set>
#include <unordered_map>
#include <vector>

#include "semireg/domain/core/position_key.hpp"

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

// The lowest-index face of `m` at each of `edges` (-1 where there is none): what
// edge_faces(m)[minmax(v0, v1)].front() gives, without a map of every edge of the mesh (which
// cost ~3 % of convert bunny00 --levels 6, built once per snap on a mesh without sharp edges).
class FirstFaces {
 public:
  FirstFaces(const domain::TriMesh& m, const std::vector<domain::CreaseEdge>& edges) {
    if (edges.empty()) return;
    at_.reserve(edges.size());
    for (const auto& e : edges) at_.emplace(key(e.v0, e.v1), -1);
    for (int f = 0; f < m.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto it = at_.find(key(m.faces[size_t(f)][k], m.faces[size_t(f)][(k + 1) % 3]));
        if (it != at_.end() && it->second < 0) it->second = f;
      }
  }
  int operator()(int a, int b) const {
    const auto it = at_.find(key(a, b));
    return it == at_.end() ? -1 : it->second;
  }

 private:
  static std::uint64_t key(int a, int b) {
    const auto [lo, hi] = std::minmax(a, b);
    return (std::uint64_t{static_cast<std::uint32_t>(lo)} << 32) | static_cast<std::uint32_t>(hi);
  }
  std::unordered_map<std::uint64_t, int> at_;
};

// Exact position key (QEM keeps input positions bit for bit; -0 and +0 are the same).
std::string position_key(const domain::Vec3& p) {
  std::string k(24, '\0');
  for (int c = 0; c < 3; ++c) {
    const double x = p[c] == 0.0 ? 0.0 : p[c];
    std::memcpy(&k[8 * static_cast<size_t>(c)], &x, 8);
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

std::string CreaseLimitReport::brief() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "crease limit: %d crease samples moved (at most %.3g) so that the limit crease "
                "runs through the placed points (residual %.3g, %d sweeps)",
                num_vertices, max_offset, max_residual, num_iterations);
  return buf;
}

std::string SnapReport::brief() const {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "%d crease samples moved onto input feature edges (%d along their base edge's "
                "feature path, %d to ends or junctions), %d out of reach, largest move %.3g",
                snapped, on_paths, corners, too_far, max_move);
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

namespace {

// snap_crease_samples on the crease vertices not in `skip` (null: all).
SnapReport snap_closest(const domain::TriMesh& input,
                        const std::vector<domain::CreaseEdge>& features,
                        const std::vector<domain::CreaseEdge>& creases,
                        const std::vector<domain::CornerVertex>& corners, double max_move,
                        const std::vector<char>* skip, ResampleResult* samples) {
  SnapReport rep;
  if (features.empty() || (creases.empty() && corners.empty())) return rep;
  const FirstFaces first_face(input, features);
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
  // Every sample's position: two crease samples snapped to one junction or segment end would be
  // coincident finest vertices (issue 11: mpi.off), so a snap onto a position in use is skipped.
  domain::PositionSet used;
  used.reserve(static_cast<size_t>(n));
  const auto key = [](const domain::Vec3& q) { return domain::position_key(q.x(), q.y(), q.z()); };
  for (int v = 0; v < n; ++v) used.insert(key(samples->positions.row(v).transpose()));
  for (int v = 0; v < n; ++v) {
    if (valence[size_t(v)] == 0 || (skip && (*skip)[size_t(v)])) continue;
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
          face = first_face(e.v0, e.v1);
        }
      }
    if (to == p && face == -1) {
      ++rep.too_far;
      continue;
    }
    if (to != p && used.count(key(to)) > 0) continue;
    used.insert(key(to));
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

}  // namespace

SnapReport snap_crease_samples(const domain::TriMesh& input,
                               const std::vector<domain::CreaseEdge>& features,
                               const std::vector<domain::CreaseEdge>& creases,
                               const std::vector<domain::CornerVertex>& corners, double max_move,
                               ResampleResult* samples) {
  return snap_closest(input, features, creases, corners, max_move, nullptr, samples);
}

namespace {

// The input's feature edges as a graph: closest points on it and shortest paths along it.
class FeatureGraph {
 public:
  struct Point {
    int edge = -1;   // index into edges_
    double t = 0.0;  // position = (1 - t) a + t b
  };

  FeatureGraph(const domain::TriMesh& input, const std::vector<domain::CreaseEdge>& features)
      : input_(input), at_(size_t(input.num_vertices())) {
    const FirstFaces first_face(input, features);
    std::set<std::pair<int, int>> seen;
    for (const auto& e : features) {
      const auto k = std::minmax(e.v0, e.v1);
      if (k.first < 0 || k.second >= input.num_vertices() || k.first == k.second) continue;
      if (!seen.insert(k).second) continue;
      at_[size_t(k.first)].push_back(static_cast<int>(edges_.size()));
      at_[size_t(k.second)].push_back(static_cast<int>(edges_.size()));
      edges_.push_back({k.first, k.second});
      face_.push_back(first_face(k.first, k.second));
    }
  }

  bool empty() const { return edges_.empty(); }
  domain::Vec3 pos(int v) const { return input_.positions[size_t(v)]; }
  domain::Vec3 position(const Point& q) const {
    const auto& e = edges_[size_t(q.edge)];
    return (1.0 - q.t) * pos(e[0]) + q.t * pos(e[1]);
  }
  int face(int edge) const { return face_[size_t(edge)]; }

  // The closest point on a feature edge within `reach` of p; for a corner the closest end or
  // junction of the features (feature valence != 2) instead, if there is one within reach.
  bool closest(const domain::Vec3& p, bool corner, double reach, Point* out) const {
    double best = reach * reach;
    bool found = false;
    if (corner)
      for (int v = 0; v < input_.num_vertices(); ++v) {
        const auto& at = at_[size_t(v)];
        if (at.empty() || at.size() == 2) continue;
        const double d2 = (pos(v) - p).squaredNorm();
        if (d2 <= best)
          best = d2, found = true, *out = {at[0], edges_[size_t(at[0])][0] == v ? 0.0 : 1.0};
      }
    if (found) return true;
    for (size_t i = 0; i < edges_.size(); ++i) {
      const domain::Vec3 a = pos(edges_[i][0]), d = pos(edges_[i][1]) - a;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
      const double d2 = (a + t * d - p).squaredNorm();
      if (d2 <= best) best = d2, found = true, *out = {static_cast<int>(i), t};
    }
    return found;
  }

  // The shortest path from a to b along the feature edges, no longer than max_length: its
  // points (a first, b last) and per segment the feature edge it runs on.
  bool path(const Point& a, const Point& b, double max_length, std::vector<domain::Vec3>* pts,
            std::vector<int>* segs) const {
    pts->assign({position(a)});
    segs->clear();
    if (a.edge == b.edge) {
      pts->push_back(position(b));
      segs->push_back(a.edge);
      return (pts->back() - pts->front()).norm() <= max_length;
    }
    const int target = dijkstra(a, b, max_length);
    if (target < 0) return false;
    std::vector<int> chain;  // vertices from a's edge to b's edge
    for (int v = target; v >= 0; v = prev_vertex_.at(v)) chain.push_back(v);
    std::reverse(chain.begin(), chain.end());
    int edge = a.edge;
    for (size_t i = 0; i < chain.size(); ++i) {
      if (i > 0) edge = prev_edge_.at(chain[i]);
      pts->push_back(pos(chain[i]));
      segs->push_back(edge);
    }
    pts->push_back(position(b));
    segs->push_back(b.edge);
    return true;
  }

 private:
  // Dijkstra from a's edge ends to b's: the end of b's edge the best path arrives at, -1 if none
  // within max_length. Fills prev_vertex_ / prev_edge_ for the vertices it settles.
  int dijkstra(const Point& a, const Point& b, double max_length) const {
    prev_vertex_.clear();
    prev_edge_.clear();
    std::map<int, double> dist;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    const auto& ea = edges_[size_t(a.edge)];
    const double la = (pos(ea[1]) - pos(ea[0])).norm();
    for (int k = 0; k < 2; ++k) {
      const double d = (k == 0 ? a.t : 1.0 - a.t) * la;
      dist[ea[size_t(k)]] = d;
      prev_vertex_[ea[size_t(k)]] = -1;
      queue.push({d, ea[size_t(k)]});
    }
    const auto& eb = edges_[size_t(b.edge)];
    const double lb = (pos(eb[1]) - pos(eb[0])).norm();
    double best = max_length;
    int target = -1;
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v] || d > best) continue;
      for (int k = 0; k < 2; ++k)
        if (eb[size_t(k)] == v) {
          const double total = d + (k == 0 ? b.t : 1.0 - b.t) * lb;
          if (total <= best) best = total, target = v;
        }
      for (int e : at_[size_t(v)]) {
        const auto& ed = edges_[size_t(e)];
        const int w = ed[0] == v ? ed[1] : ed[0];
        const double dw = d + (pos(w) - pos(v)).norm();
        const auto it = dist.find(w);
        if (dw > best || (it != dist.end() && it->second <= dw)) continue;
        dist[w] = dw;
        prev_vertex_[w] = v;
        prev_edge_[w] = e;
        queue.push({dw, w});
      }
    }
    return target;
  }

  const domain::TriMesh& input_;
  std::vector<std::vector<int>> at_;  // per input vertex: feature edges at it
  std::vector<std::array<int, 2>> edges_;
  std::vector<int> face_;  // per feature edge: an input face beside it
  mutable std::map<int, int> prev_vertex_, prev_edge_;
};

// The finest crease vertices from base vertex a along one crease child edge to the next base
// vertex (index < nb), a and that vertex included; empty if the chain branches first.
std::vector<int> crease_chain(const std::vector<std::vector<int>>& nbrs, int nb, int a, int w) {
  std::vector<int> chain{a};
  int prev = a;
  while (w >= nb && chain.size() <= nbrs.size()) {
    chain.push_back(w);
    if (nbrs[size_t(w)].size() != 2) return {};
    const int next = nbrs[size_t(w)][0] == prev ? nbrs[size_t(w)][1] : nbrs[size_t(w)][0];
    prev = w;
    w = next;
  }
  if (w >= nb) return {};
  chain.push_back(w);
  return chain;
}

// The point at arc length s along a polyline, and the index of its segment.
domain::Vec3 at_arc_length(const std::vector<domain::Vec3>& pts, double s, int* seg) {
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double l = (pts[i + 1] - pts[i]).norm();
    if (s <= l || i + 2 == pts.size()) {
      *seg = static_cast<int>(i);
      const double t = l > 0 ? std::clamp(s / l, 0.0, 1.0) : 0.0;
      return (1.0 - t) * pts[i] + t * pts[i + 1];
    }
    s -= l;
  }
  *seg = 0;
  return pts.front();
}

}  // namespace

SnapReport place_crease_samples(const domain::TriMesh& input,
                                const std::vector<domain::CreaseEdge>& features,
                                const std::vector<domain::Vec3>& base_positions,
                                const std::vector<domain::CreaseEdge>& creases,
                                const std::vector<domain::CornerVertex>& corners, double max_move,
                                ResampleResult* samples, double max_path_ratio) {
  const int n = static_cast<int>(samples->positions.rows());
  const int nb = std::min(static_cast<int>(base_positions.size()), n);
  const FeatureGraph graph(input, features);
  std::vector<char> placed(static_cast<size_t>(n), 0);
  if (graph.empty() || creases.empty())
    return snap_closest(input, features, creases, corners, max_move, nullptr, samples);
  std::vector<std::vector<int>> nbrs(static_cast<size_t>(n));
  for (const auto& c : creases)
    if (c.v0 < n && c.v1 < n && c.v0 != c.v1)
      nbrs[size_t(c.v0)].push_back(c.v1), nbrs[size_t(c.v1)].push_back(c.v0);
  std::vector<char> corner(static_cast<size_t>(n), 0);
  for (const auto& c : corners)
    if (c.v < n) corner[size_t(c.v)] = 1;
  // Each base crease vertex on the features (a corner at an end or junction).
  std::vector<FeatureGraph::Point> at(static_cast<size_t>(nb));
  std::vector<char> located(static_cast<size_t>(nb), 0);
  for (int a = 0; a < nb; ++a)
    if (!nbrs[size_t(a)].empty())
      located[size_t(a)] =
          graph.closest(base_positions[size_t(a)], corner[size_t(a)] || nbrs[size_t(a)].size() != 2,
                        max_move, &at[size_t(a)]);
  // Two base crease vertices located at one feature point (both nearest to one junction or
  // end), or one located where a sample off the creases already lies (a closest point at an
  // input vertex), would be coincident finest vertices (u.off, mpi_triang.off, anchor.off). Such
  // a vertex is left to the closest-point snap, which skips positions in use.
  domain::PositionSet located_at;
  for (int v = 0; v < n; ++v)
    if (nbrs[size_t(v)].empty()) {
      const auto row = samples->positions.row(v);
      located_at.insert(domain::position_key(row.x(), row.y(), row.z()));
    }
  for (int a = 0; a < nb; ++a) {
    if (!located[size_t(a)]) continue;
    const domain::Vec3 q = graph.position(at[size_t(a)]);
    if (!located_at.insert(domain::position_key(q.x(), q.y(), q.z())).second)
      located[size_t(a)] = 0;
  }
  SnapReport rep;
  std::vector<domain::Vec3> pts;
  std::vector<int> segs;
  for (int a = 0; a < nb; ++a) {
    if (!located[size_t(a)]) continue;
    for (int w : nbrs[size_t(a)]) {
      const std::vector<int> chain = crease_chain(nbrs, nb, a, w);
      if (chain.size() < 2 || chain.back() <= a || !located[size_t(chain.back())]) continue;
      const int b = chain.back();
      const double chord = (base_positions[size_t(b)] - base_positions[size_t(a)]).norm();
      if (!graph.path(at[size_t(a)], at[size_t(b)], max_path_ratio * chord + 2.0 * max_move, &pts,
                      &segs))
        continue;
      double length = 0.0;
      for (size_t i = 0; i + 1 < pts.size(); ++i) length += (pts[i + 1] - pts[i]).norm();
      // Both ends located at one feature point (an end or junction both snapped to): equal arc
      // lengths along an empty path would put the whole chain at one position (issue 11: mpi.off's
      // 16 coincident finest vertices). Such chains take the closest-point snap below.
      if (!(length > 1e-6 * chord)) continue;
      const int m = static_cast<int>(chain.size()) - 1;
      for (int i = 0; i <= m; ++i) {
        const int v = chain[size_t(i)];
        int seg = 0;
        const domain::Vec3 q = at_arc_length(pts, length * i / m, &seg);
        const domain::Vec3 p = samples->positions.row(v).transpose();
        if (!placed[size_t(v)]) {
          ++rep.snapped;
          ++rep.on_paths;
          rep.corners += v < nb && (corner[size_t(v)] || nbrs[size_t(v)].size() != 2);
          rep.max_move = std::max(rep.max_move, (q - p).norm());
        }
        placed[size_t(v)] = 1;
        samples->positions.row(v) = q.transpose();
        const int f = graph.face(segs[size_t(seg)]);
        if (f >= 0 && v < static_cast<int>(samples->faces.size())) samples->faces[size_t(v)] = f;
        if (v < static_cast<int>(samples->surface_distance.size()))
          samples->surface_distance[size_t(v)] = 0.0;
      }
    }
  }
  const SnapReport rest =
      snap_closest(input, features, creases, corners, max_move, &placed, samples);
  rep.snapped += rest.snapped;
  rep.corners += rest.corners;
  rep.too_far = rest.too_far;
  rep.max_move = std::max(rep.max_move, rest.max_move);
  return rep;
}

CreaseLimitReport interpolate_crease_limit(const std::vector<domain::CreaseEdge>& creases,
                                           const std::vector<domain::CornerVertex>& corners,
                                           const std::vector<domain::Face>& faces,
                                           ResampleResult* samples, int max_iterations) {
  CreaseLimitReport rep;
  const int n = static_cast<int>(samples->positions.rows());
  std::vector<std::vector<int>> nbrs(static_cast<size_t>(n));
  std::vector<char> eligible(static_cast<size_t>(n), 1);
  for (const auto& c : creases) {
    if (c.v0 < 0 || c.v1 < 0 || c.v0 >= n || c.v1 >= n || c.v0 == c.v1) continue;
    nbrs[size_t(c.v0)].push_back(c.v1);
    nbrs[size_t(c.v1)].push_back(c.v0);
    if (c.sharpness < domain::kInfiniteSharpness)  // semi-sharp: another limit rule
      eligible[size_t(c.v0)] = eligible[size_t(c.v1)] = 0;
  }
  for (const auto& c : corners)
    if (c.v >= 0 && c.v < n) eligible[size_t(c.v)] = 0;
  std::map<std::pair<int, int>, int> edge_count;
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) ++edge_count[std::minmax(f[k], f[(k + 1) % 3])];
  for (const auto& [e, k] : edge_count)
    if (k == 1 && e.first < n && e.second < n)
      eligible[size_t(e.first)] = eligible[size_t(e.second)] = 0;
  std::vector<int> moved;
  for (int v = 0; v < n; ++v)
    if (eligible[size_t(v)] && nbrs[size_t(v)].size() == 2) moved.push_back(v);
  rep.num_vertices = static_cast<int>(moved.size());
  if (moved.empty()) return rep;
  const Eigen::MatrixX3d target = samples->positions;
  Eigen::MatrixX3d& c = samples->positions;
  auto limit = [&](int v) {
    const auto& nb = nbrs[size_t(v)];
    return Eigen::RowVector3d((c.row(nb[0]) + 4.0 * c.row(v) + c.row(nb[1])) / 6.0);
  };
  std::vector<Eigen::RowVector3d> step(moved.size());
  for (int it = 0; it < max_iterations; ++it) {
    rep.num_iterations = it + 1;
    double worst = 0.0;
    for (size_t i = 0; i < moved.size(); ++i) {
      step[i] = target.row(moved[i]) - limit(moved[i]);
      worst = std::max(worst, step[i].norm());
    }
    for (size_t i = 0; i < moved.size(); ++i) c.row(moved[i]) += step[i];
    if (worst <= 1e-15 * (1.0 + target.cwiseAbs().maxCoeff())) break;
  }
  for (int v : moved) {
    rep.max_offset = std::max(rep.max_offset, (c.row(v) - target.row(v)).norm());
    rep.max_residual = std::max(rep.max_residual, (limit(v) - target.row(v)).norm());
  }
  return rep;
}

}  // namespace semireg::multires
