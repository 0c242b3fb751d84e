// The decomposition along the sharp curves: regions split by patch, base snapped and tagged.
#include "decompose/crease_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <set>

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

// Candidates (where a dropped dangling curve left a kept one) where exactly two kept sharp
// edges meet at less than kKinkDegrees: the sharp curve turns there (fandisk's input vertex
// 1450: two 90-degree curves meet at a right angle where a dangling curve leaves). Not where
// small patches were joined: pinion's 20 such turns as corners cost 0.27 -> 0.32 % Hausdorff.
// OpenSubdiv's crease rule would round the turn off and fold the limit surface beside it, so the
// base vertex there gets corner sharpness.
constexpr double kKinkDegrees = 120.0;

std::vector<int> kink_vertices(const TriMesh& input, const std::vector<SharpSegment>& segments,
                               const std::vector<int>& candidates) {
  std::map<int, std::vector<int>> other;
  for (const SharpSegment& g : segments) {
    other[g.a].push_back(g.b);
    other[g.b].push_back(g.a);
  }
  const double cos_kink = std::cos(kKinkDegrees * 3.14159265358979323846 / 180.0);
  std::vector<int> kinks;
  for (const auto& [v, o] : other) {
    if (o.size() != 2 || !std::binary_search(candidates.begin(), candidates.end(), v)) continue;
    const Vec3& p = input.positions[static_cast<size_t>(v)];
    const Vec3 a = (input.positions[static_cast<size_t>(o[0])] - p).normalized();
    const Vec3 b = (input.positions[static_cast<size_t>(o[1])] - p).normalized();
    if (a.dot(b) > cos_kink) kinks.push_back(v);
  }
  return kinks;
}

// Corner sharpness for the base crease vertices of crease degree 2 within `tolerance` of a kink.
void add_kink_corners(const TriMesh& input, const std::vector<int>& kinks, double tolerance,
                      TriMesh* mesh) {
  std::vector<int> degree(static_cast<size_t>(mesh->num_vertices()), 0);
  for (const CreaseEdge& c : mesh->creases)
    ++degree[static_cast<size_t>(c.v0)], ++degree[static_cast<size_t>(c.v1)];
  for (int v = 0; v < mesh->num_vertices(); ++v) {
    if (degree[static_cast<size_t>(v)] != 2) continue;
    const Vec3& p = mesh->positions[static_cast<size_t>(v)];
    if (std::any_of(kinks.begin(), kinks.end(), [&](int k) {
          return (input.positions[static_cast<size_t>(k)] - p).norm() <= tolerance;
        }))
      mesh->corners.push_back({v, kInfiniteSharpness});
  }
}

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
    rep_ = &rep;
    base_face_patches(m1_face_region);
    const std::vector<Vec3> before = base_.mesh.positions;
    const std::vector<int> input_before = base_.input_vertex;
    snap_vertices(tolerance, rep);
    index_m1();
    undo_bad_snaps(before, input_before, min_angle_deg, rep);
    update_face_uv();
    tag_creases(rep);
  }

 private:
  void collect_segments(const SharpFeatures& sharp) {
    dangling_junctions_ = sharp.dangling_junctions;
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

  // Whether face `f` is fine after the snaps: its smallest angle at least `min_angle_deg` and
  // its normal on the side of `n_ref` (its own normal before them, or the flipped pair's).
  bool face_ok(const Face& f, const Vec3& n_ref, double min_angle_deg) const {
    const auto& P = base_.mesh.positions;
    const Vec3 n = (P[f[1]] - P[f[0]]).cross(P[f[2]] - P[f[0]]);
    return min_triangle_angle_deg(P[f[0]], P[f[1]], P[f[2]]) >= min_angle_deg && n.dot(n_ref) > 0.0;
  }

  // Twice the signed area of a parametric triangle.
  static double uv_area(const std::array<Vec2, 3>& t) {
    const Vec2 a = t[1] - t[0], b = t[2] - t[0];
    return a.x() * b.y() - a.y() * b.x();
  }

  // A face a snap turned over or left too thin is most often a sliver along a straightened
  // region curve: an interior vertex beside a crease edge whose two ends moved onto the sharp
  // curve, so that all three lie on one line (fandisk: face (40, 7, 6) by the curve 7-6). Flipping
  // one of its edges with the face across (same region, so no region curve is lost) removes the
  // sliver and keeps the snaps. A flip is made when the new edge is not in the base yet, both new
  // faces keep the orientation the pair had before the snaps (3D and uv) and the smallest angle;
  // of the candidate edges the one whose new faces have the larger smallest angle.
  bool flip_bad_face(int f, double min_angle_deg) {
    const auto& F = base_.mesh.faces;
    const auto& P = base_.mesh.positions;
    const bool has_uv = base_.face_uv.size() == F.size();
    double best_angle = -1.0;
    int best_g = -1, best_k = -1;
    for (int k = 0; k < 3; ++k) {
      const int a = F[f][k], b = F[f][(k + 1) % 3], c = F[f][(k + 2) % 3];
      for (int g = 0; g < static_cast<int>(F.size()); ++g) {
        if (g == f || base_.face_region[g] != base_.face_region[f]) continue;
        int m = -1;
        for (int j = 0; j < 3; ++j)
          if (F[g][j] == b && F[g][(j + 1) % 3] == a) m = (j + 2) % 3;
        if (m < 0) continue;
        const int d = F[g][m];
        if (d == c || edge_exists(c, d)) break;
        const Vec3 n_ref = ref_normal_[f] + ref_normal_[g];
        const Face t1{a, d, c}, t2{d, b, c};
        if (!face_ok(t1, n_ref, min_angle_deg) || !face_ok(t2, n_ref, min_angle_deg)) break;
        if (has_uv && !flipped_uv_ok(f, k, g, m)) break;
        const double ang = std::min(min_triangle_angle_deg(P[a], P[d], P[c]),
                                    min_triangle_angle_deg(P[d], P[b], P[c]));
        if (ang > best_angle) best_angle = ang, best_g = g, best_k = k;
        break;
      }
    }
    if (best_g < 0) return false;
    const Vec3 n_ref = (ref_normal_[f] + ref_normal_[best_g]).normalized();
    flip(f, best_k, best_g);
    ref_normal_[f] = ref_normal_[best_g] = n_ref;
    ++rep_->num_snap_flips;
    return true;
  }

  bool edge_exists(int u, int v) const {
    for (const Face& t : base_.mesh.faces)
      for (int j = 0; j < 3; ++j)
        if ((t[j] == u && t[(j + 1) % 3] == v) || (t[j] == v && t[(j + 1) % 3] == u)) return true;
    return false;
  }

  // The corners of face f's edge k (a -> b, apex c) and of the face g across it (apex at m).
  struct FlipCorners {
    int a, b, c, d;
    Vec2 ua, ub, uc, ud;
  };
  FlipCorners flip_corners(int f, int k, int g, int m) const {
    const Face &tf = base_.mesh.faces[f], &tg = base_.mesh.faces[g];
    FlipCorners q{tf[k], tf[(k + 1) % 3], tf[(k + 2) % 3], tg[m], {}, {}, {}, {}};
    if (base_.face_uv.size() == base_.mesh.faces.size()) {
      q.ua = base_.face_uv[f][k], q.ub = base_.face_uv[f][(k + 1) % 3];
      q.uc = base_.face_uv[f][(k + 2) % 3], q.ud = base_.face_uv[g][m];
    }
    return q;
  }

  // The flip keeps the parametric triangles: the shared edge has the same uv in both faces (no
  // seam) and both new triangles keep the old ones' orientation.
  bool flipped_uv_ok(int f, int k, int g, int m) const {
    const FlipCorners q = flip_corners(f, k, g, m);
    const auto& ug = base_.face_uv[g];
    if (ug[(m + 1) % 3] != q.ub || ug[(m + 2) % 3] != q.ua) return false;
    // Where update_face_uv will put the corners.
    const Vec2 ua = corner_uv(f, k), ub = corner_uv(f, (k + 1) % 3);
    const Vec2 uc = corner_uv(f, (k + 2) % 3), ud = corner_uv(g, m);
    const double s = uv_area(base_.face_uv[f]);
    return uv_area({ua, ud, uc}) * s > 0.0 && uv_area({ud, ub, uc}) * s > 0.0;
  }

  void flip(int f, int k, int g) {
    int m = 0;
    while (base_.mesh.faces[g][m] == base_.mesh.faces[f][k] ||
           base_.mesh.faces[g][m] == base_.mesh.faces[f][(k + 1) % 3])
      ++m;
    const FlipCorners q = flip_corners(f, k, g, m);
    base_.mesh.faces[f] = Face{q.a, q.d, q.c};
    base_.mesh.faces[g] = Face{q.d, q.b, q.c};
    if (base_.face_uv.size() == base_.mesh.faces.size()) {
      base_.face_uv[f] = {q.ua, q.ud, q.uc};
      base_.face_uv[g] = {q.ud, q.ub, q.uc};
    }
  }

  // Face fi with two or more snapped vertices: the first whose snap alone taken back leaves fi
  // and every face around it valid is undone (the others keep theirs).
  bool undo_one_snap(int fi, const std::vector<Vec3>& before, const std::vector<int>& input_before,
                     CreaseReport& rep) {
    const Face f = base_.mesh.faces[fi];
    auto& P = base_.mesh.positions;
    int moved = 0;
    for (int v : f) moved += on_curve_[v] && P[v] != before[v];
    if (moved < 2) return false;
    for (int v : f) {
      if (!on_curve_[v] || P[v] == before[v]) continue;
      const Vec3 snapped = P[v];
      P[v] = before[v];
      bool ok = true;
      for (int g = 0; g < static_cast<int>(base_.mesh.faces.size()) && ok; ++g) {
        const Face& t = base_.mesh.faces[g];
        if (t[0] == v || t[1] == v || t[2] == v) ok = face_ok(t, ref_normal_[g], min_angle_deg_);
      }
      if (!ok) {
        P[v] = snapped;
        continue;
      }
      if (static_cast<size_t>(v) < input_before.size()) base_.input_vertex[v] = input_before[v];
      on_curve_[v] = 0;
      --rep.num_snapped;
      ++rep.num_unsnapped;
      return true;
    }
    return false;
  }

  // A snap must keep the base valid: a face it leaves below the smallest angle the base may have
  // (BaseMeshOptions::min_angle_deg), or turned over, is flipped away where that mends it
  // (flip_bad_face), else takes its moved vertices back (repeated: an undo can spoil a
  // neighbour). Those vertices and their edges are then no creases.
  void undo_bad_snaps(const std::vector<Vec3>& before, const std::vector<int>& input_before,
                      double min_angle_deg, CreaseReport& rep) {
    const auto& P = base_.mesh.positions;
    min_angle_deg_ = min_angle_deg;
    ref_normal_.clear();
    for (const Face& f : base_.mesh.faces)
      ref_normal_.push_back(
          (before[f[1]] - before[f[0]]).cross(before[f[2]] - before[f[0]]).normalized());
    for (int round = 0; round < 32; ++round) {
      bool changed = false;
      for (int fi = 0; fi < static_cast<int>(base_.mesh.faces.size()); ++fi) {
        const Face f = base_.mesh.faces[fi];
        if (!on_curve_[f[0]] && !on_curve_[f[1]] && !on_curve_[f[2]]) continue;
        if (face_ok(f, ref_normal_[fi], min_angle_deg)) continue;
        if (flip_bad_face(fi, min_angle_deg) || undo_one_snap(fi, before, input_before, rep)) {
          changed = true;
          continue;
        }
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
    std::vector<std::array<Vec2, 3>> uv(base_.face_uv.size());
    for (size_t f = 0; f < uv.size(); ++f)
      for (int k = 0; k < 3; ++k) uv[f][k] = corner_uv(static_cast<int>(f), k);
    base_.face_uv = std::move(uv);
  }

  // Where corner k of base face f goes in uv: for a snapped vertex the M1 copy of its target
  // closest to the corner's uv, else the corner's uv.
  Vec2 corner_uv(int f, int k) const {
    const Vec2& corner = base_.face_uv[f][k];
    const int v = base_.mesh.faces[f][k];
    if (!on_curve_[v]) return corner;
    const SnapTarget& s = targets_[v];
    double best = std::numeric_limits<double>::infinity();
    Vec2 uv = corner;
    if (s.segment < 0) {
      for (int c : m1_copies_[s.vertex])
        if ((uv_[c] - corner).norm() < best) best = (uv_[c] - corner).norm(), uv = uv_[c];
      return uv;
    }
    const SharpSegment& g = segments_[s.segment];
    for (int ca : m1_copies_[g.a])
      for (int cb : m1_copies_[g.b]) {
        if (!m1_edges_.count(undirected_edge_key(ca, cb))) continue;
        const Vec2 q = (1.0 - s.t) * uv_[ca] + s.t * uv_[cb];
        if ((q - corner).norm() < best) best = (q - corner).norm(), uv = q;
      }
    return uv;
  }

  // The M1 copies of every input vertex and M1's edges, for corner_uv.
  void index_m1() {
    m1_copies_.assign(input_.num_vertices(), {});
    for (int c = 0; c < cut_.mesh.num_vertices(); ++c)
      m1_copies_[cut_.input_vertex[c]].push_back(c);
    const EdgeTable t = build_edge_table(cut_.mesh);
    for (int e = 0; e < t.num_edges(); ++e) m1_edges_.insert(undirected_edge_key(t.v0[e], t.v1[e]));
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
    add_kink_corners(input_, kink_vertices(input_, segments_, dangling_junctions_), tolerance_,
                     &base_.mesh);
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
  std::vector<int> dangling_junctions_;           // sorted (SharpFeatures::dangling_junctions)
  std::vector<int> sharp_vertices_;               // input vertices on a separating sharp edge
  std::vector<std::vector<int>> vertex_patches_;  // per input vertex: patches around it
  std::vector<double> longest_edge_at_;           // per input vertex
  std::vector<int> face_patch_;                   // per base face
  std::vector<SnapTarget> targets_;               // per base vertex
  std::vector<char> on_curve_;                    // per base vertex: snapped onto a curve
  std::vector<Vec3> ref_normal_;  // per base face: its unit normal before the snaps (or flip's)
  CreaseReport* rep_ = nullptr;   // the report run() fills
  double min_angle_deg_ = 0.0;    // the base's smallest angle (undo_bad_snaps)
  std::vector<std::vector<int>> m1_copies_;  // per input vertex: its M1 vertices
  std::set<std::uint64_t> m1_edges_;         // M1's edges (undirected keys)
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
