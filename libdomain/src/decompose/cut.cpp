// Stage 1 (paper §3.1): cut a component to a topological disk, keeping the cut as seams.
#include "semireg/domain/decompose/cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "mesh/mesh_graph.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/cut_graph.hpp"

namespace semireg::domain {

namespace {

using Key = std::uint64_t;
using detail::UnionFind;  // smallest index is the root
Key undirected_key(int a, int b) { return detail::undirected_edge_key(a, b); }

// Halfedge view of an indexed mesh: directed edge (a, b) -> corner 3f + k with faces[f][k] = a
// and faces[f][k+1] = b, stored per source vertex (CSR; a vertex has few outgoing edges, so a
// lookup is a short scan, much cheaper than the hash map this replaced on 1M-face meshes).
// Built once, validates indices and orientation.
struct Connectivity {
  std::vector<int> first;      // #V + 1: range of a vertex's outgoing edges in `target`/`corner_at`
  std::vector<int> target;     // per outgoing edge: its head vertex
  std::vector<int> corner_at;  // per outgoing edge: its corner
  // Within a vertex the edges are sorted by (target, corner): a short linear scan for the usual
  // degree, a binary search around a high-degree vertex (a fan apex).
  std::vector<char> referenced;
  int num_referenced = 0;
  int num_edges = 0;

  int corner(int a, int b) const {  // corner of (a, b) or -1
    const int lo = first[a], hi = first[a + 1];
    if (hi - lo <= 16) {
      for (int i = lo; i < hi; ++i)
        if (target[i] == b) return corner_at[i];
      return -1;
    }
    const auto it = std::lower_bound(target.begin() + lo, target.begin() + hi, b);
    return it != target.begin() + hi && *it == b ? corner_at[it - target.begin()] : -1;
  }
  int opposite(int a, int b) const { return corner(b, a); }  // corner of (b, a) or -1
  int num_corners() const { return static_cast<int>(target.size()); }
};

// Corner c's directed edge (faces[f][k], faces[f][k+1]).
std::array<int, 2> corner_edge(const TriMesh& m, int c) {
  const Face& t = m.faces[c / 3];
  return {t[c % 3], t[(c % 3 + 1) % 3]};
}

Connectivity build_connectivity(const TriMesh& m, const char* stage) {
  Connectivity c;
  const int nv = m.num_vertices(), nf = m.num_faces();
  // Faces are checked in order; an edge used twice is reported at the first face that reuses
  // it, unless a face before that has a bad index (the order the checks always had).
  int bad_face = nf;
  std::string bad_message;
  for (int f = 0; f < nf && bad_face == nf; ++f) {
    const Face& t = m.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv) {
        bad_face = f;
        bad_message = std::string(stage) + ": face " + std::to_string(f) + " has vertex index " +
                      std::to_string(t[k]) + " out of range";
        break;
      }
    if (bad_face == nf && (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])) {
      bad_face = f;
      bad_message = std::string(stage) + ": face " + std::to_string(f) + " repeats a vertex";
    }
  }
  c.referenced.assign(nv, 0);
  c.first.assign(nv + 1, 0);
  for (int f = 0; f < bad_face; ++f)
    for (int k = 0; k < 3; ++k) {
      ++c.first[m.faces[f][k] + 1];
      c.referenced[m.faces[f][k]] = 1;
    }
  for (int v = 0; v < nv; ++v) c.first[v + 1] += c.first[v];
  c.target.resize(3 * static_cast<size_t>(bad_face));
  c.corner_at.resize(3 * static_cast<size_t>(bad_face));
  {
    std::vector<int> fill(c.first.begin(), c.first.end() - 1);
    for (int corner = 0; corner < 3 * bad_face; ++corner) {
      const auto e = corner_edge(m, corner);
      const int i = fill[e[0]]++;
      c.target[i] = e[1];
      c.corner_at[i] = corner;
    }
  }
  // Sort each vertex's edges by (target, corner); a directed edge used twice shows as a run of
  // equal targets, and the earliest reuse (smallest second corner of a run) is reported.
  std::vector<std::pair<int, int>> scratch;
  for (int v = 0; v < nv; ++v) {
    const int lo = c.first[v], hi = c.first[v + 1];
    scratch.clear();
    for (int i = lo; i < hi; ++i) scratch.emplace_back(c.target[i], c.corner_at[i]);
    std::sort(scratch.begin(), scratch.end());
    for (int i = lo; i < hi; ++i) std::tie(c.target[i], c.corner_at[i]) = scratch[i - lo];
  }
  int reuse = -1, reused = -1;
  for (int v = 0; v < nv; ++v)
    for (int i = c.first[v] + 1; i < c.first[v + 1]; ++i)
      if (c.target[i] == c.target[i - 1] &&
          (i == c.first[v] + 1 || c.target[i - 2] != c.target[i]) &&
          (reuse < 0 || c.corner_at[i] < reuse)) {
        reuse = c.corner_at[i];
        reused = c.corner_at[i - 1];
      }
  if (reuse >= 0) {
    const auto e = corner_edge(m, reuse);
    throw InvalidInput(std::string(stage) + ": directed edge (" + std::to_string(e[0]) + ", " +
                       std::to_string(e[1]) + ") is used by faces " + std::to_string(reused / 3) +
                       " and " + std::to_string(reuse / 3) +
                       ": the mesh is not an oriented 2-manifold");
  }
  if (bad_face < nf) throw InvalidInput(bad_message);
  c.num_referenced = static_cast<int>(std::count(c.referenced.begin(), c.referenced.end(), 1));
  int border = 0;
  for (int corner = 0; corner < c.num_corners(); ++corner) {
    const auto e = corner_edge(m, corner);
    if (c.opposite(e[0], e[1]) < 0) ++border;
  }
  c.num_edges = (c.num_corners() - border) / 2 + border;
  return c;
}

// Neighbours of every vertex, ascending (CSR): the edge graph the Dijkstra sweeps walk.
struct Graph {
  std::vector<int> first;  // #V + 1
  std::vector<int> nbr;
};

// Both directions of every face edge, deduplicated and sorted per vertex.
Graph edge_graph(const TriMesh& m) {
  const int nv = m.num_vertices();
  Graph g;
  g.first.assign(nv + 1, 0);
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      ++g.first[f[k] + 1];
      ++g.first[f[(k + 1) % 3] + 1];
    }
  for (int v = 0; v < nv; ++v) g.first[v + 1] += g.first[v];
  std::vector<int> raw(g.first.back());
  std::vector<int> fill(g.first.begin(), g.first.end() - 1);
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      raw[fill[a]++] = b;
      raw[fill[b]++] = a;
    }
  g.nbr.reserve(raw.size() / 2 + nv);
  std::vector<int> first(nv + 1, 0);
  for (int v = 0; v < nv; ++v) {
    auto b = raw.begin() + g.first[v], e = raw.begin() + g.first[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    g.nbr.insert(g.nbr.end(), b, e);
    first[v + 1] = static_cast<int>(g.nbr.size());
  }
  g.first = std::move(first);
  return g;
}

// Number of face-connected components (through shared edges).
int count_components(const TriMesh& m, const Connectivity& c) {
  UnionFind uf(m.num_faces());
  for (int corner = 0; corner < c.num_corners(); ++corner) {
    const auto e = corner_edge(m, corner);
    const int o = c.opposite(e[0], e[1]);
    if (o >= 0) uf.unite(corner / 3, o / 3);
  }
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) n += uf.find(f) == f;
  return n;
}

// Boundary loops of an indexed mesh given as "next boundary vertex" per vertex (-1 = none).
// Returns the number of loops, -1 if some vertex has two outgoing boundary edges (a pinch).
struct BoundaryLoops {
  int num_loops = 0;
  bool pinched = false;
  int num_boundary_edges = 0;
  std::vector<int> first_loop;  // the loop that starts at the smallest boundary vertex
};

BoundaryLoops boundary_loops(const TriMesh& m, const Connectivity& c) {
  BoundaryLoops out;
  std::vector<int> next(m.num_vertices(), -1);
  for (int corner = 0; corner < c.num_corners(); ++corner) {
    const auto [a, b] = corner_edge(m, corner);
    if (c.opposite(a, b) >= 0) continue;
    ++out.num_boundary_edges;
    if (next[a] >= 0) out.pinched = true;
    next[a] = b;
  }
  if (out.pinched) return out;
  std::vector<char> seen(m.num_vertices(), 0);
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (next[v] < 0 || seen[v]) continue;
    ++out.num_loops;
    std::vector<int> loop;
    for (int u = v; !seen[u]; u = next[u]) {
      if (next[u] < 0) {  // an open chain cannot happen in a manifold; treat as pinched
        out.pinched = true;
        return out;
      }
      seen[u] = 1;
      loop.push_back(u);
    }
    if (out.num_loops == 1) out.first_loop = std::move(loop);
  }
  return out;
}

// Dijkstra over the edge graph with 3D edge lengths from `source`.
struct Paths {
  std::vector<double> dist;
  std::vector<int> parent;
};

Paths dijkstra(const TriMesh& m, const Graph& adj, const std::vector<int>& sources) {
  Paths p;
  const int n = m.num_vertices();
  p.dist.assign(n, std::numeric_limits<double>::infinity());
  p.parent.assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int source : sources) {
    p.dist[source] = 0.0;
    queue.emplace(0.0, source);
  }
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > p.dist[v]) continue;
    for (int i = adj.first[v]; i < adj.first[v + 1]; ++i) {
      const int w = adj.nbr[i];
      const double nd = d + (m.positions[w] - m.positions[v]).norm();
      if (nd < p.dist[w]) {
        p.dist[w] = nd;
        p.parent[w] = v;
        queue.emplace(nd, w);
      }
    }
  }
  return p;
}

int farthest(const Paths& p) {
  int best = -1;
  for (int v = 0; v < static_cast<int>(p.dist.size()); ++v)
    if (std::isfinite(p.dist[v]) && (best < 0 || p.dist[v] > p.dist[best])) best = v;
  return best;
}

}  // namespace

void CutOptions::validate() const {
  if (num_diameter_sweeps < 2 || num_diameter_sweeps > 16)
    throw InvalidOptions("cut: num_diameter_sweeps = " + std::to_string(num_diameter_sweeps) +
                         ": must be in [2, 16]");
  if (num_extremities < 2 || num_extremities > 64)
    throw InvalidOptions("cut: num_extremities = " + std::to_string(num_extremities) +
                         ": must be in [2, 64]");
}

std::string CutReport::brief() const {
  std::ostringstream s;
  s << "cut: " << num_input_faces << " faces, " << num_boundary_loops << " boundary loop(s), genus "
    << genus << "; " << num_cut_edges << " cut edges (length " << cut_length << "), " << num_seams
    << " seam(s), M1 " << num_cut_vertices << " vertices, boundary " << num_boundary_vertices
    << ", " << seconds << " s";
  return s.str();
}

namespace {

using CutAdjacency = std::vector<std::vector<int>>;  // per vertex: its cut-graph neighbours

bool is_cut(const CutAdjacency& cut_adj, int a, int b) {
  return std::find(cut_adj[a].begin(), cut_adj[a].end(), b) != cut_adj[a].end();
}

// The cut graph: undirected interior edges (real boundary edges are already "cut"), as
// per-vertex neighbour lists (empty for almost every vertex).
CutAdjacency cut_adjacency(const TriMesh& m, const Connectivity& conn,
                           const std::vector<std::array<int, 2>>& cut_edges) {
  const int nv = m.num_vertices();
  CutAdjacency cut_adj(nv);
  for (const auto& e : cut_edges) {
    const int a = e[0], b = e[1];
    const bool valid = a >= 0 && b >= 0 && a < nv && b < nv;
    const bool ab = valid && conn.corner(a, b) >= 0;
    const bool ba = valid && conn.corner(b, a) >= 0;
    if (!ab && !ba)
      throw InvalidInput("cut: cut edge (" + std::to_string(a) + ", " + std::to_string(b) +
                         ") is not an edge of the mesh");
    if (!(ab && ba)) continue;  // a real boundary edge
    if (!is_cut(cut_adj, a, b)) {
      cut_adj[a].push_back(b);
      cut_adj[b].push_back(a);
    }
  }
  return cut_adj;
}

// Split every vertex into fan wedges: corners are joined across interior, uncut edges.
UnionFind fan_wedges(const TriMesh& m, const Connectivity& conn, const CutAdjacency& cut_adj) {
  UnionFind uf(3 * m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Face& t = m.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a > b) continue;  // each interior edge once
      const int o = conn.opposite(a, b);
      if (o < 0 || (!cut_adj[a].empty() && is_cut(cut_adj, a, b))) continue;
      const int g = o / 3, j = o % 3;  // faces[g][j] = b, faces[g][j+1] = a
      uf.unite(3 * f + k, 3 * g + (j + 1) % 3);
      uf.unite(3 * f + (k + 1) % 3, 3 * g + j);
    }
  }
  return uf;
}

// M1: one vertex per wedge. Cut-vertex ids: the first copy of the r-th referenced input vertex
// is r, extra copies follow.
void build_cut_mesh(const TriMesh& m, const Connectivity& conn, UnionFind& uf, CutMesh& out) {
  const int nc = 3 * m.num_faces();
  std::vector<int> rank(m.num_vertices(), -1);
  int num_ref = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (conn.referenced[v]) rank[v] = num_ref++;
  std::vector<int> wedge_id(nc, -1);
  std::vector<char> first_taken(m.num_vertices(), 0);
  out.num_input_vertices = m.num_vertices();
  out.input_vertex.assign(num_ref, -1);
  int next_id = num_ref;
  for (int c = 0; c < nc; ++c) {
    const int r = uf.find(c);
    if (wedge_id[r] >= 0) continue;
    const int v = m.faces[c / 3][c % 3];
    if (!first_taken[v]) {
      first_taken[v] = 1;
      wedge_id[r] = rank[v];
      out.input_vertex[rank[v]] = v;
    } else {
      wedge_id[r] = next_id++;
      out.input_vertex.push_back(v);
    }
  }
  TriMesh& m1 = out.mesh;
  m1.positions.resize(next_id);
  if (m.has_colors()) m1.colors.resize(next_id);
  for (int i = 0; i < next_id; ++i) {
    m1.positions[i] = m.positions[out.input_vertex[i]];
    if (m.has_colors()) m1.colors[i] = m.colors[out.input_vertex[i]];
  }
  m1.faces.resize(m.num_faces());
  out.input_face.resize(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) m1.faces[f][k] = wedge_id[uf.find(3 * f + k)];
    out.input_face[f] = f;
  }
}

// M1 must be a disk: its boundary loop, with per boundary edge no seam yet.
void disk_boundary(CutMesh& out) {
  const TriMesh& m1 = out.mesh;
  Connectivity c1;
  try {
    c1 = build_connectivity(m1, "cut");
  } catch (const InvalidInput& e) {
    throw ProcessingError(std::string("cut: the cut graph does not give a valid mesh: ") +
                          e.what());
  }
  const BoundaryLoops loops = boundary_loops(m1, c1);
  const int chi = c1.num_referenced - c1.num_edges + m1.num_faces();
  if (loops.pinched || loops.num_loops != 1 || chi != 1)
    throw ProcessingError("cut: the cut mesh is not a topological disk (" +
                          std::to_string(loops.num_loops) +
                          " boundary loops, Euler characteristic " + std::to_string(chi) +
                          (loops.pinched ? ", pinched boundary" : "") + ")");
  out.boundary = loops.first_loop;
  const int nb = static_cast<int>(out.boundary.size());
  out.boundary_seam.assign(nb, -1);
  out.boundary_seam_side.assign(nb, -1);
  out.boundary_seam_index.assign(nb, -1);
}

// Seams: chains of the cut graph between nodes (degree != 2, or on the input boundary).
// \pre every neighbour list of cut_adj is sorted.
std::vector<std::vector<int>> seam_chains(const TriMesh& m, const Connectivity& conn,
                                          const CutAdjacency& cut_adj) {
  std::vector<char> on_input_boundary(m.num_vertices(), 0);
  for (int corner = 0; corner < conn.num_corners(); ++corner) {
    const auto [a, b] = corner_edge(m, corner);
    if (conn.opposite(a, b) < 0) on_input_boundary[a] = on_input_boundary[b] = 1;
  }
  auto is_node = [&](int v) { return cut_adj[v].size() != 2 || on_input_boundary[v]; };
  std::unordered_set<Key> visited;
  std::vector<std::vector<int>> chains;
  auto walk = [&](int start, int second) {
    std::vector<int> chain{start};
    int prev = start, cur = second;
    visited.insert(undirected_key(prev, cur));
    chain.push_back(cur);
    while (!is_node(cur) && cur != start) {
      const int nxt = cut_adj[cur][0] == prev ? cut_adj[cur][1] : cut_adj[cur][0];
      if (!visited.insert(undirected_key(cur, nxt)).second) break;
      prev = cur;
      cur = nxt;
      chain.push_back(cur);
    }
    chains.push_back(std::move(chain));
  };
  for (int v = 0; v < m.num_vertices(); ++v)
    if (!cut_adj[v].empty() && is_node(v))
      for (int w : cut_adj[v])
        if (!visited.count(undirected_key(v, w))) walk(v, w);
  for (int v = 0; v < m.num_vertices(); ++v)  // closed cycles without a node
    for (int w : cut_adj[v])
      if (!visited.count(undirected_key(v, w))) walk(v, w);
  return chains;
}

// One seam: its two sides in M1 and the boundary edges they cover.
void add_seam(const Connectivity& conn, const std::vector<int>& chain,
              const std::vector<int>& boundary_from, CutMesh& out) {
  const TriMesh& m1 = out.mesh;
  const int nb = static_cast<int>(out.boundary.size());
  auto boundary_pos = [&](int u, int w) {
    const int i = boundary_from[u];
    return i >= 0 && out.boundary[(i + 1) % nb] == w ? i : -1;
  };
  const int s = static_cast<int>(out.seams.size());
  Seam seam;
  seam.input_vertices = chain;
  const int k = static_cast<int>(chain.size());
  seam.sides[0].assign(k, -1);
  seam.sides[1].assign(k, -1);
  for (int i = 0; i + 1 < k; ++i) {
    const int a = chain[i], b = chain[i + 1];
    const int fwd = conn.corner(a, b), bwd = conn.corner(b, a);  // cut edges are interior
    const int u0 = m1.faces[fwd / 3][fwd % 3], u1 = m1.faces[fwd / 3][(fwd % 3 + 1) % 3];
    const int w1 = m1.faces[bwd / 3][bwd % 3], w0 = m1.faces[bwd / 3][(bwd % 3 + 1) % 3];
    const int sides_new[2][2] = {{u0, u1}, {w0, w1}};
    for (int sd = 0; sd < 2; ++sd) {
      if (seam.sides[sd][i] >= 0 && seam.sides[sd][i] != sides_new[sd][0])
        throw ProcessingError("cut: seam " + std::to_string(s) + " side " + std::to_string(sd) +
                              " is not a chain at input vertex " + std::to_string(a));
      seam.sides[sd][i] = sides_new[sd][0];
      seam.sides[sd][i + 1] = sides_new[sd][1];
    }
    // side 0 runs along the loop in seam order, side 1 against it
    const int p0 = boundary_pos(u0, u1);
    const int p1 = boundary_pos(w1, w0);
    if (p0 < 0 || p1 < 0)
      throw ProcessingError("cut: seam edge (" + std::to_string(a) + ", " + std::to_string(b) +
                            ") is not on the disk boundary");
    out.boundary_seam[p0] = s;
    out.boundary_seam_side[p0] = 0;
    out.boundary_seam_index[p0] = i;
    out.boundary_seam[p1] = s;
    out.boundary_seam_side[p1] = 1;
    out.boundary_seam_index[p1] = i;
  }
  out.seams.push_back(std::move(seam));
}

// cut_along_edges with the input's connectivity already built (cut_to_disk has it).
CutMesh cut_along_edges(const TriMesh& component, const Connectivity& conn,
                        const std::vector<std::array<int, 2>>& cut_edges) {
  const TriMesh& m = component;
  CutAdjacency cut_adj = cut_adjacency(m, conn, cut_edges);
  UnionFind uf = fan_wedges(m, conn, cut_adj);
  CutMesh out;
  build_cut_mesh(m, conn, uf, out);
  disk_boundary(out);
  // Position of boundary edge (u, w) in the loop: the loop is not pinched, so u has one
  // outgoing boundary edge.
  std::vector<int> boundary_from(out.mesh.num_vertices(), -1);
  for (int i = 0; i < static_cast<int>(out.boundary.size()); ++i)
    boundary_from[out.boundary[i]] = i;
  for (auto& nbrs : cut_adj) std::sort(nbrs.begin(), nbrs.end());
  for (const auto& chain : seam_chains(m, conn, cut_adj)) add_seam(conn, chain, boundary_from, out);
  return out;
}

}  // namespace

CutMesh cut_along_edges(const TriMesh& component,
                        const std::vector<std::array<int, 2>>& cut_edges) {
  return cut_along_edges(component, build_connectivity(component, "cut"), cut_edges);
}

CutMesh cut_to_disk(const TriMesh& component, const CutOptions& options, CutReport* report) {
  options.validate();
  const Timer timer;
  const TriMesh& m = component;
  if (m.num_faces() == 0) throw InvalidInput("cut: the mesh has no faces");
  const Connectivity conn = build_connectivity(m, "cut");
  const int num_components = count_components(m, conn);
  if (num_components != 1)
    throw InvalidInput("cut: expected one connected component, got " +
                       std::to_string(num_components) + " (decompose components separately)");
  const BoundaryLoops loops = boundary_loops(m, conn);
  if (loops.pinched) throw InvalidInput("cut: the mesh has a non-manifold boundary vertex");
  CutReport rep;
  rep.num_input_vertices = conn.num_referenced;
  rep.num_input_faces = m.num_faces();
  rep.num_boundary_loops = loops.num_loops;
  const int chi = conn.num_referenced - conn.num_edges + m.num_faces();
  rep.genus = (2 - chi - loops.num_loops) / 2;
  std::vector<std::array<int, 2>> cut_edges;
  if (rep.genus != 0 || loops.num_loops > 1) {
    // Any other topology: tree-cotree cut graph (2g shortest loops through a root plus
    // shortest paths joining the boundary loops, pruned); see cut_graph.hpp.
    CutGraphOptions graph_options;
    graph_options.num_diameter_sweeps = options.num_diameter_sweeps;
    CutGraphReport graph_report;
    cut_edges = compute_cut_graph(m, graph_options, &graph_report);
    rep.cut_length = graph_report.cut_length;
    for (const auto& w : graph_report.warnings) rep.warnings.push_back("cut graph: " + w);
  } else if (loops.num_loops == 0) {
    // Closed genus 0: cut along the shortest path between the ends of an approximate diameter.
    // A long cut spreads the disk boundary over the surface; a short one forces the whole
    // sphere through a tiny boundary and explodes the area distortion near it.
    const Graph adj = edge_graph(m);  // closed: the outgoing edges are all the edges
    int source = static_cast<int>(std::find(conn.referenced.begin(), conn.referenced.end(), 1) -
                                  conn.referenced.begin());
    Paths paths;
    int target = source;
    for (int sweep = 0; sweep < options.num_diameter_sweeps; ++sweep) {
      if (sweep > 0) source = target;
      paths = dijkstra(m, adj, {source});
      target = farthest(paths);
    }
    std::vector<int> path;
    for (int v = target; v >= 0; v = paths.parent[v]) path.push_back(v);
    std::reverse(path.begin(), path.end());  // source ... target
    if (path.size() == 2) {
      // One edge would be cut to a 2-gon: extend by an edge to another neighbour.
      for (int i = adj.first[path[1]]; i < adj.first[path[1] + 1]; ++i)
        if (adj.nbr[i] != path[0]) {
          path.push_back(adj.nbr[i]);
          break;
        }
    }
    if (path.size() < 3) throw ProcessingError("cut: no cut path of two edges exists");
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      cut_edges.push_back({path[i], path[i + 1]});
      rep.cut_length += (m.positions[path[i + 1]] - m.positions[path[i]]).norm();
    }
    // More extremities: join the vertex farthest from the cut tree by its shortest path.
    std::vector<int> tree = path;
    for (int e = 2; e < options.num_extremities; ++e) {
      const Paths from_tree = dijkstra(m, adj, tree);
      const int x = farthest(from_tree);
      if (x < 0 || !(from_tree.dist[x] > 0)) break;
      for (int v = x; from_tree.parent[v] >= 0; v = from_tree.parent[v]) {
        cut_edges.push_back({v, from_tree.parent[v]});
        rep.cut_length += (m.positions[v] - m.positions[from_tree.parent[v]]).norm();
        tree.push_back(v);
      }
    }
  }
  CutMesh out = cut_along_edges(m, conn, cut_edges);
  rep.num_cut_edges = static_cast<int>(cut_edges.size());
  rep.num_seams = static_cast<int>(out.seams.size());
  rep.num_cut_vertices = out.mesh.num_vertices();
  rep.num_boundary_vertices = static_cast<int>(out.boundary.size());
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  return out;
}

CutMesh augment_cut(const TriMesh& component, const CutMesh& cut, int from, double* path_length) {
  const TriMesh& m = component;
  if (from < 0 || from >= m.num_vertices())
    throw InvalidInput("cut: augmentation vertex " + std::to_string(from) + " out of range");
  std::vector<std::array<int, 2>> edges;
  for (const Seam& seam : cut.seams)
    for (size_t i = 0; i + 1 < seam.input_vertices.size(); ++i)
      edges.push_back({seam.input_vertices[i], seam.input_vertices[i + 1]});
  std::vector<int> sources;
  std::vector<char> on_boundary(m.num_vertices(), 0);
  for (int b : cut.boundary) {
    const int v = cut.input_vertex.at(b);
    if (!on_boundary[v]) sources.push_back(v);
    on_boundary[v] = 1;
  }
  if (on_boundary[from])
    throw InvalidInput("cut: augmentation vertex " + std::to_string(from) +
                       " is on the cut already");
  const Graph adj = edge_graph(m);
  const Paths paths = dijkstra(m, adj, sources);
  if (!std::isfinite(paths.dist[from]))
    throw InvalidInput("cut: augmentation vertex " + std::to_string(from) +
                       " is not connected to the cut");
  double length = 0.0;
  for (int v = from; paths.parent[v] >= 0; v = paths.parent[v]) {
    edges.push_back({v, paths.parent[v]});
    length += (m.positions[v] - m.positions[paths.parent[v]]).norm();
  }
  if (path_length) *path_length = length;
  return cut_along_edges(m, edges);
}

std::string check_cut_mesh(const CutMesh& cut) {
  const TriMesh& m1 = cut.mesh;
  const int nv = m1.num_vertices(), nf = m1.num_faces(), nb = cut.num_boundary_edges();
  if (nf == 0) return "no faces";
  if (static_cast<int>(cut.input_vertex.size()) != nv) return "input_vertex size != #V(M1)";
  if (static_cast<int>(cut.input_face.size()) != nf) return "input_face size != #F(M1)";
  if (static_cast<int>(cut.boundary_seam.size()) != nb)
    return "boundary_seam size != boundary size";
  const bool has_side = !cut.boundary_seam_side.empty();
  if (has_side && (static_cast<int>(cut.boundary_seam_side.size()) != nb ||
                   static_cast<int>(cut.boundary_seam_index.size()) != nb))
    return "boundary_seam_side/index size != boundary size";
  Connectivity c;
  try {
    c = build_connectivity(m1, "cut");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  if (c.num_referenced != nv) return "M1 has unreferenced vertices";
  const BoundaryLoops loops = boundary_loops(m1, c);
  if (loops.pinched || loops.num_loops != 1) return "M1 does not have exactly one boundary loop";
  if (nv - c.num_edges + nf != 1) return "Euler characteristic of M1 != 1";
  if (loops.num_boundary_edges != nb) return "boundary loop does not cover all boundary edges";
  for (int i = 0; i < nb; ++i) {
    const auto e = cut.boundary_edge(i);
    if (e[0] < 0 || e[0] >= nv) return "boundary vertex out of range";
    if (e[1] < 0 || e[1] >= nv || c.corner(e[0], e[1]) < 0 || c.opposite(e[0], e[1]) >= 0)
      return "boundary edge " + std::to_string(i) + " is not a counter-clockwise border edge of M1";
  }
  std::vector<int> seam_edges(cut.seams.size(), 0);
  for (int i = 0; i < nb; ++i) {
    const int s = cut.boundary_seam[i];
    if (s < -1 || s >= static_cast<int>(cut.seams.size())) return "boundary_seam out of range";
    if (s >= 0) ++seam_edges[s];
  }
  for (size_t s = 0; s < cut.seams.size(); ++s) {
    const Seam& seam = cut.seams[s];
    const size_t k = seam.input_vertices.size();
    if (k < 2) return "seam " + std::to_string(s) + " has fewer than two vertices";
    if (static_cast<size_t>(seam_edges[s]) != 2 * (k - 1))
      return "seam " + std::to_string(s) + " does not appear twice on the boundary";
    for (int sd = 0; sd < 2; ++sd) {
      if (seam.sides[sd].size() != k) return "seam " + std::to_string(s) + " side size mismatch";
      for (size_t i = 0; i < k; ++i) {
        const int v = seam.sides[sd][i];
        if (v < 0 || v >= nv || cut.input_vertex[v] != seam.input_vertices[i])
          return "seam " + std::to_string(s) + " side " + std::to_string(sd) + " vertex " +
                 std::to_string(i) + " does not copy its input vertex";
      }
    }
  }
  if (has_side)
    for (int i = 0; i < nb; ++i) {
      const int s = cut.boundary_seam[i];
      if (s < 0) continue;
      const int sd = cut.boundary_seam_side[i], j = cut.boundary_seam_index[i];
      const auto& side = cut.seams[s].sides[sd < 0 ? 0 : sd];
      if (sd < 0 || sd > 1 || j < 0 || j + 1 >= static_cast<int>(side.size()))
        return "boundary edge " + std::to_string(i) + " has a bad seam side/index";
      const auto e = cut.boundary_edge(i);
      const std::array<int, 2> want = sd == 0 ? std::array<int, 2>{side[j], side[j + 1]}
                                              : std::array<int, 2>{side[j + 1], side[j]};
      if (e != want) return "boundary edge " + std::to_string(i) + " is not its seam side's edge";
    }
  return {};
}

}  // namespace semireg::domain
