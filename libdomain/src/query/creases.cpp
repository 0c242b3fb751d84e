// Sharp features of the input: detection by dihedral angle, chaining, spur removal, patches.
#include "semireg/domain/query/creases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include "core/helpers.hpp"
#include "mesh/mesh_graph.hpp"
#include "semireg/domain/core/error.hpp"

namespace semireg::domain {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The sharp-edge graph: per vertex the sharp edges at it.
struct SharpGraph {
  std::vector<std::vector<int>> edges_at;  // per vertex: indices into the edge table
  explicit SharpGraph(int nv) : edges_at(nv) {}
};

SharpGraph sharp_graph(const TriMesh& mesh, const detail::EdgeTable& t,
                       const std::vector<char>& sharp) {
  SharpGraph g(mesh.num_vertices());
  for (int e = 0; e < t.num_edges(); ++e)
    if (sharp[e]) {
      g.edges_at[t.v0[e]].push_back(e);
      g.edges_at[t.v1[e]].push_back(e);
    }
  return g;
}

int other_end(const detail::EdgeTable& t, int e, int v) { return t.v0[e] == v ? t.v1[e] : t.v0[e]; }

// A chain ends where the sharp degree is not 2 or on the mesh boundary.
bool is_node(const SharpGraph& g, const std::vector<char>& on_boundary, int v) {
  return g.edges_at[v].size() != 2 || on_boundary[v];
}

// Chains of sharp edges from node to node (as edge lists); closed loops without a node last.
std::vector<std::vector<int>> chain_edges(const TriMesh& mesh, const detail::EdgeTable& t,
                                          const std::vector<char>& sharp,
                                          const std::vector<char>& on_boundary) {
  const SharpGraph g = sharp_graph(mesh, t, sharp);
  std::vector<char> used(t.num_edges(), 0);
  std::vector<std::vector<int>> chains;
  auto walk = [&](int start, int e) {
    std::vector<int> chain;
    int v = start;
    while (!used[e]) {
      used[e] = 1;
      chain.push_back(e);
      v = other_end(t, e, v);
      if (is_node(g, on_boundary, v)) break;
      const auto& at = g.edges_at[v];
      e = at[0] == e ? at[1] : at[0];
    }
    return chain;
  };
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (is_node(g, on_boundary, v))
      for (int e : g.edges_at[v])
        if (!used[e]) chains.push_back(walk(v, e));
  for (int e = 0; e < t.num_edges(); ++e)
    if (sharp[e] && !used[e]) chains.push_back(walk(t.v0[e], e));
  return chains;
}

// Vertices of a chain of edges, in order (closed: the first vertex repeated last).
std::vector<int> chain_vertices(const detail::EdgeTable& t, const std::vector<int>& chain) {
  std::vector<int> vs;
  if (chain.empty()) return vs;
  int v = t.v0[chain[0]];
  if (chain.size() > 1) {
    const int e1 = chain[1];
    if (v == t.v0[e1] || v == t.v1[e1]) v = t.v1[chain[0]];  // start at the end not shared
  }
  vs.push_back(v);
  for (int e : chain) {
    v = other_end(t, e, v);
    vs.push_back(v);
  }
  return vs;
}

// Drop dangling chains (a free end: sharp degree 1, not on the boundary) shorter than
// `min_length`, until none is left; returns the number of edges dropped.
int drop_spurs(const TriMesh& mesh, const detail::EdgeTable& t, std::vector<char>& sharp,
               const std::vector<char>& keep, const std::vector<char>& on_boundary,
               double min_length) {
  int dropped = 0;
  for (int round = 0; round < 8; ++round) {
    const SharpGraph g = sharp_graph(mesh, t, sharp);
    auto free_end = [&](int v) { return g.edges_at[v].size() == 1 && !on_boundary[v]; };
    bool changed = false;
    for (const auto& chain : chain_edges(mesh, t, sharp, on_boundary)) {
      const std::vector<int> vs = chain_vertices(t, chain);
      if (!free_end(vs.front()) && !free_end(vs.back())) continue;
      double length = 0.0;
      bool tagged = false;
      for (int e : chain) {
        length += (mesh.positions[t.v0[e]] - mesh.positions[t.v1[e]]).norm();
        tagged = tagged || keep[e];
      }
      if (tagged || length >= min_length) continue;
      for (int e : chain) sharp[e] = 0;
      dropped += static_cast<int>(chain.size());
      changed = true;
    }
    if (!changed) break;
  }
  return dropped;
}

// Per face: its patch (faces joined across every edge that is not sharp), roots of a union-find.
std::vector<int> patch_roots(const TriMesh& mesh, const detail::EdgeTable& t,
                             const std::vector<char>& sharp) {
  detail::UnionFind uf(mesh.faces.size());
  for (int e = 0; e < t.num_edges(); ++e) {
    if (sharp[e]) continue;
    for (int i = t.start[e] + 1; i < t.start[e + 1]; ++i)
      uf.unite(t.halfedges[t.start[e]] / 3, t.halfedges[i] / 3);
  }
  std::vector<int> root(mesh.faces.size());
  for (int f = 0; f < mesh.num_faces(); ++f) root[f] = uf.find(f);
  return root;
}

// Patches below `min_area` cannot become regions of their own (quantize merges such regions):
// smallest first, each joins the neighbour it shares the longest sharp boundary with, and the
// sharp edges between joined patches are dropped (input tags stay). Returns the edges dropped;
// `dangling` counts those dropped inside one patch, `dangling_vertices` gets their ends.
int merge_small_patches(const TriMesh& mesh, const detail::EdgeTable& t, std::vector<char>& sharp,
                        const std::vector<char>& keep, double min_area, bool keep_dangling,
                        int* dangling, std::vector<int>* dangling_vertices) {
  const std::vector<int> face_root = patch_roots(mesh, t, sharp);
  const int nf = mesh.num_faces();
  std::vector<double> area(nf, 0.0);
  for (int f = 0; f < nf; ++f) area[face_root[f]] += face_area(mesh, f);
  std::map<std::pair<int, int>, double> shared;  // (patch, patch) -> sharp length between them
  for (int e = 0; e < t.num_edges(); ++e) {
    if (!sharp[e] || t.num_faces(e) != 2) continue;
    const int a = face_root[t.halfedges[t.start[e]] / 3];
    const int b = face_root[t.halfedges[t.start[e] + 1] / 3];
    if (a != b)
      shared[std::minmax(a, b)] += (mesh.positions[t.v0[e]] - mesh.positions[t.v1[e]]).norm();
  }
  detail::UnionFind joined(nf);
  for (;;) {
    std::map<int, std::map<int, double>> adj;  // current roots
    for (const auto& [ab, len] : shared) {
      const int a = joined.find(ab.first), b = joined.find(ab.second);
      if (a != b) adj[a][b] += len, adj[b][a] += len;
    }
    int small = -1;
    for (const auto& [p, nbrs] : adj)
      if (area[p] < min_area && (small < 0 || area[p] < area[small])) small = p;
    if (small < 0) break;
    int best = -1;
    for (const auto& [o, len] : adj[small])
      if (best < 0 || len > adj[small][best]) best = o;
    const double total = area[small] + area[best];
    joined.unite(small, best);
    area[joined.find(small)] = total;
  }
  int dropped = 0;
  for (int e = 0; e < t.num_edges(); ++e) {
    if (!sharp[e] || keep[e] || t.num_faces(e) != 2) continue;
    const int a = face_root[t.halfedges[t.start[e]] / 3];
    const int b = face_root[t.halfedges[t.start[e] + 1] / 3];
    // Between two joined patches, or inside one patch (a dangling curve that closes nothing: no
    // region boundary can follow it): dropped, counted apart (kept when asked: a QEM base keeps
    // it as a chain of crease edges, its free ends darts).
    if (a == b) {
      ++*dangling;
      if (!keep_dangling) {
        sharp[e] = 0;
        dangling_vertices->push_back(t.v0[e]);
        dangling_vertices->push_back(t.v1[e]);
      }
    } else if (joined.find(a) == joined.find(b))
      sharp[e] = 0, ++dropped;
  }
  return dropped;
}

std::vector<char> boundary_vertices(const TriMesh& mesh, const detail::EdgeTable& t) {
  std::vector<char> on(mesh.num_vertices(), 0);
  for (int e = 0; e < t.num_edges(); ++e)
    if (t.num_faces(e) == 1) on[t.v0[e]] = on[t.v1[e]] = 1;
  return on;
}

// Dihedral turn (degrees) of every interior edge between two non-degenerate faces, else -1.
std::vector<double> edge_angles(const TriMesh& mesh, const detail::EdgeTable& t) {
  std::vector<Vec3> n(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) n[f] = face_normal(mesh, f);
  std::vector<double> angle(t.num_edges(), -1.0);
  for (int e = 0; e < t.num_edges(); ++e) {
    if (t.num_faces(e) != 2) continue;
    const Vec3& a = n[t.halfedges[t.start[e]] / 3];
    const Vec3& b = n[t.halfedges[t.start[e] + 1] / 3];
    if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0) continue;  // degenerate: no angle
    angle[e] = std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / kPi;
  }
  return angle;
}

// Edges that turn by more than the angle while the smooth edges of their two faces turn by at
// most `ratio` times as much: a crease between smooth parts, not the curvature of a coarse
// organic mesh (cow, elephant), where every edge around turns about as much.
std::vector<char> detect_by_angle(const TriMesh& mesh, const detail::EdgeTable& t, double angle_deg,
                                  double ratio) {
  std::vector<char> sharp(t.num_edges(), 0);
  if (angle_deg >= 180.0) return sharp;
  const std::vector<double> angle = edge_angles(mesh, t);
  for (int e = 0; e < t.num_edges(); ++e) {
    if (!(angle[e] > angle_deg)) continue;
    double smooth_max = 0.0;
    for (int i = t.start[e]; i < t.start[e + 1]; ++i)
      for (int k = 0; k < 3; ++k) {
        const double a = angle[t.edge_of[3 * (t.halfedges[i] / 3) + k]];
        if (a <= angle_deg) smooth_max = std::max(smooth_max, a);
      }
    sharp[e] = smooth_max <= ratio * angle[e];
  }
  return sharp;
}

}  // namespace

void CreaseOptions::validate() const {
  if (!(angle_deg > 0.0 && angle_deg <= 180.0))
    throw InvalidOptions("creases: crease angle = " + detail::fmt(angle_deg) +
                         " degrees: must be in (0, 180]");
  if (!(max_smooth_ratio >= 0.0 && max_smooth_ratio <= 1.0))
    throw InvalidOptions("creases: max_smooth_ratio = " + detail::fmt(max_smooth_ratio) +
                         ": must be in [0, 1]");
  if (!(min_patch_percent >= 0.0 && min_patch_percent <= 100.0))
    throw InvalidOptions("creases: min_patch_percent = " + detail::fmt(min_patch_percent) +
                         ": must be in [0, 100]");
  if (!(min_spur_percent >= 0.0 && min_spur_percent <= 100.0))
    throw InvalidOptions("creases: min_spur_percent = " + detail::fmt(min_spur_percent) +
                         ": must be in [0, 100]");
}

std::string to_string_creases(bool enabled) { return enabled ? "auto" : "none"; }

bool parse_creases_mode(const std::string& name) {
  if (name == "auto") return true;
  if (name == "none") return false;
  throw InvalidOptions("--creases: unknown mode '" + name + "' (accepted: auto, none)");
}

std::string CreaseReport::brief() const {
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "creases: %d sharp edges (%d detected, %d tagged; dropped: %d spur, %d small-patch, "
      "%d dangling) in %d curves, %d patches; base: %d crease edges, %d corners, %d vertices "
      "snapped "
      "(max %.3g), %d unaligned sharp edges",
      num_sharp_edges, num_detected_edges, num_tagged_edges, num_spur_edges, num_small_patch_edges,
      num_dangling_edges, num_curves, num_patches, num_base_creases, num_base_corners, num_snapped,
      max_snap, num_unaligned_edges);
  std::string out = buf;
  if (num_snap_flips > 0)
    out += ", " + std::to_string(num_snap_flips) + " edges flipped after the snaps";
  if (num_covered_edges >= 0 && num_sharp_edges > 0) {
    std::snprintf(buf, sizeof buf, "; on a base crease: %d of %d (%.1f %%, worst curve %.1f %%)",
                  num_covered_edges, num_sharp_edges, 100.0 * num_covered_edges / num_sharp_edges,
                  100.0 * min_curve_coverage);
    out += buf;
  }
  return out;
}

CreaseCoverage crease_coverage(const TriMesh& input, const SharpFeatures& sharp,
                               const TriMesh& base, double tolerance) {
  if (!(tolerance >= 0.0))
    throw InvalidOptions("crease_coverage: tolerance must be >= 0 (got " +
                         std::to_string(tolerance) + ")");
  auto distance = [&](const Vec3& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const CreaseEdge& c : base.creases)
      best = std::min(
          best, detail::point_segment_distance(p, base.positions[c.v0], base.positions[c.v1]));
    return best;
  };
  auto covered = [&](int v0, int v1) {
    const Vec3 &a = input.positions[v0], &b = input.positions[v1];
    return distance(a) <= tolerance && distance(b) <= tolerance &&
           distance(0.5 * (a + b)) <= tolerance;
  };
  CreaseCoverage out;
  out.num_edges = static_cast<int>(sharp.edges.size());
  std::map<std::pair<int, int>, bool> on;
  for (const CreaseEdge& e : sharp.edges) {
    const bool c = covered(e.v0, e.v1);
    on[std::minmax(e.v0, e.v1)] = c;
    out.num_covered += c;
  }
  for (const std::vector<int>& curve : sharp.curves) {
    int n = 0, k = 0;
    for (size_t i = 0; i + 1 < curve.size(); ++i) {
      const auto it = on.find(std::minmax(curve[i], curve[i + 1]));
      if (it == on.end()) continue;
      ++n;
      k += it->second;
    }
    if (n == 0) continue;
    out.min_curve_share = std::min(out.min_curve_share, static_cast<double>(k) / n);
    out.num_uncovered_curves += k == 0;
  }
  return out;
}

SharpFeatures find_sharp_features(const TriMesh& mesh, const CreaseOptions& options,
                                  CreaseReport* report) {
  options.validate();
  CreaseReport rep;
  SharpFeatures out;
  if (!options.enabled || mesh.faces.empty()) {
    if (report) *report = rep;
    return out;
  }
  const detail::EdgeTable t = detail::build_edge_table(mesh);
  const std::vector<char> on_boundary = boundary_vertices(mesh, t);
  std::vector<char> sharp = detect_by_angle(mesh, t, options.angle_deg, options.max_smooth_ratio);
  for (char s : sharp) rep.num_detected_edges += s;
  // Input tags: always kept (no spur rule), with their own sharpness.
  std::map<std::uint64_t, int> edge_index;
  for (int e = 0; e < t.num_edges(); ++e)
    edge_index.emplace(detail::undirected_edge_key(t.v0[e], t.v1[e]), e);
  std::vector<char> tagged(t.num_edges(), 0);
  std::vector<double> sharpness(t.num_edges(), kInfiniteSharpness);
  for (const CreaseEdge& c : mesh.creases) {
    const bool valid = c.v0 >= 0 && c.v1 >= 0 && c.v0 < mesh.num_vertices() &&
                       c.v1 < mesh.num_vertices() && c.sharpness > 0.0;
    const auto it =
        valid ? edge_index.find(detail::undirected_edge_key(c.v0, c.v1)) : edge_index.end();
    if (it == edge_index.end()) {
      ++rep.num_ignored_tags;
      continue;
    }
    tagged[it->second] = 1;
    sharp[it->second] = 1;
    sharpness[it->second] = std::min(c.sharpness, kInfiniteSharpness);
    ++rep.num_tagged_edges;
  }
  const double min_length = options.min_spur_percent / 100.0 * bbox_diagonal(mesh);
  rep.num_spur_edges = drop_spurs(mesh, t, sharp, tagged, on_boundary, min_length);
  std::vector<int> dangling_vertices;
  rep.num_small_patch_edges = merge_small_patches(
      mesh, t, sharp, tagged, options.min_patch_percent / 100.0 * surface_area(mesh),
      options.keep_dangling, &rep.num_dangling_edges, &dangling_vertices);
  rep.num_spur_edges += drop_spurs(mesh, t, sharp, tagged, on_boundary, min_length);
  for (int e = 0; e < t.num_edges(); ++e)
    if (sharp[e]) out.edges.push_back({t.v0[e], t.v1[e], sharpness[e]});
  // Where a dropped dangling curve met a kept one.
  std::vector<char> on_kept(static_cast<size_t>(mesh.num_vertices()), 0);
  for (const CreaseEdge& c : out.edges)
    on_kept[static_cast<size_t>(c.v0)] = on_kept[static_cast<size_t>(c.v1)] = 1;
  std::sort(dangling_vertices.begin(), dangling_vertices.end());
  for (size_t i = 0; i < dangling_vertices.size(); ++i)
    if ((i == 0 || dangling_vertices[i] != dangling_vertices[i - 1]) &&
        on_kept[static_cast<size_t>(dangling_vertices[i])])
      out.dangling_junctions.push_back(dangling_vertices[i]);
  for (const auto& chain : chain_edges(mesh, t, sharp, on_boundary))
    out.curves.push_back(chain_vertices(t, chain));
  rep.num_sharp_edges = static_cast<int>(out.edges.size());
  rep.num_curves = static_cast<int>(out.curves.size());
  face_patches(mesh, out, &rep.num_patches);
  if (rep.num_ignored_tags > 0)
    rep.warnings.push_back(std::to_string(rep.num_ignored_tags) +
                           " crease tags name no edge of the mesh (or a sharpness <= 0): ignored");
  if (report) *report = rep;
  return out;
}

std::vector<int> face_patches(const TriMesh& mesh, const SharpFeatures& sharp, int* num_patches) {
  const detail::EdgeTable t = detail::build_edge_table(mesh);
  std::vector<char> is_sharp(t.num_edges(), 0);
  std::map<std::uint64_t, int> edge_index;
  for (int e = 0; e < t.num_edges(); ++e)
    edge_index.emplace(detail::undirected_edge_key(t.v0[e], t.v1[e]), e);
  for (const CreaseEdge& c : sharp.edges) {
    const auto it = edge_index.find(detail::undirected_edge_key(c.v0, c.v1));
    if (it != edge_index.end()) is_sharp[it->second] = 1;
  }
  detail::UnionFind uf(mesh.faces.size());
  for (int e = 0; e < t.num_edges(); ++e) {
    if (is_sharp[e]) continue;
    for (int i = t.start[e] + 1; i < t.start[e + 1]; ++i)
      uf.unite(t.halfedges[t.start[e]] / 3, t.halfedges[i] / 3);
  }
  std::vector<int> id(mesh.faces.size(), -1), patch(mesh.faces.size());
  int n = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int r = uf.find(f);
    if (id[r] < 0) id[r] = n++;
    patch[f] = id[r];
  }
  if (num_patches) *num_patches = n;
  return patch;
}

std::vector<CornerVertex> crease_corners(const TriMesh& mesh,
                                         const std::vector<CreaseEdge>& creases) {
  const detail::EdgeTable t = detail::build_edge_table(mesh);
  std::vector<int> degree(mesh.num_vertices(), 0);
  for (int e = 0; e < t.num_edges(); ++e)
    if (t.num_faces(e) == 1) ++degree[t.v0[e]], ++degree[t.v1[e]];
  for (const CreaseEdge& c : creases) ++degree[c.v0], ++degree[c.v1];
  std::vector<CornerVertex> corners;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (degree[v] >= 3) corners.push_back({v, kInfiniteSharpness});
  return corners;
}

TriMesh with_crease_tags(TriMesh mesh, const SharpFeatures& sharp) {
  mesh.creases = sharp.edges;
  std::vector<CornerVertex> tagged = std::move(mesh.corners);
  mesh.corners = sharp.empty() ? std::vector<CornerVertex>{} : crease_corners(mesh, mesh.creases);
  for (const CornerVertex& c : tagged)  // the input's own corner tags stay
    if (c.v >= 0 && c.v < mesh.num_vertices() &&
        std::none_of(mesh.corners.begin(), mesh.corners.end(),
                     [&](const CornerVertex& x) { return x.v == c.v; }))
      mesh.corners.push_back(c);
  return mesh;
}

}  // namespace semireg::domain
