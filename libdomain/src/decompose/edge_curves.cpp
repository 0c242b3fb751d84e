// Paper §3.3: marching squares on the region label image, segments linked into curves between
// junctions; the exact boundary loop of M1 (real boundary and seam sides) split at the nodes.
// Rules (docs/decomposition.md): background and the outside of the image are label -1; a cell
// with >= 3 labels holds a node at its centre; a two-label saddle connects the smaller region
// id across the cell, and -1 never connects; curves touching -1 are the raster outline and are
// replaced by the exact boundary loop; their junctions snap to the nearest boundary vertex.
#include "semireg/domain/decompose/edge_curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/helpers.hpp"
#include "mesh/mesh_graph.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain {
using detail::cross2;
using detail::fmt;
namespace {

//! Point-in-polygon (crossing number) with the polygon's edges bucketed by rows.
class PolygonTest {
 public:
  PolygonTest(std::vector<Vec2> poly, double y0, double row_height, int num_rows)
      : poly_(std::move(poly)), y0_(y0), dy_(row_height), rows_(std::max(num_rows, 1)) {
    const int n = static_cast<int>(poly_.size());
    for (int i = 0; i < n; ++i) {
      const Vec2& a = poly_[i];
      const Vec2& b = poly_[(i + 1) % n];
      int r0 = row(std::min(a.y(), b.y())), r1 = row(std::max(a.y(), b.y()));
      for (int r = r0; r <= r1; ++r) rows_[r].push_back(i);
    }
  }
  bool inside(const Vec2& p) const {
    const int n = static_cast<int>(poly_.size());
    bool in = false;
    for (int i : rows_[row(p.y())]) {
      const Vec2& a = poly_[i];
      const Vec2& b = poly_[(i + 1) % n];
      if ((a.y() > p.y()) != (b.y() > p.y())) {
        double x = a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        if (x > p.x()) in = !in;
      }
    }
    return in;
  }

 private:
  int row(double y) const {
    int r = static_cast<int>(std::floor((y - y0_) / dy_));
    return std::clamp(r, 0, static_cast<int>(rows_.size()) - 1);
  }
  std::vector<Vec2> poly_;
  double y0_, dy_;
  std::vector<std::vector<int>> rows_;
};

//! A traced marching-squares chain: graph vertices from one end to the other.
struct Chain {
  std::vector<int> verts;  // point ids (< num_points) or num_points + junction index
  bool closed = false;
};

}  // namespace

void EdgeCurvesOptions::validate() const {
  if (!(seam_match_px >= 0.0 && std::isfinite(seam_match_px)))
    throw InvalidOptions("edge_curves: seam_match_px = " + fmt(seam_match_px) +
                         " must be finite and >= 0");
  if (!(merge_nodes_px >= 0.0 && std::isfinite(merge_nodes_px)))
    throw InvalidOptions("edge_curves: merge_nodes_px = " + fmt(merge_nodes_px) +
                         " must be finite and >= 0");
}

std::string EdgeCurvesReport::brief() const {
  std::ostringstream s;
  s << "edge_curves: " << num_region_curves << " region curves (" << num_closed_curves
    << " closed), " << num_boundary_curves << " boundary + " << num_seam_curves << " seam curves, "
    << num_junctions << " junctions, " << num_boundary_nodes << " boundary nodes, " << num_saddles
    << " saddles, " << seconds << " s";
  return s.str();
}

namespace {

// The stage's steps, one method each (the driver is extract_edge_curves below): marching squares
// -> link graph -> chains -> the exact domain loop and its seams -> region curves -> seam
// matching -> node merging -> cleanup -> boundary loop pieces -> seam twins -> report.
class CurveExtractor {
 public:
  CurveExtractor(const RegionMap& region_map, const ShapeImage& shape_image, const CutMesh& m1,
                 const std::vector<Vec2>& m1_uv, const EdgeCurvesOptions& opts)
      : regions_(region_map),
        image_(shape_image),
        cut_(m1),
        uv_(m1_uv),
        options_(opts),
        W_(shape_image.width),
        H_(shape_image.height),
        upp_(shape_image.uv_per_pixel),
        nb_(static_cast<int>(m1.boundary.size())) {}

  CurveNetwork run(EdgeCurvesReport& report) {
    march_squares();
    link_graph();
    trace_chains();
    domain_loop();
    for (const Chain& c : chains_) region_curve(c);
    if (!cut_.seams.empty() && options_.seam_match_px * upp_ > 0.0)
      for (int s = 0; s < static_cast<int>(cut_.seams.size()); ++s) match_seam(s);
    if (options_.merge_nodes_px > 0.0) merge_close_nodes();
    drop_degenerate_curves();
    compact_nodes();
    boundary_pieces();
    seam_twins();
    count();
    report = rep_;
    return std::move(net_);
  }

 private:
  struct JunctionCell {
    int cx, cy;
    bool touches_outside;
  };
  struct SeamRef {
    int seam, side, index;
  };

  void march_squares();
  void link_graph();
  void trace_chains();
  void domain_loop();
  void region_curve(const Chain& c);
  void match_seam(int s);
  void merge_close_nodes();
  void drop_degenerate_curves();
  void compact_nodes();
  void boundary_pieces();
  void add_piece(int start, int num, int from, int to);
  int piece_region(int first_edge, int num) const;
  void seam_twins();
  void count();
  int nearest_boundary_vertex(const Vec2& p) const;
  int boundary_node(int pos);
  int junction_node(int j);
  Vec2 junction_centre(int j) const {
    return image_.pixel_center(junction_cells_[j].cx, junction_cells_[j].cy) +
           Vec2(0.5, 0.5) * upp_;
  }

  // Pixel edges: horizontal H(x, y) joins pixels (x, y), (x+1, y), x in [-1, W-1], y in [-1, H];
  // vertical V(x, y) joins (x, y), (x, y+1), x in [-1, W], y in [-1, H-1].
  int label_at(int x, int y) const { return regions_.at(x, y); }  // the region of pixel (x, y)
  int hid(int x, int y) const { return (y + 1) * (W_ + 1) + (x + 1); }
  int vid(int x, int y) const { return (W_ + 1) * (H_ + 2) + (y + 1) * (W_ + 2) + (x + 1); }
  int make_point(int eid, int x0, int y0, int x1, int y1) {
    int& p = point_of_edge_[eid];
    if (p < 0) {
      p = static_cast<int>(point_uv_.size());
      Vec2 a = image_.pixel_center(x0, y0), b = image_.pixel_center(x1, y1);
      point_uv_.push_back(0.5 * (a + b));
      point_labels_.push_back({label_at(x0, y0), label_at(x1, y1)});
      point_pixel_uv_.push_back({a, b});
    }
    return p;
  }

  const RegionMap& regions_;
  const ShapeImage& image_;
  const CutMesh& cut_;
  const std::vector<Vec2>& uv_;
  const EdgeCurvesOptions& options_;
  const int W_, H_;
  const double upp_;
  const int nb_;
  EdgeCurvesReport rep_;
  CurveNetwork net_;
  // marching squares
  std::vector<int> point_of_edge_;
  std::vector<Vec2> point_uv_;
  std::vector<std::array<int, 2>> point_labels_;  // labels of the first / second pixel
  std::vector<std::array<Vec2, 2>> point_pixel_uv_;
  // Links are collected first, with junction ids encoded as negative numbers -(j + 1).
  std::vector<std::array<int, 2>> links_;
  std::vector<JunctionCell> junction_cells_;
  int np_ = 0, nj_ = 0;
  std::vector<std::vector<int>> adj_;
  std::vector<Chain> chains_;
  // the exact domain loop
  std::vector<Vec2> poly_;
  bool ccw_ = true;
  std::unique_ptr<PolygonTest> inside_;
  std::vector<std::vector<SeamRef>> vertex_seams_;
  std::vector<std::array<int, 2>> edge_label_;  // per boundary edge: (seam, side), -1 = none
  std::vector<int> edge_face_;                  // per boundary edge: the face it borders
  std::vector<int> boundary_pos_;               // cut vertex -> loop position, -1
  // nodes
  std::map<int, int> node_of_junction_;      // junction cell -> node
  std::map<int, int> node_of_boundary_pos_;  // loop position -> node
  std::set<int> boundary_split_;             // loop positions that are nodes
  size_t first_boundary_curve_ = 0;
};

void CurveExtractor::march_squares() {
  point_of_edge_.assign((W_ + 1) * (H_ + 2) + (W_ + 2) * (H_ + 1), -1);
  for (int cy = -1; cy < H_; ++cy)
    for (int cx = -1; cx < W_; ++cx) {
      const int a[4] = {label_at(cx, cy), label_at(cx + 1, cy), label_at(cx + 1, cy + 1),
                        label_at(cx, cy + 1)};
      if (a[0] == a[1] && a[1] == a[2] && a[2] == a[3]) continue;
      // edge e joins corners e and e+1: bottom, right, top, left
      int pts[4] = {-1, -1, -1, -1};
      if (a[0] != a[1]) pts[0] = make_point(hid(cx, cy), cx, cy, cx + 1, cy);
      if (a[1] != a[2]) pts[1] = make_point(vid(cx + 1, cy), cx + 1, cy, cx + 1, cy + 1);
      if (a[2] != a[3]) pts[2] = make_point(hid(cx, cy + 1), cx, cy + 1, cx + 1, cy + 1);
      if (a[3] != a[0]) pts[3] = make_point(vid(cx, cy), cx, cy, cx, cy + 1);
      std::set<int> labels(a, a + 4);
      if (labels.size() >= 3) {
        int j = static_cast<int>(junction_cells_.size());
        junction_cells_.push_back({cx, cy, labels.count(-1) > 0});
        for (int e = 0; e < 4; ++e)
          if (pts[e] >= 0) links_.push_back({pts[e], -(j + 1)});
        continue;
      }
      int changes = 0;
      for (int e = 0; e < 4; ++e) changes += pts[e] >= 0;
      if (changes == 2) {
        int p = -1, q = -1;
        for (int e = 0; e < 4; ++e)
          if (pts[e] >= 0) (p < 0 ? p : q) = pts[e];
        links_.push_back({p, q});
      } else {  // saddle: a0 == a2 != a1 == a3
        ++rep_.num_saddles;
        int la = a[0], lb = a[1];
        bool a_connects = (lb == -1) || (la != -1 && la < lb);
        if (a_connects) {  // diagonal c0-c2 joined: cut off corners c1 and c3
          links_.push_back({pts[0], pts[1]});
          links_.push_back({pts[2], pts[3]});
        } else {  // diagonal c1-c3 joined: cut off corners c0 and c2
          links_.push_back({pts[3], pts[0]});
          links_.push_back({pts[1], pts[2]});
        }
      }
    }
}

void CurveExtractor::link_graph() {
  np_ = static_cast<int>(point_uv_.size());
  nj_ = static_cast<int>(junction_cells_.size());
  auto gid = [&](int v) { return v >= 0 ? v : np_ + (-v - 1); };
  adj_.assign(np_ + nj_, {});
  for (const auto& l : links_) {
    int u = gid(l[0]), v = gid(l[1]);
    adj_[u].push_back(v);
    adj_[v].push_back(u);
  }
  for (int p = 0; p < np_; ++p)
    if (adj_[p].size() != 2)
      throw ProcessingError("edge_curves: internal error: curve point " + std::to_string(p) +
                            " has " + std::to_string(adj_[p].size()) + " links");
}

// From each junction along each link, then the remaining closed loops.
void CurveExtractor::trace_chains() {
  std::vector<char> used_point(np_, 0);
  for (int j = 0; j < nj_; ++j) {
    int start = np_ + j;
    for (int first : adj_[start]) {
      if (first < np_ && used_point[first]) continue;
      Chain c;
      c.verts.push_back(start);
      int prev = start, cur = first;
      while (cur < np_) {
        used_point[cur] = 1;
        c.verts.push_back(cur);
        int next = adj_[cur][0] == prev ? adj_[cur][1] : adj_[cur][0];
        if (adj_[cur][0] == prev && adj_[cur][1] == prev) next = prev;  // both links to one node
        prev = cur;
        cur = next;
      }
      c.verts.push_back(cur);
      if (first >= np_) {  // two junctions linked directly: no point in between (cannot happen:
        continue;          // links always touch a point), kept defensive
      }
      chains_.push_back(std::move(c));
    }
  }
  for (int p = 0; p < np_; ++p) {
    if (used_point[p]) continue;
    Chain c;
    c.closed = true;
    int prev = adj_[p][1], cur = p;
    while (true) {
      used_point[cur] = 1;
      c.verts.push_back(cur);
      int next = adj_[cur][0] == prev ? adj_[cur][1] : adj_[cur][0];
      prev = cur;
      cur = next;
      if (cur == p) break;
    }
    c.verts.push_back(p);
    chains_.push_back(std::move(c));
  }
}

// The domain polygon p(dM1), the seam chains, and per boundary edge its (seam, side) and face.
void CurveExtractor::domain_loop() {
  poly_.resize(nb_);
  for (int i = 0; i < nb_; ++i) poly_[i] = uv_[cut_.boundary[i]];
  double signed_area = 0.0;
  for (int i = 0; i < nb_; ++i) signed_area += cross2(poly_[i], poly_[(i + 1) % nb_]);
  ccw_ = signed_area > 0.0;
  inside_ = std::make_unique<PolygonTest>(poly_, image_.uv_min.y(), upp_, H_);

  // Per boundary edge: (seam, side) label and the face it borders.
  std::unordered_map<std::uint64_t, int> face_of_edge;
  for (int f = 0; f < cut_.mesh.num_faces(); ++f)
    for (int e = 0; e < 3; ++e)
      face_of_edge[detail::undirected_edge_key(cut_.mesh.faces[f][e],
                                               cut_.mesh.faces[f][(e + 1) % 3])] = f;
  std::unordered_map<std::uint64_t, SeamRef> seam_edge;
  vertex_seams_.assign(cut_.mesh.positions.size(), {});
  for (int s = 0; s < static_cast<int>(cut_.seams.size()); ++s)
    for (int k = 0; k < 2; ++k) {
      const auto& chain = cut_.seams[s].sides[k];
      for (int i = 0; i < static_cast<int>(chain.size()); ++i) {
        if (chain[i] < 0 || chain[i] >= static_cast<int>(vertex_seams_.size()))
          throw InvalidInput("edge_curves: seam " + std::to_string(s) + " side " +
                             std::to_string(k) + " has invalid cut vertex " +
                             std::to_string(chain[i]));
        vertex_seams_[chain[i]].push_back({s, k, i});
        if (i + 1 < static_cast<int>(chain.size()))
          seam_edge[detail::undirected_edge_key(chain[i], chain[i + 1])] = {s, k, i};
      }
    }
  edge_label_.assign(nb_, {-1, -1});
  edge_face_.assign(nb_, -1);
  for (int i = 0; i < nb_; ++i) {
    auto key = detail::undirected_edge_key(cut_.boundary[i], cut_.boundary[(i + 1) % nb_]);
    auto it = seam_edge.find(key);
    if (it != seam_edge.end()) edge_label_[i] = {it->second.seam, it->second.side};
    auto fi = face_of_edge.find(key);
    if (fi != face_of_edge.end()) edge_face_[i] = fi->second;
  }
  boundary_pos_.assign(cut_.mesh.positions.size(), -1);
  for (int i = 0; i < nb_; ++i) boundary_pos_[cut_.boundary[i]] = i;
}

int CurveExtractor::nearest_boundary_vertex(const Vec2& p) const {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nb_; ++i) {
    double d = (poly_[i] - p).squaredNorm();
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;  // position in the loop
}

int CurveExtractor::boundary_node(int pos) {
  auto it = node_of_boundary_pos_.find(pos);
  if (it != node_of_boundary_pos_.end()) return it->second;
  int id = static_cast<int>(net_.nodes.size());
  CurveNode node;
  node.kind = NodeKind::Boundary;
  node.cut_vertex = cut_.boundary[pos];
  node.uv = poly_[pos];
  net_.nodes.push_back(node);
  node_of_boundary_pos_[pos] = id;
  return id;
}

int CurveExtractor::junction_node(int j) {
  const JunctionCell& jc = junction_cells_[j];
  Vec2 centre = junction_centre(j);
  if (jc.touches_outside) return boundary_node(nearest_boundary_vertex(centre));
  auto it = node_of_junction_.find(j);
  if (it != node_of_junction_.end()) return it->second;
  int id = static_cast<int>(net_.nodes.size());
  CurveNode node;
  node.kind = NodeKind::Junction;
  node.uv = centre;
  net_.nodes.push_back(node);
  node_of_junction_[j] = id;
  return id;
}

// One traced chain as a region curve (the raster outline, touching -1, is skipped).
void CurveExtractor::region_curve(const Chain& c) {
  int p0 = c.verts[1 % c.verts.size()];
  if (c.closed) p0 = c.verts[0];
  if (p0 >= np_) return;
  const auto& lab = point_labels_[p0];
  if (lab[0] < 0 || lab[1] < 0) return;  // raster outline: replaced by the exact loop
  EdgeCurve curve;
  curve.kind = CurveKind::RegionBoundary;
  std::vector<int> pts;
  for (int v : c.verts)
    if (v < np_) pts.push_back(v);
  if (c.closed) pts.pop_back();
  // left / right from the first point and the direction through it
  {
    Vec2 here = point_uv_[pts[0]];
    Vec2 dir;
    if (c.closed)
      dir = point_uv_[pts[1 % pts.size()]] - point_uv_[pts[pts.size() - 1]];
    else {
      Vec2 prev = c.verts.front() >= np_ ? junction_centre(c.verts.front() - np_)
                                         : point_uv_[c.verts.front()];
      dir = here - prev;
    }
    const Vec2 side0 = point_pixel_uv_[pts[0]][0] - here;
    bool first_left = cross2(dir, side0) > 0.0;
    curve.regions =
        first_left ? std::array<int, 2>{lab[0], lab[1]} : std::array<int, 2>{lab[1], lab[0]};
  }
  for (int p : pts) {
    if (inside_->inside(point_uv_[p]))
      curve.uv.push_back(point_uv_[p]);
    else
      ++rep_.num_dropped_points;
  }
  if (c.closed) {
    if (curve.uv.size() < 3) {
      ++rep_.num_dropped_curves;
      return;
    }
    curve.uv.push_back(curve.uv.front());
    net_.curves.push_back(std::move(curve));
    return;
  }
  curve.from = junction_node(c.verts.front() - np_);
  curve.to = junction_node(c.verts.back() - np_);
  if (curve.from == curve.to && curve.uv.size() < 3) {
    ++rep_.num_dropped_curves;  // both ends on one boundary vertex, nothing enclosed
    return;
  }
  curve.uv.insert(curve.uv.begin(), net_.nodes[curve.from].uv);
  curve.uv.push_back(net_.nodes[curve.to].uv);
  net_.curves.push_back(std::move(curve));
}

// A region curve crossing a seam reaches both sides at nearby but independently snapped
// vertices; move the side-1 end onto the side-0 chain index so both uv copies are one point.
void CurveExtractor::match_seam(int s) {
  const double match_uv = options_.seam_match_px * upp_;
  const Seam& seam = cut_.seams[s];
  std::vector<std::pair<int, int>> ends[2];  // (chain index, node) per side
  for (const auto& [pos, node] : node_of_boundary_pos_)
    for (const SeamRef& r : vertex_seams_[cut_.boundary[pos]])
      if (r.seam == s) ends[r.side].push_back({r.index, node});
  std::set<int> taken1;
  std::set<int> indices0, indices1;
  for (const auto& e : ends[0]) indices0.insert(e.first);
  for (const auto& e : ends[1]) indices1.insert(e.first);
  std::vector<std::tuple<double, int, int>> candidates;  // (dist, end0, end1)
  for (int a = 0; a < static_cast<int>(ends[0].size()); ++a)
    for (int b = 0; b < static_cast<int>(ends[1].size()); ++b) {
      int i = ends[0][a].first, j = ends[1][b].first;
      if (i == j) continue;
      double d = std::min((uv_[seam.sides[0][i]] - uv_[seam.sides[0][j]]).norm(),
                          (uv_[seam.sides[1][i]] - uv_[seam.sides[1][j]]).norm());
      if (d <= match_uv) candidates.emplace_back(d, a, b);
    }
  std::sort(candidates.begin(), candidates.end());
  std::set<int> done0;
  for (const auto& [d, a, b] : candidates) {
    (void)d;
    if (done0.count(a) || taken1.count(b)) continue;
    int i = ends[0][a].first, j = ends[1][b].first;
    if (indices0.count(j) || indices1.count(i) || boundary_pos_[seam.sides[1][i]] < 0) continue;
    // the side-1 node at index j becomes the side-1 copy at index i (if j's copy on side 1
    // is already needed as the twin of a side-0 node at j, skip: nothing to merge)
    done0.insert(a);
    taken1.insert(b);
    int old_node = ends[1][b].second;
    int new_node = boundary_node(boundary_pos_[seam.sides[1][i]]);
    if (new_node == old_node) continue;
    for (EdgeCurve& c : net_.curves) {
      if (c.kind != CurveKind::RegionBoundary) continue;
      if (c.from == old_node) {
        c.from = new_node;
        c.uv.front() = net_.nodes[new_node].uv;
      }
      if (c.to == old_node) {
        c.to = new_node;
        c.uv.back() = net_.nodes[new_node].uv;
      }
    }
  }
}

// Nodes joined by a very short region curve (two junction cells next to each other where four
// regions meet, a junction one pixel from the boundary) become one node: such curves would
// only give the base mesh a tiny edge. A merged set keeps at most one boundary node, which
// then decides the position; otherwise the junctions' mean is used.
void CurveExtractor::merge_close_nodes() {
  const double limit = options_.merge_nodes_px * upp_;
  std::vector<int> parent(net_.nodes.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::function<int(int)> find = [&](int a) {
    return parent[a] == a ? a : parent[a] = find(parent[a]);
  };
  std::vector<int> num_boundary(net_.nodes.size(), 0);
  for (size_t i = 0; i < net_.nodes.size(); ++i)
    num_boundary[i] = net_.nodes[i].kind == NodeKind::Boundary;
  std::vector<std::pair<double, int>> short_curves;
  for (int i = 0; i < static_cast<int>(net_.curves.size()); ++i) {
    const EdgeCurve& c = net_.curves[i];
    if (c.from < 0 || c.from == c.to) continue;
    double l = 0.0;
    for (size_t k = 0; k + 1 < c.uv.size(); ++k) l += (c.uv[k + 1] - c.uv[k]).norm();
    if (l < limit) short_curves.emplace_back(l, i);
  }
  std::sort(short_curves.begin(), short_curves.end());
  std::vector<char> collapsed(net_.curves.size(), 0);
  for (const auto& [l, i] : short_curves) {
    int a = find(net_.curves[i].from), b = find(net_.curves[i].to);
    if (a == b || num_boundary[a] + num_boundary[b] > 1) continue;
    if (num_boundary[b] > num_boundary[a]) std::swap(a, b);  // the boundary node survives
    parent[b] = a;
    num_boundary[a] += num_boundary[b];
    collapsed[i] = 1;
    ++rep_.num_merged_nodes;
  }
  if (rep_.num_merged_nodes > 0) {
    std::vector<Vec2> sum(net_.nodes.size(), Vec2::Zero());
    std::vector<int> count(net_.nodes.size(), 0);
    for (size_t i = 0; i < net_.nodes.size(); ++i) {
      int r = find(static_cast<int>(i));
      sum[r] += net_.nodes[i].uv;
      ++count[r];
    }
    for (size_t i = 0; i < net_.nodes.size(); ++i)
      if (find(static_cast<int>(i)) == static_cast<int>(i) &&
          net_.nodes[i].kind == NodeKind::Junction)
        net_.nodes[i].uv = sum[i] / count[i];
    std::vector<EdgeCurve> kept;
    for (size_t i = 0; i < net_.curves.size(); ++i) {
      if (collapsed[i]) continue;
      EdgeCurve& c = net_.curves[i];
      if (c.from >= 0) {
        c.from = find(c.from);
        c.to = find(c.to);
        c.uv.front() = net_.nodes[c.from].uv;
        c.uv.back() = net_.nodes[c.to].uv;
      }
      kept.push_back(std::move(c));
    }
    net_.curves = std::move(kept);
  }
}

void CurveExtractor::drop_degenerate_curves() {
  std::vector<EdgeCurve> kept;
  for (EdgeCurve& c : net_.curves) {
    if (c.from >= 0 && c.from == c.to && c.uv.size() < 5) {  // 2 nodes + < 3 interior points
      ++rep_.num_dropped_curves;
      continue;
    }
    kept.push_back(std::move(c));
  }
  net_.curves = std::move(kept);
}

// Nodes no curve uses go; the boundary nodes are the first loop split points.
void CurveExtractor::compact_nodes() {
  std::vector<char> used(net_.nodes.size(), 0);
  for (const EdgeCurve& c : net_.curves) {
    if (c.from >= 0) used[c.from] = 1;
    if (c.to >= 0) used[c.to] = 1;
  }
  std::vector<CurveNode> nodes;
  std::vector<int> remap(net_.nodes.size(), -1);
  for (size_t i = 0; i < net_.nodes.size(); ++i)
    if (used[i]) {
      remap[i] = static_cast<int>(nodes.size());
      nodes.push_back(net_.nodes[i]);
    }
  net_.nodes = std::move(nodes);
  for (EdgeCurve& c : net_.curves) {
    if (c.from >= 0) c.from = remap[c.from];
    if (c.to >= 0) c.to = remap[c.to];
  }
  node_of_boundary_pos_.clear();
  for (int i = 0; i < static_cast<int>(net_.nodes.size()); ++i)
    if (net_.nodes[i].kind == NodeKind::Boundary) {
      int pos = boundary_pos_[net_.nodes[i].cut_vertex];
      node_of_boundary_pos_[pos] = i;
      boundary_split_.insert(pos);
    }
}

// The exact loop split at: boundary nodes, their seam twins, and every change of (seam, side).
void CurveExtractor::boundary_pieces() {
  for (int i = 0; i < nb_; ++i)
    if (edge_label_[i] != edge_label_[(i + nb_ - 1) % nb_]) boundary_split_.insert(i);
  {
    std::vector<int> todo(boundary_split_.begin(), boundary_split_.end());
    while (!todo.empty()) {
      int pos = todo.back();
      todo.pop_back();
      for (const SeamRef& r : vertex_seams_[cut_.boundary[pos]]) {
        int other = cut_.seams[r.seam].sides[1 - r.side][r.index];
        int opos = boundary_pos_[other];
        if (opos >= 0 && boundary_split_.insert(opos).second) todo.push_back(opos);
      }
    }
  }
  for (int pos : boundary_split_) boundary_node(pos);
  for (auto& [pos, node] : node_of_boundary_pos_) {
    for (const SeamRef& r : vertex_seams_[cut_.boundary[pos]]) {
      int other = cut_.seams[r.seam].sides[1 - r.side][r.index];
      int opos = boundary_pos_[other];
      if (opos >= 0 && node_of_boundary_pos_.count(opos)) {
        net_.nodes[node].twin = node_of_boundary_pos_.at(opos);
        break;
      }
    }
  }
  first_boundary_curve_ = net_.curves.size();
  if (boundary_split_.empty()) {
    add_piece(0, nb_, -1, -1);
  } else {
    std::vector<int> splits(boundary_split_.begin(), boundary_split_.end());
    for (size_t k = 0; k < splits.size(); ++k) {
      int a = splits[k], b = splits[(k + 1) % splits.size()];
      int num = (b - a + nb_) % nb_;
      if (num == 0) num = nb_;  // a single split point: the whole loop
      add_piece(a, num, node_of_boundary_pos_.at(a), node_of_boundary_pos_.at(b));
    }
  }
}

// The region of a loop piece: a vote over its edges' faces.
int CurveExtractor::piece_region(int first_edge, int num) const {
  std::map<int, int> votes;
  for (int k = 0; k < num; ++k) {
    int f = edge_face_[(first_edge + k) % nb_];
    if (f >= 0 && f < static_cast<int>(regions_.face_region.size()))
      ++votes[regions_.face_region[f]];
  }
  int best = -1, bc = 0;
  for (const auto& [r, c] : votes)
    if (c > bc) {
      bc = c;
      best = r;
    }
  return best;
}

void CurveExtractor::add_piece(int start, int num, int from, int to) {
  EdgeCurve c;
  int s = edge_label_[start][0];
  c.kind = s < 0 ? CurveKind::DomainBoundary : CurveKind::Seam;
  c.seam = s;
  c.seam_side = edge_label_[start][1];
  for (int k = 0; k <= num; ++k) {
    int v = cut_.boundary[(start + k) % nb_];
    c.cut_vertices.push_back(v);
    c.uv.push_back(uv_[v]);
  }
  c.from = from;
  c.to = to;
  int r = piece_region(start, num);
  c.regions = ccw_ ? std::array<int, 2>{r, -1} : std::array<int, 2>{-1, r};
  net_.curves.push_back(std::move(c));
}

// Seam twins: the pieces over the same chain interval on the two sides.
void CurveExtractor::seam_twins() {
  std::map<std::tuple<int, int, int, int>, int> by_interval;  // (seam, side, lo, hi)
  auto interval = [&](const EdgeCurve& c, int* lo, int* hi) {
    int ia = -1, ib = -1;
    for (const SeamRef& r : vertex_seams_[c.cut_vertices.front()])
      if (r.seam == c.seam && r.side == c.seam_side) ia = r.index;
    for (const SeamRef& r : vertex_seams_[c.cut_vertices.back()])
      if (r.seam == c.seam && r.side == c.seam_side) ib = r.index;
    *lo = std::min(ia, ib);
    *hi = std::max(ia, ib);
  };
  for (size_t i = first_boundary_curve_; i < net_.curves.size(); ++i) {
    const EdgeCurve& c = net_.curves[i];
    if (c.kind != CurveKind::Seam) continue;
    int lo, hi;
    interval(c, &lo, &hi);
    by_interval[{c.seam, c.seam_side, lo, hi}] = static_cast<int>(i);
  }
  for (size_t i = first_boundary_curve_; i < net_.curves.size(); ++i) {
    EdgeCurve& c = net_.curves[i];
    if (c.kind != CurveKind::Seam) continue;
    int lo, hi;
    interval(c, &lo, &hi);
    auto it = by_interval.find({c.seam, 1 - c.seam_side, lo, hi});
    if (it != by_interval.end())
      c.twin = it->second;
    else
      rep_.warnings.push_back(coded_warning(
          "curves.seam-no-twin",
          "edge_curves: seam " + std::to_string(c.seam) + " side " + std::to_string(c.seam_side) +
              " piece [" + std::to_string(lo) + ", " + std::to_string(hi) +
              "] has no twin: the base may not close along the cut there",
          "Try another --image-size"));
  }
}

void CurveExtractor::count() {
  rep_.num_nodes = static_cast<int>(net_.nodes.size());
  for (const CurveNode& n : net_.nodes)
    (n.kind == NodeKind::Junction ? rep_.num_junctions : rep_.num_boundary_nodes)++;
  for (const EdgeCurve& c : net_.curves) {
    if (c.kind == CurveKind::RegionBoundary) {
      ++rep_.num_region_curves;
      if (c.from < 0) ++rep_.num_closed_curves;
    } else if (c.kind == CurveKind::DomainBoundary) {
      ++rep_.num_boundary_curves;
    } else {
      ++rep_.num_seam_curves;
    }
  }
  if (rep_.num_dropped_points > 0)
    rep_.warnings.push_back(coded_warning(
        "curves.points-dropped",
        "edge_curves: " + std::to_string(rep_.num_dropped_points) +
            " curve points outside the uv domain dropped: region borders there are straightened",
        "Usually harmless; a larger --image-size keeps more of them"));
}

}  // namespace

CurveNetwork extract_edge_curves(const RegionMap& regions, const ShapeImage& image,
                                 const CutMesh& cut, const std::vector<Vec2>& uv,
                                 const EdgeCurvesOptions& options, EdgeCurvesReport* report) {
  Timer timer;
  options.validate();
  const int W = image.width, H = image.height;
  if (regions.width != W || regions.height != H ||
      regions.label.size() != static_cast<size_t>(W) * static_cast<size_t>(H))
    throw InvalidInput("edge_curves: region map is " + std::to_string(regions.width) + "x" +
                       std::to_string(regions.height) + " but the shape image is " +
                       std::to_string(W) + "x" + std::to_string(H));
  if (uv.size() != cut.mesh.positions.size())
    throw InvalidInput("edge_curves: " + std::to_string(uv.size()) + " uv for " +
                       std::to_string(cut.mesh.positions.size()) + " cut-mesh vertices");
  const int nb = static_cast<int>(cut.boundary.size());
  if (nb < 3)
    throw InvalidInput("edge_curves: the cut mesh boundary loop has " + std::to_string(nb) +
                       " vertices (a disk needs >= 3)");
  EdgeCurvesReport rep;
  CurveNetwork net = CurveExtractor(regions, image, cut, uv, options).run(rep);
  rep.seconds = timer.seconds();
  if (report) *report = rep;
  progress("edge_curves", rep.brief());
  return net;
}

}  // namespace semireg::domain
