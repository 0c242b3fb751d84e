// Paper §3.4: Douglas-Peucker in 3D with seam consistency and conflict refinement in uv.
#include "semireg/domain/decompose/simplify_curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

#include "core/helpers.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"

namespace semireg::domain {
using detail::cross2;
using detail::point_segment_distance;

void SimplifyCurvesOptions::validate() const {
  if (!(epsilon_percent > 0.0) || !std::isfinite(epsilon_percent)) {
    std::ostringstream s;
    s << "simplify_curves: epsilon_percent = " << epsilon_percent << " must be > 0 and finite";
    throw InvalidOptions(s.str());
  }
  if (max_refinements < 0)
    throw InvalidOptions("simplify_curves: max_refinements = " + std::to_string(max_refinements) +
                         " must be >= 0");
}

std::string SimplifyCurvesReport::brief() const {
  std::ostringstream s;
  s << num_curves << " curves, " << points_before << " -> " << points_after << " points, "
    << num_segments << " segments, " << num_conflict_refinements << " conflict refinements";
  if (num_rerouted_ends + num_collapsed_loops > 0)
    s << " (" << num_rerouted_ends << " rerouted curve ends, " << num_collapsed_loops
      << " collapsed loops)";
  s << ", max 3D error " << max_error;
  return s.str();
}

namespace {

// Orientation of r relative to the line p->q, with values below a relative tolerance snapped
// to zero (collinear).
int orient(const Vec2& p, const Vec2& q, const Vec2& r) {
  double c = cross2(q - p, r - p);
  double scale = (q - p).norm() * (r - p).norm();
  if (std::abs(c) <= 1e-12 * scale) return 0;
  return c > 0 ? 1 : -1;
}

bool on_segment_collinear(const Vec2& p, const Vec2& q, const Vec2& r) {
  // r collinear with p,q: does it lie within the closed segment?
  return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
         std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
}

// Do segments (p,q) and (r,t) conflict? ip.. are vertex ids; shared ids are allowed to touch.
bool segments_conflict(const Vec2& p, const Vec2& q, int ip, int iq, const Vec2& r, const Vec2& t,
                       int ir, int it) {
  bool sp = (ip == ir || ip == it), sq = (iq == ir || iq == it);
  if (sp && sq) return true;  // the same edge twice: a region with two corners would vanish
  if (sp || sq) {
    // One shared endpoint: conflict only if they overlap along a common direction.
    const Vec2& s = sp ? p : q;
    const Vec2& a = sp ? q : p;
    const Vec2& b = (sp ? ip : iq) == ir ? t : r;
    if (orient(s, a, b) != 0) return false;
    return (a - s).dot(b - s) > 0.0;
  }
  int o1 = orient(p, q, r), o2 = orient(p, q, t), o3 = orient(r, t, p), o4 = orient(r, t, q);
  if (o1 == 0 && o2 == 0) {
    return on_segment_collinear(p, q, r) || on_segment_collinear(p, q, t) ||
           on_segment_collinear(r, t, p) || on_segment_collinear(r, t, q);
  }
  if (o1 * o2 > 0 || o3 * o4 > 0) return false;
  if (o1 == 0 && !on_segment_collinear(p, q, r)) return false;
  if (o2 == 0 && !on_segment_collinear(p, q, t)) return false;
  if (o3 == 0 && !on_segment_collinear(r, t, p)) return false;
  if (o4 == 0 && !on_segment_collinear(r, t, q)) return false;
  return true;
}

// One simplification unit: a chain of 3D points simplified once, seen in uv by one curve
// (region / domain boundary) or by the two sides of a seam.
struct Side {
  std::vector<Vec2> uv;  // per unit point (valid where covered)
  std::vector<int> key;  // per unit point: vertex key (see Builder::vertex_for), -2 = not covered
  std::vector<int> id;   // per unit point: global vertex id, -1 = not yet assigned
};

struct Unit {
  std::vector<Vec3> pos;
  std::vector<char> fixed;
  std::vector<char> keep;
  std::vector<char> dropped;  // points a rerouted end skips: never kept again (see reroute_end)
  std::vector<Side> sides;    // 1 or 2
  bool closed = false;
  bool region = false;  // a traced region curve (its points approximate the curve in uv)
  std::vector<int>
      input_id;  // per point: the input vertex (seam / domain-boundary units), else empty
};

struct Seg {
  int unit, a, b;
  bool alive = true;
};

class Grid {
 public:
  Grid(const Vec2& lo, const Vec2& hi, int n) : lo_(lo), n_(n), cells_(static_cast<size_t>(n) * n) {
    Vec2 ext = (hi - lo).cwiseMax(Vec2(1e-12, 1e-12));
    inv_ = Vec2(n / ext.x(), n / ext.y());
  }
  template <class F>
  void for_cells(const Vec2& a, const Vec2& b, F&& f) {
    int x0 = cx(std::min(a.x(), b.x())), x1 = cx(std::max(a.x(), b.x()));
    int y0 = cy(std::min(a.y(), b.y())), y1 = cy(std::max(a.y(), b.y()));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) f(cells_[static_cast<size_t>(y) * n_ + x]);
  }
  using Cell = std::vector<std::pair<int, int>>;  // (segment, side)

 private:
  int cx(double x) const {
    return std::clamp(static_cast<int>((x - lo_.x()) * inv_.x()), 0, n_ - 1);
  }
  int cy(double y) const {
    return std::clamp(static_cast<int>((y - lo_.y()) * inv_.y()), 0, n_ - 1);
  }
  Vec2 lo_, inv_;
  int n_;
  std::vector<Cell> cells_;
};

class Builder {
 public:
  Builder(std::vector<Unit>& units, SimplifiedNetwork& net, Grid& grid, int max_refinements)
      : units_(units), net_(net), grid_(grid), max_refinements_(max_refinements) {}

  int num_refinements() const { return refinements_; }
  int num_rerouted_ends() const { return rerouted_; }
  int num_collapsed_loops() const { return collapsed_; }
  const std::vector<Seg>& segs() const { return segs_; }

  // Global vertex id of point i on side s of unit u (created on first use).
  int vertex(int u, int s, int i) {
    // A closed curve's last point is its first.
    if (units_[u].closed && i + 1 == static_cast<int>(units_[u].pos.size())) i = 0;
    Side& side = units_[u].sides[s];
    if (side.id[i] >= 0) return side.id[i];
    int key = side.key[i];
    int id;
    if (key >= 0) {
      auto it = by_key_.find(key);
      if (it != by_key_.end()) {
        id = it->second;
      } else {
        id = new_vertex(u, s, i);
        by_key_.emplace(key, id);
      }
    } else {
      id = new_vertex(u, s, i);
    }
    side.id[i] = id;
    return id;
  }

  // Douglas-Peucker in 3D between consecutive fixed points of unit u.
  void initial(int u, double eps) {
    Unit& un = units_[u];
    int n = static_cast<int>(un.pos.size());
    un.keep.assign(n, 0);
    un.dropped.assign(n, 0);
    for (int i = 0; i < n; ++i) un.keep[i] = un.fixed[i];
    if (un.closed) {
      // A closed curve without junction: keep >= 3 distinct vertices.
      if (n < 4)
        throw ProcessingError("simplify_curves: a closed curve has only " + std::to_string(n - 1) +
                              " distinct points; a region needs at least 3 corners");
      int k = 1;
      double best = -1;
      for (int i = 1; i < n - 1; ++i) {
        double d = (un.pos[i] - un.pos[0]).norm();
        if (d > best) best = d, k = i;
      }
      un.keep[k] = 1;
      int m = farthest(un, k, n - 1);
      if (m < 0) m = farthest(un, 0, k);
      if (m < 0) throw ProcessingError("simplify_curves: cannot keep 3 corners on a closed curve");
      un.keep[m] = 1;
    }
    std::vector<std::pair<int, int>> stack;
    int prev = 0;
    for (int i = 1; i < n; ++i)
      if (un.keep[i]) stack.emplace_back(prev, i), prev = i;
    while (!stack.empty()) {
      auto [a, b] = stack.back();
      stack.pop_back();
      if (b <= a + 1) continue;
      int k = farthest(un, a, b);
      double d = point_segment_distance(un.pos[k], un.pos[a], un.pos[b]);
      if (d > eps) {
        un.keep[k] = 1;
        stack.emplace_back(a, k);
        stack.emplace_back(k, b);
      }
    }
  }

  // Add unit u's segments one by one, refining on conflicts.
  void resolve(int u) {
    Unit& un = units_[u];
    std::vector<int> work;
    int n = static_cast<int>(un.pos.size());
    int prev = 0;
    for (int i = 1; i < n; ++i)
      if (un.keep[i]) {
        work.push_back(add_seg(u, prev, i));
        prev = i;
      }
    std::reverse(work.begin(), work.end());
    while (!work.empty()) {
      int sid = work.back();
      work.pop_back();
      if (!segs_[sid].alive) continue;
      std::vector<int> conflicts = find_conflicts(sid);
      if (conflicts.empty()) {
        insert(sid);
        continue;
      }
      // An inserted shortcut that crosses this segment's own chain (the curve between its ends)
      // is the one to refine: refining this segment cannot clear it, it only walked down the
      // chain one point per step until a single input edge was left (fandisk at epsilon 6 %:
      // 21 refinements, 17 of them such walks; the network had more points than at 3 %).
      bool culprit = false;
      for (int c : conflicts)
        if (c != sid && segs_[c].alive && splittable(c) && chord_crosses_chain(c, sid)) {
          split(c, work, sid);
          culprit = true;
        }
      if (culprit) {
        work.push_back(sid);
        continue;
      }
      if (splittable(sid)) {
        split(sid, work);
        continue;
      }
      bool any = false;
      for (int c : conflicts)
        if (segs_[c].alive && splittable(c)) {
          split(c, work);
          any = true;
        }
      if (!any && reroute_any_end(sid, conflicts, work)) any = true;
      if (!any) {
        const Seg& s = segs_[sid];
        const Vec2& p = units_[s.unit].sides[0].uv[s.a];
        std::ostringstream msg;
        msg << "simplify_curves: two edge-curve segments cross in uv near (" << p.x() << ", "
            << p.y() << ") and neither can be refined";
        throw ProcessingError(msg.str());
      }
      work.push_back(sid);
    }
  }

 private:
  int new_vertex(int u, int s, int i) {
    SimplifiedVertex v;
    v.uv = units_[u].sides[s].uv[i];
    v.position = units_[u].pos[i];
    v.cut_vertex = -1;
    int key = units_[u].sides[s].key[i];
    if (key >= 0 && (key & 1) == 0) v.cut_vertex = key >> 1;
    net_.vertices.push_back(v);
    return static_cast<int>(net_.vertices.size()) - 1;
  }

  int farthest(const Unit& un, int a, int b) const {
    int k = -1;
    double best = -1.0;
    for (int i = a + 1; i < b; ++i) {
      double d = point_segment_distance(un.pos[i], un.pos[a], un.pos[b]);
      if (d > best) best = d, k = i;
    }
    return k;
  }

  bool splittable(int sid) const {
    const Seg& s = segs_[sid];
    const auto& dropped = units_[s.unit].dropped;
    for (int i = s.a + 1; i < s.b; ++i)
      if (!dropped[i]) return true;
    return false;
  }

  // The first of `sid` and its conflicts that is a region curve's segment at one of its end
  // nodes, rerouted (see reroute_end); else the first such curve that leaves its node and comes
  // back to it, collapsed (see collapse_loop).
  bool reroute_any_end(int sid, const std::vector<int>& conflicts, std::vector<int>& work) {
    std::vector<int> cand{sid};
    cand.insert(cand.end(), conflicts.begin(), conflicts.end());
    for (int pass = 0; pass < 2; ++pass)
      for (int t : cand) {
        if (!segs_[t].alive) continue;
        const Seg s = segs_[t];
        const Unit& un = units_[s.unit];
        if (!un.region || un.closed) continue;
        const int last = static_cast<int>(un.pos.size()) - 1;
        if (pass == 0 && s.a == 0 && reroute_end(s.unit, 0, work)) return true;
        if (pass == 0 && s.b == last && reroute_end(s.unit, last, work)) return true;
        if (pass == 1 && collapse_loop(s.unit)) return true;
      }
    return false;
  }

  // A region curve from a node back to the same node whose crossing no reroute clears: the
  // region it encloses was squeezed into a needle when its two ends went to one boundary vertex
  // (several pixels away on a coarse mesh), so no base face can hold it. The curve keeps only
  // its node (the triangulation skips the zero-length segment) and the region joins its
  // neighbour.
  bool collapse_loop(int u) {
    Unit& un = units_[u];
    const int last = static_cast<int>(un.pos.size()) - 1;
    if (peek_vertex(u, 0, 0) != peek_vertex(u, 0, last) || ++refinements_ > max_refinements_)
      return false;
    for (Seg& g : segs_)
      if (g.unit == u) g.alive = false;
    for (int i = 1; i < last; ++i) un.dropped[i] = 1, un.keep[i] = 0;
    ++collapsed_;
    return true;
  }

  // A region curve's end node is placed after the curve was traced: a junction touching the
  // domain boundary goes to the nearest M1 boundary vertex (on a coarse mesh many pixels away in
  // uv), and merged nodes move. The straight jump from the traced points to the node can then
  // cross the curves that meet the node nearby, and a crossing of two input segments cannot be
  // refined away. The traced points between the node and the far side of that tangle carry no
  // position the jump has not already discarded: drop them, and go from the node straight to the
  // nearest later point whose chord crosses no inserted segment and not the rest of its own
  // chain. Dropped points are never kept again, so each reroute moves on and this terminates.
  bool reroute_end(int u, int e, std::vector<int>& work) {
    Unit& un = units_[u];
    const int dir = e == 0 ? 1 : -1;
    int f = e + dir;  // the other fixed end of this span
    while (!un.fixed[f]) f += dir;
    const int lo = std::min(e, f), hi = std::max(e, f);
    std::vector<int> killed;  // this unit's segments in the span (inserted or waiting)
    for (size_t i = 0; i < segs_.size(); ++i)
      if (segs_[i].alive && segs_[i].unit == u && segs_[i].a >= lo && segs_[i].b <= hi) {
        segs_[i].alive = false;
        killed.push_back(static_cast<int>(i));
      }
    const int rest = add_seg(u, lo, hi);  // dead: only names the chain for chord_crosses_chain
    segs_[rest].alive = false;
    // The tangle is local (a node moved by some pixels): look that far along the curve only,
    // which also keeps a reroute's cost independent of the curve's length.
    // The new chord ends beyond the point the end goes to now (a reroute always drops a kept
    // point, so the same end cannot be rerouted to the same place forever).
    constexpr int kMaxReach = 64;
    int cur = e + dir;
    while (!un.keep[cur]) cur += dir;
    int k = -1;
    for (int c = cur + dir; c != f + dir && k < 0 && std::abs(c - e) <= kMaxReach; c += dir) {
      if (un.dropped[c]) continue;
      const Seg chord{u, std::min(e, c), std::max(e, c)};
      if (count_conflicts(u, chord.a, chord.b) != 0) continue;
      segs_[rest].a = dir > 0 ? c : lo;  // the chain beyond c
      segs_[rest].b = dir > 0 ? hi : c;
      if (segs_[rest].b > segs_[rest].a && chord_crosses_chain(chord, rest)) continue;
      k = c;
    }
    if (k < 0 || ++refinements_ > max_refinements_) {
      for (int i : killed) segs_[i].alive = true;
      return false;
    }
    ++rerouted_;
    for (int i = e + dir; i != k; i += dir) un.dropped[i] = 1, un.keep[i] = 0;
    un.keep[k] = 1;
    int prev = lo;
    for (int i = lo + 1; i <= hi; ++i)
      if (un.keep[i]) work.push_back(add_seg(u, prev, i)), prev = i;
    return true;
  }

  int add_seg(int u, int a, int b) {
    segs_.push_back({u, a, b, true});
    return static_cast<int>(segs_.size()) - 1;
  }

  // The point at which a conflicting segment is refined. Douglas-Peucker's next point (the
  // farthest in 3D) need not resolve a crossing in uv, where the parameterization's distortion
  // separates the two metrics. Among the chain's points (all of them, or an even sample of
  // kMaxCandidates plus the farthest), take the one whose two halves cross the fewest inserted
  // segments and, when `avoid` >= 0 (a segment whose own chain this one crosses), that chain;
  // ties go to the larger 3D distance from the chord, so when the Douglas-Peucker point resolves
  // the crossing it is the one chosen.
  int refinement_point(const Seg& s, int avoid) {
    constexpr int kMaxCandidates = 48;
    const Unit& un = units_[s.unit];
    const int inner = s.b - s.a - 1;
    std::vector<int> cand;
    if (inner <= kMaxCandidates) {
      for (int i = s.a + 1; i < s.b; ++i) cand.push_back(i);
    } else {
      for (int j = 0; j < kMaxCandidates; ++j)
        cand.push_back(
            s.a + 1 +
            static_cast<int>((static_cast<long long>(j) * (inner - 1)) / (kMaxCandidates - 1)));
      cand.push_back(farthest(un, s.a, s.b));
    }
    int best = -1, best_conf = 0;
    double best_d = -1.0;
    for (int k : cand) {
      if (un.dropped[k]) continue;
      const double d = point_segment_distance(un.pos[k], un.pos[s.a], un.pos[s.b]);
      // A conflict count cannot beat 0; skip the count when it cannot win.
      if (best >= 0 && best_conf == 0 && d <= best_d) continue;
      int conf = count_conflicts(s.unit, s.a, k) + count_conflicts(s.unit, k, s.b);
      if (avoid >= 0)
        conf += chord_crosses_chain(Seg{s.unit, s.a, k}, avoid) +
                chord_crosses_chain(Seg{s.unit, k, s.b}, avoid);
      if (best < 0 || conf < best_conf || (conf == best_conf && d > best_d))
        best = k, best_conf = conf, best_d = d;
    }
    for (int i = s.a + 1; i < s.b && best < 0; ++i)  // the sample met only dropped points
      if (!un.dropped[i]) best = i;
    return best;
  }

  // Vertex id of point i on side s of unit u without creating it (a fresh point gets an id no
  // other point has): only for the shared-endpoint test of a candidate segment.
  int peek_vertex(int u, int s, int i) const {
    if (units_[u].closed && i + 1 == static_cast<int>(units_[u].pos.size())) i = 0;
    const Side& side = units_[u].sides[s];
    if (side.id[i] >= 0) return side.id[i];
    if (side.key[i] >= 0) {
      auto it = by_key_.find(side.key[i]);
      if (it != by_key_.end()) return it->second;
      return -3 - side.key[i];  // distinct from every real id and from fresh points
    }
    return -(1 << 30) - i;  // a fresh point of this unit (candidates are compared within one unit)
  }

  // Does segment t's chord (in uv, on either side) conflict with an edge of segment s's chain?
  bool chord_crosses_chain(int tid, int sid) const { return chord_crosses_chain(segs_[tid], sid); }
  bool chord_crosses_chain(const Seg& t, int sid) const {
    const Seg& s = segs_[sid];
    const Unit& tu = units_[t.unit];
    const Unit& su = units_[s.unit];
    for (int tside = 0; tside < static_cast<int>(tu.sides.size()); ++tside) {
      const Vec2& p = tu.sides[tside].uv[t.a];
      const Vec2& q = tu.sides[tside].uv[t.b];
      const int ip = peek_vertex(t.unit, tside, t.a), iq = peek_vertex(t.unit, tside, t.b);
      const Vec2 lo = p.cwiseMin(q), hi = p.cwiseMax(q);
      for (int side = 0; side < static_cast<int>(su.sides.size()); ++side) {
        const Side& ss = su.sides[side];
        for (int i = s.a; i < s.b; ++i) {
          const Vec2& r = ss.uv[i];
          const Vec2& w = ss.uv[i + 1];
          if (std::max(r.x(), w.x()) < lo.x() || std::min(r.x(), w.x()) > hi.x() ||
              std::max(r.y(), w.y()) < lo.y() || std::min(r.y(), w.y()) > hi.y())
            continue;
          if (segments_conflict(p, q, ip, iq, r, w, peek_vertex(s.unit, side, i),
                                peek_vertex(s.unit, side, i + 1)))
            return true;
        }
      }
    }
    return false;
  }

  // Number of inserted segments that the candidate segment (u, a, b) would conflict with.
  int count_conflicts(int u, int a, int b) {
    const Unit& un = units_[u];
    std::vector<int> hits;
    const int nsides = static_cast<int>(un.sides.size());
    for (int side = 0; side < nsides; ++side) {
      const Vec2 p = un.sides[side].uv[a], q = un.sides[side].uv[b];
      const int ip = peek_vertex(u, side, a), iq = peek_vertex(u, side, b);
      grid_.for_cells(p, q, [&](Grid::Cell& c) {
        for (auto [tid, tside] : c) {
          if (!segs_[tid].alive) continue;
          const Seg& t = segs_[tid];
          const Side& ts = units_[t.unit].sides[tside];
          const int ir = peek_vertex(t.unit, tside, t.a), it = peek_vertex(t.unit, tside, t.b);
          if (segments_conflict(p, q, ip, iq, ts.uv[t.a], ts.uv[t.b], ir, it)) hits.push_back(tid);
        }
      });
    }
    std::sort(hits.begin(), hits.end());
    return static_cast<int>(std::unique(hits.begin(), hits.end()) - hits.begin());
  }

  void split(int sid, std::vector<int>& work, int avoid = -1) {
    if (++refinements_ > max_refinements_)
      throw ProcessingError("simplify_curves: more than " + std::to_string(max_refinements_) +
                            " conflict refinements; the curve network is too tangled");
    Seg s = segs_[sid];
    segs_[sid].alive = false;
    Unit& un = units_[s.unit];
    const int k = refinement_point(s, avoid);
    un.keep[k] = 1;
    int s2 = add_seg(s.unit, k, s.b);
    int s1 = add_seg(s.unit, s.a, k);
    work.push_back(s2);
    work.push_back(s1);
  }

  // 3D identity of a segment whose ends are input vertices (seam / domain-boundary units):
  // the unordered input-vertex pair, or 0 when it has none. Two such segments with the same
  // pair would be one 3D edge after stitching (e.g. two seams between the same two nodes of a
  // genus > 0 cut graph, or a closed seam simplified to root-X-root), although far apart in uv.
  std::uint64_t key3d(const Seg& s) const {
    const Unit& un = units_[s.unit];
    if (un.input_id.empty()) return 0;
    const int a = un.input_id[s.a], b = un.input_id[s.b];
    if (a < 0 || b < 0) return 0;
    const auto lo = static_cast<std::uint64_t>(std::min(a, b)),
               hi = static_cast<std::uint64_t>(std::max(a, b));
    return ((lo << 32) | hi) + 1;
  }

  void insert(int sid) {
    const Seg& s = segs_[sid];
    Unit& un = units_[s.unit];
    if (const std::uint64_t k = key3d(s)) by_edge3d_[k].push_back(sid);
    for (int side = 0; side < static_cast<int>(un.sides.size()); ++side) {
      const Vec2& p = un.sides[side].uv[s.a];
      const Vec2& q = un.sides[side].uv[s.b];
      grid_.for_cells(p, q, [&](Grid::Cell& c) { c.emplace_back(sid, side); });
    }
  }

  std::vector<int> find_conflicts(int sid) {
    const Seg s = segs_[sid];
    std::vector<int> out;
    int nsides = static_cast<int>(units_[s.unit].sides.size());
    ++stamp_;
    for (int side = 0; side < nsides; ++side) {
      const Vec2 p = units_[s.unit].sides[side].uv[s.a];
      const Vec2 q = units_[s.unit].sides[side].uv[s.b];
      int ip = vertex(s.unit, side, s.a), iq = vertex(s.unit, side, s.b);
      auto test = [&](int tid, int tside) {
        const Seg& t = segs_[tid];
        const Side& ts = units_[t.unit].sides[tside];
        int ir = vertex(t.unit, tside, t.a), it = vertex(t.unit, tside, t.b);
        if (segments_conflict(p, q, ip, iq, ts.uv[t.a], ts.uv[t.b], ir, it)) out.push_back(tid);
      };
      grid_.for_cells(p, q, [&](Grid::Cell& c) {
        for (auto [tid, tside] : c) {
          if (!segs_[tid].alive) continue;
          size_t tag = static_cast<size_t>(tid) * 2 + tside;
          if (seen_.size() <= tag) seen_.resize(2 * tag + 2, 0);
          std::uint64_t want = stamp_ * 2 + side;
          if (seen_[tag] == want) continue;
          seen_[tag] = want;
          test(tid, tside);
        }
      });
      // The two sides of the same seam segment against each other (e.g. a seam simplified to
      // a single segment whose two copies share both ends).
      if (side == 1) test(sid, 0);
    }
    if (const std::uint64_t k = key3d(s)) {
      const Unit& un = units_[s.unit];
      // Both ends copy one input vertex (a small hole's loop or a closed seam as one segment).
      if (un.input_id[s.a] == un.input_id[s.b]) out.push_back(sid);
      auto it = by_edge3d_.find(k);
      if (it != by_edge3d_.end())
        for (int t : it->second)
          if (t != sid && segs_[t].alive) out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  std::vector<Unit>& units_;
  SimplifiedNetwork& net_;
  Grid& grid_;
  int max_refinements_;
  int refinements_ = 0;
  int rerouted_ = 0;
  int collapsed_ = 0;
  std::vector<Seg> segs_;
  std::unordered_map<int, int> by_key_;
  std::unordered_map<std::uint64_t, std::vector<int>> by_edge3d_;  // key3d -> inserted segments
  std::vector<std::uint64_t> seen_;  // per (segment, side): last query stamp that tested it
  std::uint64_t stamp_ = 0;
};

struct CurveMap {  // where an input curve lives in the units
  int unit = -1;
  int side = 0;
  std::vector<int> index;  // per curve point: unit point index
};

}  // namespace

namespace {

// The curves' preconditions (InvalidInput naming the curve and point); their uv bounds and
// number of points.
int check_curves(const std::vector<CurveToSimplify>& curves, const CutMesh& cut, Vec2& lo,
                 Vec2& hi) {
  const int nv_cut = cut.mesh.num_vertices();
  int points_before = 0;
  for (size_t c = 0; c < curves.size(); ++c) {
    const CurveToSimplify& cv = curves[c];
    std::string name = "simplify_curves: curve " + std::to_string(c);
    if (cv.uv.size() < 2) throw InvalidInput(name + " has fewer than 2 points");
    if (cv.position.size() != cv.uv.size())
      throw InvalidInput(name + ": position and uv sizes differ");
    if (!cv.cut_vertex.empty() && cv.cut_vertex.size() != cv.uv.size())
      throw InvalidInput(name + ": cut_vertex and uv sizes differ");
    for (int v : cv.cut_vertex)
      if (v >= nv_cut)
        throw InvalidInput(name + ": cut vertex " + std::to_string(v) + " out of range");
    if (cv.kind != SimplifyCurveKind::Region) {
      if (cv.cut_vertex.empty()) throw InvalidInput(name + ": a boundary curve needs cut vertices");
      for (int v : cv.cut_vertex)
        if (v < 0) throw InvalidInput(name + ": a boundary curve point has no cut vertex");
    }
    if (cv.kind == SimplifyCurveKind::Seam &&
        (cv.seam < 0 || cv.seam >= static_cast<int>(cut.seams.size())))
      throw InvalidInput(name + ": seam index " + std::to_string(cv.seam) + " out of range");
    for (size_t i = 0; i < cv.uv.size(); ++i) {
      if (!cv.uv[i].allFinite() || !cv.position[i].allFinite())
        throw InvalidInput(name + ": point " + std::to_string(i) + " is not finite");
      lo = lo.cwiseMin(cv.uv[i]);
      hi = hi.cwiseMax(cv.uv[i]);
    }
    points_before += static_cast<int>(cv.uv.size());
  }
  return points_before;
}

// Vertex keys: cut vertex v -> 2v, node n -> 2n+1, else -1 (a fresh vertex).
int key_of(const CurveToSimplify& cv, size_t i) {
  if (!cv.cut_vertex.empty() && cv.cut_vertex[i] >= 0) return 2 * cv.cut_vertex[i];
  if (i == 0 && cv.from_node >= 0) return 2 * cv.from_node + 1;
  if (i + 1 == cv.uv.size() && cv.to_node >= 0) return 2 * cv.to_node + 1;
  return -1;
}

// Seam s as one unit with both sides (if a curve uses it), its curves mapped onto the sides.
void add_seam_unit(size_t s, const std::vector<CurveToSimplify>& curves, const CutMesh& cut,
                   std::vector<Unit>& units, std::vector<CurveMap>& maps) {
  const Seam& seam = cut.seams[s];
  int n = static_cast<int>(seam.input_vertices.size());
  bool used = false;
  for (const auto& cv : curves) used |= (cv.kind == SimplifyCurveKind::Seam && cv.seam == int(s));
  if (!used || n < 2) return;
  Unit un;
  int uidx = static_cast<int>(units.size());
  un.pos.resize(n);
  un.fixed.assign(n, 0);
  un.fixed[0] = un.fixed[n - 1] = 1;
  un.sides.resize(2);
  std::array<std::unordered_map<int, int>, 2> where;
  for (int side = 0; side < 2; ++side) {
    if (static_cast<int>(seam.sides[side].size()) != n)
      throw InvalidInput("simplify_curves: seam " + std::to_string(s) + " side " +
                         std::to_string(side) + " has the wrong length");
    un.sides[side].uv.assign(n, Vec2::Zero());
    un.sides[side].key.assign(n, -2);
    un.sides[side].id.assign(n, -1);
    for (int i = 0; i < n; ++i) where[side][seam.sides[side][i]] = i;
  }
  for (int i = 0; i < n; ++i) un.pos[i] = cut.mesh.positions.at(seam.sides[0][i]);
  un.input_id = seam.input_vertices;
  for (size_t c = 0; c < curves.size(); ++c) {
    const CurveToSimplify& cv = curves[c];
    if (cv.kind != SimplifyCurveKind::Seam || cv.seam != static_cast<int>(s)) continue;
    // Which side: the one containing all its cut vertices.
    int side = -1;
    for (int t = 0; t < 2 && side < 0; ++t) {
      bool all = true;
      for (int v : cv.cut_vertex) all &= where[t].count(v) > 0;
      if (all) side = t;
    }
    if (side < 0)
      throw InvalidInput("simplify_curves: seam curve " + std::to_string(c) +
                         " is not a chain of either side of seam " + std::to_string(s));
    CurveMap& m = maps[c];
    m.unit = uidx;
    m.side = side;
    for (size_t i = 0; i < cv.uv.size(); ++i) {
      int k = where[side].at(cv.cut_vertex[i]);
      m.index.push_back(k);
      un.sides[side].uv[k] = cv.uv[i];
      un.sides[side].key[k] = 2 * cv.cut_vertex[i];
    }
    for (size_t i = 1; i < m.index.size(); ++i)
      if (std::abs(m.index[i] - m.index[i - 1]) != 1)
        throw InvalidInput("simplify_curves: seam curve " + std::to_string(c) +
                           " skips vertices of its seam side");
    un.fixed[m.index.front()] = un.fixed[m.index.back()] = 1;
  }
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < n; ++i)
      if (un.sides[side].key[i] == -2)
        throw InvalidInput("simplify_curves: side " + std::to_string(side) + " of seam " +
                           std::to_string(s) + " is not covered by seam curves");
  units.push_back(std::move(un));
}

// Then domain-boundary curves, then region curves (longest first: they shape the regions).
void add_curve_units(const std::vector<CurveToSimplify>& curves, const CutMesh& cut,
                     std::vector<Unit>& units, std::vector<CurveMap>& maps) {
  const int nv_cut = cut.mesh.num_vertices();
  std::vector<int> order;
  for (size_t c = 0; c < curves.size(); ++c)
    if (curves[c].kind == SimplifyCurveKind::DomainBoundary) order.push_back(static_cast<int>(c));
  std::vector<int> region;
  for (size_t c = 0; c < curves.size(); ++c)
    if (curves[c].kind == SimplifyCurveKind::Region) region.push_back(static_cast<int>(c));
  std::stable_sort(region.begin(), region.end(),
                   [&](int a, int b) { return curves[a].uv.size() > curves[b].uv.size(); });
  order.insert(order.end(), region.begin(), region.end());
  for (int c : order) {
    const CurveToSimplify& cv = curves[c];
    int n = static_cast<int>(cv.uv.size());
    Unit un;
    un.pos = cv.position;
    un.fixed.assign(n, 0);
    un.fixed[0] = un.fixed[n - 1] = 1;
    un.closed = cv.from_node < 0 && cv.to_node < 0;
    un.region = cv.kind == SimplifyCurveKind::Region;
    if (un.closed && (cv.uv.front() - cv.uv.back()).norm() > 1e-12)
      throw InvalidInput("simplify_curves: curve " + std::to_string(c) +
                         " has no junctions but is not closed");
    un.sides.resize(1);
    un.sides[0].uv = cv.uv;
    un.sides[0].key.resize(n);
    un.sides[0].id.assign(n, -1);
    for (int i = 0; i < n; ++i) un.sides[0].key[i] = key_of(cv, i);
    if (cv.kind == SimplifyCurveKind::DomainBoundary &&
        cut.input_vertex.size() == static_cast<size_t>(nv_cut))
      for (int v : cv.cut_vertex) un.input_id.push_back(cut.input_vertex.at(v));
    CurveMap& m = maps[c];
    m.unit = static_cast<int>(units.size());
    for (int i = 0; i < n; ++i) m.index.push_back(i);
    units.push_back(std::move(un));
  }
}

// The kept unit points of every curve, and the nodes at their ends.
void output_curves(const std::vector<CurveToSimplify>& curves, std::vector<Unit>& units,
                   const std::vector<CurveMap>& maps, Builder& builder, SimplifiedNetwork& net) {
  net.curves.resize(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const CurveMap& m = maps[c];
    SimplifiedCurve& out = net.curves[c];
    out.curve = static_cast<int>(c);
    out.kind = curves[c].kind;
    out.region_left = curves[c].region_left;
    out.region_right = curves[c].region_right;
    if (m.unit < 0) continue;
    Unit& un = units[m.unit];
    for (int k : m.index)
      if (un.keep[k]) out.vertices.push_back(builder.vertex(m.unit, m.side, k));
  }
  // Nodes.
  for (size_t c = 0; c < curves.size(); ++c) {
    const auto& vs = net.curves[c].vertices;
    if (vs.empty()) continue;
    if (curves[c].from_node >= 0) net.vertices[vs.front()].node = curves[c].from_node;
    if (curves[c].to_node >= 0) net.vertices[vs.back()].node = curves[c].to_node;
  }
}

SimplifyCurvesReport make_report(const std::vector<CurveToSimplify>& curves, int points_before,
                                 const std::vector<Unit>& units, const SimplifiedNetwork& net,
                                 const Builder& builder) {
  SimplifyCurvesReport r;
  r.num_curves = static_cast<int>(curves.size());
  r.points_before = points_before;
  r.points_after = static_cast<int>(net.vertices.size());
  r.num_conflict_refinements = builder.num_refinements();
  r.num_rerouted_ends = builder.num_rerouted_ends();
  r.num_collapsed_loops = builder.num_collapsed_loops();
  for (const Seg& s : builder.segs()) {
    if (!s.alive) continue;
    const Unit& un = units[s.unit];
    r.num_segments += static_cast<int>(un.sides.size());
    for (int i = s.a + 1; i < s.b; ++i)
      r.max_error =
          std::max(r.max_error, point_segment_distance(un.pos[i], un.pos[s.a], un.pos[s.b]));
  }
  return r;
}

}  // namespace

SimplifiedNetwork simplify_curves(const std::vector<CurveToSimplify>& curves, const CutMesh& cut,
                                  double diagonal, const SimplifyCurvesOptions& options,
                                  SimplifyCurvesReport* report) {
  Timer timer;
  options.validate();
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
    throw InvalidInput("simplify_curves: the bounding-box diagonal must be positive");
  const double eps = options.epsilon_percent * diagonal / 100.0;
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  const int points_before = check_curves(curves, cut, lo, hi);

  std::vector<Unit> units;
  std::vector<CurveMap> maps(curves.size());
  for (size_t s = 0; s < cut.seams.size(); ++s) add_seam_unit(s, curves, cut, units, maps);
  add_curve_units(curves, cut, units, maps);

  SimplifiedNetwork net;
  net.epsilon = eps;
  int grid_n = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(points_before))), 8, 256);
  Grid grid(lo, hi, grid_n);
  Builder builder(units, net, grid, options.max_refinements);
  for (size_t u = 0; u < units.size(); ++u) {
    builder.initial(static_cast<int>(u), eps);
    builder.resolve(static_cast<int>(u));
  }
  output_curves(curves, units, maps, builder, net);
  if (report) {
    *report = make_report(curves, points_before, units, net, builder);
    report->seconds = timer.seconds();
  }
  return net;
}

}  // namespace semireg::domain
