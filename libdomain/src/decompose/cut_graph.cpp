// Issue 5, item 1: tree-cotree cut graph for any genus and any number of boundary loops.
// See cut_graph.hpp for the construction and why the result cuts the component to a disk.
#include "semireg/domain/decompose/cut_graph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"

namespace semireg::domain {

namespace {

using Key = std::uint64_t;
Key key(int a, int b) {
  return (static_cast<Key>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

struct Edge {
  int a = -1, b = -1;    // a < b
  int f0 = -1, f1 = -1;  // the faces on either side (f1 = -1 on the boundary)
  double length = 0.0;
};

// Undirected edges, boundary loops and the checks the construction relies on.
struct Graph {
  std::vector<Edge> edges;
  std::vector<int> loop_of;             // per vertex: boundary loop index or -1
  std::vector<std::vector<int>> loops;  // boundary loops as vertex lists
  std::vector<char> referenced;
  int num_referenced = 0;
};

Graph build_graph(const TriMesh& m) {
  const char* stage = "cut_graph";
  Graph g;
  const int nv = m.num_vertices(), nf = m.num_faces();
  if (nf == 0) throw InvalidInput("cut_graph: the mesh has no faces");
  g.referenced.assign(nv, 0);
  std::unordered_map<Key, int> face_of;  // directed edge -> face
  face_of.reserve(3 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const Face& t = m.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw InvalidInput(std::string(stage) + ": face " + std::to_string(f) +
                           " has vertex index " + std::to_string(t[k]) + " out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw InvalidInput(std::string(stage) + ": face " + std::to_string(f) + " repeats a vertex");
    for (int k = 0; k < 3; ++k) {
      g.referenced[t[k]] = 1;
      auto [it, inserted] = face_of.emplace(key(t[k], t[(k + 1) % 3]), f);
      if (!inserted)
        throw InvalidInput(std::string(stage) + ": directed edge (" + std::to_string(t[k]) + ", " +
                           std::to_string(t[(k + 1) % 3]) + ") is used by faces " +
                           std::to_string(it->second) + " and " + std::to_string(f) +
                           ": the mesh is not an oriented 2-manifold");
    }
  }
  g.num_referenced = static_cast<int>(std::count(g.referenced.begin(), g.referenced.end(), 1));
  std::vector<int> next(nv, -1);
  // Edges in face order (deterministic, independent of hashing).
  for (int f = 0; f < nf; ++f) {
    const Face& t = m.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const auto opp = face_of.find(key(b, a));
      if (opp == face_of.end()) {
        if (next[a] >= 0)
          throw InvalidInput(std::string(stage) + ": vertex " + std::to_string(a) +
                             " is a pinched (non-manifold) boundary vertex");
        next[a] = b;
      } else if (a > b) {
        continue;  // interior edge: recorded from its (a < b) side
      }
      Edge e;
      e.a = std::min(a, b);
      e.b = std::max(a, b);
      e.f0 = f;
      e.f1 = opp == face_of.end() ? -1 : opp->second;
      e.length = (m.positions[a] - m.positions[b]).norm();
      g.edges.push_back(e);
    }
  }
  // Face-connectedness through edges.
  std::vector<int> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  int num_components = nf;
  for (const Edge& e : g.edges)
    if (e.f1 >= 0) {
      const int x = find_root(parent, e.f0), y = find_root(parent, e.f1);
      if (x != y) {
        parent[std::max(x, y)] = std::min(x, y);
        --num_components;
      }
    }
  if (num_components != 1)
    throw InvalidInput("cut_graph: expected one connected component, got " +
                       std::to_string(num_components) + " (split_components first)");
  g.loop_of.assign(nv, -1);
  for (int v = 0; v < nv; ++v) {
    if (next[v] < 0 || g.loop_of[v] >= 0) continue;
    const int id = static_cast<int>(g.loops.size());
    std::vector<int> loop;
    for (int u = v; g.loop_of[u] < 0; u = next[u]) {
      if (next[u] < 0)
        throw InvalidInput("cut_graph: the boundary through vertex " + std::to_string(u) +
                           " is not a closed loop");
      g.loop_of[u] = id;
      loop.push_back(u);
    }
    g.loops.push_back(std::move(loop));
  }
  return g;
}

struct ShortestPaths {
  std::vector<double> dist;
  std::vector<int> parent_edge;  // edge index towards the root, -1 at the root / unreached
};

// Dijkstra over nodes: node(v) = v for interior vertices, #V + loop for boundary vertices.
ShortestPaths dijkstra(const std::vector<std::vector<std::pair<int, int>>>& adj,
                       const std::vector<Edge>& edges, int root) {
  ShortestPaths p;
  p.dist.assign(adj.size(), std::numeric_limits<double>::infinity());
  p.parent_edge.assign(adj.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  p.dist[root] = 0.0;
  queue.emplace(0.0, root);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > p.dist[u]) continue;
    for (const auto& [w, e] : adj[u]) {
      const double nd = d + edges[e].length;
      if (nd < p.dist[w]) {
        p.dist[w] = nd;
        p.parent_edge[w] = e;
        queue.emplace(nd, w);
      }
    }
  }
  return p;
}

// Closed genus 0: the shortest path between the ends of an approximate diameter (as cut_to_disk).
std::vector<int> diameter_path(const TriMesh& m, const Graph& g, int sweeps) {
  const int nv = m.num_vertices();
  std::vector<std::vector<std::pair<int, int>>> adj(nv);
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
    adj[g.edges[e].a].emplace_back(g.edges[e].b, e);
    adj[g.edges[e].b].emplace_back(g.edges[e].a, e);
  }
  int source = static_cast<int>(std::find(g.referenced.begin(), g.referenced.end(), 1) -
                                g.referenced.begin());
  ShortestPaths p;
  int target = source;
  for (int s = 0; s < sweeps; ++s) {
    if (s > 0) source = target;
    p = dijkstra(adj, g.edges, source);
    target = source;
    for (int v = 0; v < nv; ++v)
      if (std::isfinite(p.dist[v]) && p.dist[v] > p.dist[target]) target = v;
  }
  std::vector<int> path;  // edge indices
  int v = target;
  while (p.parent_edge[v] >= 0) {
    const Edge& e = g.edges[p.parent_edge[v]];
    path.push_back(p.parent_edge[v]);
    v = e.a == v ? e.b : e.a;
  }
  if (path.size() == 1) {
    // One edge would cut to a 2-gon: extend by another edge at its far end.
    const Edge& e = g.edges[path[0]];
    for (const auto& [w, f] : adj[target])
      if (f != path[0] && w != (e.a == target ? e.b : e.a)) {
        path.push_back(f);
        break;
      }
  }
  if (path.size() < 2) throw ProcessingError("cut_graph: no cut path of two edges exists");
  return path;
}

}  // namespace

void CutGraphOptions::validate() const {
  if (num_diameter_sweeps < 2 || num_diameter_sweeps > 16)
    throw InvalidOptions("cut_graph: num_diameter_sweeps = " + std::to_string(num_diameter_sweeps) +
                         ": must be in [2, 16]");
}

std::string CutGraphReport::brief() const {
  std::ostringstream s;
  s << "cut graph: genus " << genus << ", " << num_boundary_loops << " boundary loop(s); "
    << num_loops << " loops + " << num_boundary_paths << " boundary paths, " << num_cut_edges
    << " edges (" << num_pruned_edges << " pruned), length " << cut_length << ", " << seconds
    << " s";
  return s.str();
}

namespace {

// Tree-cotree on S' (every boundary loop collapsed to one node): a shortest-path tree from the
// root, a dual spanning tree over the other interior edges, the 2g leftover edges closed into
// loops through the tree, the non-root boundary loops joined to it, dangling trees pruned.
class TreeCotree {
 public:
  TreeCotree(const TriMesh& m, const Graph& g, const CutGraphOptions& options, CutGraphReport& rep,
             std::vector<char>& selected)
      : m_(m),
        g_(g),
        options_(options),
        rep_(rep),
        selected_(selected),
        nv_(m.num_vertices()),
        nf_(m.num_faces()),
        ne_(static_cast<int>(g.edges.size())),
        nb_(static_cast<int>(g.loops.size())),
        nn_(nv_ + nb_) {}

  void run() {
    collapsed_graph();
    choose_root();
    tree_ = dijkstra(adj_, g_.edges, root_);
    const std::vector<int> leftover = cotree_leftover();
    if (static_cast<int>(leftover.size()) != 2 * rep_.genus)
      throw ProcessingError("cut_graph: tree-cotree left " + std::to_string(leftover.size()) +
                            " edges, expected 2g = " + std::to_string(2 * rep_.genus) +
                            " (the surface is not what its Euler characteristic says)");
    for (int e : leftover) {
      selected_[e] = 1;
      climb(node(g_.edges[e].a));
      climb(node(g_.edges[e].b));
    }
    rep_.num_loops = static_cast<int>(leftover.size());
    for (int i = 0; i < nb_; ++i)
      if (nv_ + i != root_) {
        climb(nv_ + i);
        ++rep_.num_boundary_paths;
      }
    prune();
  }

 private:
  int node(int v) const { return g_.loop_of[v] >= 0 ? nv_ + g_.loop_of[v] : v; }

  // Nodes of S': vertices, with every boundary loop collapsed to node nv + loop.
  void collapsed_graph() {
    adj_.assign(nn_, {});
    for (int e = 0; e < ne_; ++e) {
      const Edge& ed = g_.edges[e];
      if (ed.f1 < 0) continue;  // boundary edge: inside its collapsed node
      const int u = node(ed.a), w = node(ed.b);
      if (u == w) continue;  // a chord of one loop: a self-loop of S', never a tree edge
      adj_[u].emplace_back(w, e);
      adj_[w].emplace_back(u, e);
    }
  }

  // The longest boundary loop, or without one the vertex nearest the centroid.
  void choose_root() {
    if (nb_ > 0) {
      double best = -1.0;
      for (int i = 0; i < nb_; ++i) {
        double len = 0.0;
        const auto& loop = g_.loops[i];
        for (size_t k = 0; k < loop.size(); ++k)
          len += (m_.positions[loop[k]] - m_.positions[loop[(k + 1) % loop.size()]]).norm();
        if (len > best) {
          best = len;
          root_ = nv_ + i;
        }
      }
      return;
    }
    Vec3 centroid = Vec3::Zero();
    for (int v = 0; v < nv_; ++v)
      if (g_.referenced[v]) centroid += m_.positions[v];
    centroid /= g_.num_referenced;
    double best = std::numeric_limits<double>::infinity();
    for (int v = 0; v < nv_; ++v)
      if (g_.referenced[v] && (m_.positions[v] - centroid).squaredNorm() < best) {
        best = (m_.positions[v] - centroid).squaredNorm();
        root_ = v;
      }
  }

  // Dual spanning tree over the non-tree interior edges; the rest closes the 2g loops.
  std::vector<int> cotree_leftover() const {
    std::vector<char> in_tree(ne_, 0);
    for (int u = 0; u < nn_; ++u)
      if (tree_.parent_edge[u] >= 0) in_tree[tree_.parent_edge[u]] = 1;
    std::vector<int> order;
    for (int e = 0; e < ne_; ++e)
      if (g_.edges[e].f1 >= 0 && !in_tree[e]) order.push_back(e);
    if (!options_.shortest_loops) return breadth_first_leftover(order);
    auto loop_length = [&](int e) {
      return tree_.dist[node(g_.edges[e].a)] + tree_.dist[node(g_.edges[e].b)] + g_.edges[e].length;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](int x, int y) { return loop_length(x) > loop_length(y); });
    std::vector<int> parent(nf_);
    std::iota(parent.begin(), parent.end(), 0);
    std::vector<int> leftover;
    for (int e : order) {  // Kruskal: maximum spanning tree by loop length
      const int x = find_root(parent, g_.edges[e].f0), y = find_root(parent, g_.edges[e].f1);
      if (x == y)
        leftover.push_back(e);
      else
        parent[std::max(x, y)] = std::min(x, y);
    }
    return leftover;
  }

  // Breadth-first dual tree from face 0 (GGH-style growth), over the same edges.
  std::vector<int> breadth_first_leftover(const std::vector<int>& order) const {
    std::vector<std::vector<std::pair<int, int>>> dual(nf_);
    for (int e : order) {
      dual[g_.edges[e].f0].emplace_back(g_.edges[e].f1, e);
      dual[g_.edges[e].f1].emplace_back(g_.edges[e].f0, e);
    }
    std::vector<char> reached(nf_, 0), crossed(ne_, 0);
    std::queue<int> queue;
    queue.push(0);
    reached[0] = 1;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (const auto& [h, e] : dual[f])
        if (!reached[h]) {
          reached[h] = 1;
          crossed[e] = 1;
          queue.push(h);
        }
    }
    std::vector<int> leftover;
    for (int e : order)
      if (!crossed[e]) leftover.push_back(e);
    return leftover;
  }

  // Mark the tree path from node u to the root.
  void climb(int u) {
    while (tree_.parent_edge[u] >= 0 && !selected_[tree_.parent_edge[u]]) {
      const int e = tree_.parent_edge[u];
      selected_[e] = 1;
      const int a = node(g_.edges[e].a), b = node(g_.edges[e].b);
      u = a == u ? b : a;
    }
  }

  // Prune dangling trees: degree-1 nodes that are not boundary nodes.
  void prune() {
    std::vector<int> degree(nn_, 0);
    std::vector<std::vector<int>> incident(nn_);
    for (int e = 0; e < ne_; ++e)
      if (selected_[e]) {
        const int a = node(g_.edges[e].a), b = node(g_.edges[e].b);
        ++degree[a];
        ++degree[b];
        incident[a].push_back(e);
        incident[b].push_back(e);
      }
    std::vector<int> stack;
    for (int u = 0; u < nv_; ++u)
      if (degree[u] == 1) stack.push_back(u);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      if (u >= nv_ || degree[u] != 1) continue;
      for (int e : incident[u]) {
        if (!selected_[e]) continue;
        selected_[e] = 0;
        ++rep_.num_pruned_edges;
        const int a = node(g_.edges[e].a), b = node(g_.edges[e].b);
        const int w = a == u ? b : a;
        --degree[u];
        --degree[w];
        if (w < nv_ && degree[w] == 1) stack.push_back(w);
        break;
      }
    }
  }

  const TriMesh& m_;
  const Graph& g_;
  const CutGraphOptions& options_;
  CutGraphReport& rep_;
  std::vector<char>& selected_;
  const int nv_, nf_, ne_, nb_, nn_;
  std::vector<std::vector<std::pair<int, int>>> adj_;
  int root_ = -1;
  ShortestPaths tree_;
};

}  // namespace

std::vector<std::array<int, 2>> compute_cut_graph(const TriMesh& component,
                                                  const CutGraphOptions& options,
                                                  CutGraphReport* report) {
  options.validate();
  const Timer timer;
  const TriMesh& m = component;
  const Graph g = build_graph(m);
  const int nf = m.num_faces();
  const int ne = static_cast<int>(g.edges.size());
  const int nb = static_cast<int>(g.loops.size());
  CutGraphReport rep;
  rep.num_vertices = g.num_referenced;
  rep.num_faces = nf;
  rep.num_boundary_loops = nb;
  const int chi = g.num_referenced - ne + nf;
  rep.genus = (2 - chi - nb) / 2;
  if ((2 - chi - nb) % 2 != 0 || rep.genus < 0)
    throw InvalidInput("cut_graph: Euler characteristic " + std::to_string(chi) + " with " +
                       std::to_string(nb) + " boundary loops is not an orientable surface");

  std::vector<char> selected(ne, 0);
  if (rep.genus == 0 && nb == 0) {
    for (int e : diameter_path(m, g, options.num_diameter_sweeps)) selected[e] = 1;
  } else if (rep.genus > 0 || nb > 1) {
    TreeCotree(m, g, options, rep, selected).run();
  }
  std::vector<std::array<int, 2>> out;
  for (int e = 0; e < ne; ++e)
    if (selected[e]) {
      out.push_back({g.edges[e].a, g.edges[e].b});
      rep.cut_length += g.edges[e].length;
    }
  std::sort(out.begin(), out.end());
  rep.num_cut_edges = static_cast<int>(out.size());
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return out;
}

}  // namespace semireg::domain
