// The decomposition along the sharp curves: regions split by patch, base snapped and tagged.
#include "decompose/crease_alignment.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <queue>

#include "mesh/mesh_graph.hpp"
#include "semireg/domain/decompose/triangulate.hpp"

namespace semireg::domain::detail {
namespace {

// The connected pieces (4-neighbours) of one region restricted to one patch.
struct Pieces {
  std::vector<int> of_pixel;                // #pixels piece id, -1 background
  std::vector<std::array<int, 2>> key;      // per piece: (old region, patch)
  std::vector<double> count;                // per piece: pixels
  std::vector<Vec3> nsum;                   // per piece: sum of pixel descriptors
  std::vector<std::map<int, int>> contact;  // per piece: neighbour piece -> shared pixel edges
};

Pieces make_pieces(const RegionMap& reg, const ShapeImage& image, const CutMesh& cut,
                   const std::vector<int>& input_patch) {
  Pieces p;
  const int n = static_cast<int>(reg.label.size());
  std::vector<std::array<int, 2>> key_of(n, {-1, -1});
  for (int i = 0; i < n; ++i)
    if (reg.label[i] >= 0 && image.face[i] >= 0)
      key_of[i] = {reg.label[i], input_patch[cut.input_face[image.face[i]]]};
  p.of_pixel.assign(n, -1);
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    if (key_of[s][0] < 0 || p.of_pixel[s] >= 0) continue;
    const int id = static_cast<int>(p.key.size());
    p.key.push_back(key_of[s]);
    p.count.push_back(0.0);
    p.nsum.push_back(Vec3::Zero());
    p.of_pixel[s] = id;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      p.count[id] += 1.0;
      const auto& v = image.values[i];
      p.nsum[id] += Vec3(v[0], v[1], v[2]);
      const int x = i % reg.width, y = i / reg.width;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        if (x + dx < 0 || y + dy < 0 || x + dx >= reg.width || y + dy >= reg.height) continue;
        const int j = reg.index(x + dx, y + dy);
        if (p.of_pixel[j] >= 0 || key_of[j] != key_of[s]) continue;
        p.of_pixel[j] = id;
        stack.push_back(j);
      }
    }
  }
  p.contact.resize(p.key.size());
  auto touch = [&](int a, int b) {
    if (a < 0 || b < 0 || a == b) return;
    ++p.contact[a][b];
    ++p.contact[b][a];
  };
  for (int y = 0; y < reg.height; ++y)
    for (int x = 0; x < reg.width; ++x) {
      const int i = reg.index(x, y);
      if (x + 1 < reg.width) touch(p.of_pixel[i], p.of_pixel[i + 1]);
      if (y + 1 < reg.height) touch(p.of_pixel[i], p.of_pixel[i + reg.width]);
    }
  return p;
}

// Per piece: 1 for a stray piece, smaller than its patch's largest piece and touching no other
// piece of its patch (pixels of a patch rasterised beyond its sharp curve, which would trace
// into loops of a few pixels): it may merge across the curve.
std::vector<char> stray_pieces(const Pieces& p) {
  std::map<int, double> largest;
  for (size_t g = 0; g < p.key.size(); ++g)
    largest[p.key[g][1]] = std::max(largest[p.key[g][1]], p.count[g]);
  std::vector<char> stray(p.key.size(), 0);
  for (size_t g = 0; g < p.key.size(); ++g) {
    if (p.count[g] >= largest[p.key[g][1]]) continue;
    bool alone = true;
    for (const auto& [o, k] : p.contact[g]) alone = alone && p.key[o][1] != p.key[g][1];
    stray[g] = alone;
  }
  return stray;
}

// Small pieces, smallest first, into the same-patch neighbour they share most pixel edges with;
// stray ones (stray_pieces) into any neighbour when no same-patch one is left.
std::vector<int> merge_small_pieces(Pieces& p, double min_pixels) {
  const int n = static_cast<int>(p.key.size());
  const std::vector<char> stray = stray_pieces(p);
  std::vector<int> into(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int i = 0; i < n; ++i)
    if (p.count[i] < min_pixels) queue.push({p.count[i], i});
  while (!queue.empty()) {
    const auto [c, g] = queue.top();
    queue.pop();
    if (into[g] >= 0 || c != p.count[g] || p.contact[g].empty()) continue;
    int best = -1, best_contact = 0;
    for (int across = 0; across < 2 && best < 0; ++across) {
      if (across == 1 && !stray[g]) break;
      for (const auto& [o, k] : p.contact[g])
        if ((across == 1 || p.key[o][1] == p.key[g][1]) && k > best_contact)
          best = o, best_contact = k;
    }
    if (best < 0) continue;
    into[g] = best;
    p.count[best] += p.count[g];
    p.nsum[best] += p.nsum[g];
    for (const auto& [o, k] : p.contact[g]) {
      p.contact[o].erase(g);
      if (o == best) continue;
      p.contact[o][best] += k;
      p.contact[best][o] += k;
    }
    p.contact[g].clear();
    if (p.count[best] < min_pixels) queue.push({p.count[best], best});
  }
  return into;
}

// Per M1 face: the majority label of its pixels; faces without pixels from a neighbour, first
// within their patch, then across.
std::vector<int> face_labels(const RegionMap& reg, const ShapeImage& image, const CutMesh& cut,
                             const std::vector<int>& input_patch) {
  const TriMesh& m = cut.mesh;
  std::vector<std::map<int, int>> votes(m.faces.size());
  for (size_t i = 0; i < reg.label.size(); ++i)
    if (reg.label[i] >= 0 && image.face[i] >= 0) ++votes[image.face[i]][reg.label[i]];
  std::vector<int> out(m.faces.size(), -1);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    int best = 0;
    for (const auto& [l, k] : votes[f])
      if (k > best) best = k, out[f] = l;
  }
  const EdgeTable t = build_edge_table(m);
  for (int pass = 0; pass < 2; ++pass) {
    std::queue<int> queue;
    for (size_t f = 0; f < m.faces.size(); ++f)
      if (out[f] >= 0) queue.push(static_cast<int>(f));
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const int e = t.edge_of[3 * f + k];
        for (int i = t.start[e]; i < t.start[e + 1]; ++i) {
          const int g = t.halfedges[i] / 3;
          if (out[g] >= 0) continue;
          if (pass == 0 && input_patch[cut.input_face[g]] != input_patch[cut.input_face[f]])
            continue;
          out[g] = out[f];
          queue.push(g);
        }
      }
    }
  }
  for (int& l : out) l = std::max(l, 0);
  return out;
}

}  // namespace

void split_regions_at_patches(RegionMap& reg, const ShapeImage& image, const CutMesh& cut,
                              const std::vector<int>& input_patch, double min_fraction) {
  Pieces p = make_pieces(reg, image, cut, input_patch);
  double valid = 0.0;
  for (double c : p.count) valid += c;
  const std::vector<int> into = merge_small_pieces(p, min_fraction * valid);
  auto root = [&](int g) {
    while (into[g] >= 0) g = into[g];
    return g;
  };
  // One region per (old region, patch) of the surviving pieces: the pieces of a region on the
  // two sides of a seam keep one id, as quantize gave them.
  std::map<std::array<int, 2>, int> region_of;
  std::vector<std::array<int, 2>> key_of_region;
  std::vector<double> count, old_pixels(reg.num_regions, 0.0);
  std::vector<Vec3> nsum;
  for (size_t g = 0; g < p.key.size(); ++g) {
    if (into[g] >= 0) continue;
    old_pixels[p.key[g][0]] += p.count[g];
    const auto [it, added] = region_of.emplace(p.key[g], static_cast<int>(key_of_region.size()));
    if (added) {
      key_of_region.push_back(p.key[g]);
      count.push_back(0.0);
      nsum.push_back(Vec3::Zero());
    }
    count[it->second] += p.count[g];
    nsum[it->second] += p.nsum[g];
  }
  for (size_t i = 0; i < reg.label.size(); ++i)
    if (p.of_pixel[i] >= 0) reg.label[i] = region_of.at(p.key[root(p.of_pixel[i])]);
  const int n = static_cast<int>(key_of_region.size());
  const std::vector<double> old_area = reg.area_3d;
  const std::vector<int> old_cluster = reg.region_cluster;
  reg.num_regions = n;
  reg.mean_normal.assign(n, Vec3::Zero());
  reg.area_3d.assign(n, 0.0);
  reg.region_cluster.assign(n, 0);
  for (int r = 0; r < n; ++r) {
    const int old = key_of_region[r][0];
    if (nsum[r].norm() > 0.0) reg.mean_normal[r] = nsum[r].normalized();
    reg.area_3d[r] = old_pixels[old] > 0.0 ? old_area[old] * count[r] / old_pixels[old] : 0.0;
    reg.region_cluster[r] = old < static_cast<int>(old_cluster.size()) ? old_cluster[old] : 0;
  }
  reg.face_region = face_labels(reg, image, cut, input_patch);
}

namespace {

// Each region's patch: the majority over its M1 faces.
std::map<int, int> region_patches(const CutMesh& cut, const std::vector<int>& m1_face_region,
                                  const std::vector<int>& input_patch) {
  std::map<int, std::map<int, int>> votes;
  for (size_t f = 0; f < m1_face_region.size(); ++f)
    if (m1_face_region[f] >= 0) ++votes[m1_face_region[f]][input_patch[cut.input_face[f]]];
  std::map<int, int> out;
  for (const auto& [r, vs] : votes) {
    int best = 0;
    for (const auto& [p, k] : vs)
      if (k > best) best = k, out[r] = p;
  }
  return out;
}

}  // namespace

std::vector<std::array<int, 2>> sharp_constraint_edges(const PlanarTriangulation& tri,
                                                       const CutMesh& cut,
                                                       const std::vector<int>& m1_face_region,
                                                       const std::vector<int>& input_patch) {
  const std::map<int, int> patch_of = region_patches(cut, m1_face_region, input_patch);
  auto patch = [&](int region) {
    const auto it = patch_of.find(region);
    return it == patch_of.end() ? -1 : it->second;
  };
  std::map<std::uint64_t, std::vector<int>> sides;  // edge -> patches of its triangles
  for (size_t t = 0; t < tri.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      sides[undirected_edge_key(tri.triangles[t][k], tri.triangles[t][(k + 1) % 3])].push_back(
          patch(tri.triangle_region[t]));
  std::vector<std::array<int, 2>> out;
  for (const auto& c : tri.constraints) {
    const auto it = sides.find(undirected_edge_key(c[0], c[1]));
    if (it == sides.end() || it->second.size() != 2) continue;
    const int pa = it->second[0], pb = it->second[1];
    if (pa >= 0 && pb >= 0 && pa != pb) out.push_back(c);
  }
  return out;
}

namespace {

// A sharp input edge with the patches on its two sides (pa <= pb).
struct SharpSegment {
  int a = 0, b = 0;
  int pa = -1, pb = -1;
  double sharpness = kInfiniteSharpness;
};

// Where a base vertex was snapped: an input vertex (t = 0 on segment `a == b`) or a point on a
// sharp segment.
struct SnapTarget {
  int segment = -1;  // index into segments, -1 = input vertex `vertex`
  int vertex = -1;
  double t = 0.0;
  Vec3 position = Vec3::Zero();
};

class BaseAligner {
 public:
  BaseAligner(BaseMesh& base, const TriMesh& input, const CutMesh& cut, const std::vector<Vec2>& uv,
              const SharpFeatures& sharp, const std::vector<int>& input_patch)
      : base_(base), input_(input), cut_(cut), uv_(uv), patch_(input_patch) {
    collect_segments(sharp);
  }

  void run(const std::vector<int>& m1_face_region, double tolerance, double min_angle_deg,
           CreaseReport& rep) {
    tolerance_ = tolerance;
    base_face_patches(m1_face_region);
    const std::vector<Vec3> before = base_.mesh.positions;
    const std::vector<int> input_before = base_.input_vertex;
    snap_vertices(tolerance, rep);
    undo_bad_snaps(before, input_before, min_angle_deg, rep);
    update_face_uv();
    tag_creases(rep);
  }

 private:
  void collect_segments(const SharpFeatures& sharp) {
    const EdgeTable t = build_edge_table(input_);
    std::map<std::uint64_t, int> index;
    for (int e = 0; e < t.num_edges(); ++e) index.emplace(undirected_edge_key(t.v0[e], t.v1[e]), e);
    longest_edge_at_.assign(input_.num_vertices(), 0.0);
    for (int e = 0; e < t.num_edges(); ++e) {
      const double l = (input_.positions[t.v0[e]] - input_.positions[t.v1[e]]).norm();
      longest_edge_at_[t.v0[e]] = std::max(longest_edge_at_[t.v0[e]], l);
      longest_edge_at_[t.v1[e]] = std::max(longest_edge_at_[t.v1[e]], l);
    }
    vertex_patches_.resize(input_.num_vertices());
    for (int f = 0; f < input_.num_faces(); ++f)
      for (int v : input_.faces[f]) vertex_patches_[v].push_back(patch_[f]);
    for (auto& ps : vertex_patches_) {
      std::sort(ps.begin(), ps.end());
      ps.erase(std::unique(ps.begin(), ps.end()), ps.end());
    }
    for (const CreaseEdge& c : sharp.edges) {
      const auto it = index.find(undirected_edge_key(c.v0, c.v1));
      if (it == index.end() || t.num_faces(it->second) != 2) continue;
      const int e = it->second;
      int pa = patch_[t.halfedges[t.start[e]] / 3], pb = patch_[t.halfedges[t.start[e] + 1] / 3];
      if (pa == pb) continue;  // inside a patch: no region boundary follows it
      if (pa > pb) std::swap(pa, pb);
      segments_.push_back({c.v0, c.v1, pa, pb, c.sharpness});
      sharp_vertices_.push_back(c.v0);
      sharp_vertices_.push_back(c.v1);
    }
    std::sort(sharp_vertices_.begin(), sharp_vertices_.end());
    sharp_vertices_.erase(std::unique(sharp_vertices_.begin(), sharp_vertices_.end()),
                          sharp_vertices_.end());
  }

  // Each base region's patch: the majority over its M1 faces.
  void base_face_patches(const std::vector<int>& m1_face_region) {
    const std::map<int, int> region_patch = region_patches(cut_, m1_face_region, patch_);
    face_patch_.assign(base_.mesh.faces.size(), -1);
    for (size_t f = 0; f < base_.face_region.size() && f < face_patch_.size(); ++f) {
      const auto it = region_patch.find(base_.face_region[f]);
      if (it != region_patch.end()) face_patch_[f] = it->second;
    }
  }

  std::vector<std::vector<int>> base_vertex_patches() const {
    std::vector<std::vector<int>> ps(base_.mesh.positions.size());
    for (size_t f = 0; f < base_.mesh.faces.size(); ++f)
      if (face_patch_[f] >= 0)
        for (int v : base_.mesh.faces[f]) ps[v].push_back(face_patch_[f]);
    for (auto& p : ps) {
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
    }
    return ps;
  }

  // The closest input vertex lying in every patch of `s` (a junction of the sharp curves).
  bool closest_junction(const Vec3& p, const std::vector<int>& s, SnapTarget& out) const {
    double best = std::numeric_limits<double>::infinity();
    for (int w : sharp_vertices_) {
      const auto& ws = vertex_patches_[w];
      if (!std::includes(ws.begin(), ws.end(), s.begin(), s.end())) continue;
      const double d = (input_.positions[w] - p).norm();
      if (d < best) best = d, out = SnapTarget{-1, w, 0.0, input_.positions[w]};
    }
    return best < std::numeric_limits<double>::infinity();
  }

  // The closest point on a sharp segment whose two patches are both in `s`.
  bool closest_on_segments(const Vec3& p, const std::vector<int>& s, SnapTarget& out) const {
    double best = std::numeric_limits<double>::infinity();
    auto in_s = [&](int x) { return std::binary_search(s.begin(), s.end(), x); };
    for (size_t i = 0; i < segments_.size(); ++i) {
      const SharpSegment& g = segments_[i];
      if (!in_s(g.pa) || !in_s(g.pb)) continue;
      const Vec3 &a = input_.positions[g.a], &b = input_.positions[g.b];
      const Vec3 ab = b - a;
      const double l2 = ab.squaredNorm();
      const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      const Vec3 q = a + t * ab;
      const double d = (q - p).norm();
      if (d < best) best = d, out = SnapTarget{static_cast<int>(i), -1, t, q};
    }
    if (out.segment >= 0 && (out.t <= 1e-12 || out.t >= 1.0 - 1e-12)) {
      const SharpSegment& g = segments_[out.segment];
      out.vertex = out.t <= 1e-12 ? g.a : g.b;  // at an end: that input vertex exactly
      out.position = input_.positions[out.vertex];
      out.segment = -1;
      out.t = 0.0;
    }
    return best < std::numeric_limits<double>::infinity();
  }

  void snap_vertices(double tolerance, CreaseReport& rep) {
    const auto ps = base_vertex_patches();
    const int nv = static_cast<int>(base_.mesh.positions.size());
    targets_.assign(nv, SnapTarget{});
    on_curve_.assign(nv, 0);
    for (int v = 0; v < nv; ++v) {
      if (ps[v].size() < 2) continue;
      const Vec3 p = base_.mesh.positions[v];
      // A curve end on a seam or boundary sits on the M1 boundary vertex nearest in uv, up to
      // two input edges from where the sharp curve crosses: it may move that far.
      const int iv =
          static_cast<size_t>(v) < base_.input_vertex.size() ? base_.input_vertex[v] : -1;
      const double reach = tolerance + (iv >= 0 ? 2.0 * longest_edge_at_[iv] : 0.0);
      SnapTarget target;
      bool found = ps[v].size() >= 3 && closest_junction(p, ps[v], target) &&
                   (target.position - p).norm() <= reach;
      if (!found) found = closest_on_segments(p, ps[v], target);
      const double d = found ? (target.position - p).norm() : 0.0;
      if (!found || d > reach) {
        ++rep.num_unsnapped;
        continue;
      }
      on_curve_[v] = 1;
      targets_[v] = target;
      if (d > 0.0) {
        ++rep.num_snapped;
        rep.max_snap = std::max(rep.max_snap, d);
      }
      base_.mesh.positions[v] = target.position;
      if (static_cast<size_t>(v) < base_.input_vertex.size()) base_.input_vertex[v] = target.vertex;
    }
  }

  // A snap must keep the base valid: a face it leaves below the smallest angle the base may have
  // (BaseMeshOptions::min_angle_deg), or turned over, takes its moved vertices back (repeated:
  // an undo can spoil a neighbour). Those vertices and their edges are then no creases.
  void undo_bad_snaps(const std::vector<Vec3>& before, const std::vector<int>& input_before,
                      double min_angle_deg, CreaseReport& rep) {
    const auto& P = base_.mesh.positions;
    for (int round = 0; round < 32; ++round) {
      bool changed = false;
      for (const Face& f : base_.mesh.faces) {
        if (!on_curve_[f[0]] && !on_curve_[f[1]] && !on_curve_[f[2]]) continue;
        const Vec3 n_old = (before[f[1]] - before[f[0]]).cross(before[f[2]] - before[f[0]]);
        const Vec3 n_new = (P[f[1]] - P[f[0]]).cross(P[f[2]] - P[f[0]]);
        const bool bad = min_triangle_angle_deg(P[f[0]], P[f[1]], P[f[2]]) < min_angle_deg ||
                         !(n_old.dot(n_new) > 0.0);
        if (!bad) continue;
        for (int v : f) {
          if (!on_curve_[v] || P[v] == before[v]) continue;
          base_.mesh.positions[v] = before[v];
          if (static_cast<size_t>(v) < input_before.size()) base_.input_vertex[v] = input_before[v];
          on_curve_[v] = 0;
          --rep.num_snapped;
          ++rep.num_unsnapped;
          changed = true;
        }
      }
      if (!changed) break;
    }
  }

  // The parametric triangles follow their corners: the M1 copy of the target closest in uv.
  void update_face_uv() {
    if (base_.face_uv.size() != base_.mesh.faces.size()) return;
    std::vector<std::vector<int>> copies(input_.num_vertices());
    for (int c = 0; c < cut_.mesh.num_vertices(); ++c) copies[cut_.input_vertex[c]].push_back(c);
    const EdgeTable t = build_edge_table(cut_.mesh);
    std::map<std::uint64_t, int> m1_edges;
    for (int e = 0; e < t.num_edges(); ++e)
      m1_edges.emplace(undirected_edge_key(t.v0[e], t.v1[e]), e);
    for (size_t f = 0; f < base_.mesh.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = base_.mesh.faces[f][k];
        if (!on_curve_[v]) continue;
        Vec2& corner = base_.face_uv[f][k];
        const SnapTarget& s = targets_[v];
        double best = std::numeric_limits<double>::infinity();
        Vec2 uv = corner;
        if (s.segment < 0) {
          for (int c : copies[s.vertex])
            if ((uv_[c] - corner).norm() < best) best = (uv_[c] - corner).norm(), uv = uv_[c];
        } else {
          const SharpSegment& g = segments_[s.segment];
          for (int ca : copies[g.a])
            for (int cb : copies[g.b]) {
              if (!m1_edges.count(undirected_edge_key(ca, cb))) continue;
              const Vec2 q = (1.0 - s.t) * uv_[ca] + s.t * uv_[cb];
              if ((q - corner).norm() < best) best = (q - corner).norm(), uv = q;
            }
        }
        corner = uv;
      }
  }

  // The sharpness of the sharp segment closest to p between patches pa and pb.
  double sharpness_near(const Vec3& p, int pa, int pb) const {
    if (pa > pb) std::swap(pa, pb);
    double best = std::numeric_limits<double>::infinity(), s = kInfiniteSharpness;
    for (const SharpSegment& g : segments_) {
      if (g.pa != pa || g.pb != pb) continue;
      const double d = (0.5 * (input_.positions[g.a] + input_.positions[g.b]) - p).norm();
      if (d < best) best = d, s = g.sharpness;
    }
    return s;
  }

  void tag_creases(CreaseReport& rep) {
    const EdgeTable t = build_edge_table(base_.mesh);
    std::vector<CreaseEdge> creases;
    for (int e = 0; e < t.num_edges(); ++e) {
      if (t.num_faces(e) != 2 || !on_curve_[t.v0[e]] || !on_curve_[t.v1[e]]) continue;
      const int pa = face_patch_[t.halfedges[t.start[e]] / 3];
      const int pb = face_patch_[t.halfedges[t.start[e] + 1] / 3];
      if (pa < 0 || pb < 0 || pa == pb) continue;
      const Vec3 mid = 0.5 * (base_.mesh.positions[t.v0[e]] + base_.mesh.positions[t.v1[e]]);
      // Both ends on the curve but the edge a shortcut off it (two curves of the same patches):
      // a crease there would pin the limit surface to a line through the smooth part.
      SnapTarget on;
      const std::vector<int> pair{std::min(pa, pb), std::max(pa, pb)};
      if (!closest_on_segments(mid, pair, on) || (on.position - mid).norm() > tolerance_) {
        ++rep.num_shortcut_edges;
        continue;
      }
      creases.push_back({t.v0[e], t.v1[e], sharpness_near(mid, pa, pb)});
    }
    base_.mesh.creases = std::move(creases);
    base_.mesh.corners = crease_corners(base_.mesh, base_.mesh.creases);
    rep.num_base_creases = static_cast<int>(base_.mesh.creases.size());
    rep.num_base_corners = static_cast<int>(base_.mesh.corners.size());
  }

  BaseMesh& base_;
  const TriMesh& input_;
  const CutMesh& cut_;
  const std::vector<Vec2>& uv_;
  const std::vector<int>& patch_;
  double tolerance_ = 0.0;
  std::vector<SharpSegment> segments_;
  std::vector<int> sharp_vertices_;               // input vertices on a separating sharp edge
  std::vector<std::vector<int>> vertex_patches_;  // per input vertex: patches around it
  std::vector<double> longest_edge_at_;           // per input vertex
  std::vector<int> face_patch_;                   // per base face
  std::vector<SnapTarget> targets_;               // per base vertex
  std::vector<char> on_curve_;                    // per base vertex: snapped onto a curve
};

}  // namespace

void align_base_to_creases(BaseMesh& base, const TriMesh& input, const CutMesh& cut,
                           const std::vector<Vec2>& uv, const SharpFeatures& sharp,
                           const std::vector<int>& input_patch,
                           const std::vector<int>& m1_face_region, double tolerance,
                           double min_angle_deg, CreaseReport& report) {
  BaseAligner(base, input, cut, uv, sharp, input_patch)
      .run(m1_face_region, tolerance, min_angle_deg, report);
}

int count_unaligned_edges(const TriMesh& input, const SharpFeatures& sharp,
                          const std::vector<int>& input_patch) {
  const EdgeTable t = build_edge_table(input);
  std::map<std::uint64_t, int> index;
  for (int e = 0; e < t.num_edges(); ++e) index.emplace(undirected_edge_key(t.v0[e], t.v1[e]), e);
  int n = 0;
  for (const CreaseEdge& c : sharp.edges) {
    const auto it = index.find(undirected_edge_key(c.v0, c.v1));
    if (it == index.end() || t.num_faces(it->second) != 2) continue;
    const int e = it->second;
    n += input_patch[t.halfedges[t.start[e]] / 3] == input_patch[t.halfedges[t.start[e] + 1] / 3];
  }
  return n;
}

}  // namespace semireg::domain::detail
