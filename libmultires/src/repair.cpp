// Fold-free finest level: detect folded, collapsed and coincident finest faces and untangle
// their samples on the input surface (repair.hpp).
#include "semireg/multires/repair.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/domain/query/surface_query.hpp"

namespace semireg::multires {
namespace {

using domain::Face;
using domain::Vec3;

constexpr int kSweeps = 10;  // Jacobi sweeps per round
// An interior edge folds when its faces' normals turn by more than 120 degrees (the fold measure
// of `semireg info`, mesh_quality.hpp): cos 120 = -0.5.
constexpr double kFoldCos = -0.5;

struct Counts {
  int bad = 0, folded = 0, collapsed = 0, coincident = 0;
  int dihedral = 0;   // interior edges turning by more than 120 degrees
  int crossings = 0;  // self-intersecting face pairs (CGAL); -1 when not searched
};

int local_bad(const Counts& c) { return c.folded + c.collapsed + c.coincident + c.dihedral; }

// The state of the finest level: samples, their input normals, which faces are bad and why.
class FoldState {
 public:
  FoldState(const domain::TriMesh& input, const std::vector<Face>& faces, ResampleResult* samples,
            double min_double_area, long max_crossing_faces, const std::vector<int>& keep)
      : input_(input),
        faces_(faces),
        s_(*samples),
        min_double_area_(min_double_area),
        max_crossing_faces_(max_crossing_faces) {
    const size_t n = static_cast<size_t>(s_.positions.rows());
    start_.assign(n + 1, 0);
    for (const Face& t : faces_)
      for (int v : t) ++start_[static_cast<size_t>(v) + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    incident_.resize(3 * faces_.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t f = 0; f < faces_.size(); ++f)
      for (int v : faces_[f])
        incident_[static_cast<size_t>(fill[static_cast<size_t>(v)]++)] = static_cast<int>(f);
    // Fixed: ends of edges with one face (the boundary) and plane points (off the surface).
    fixed_.assign(n, 0);
    std::map<std::pair<int, int>, int> edge_faces;
    for (const Face& t : faces_)
      for (int k = 0; k < 3; ++k)
        ++edge_faces[std::minmax(t[static_cast<size_t>(k)], t[static_cast<size_t>((k + 1) % 3)])];
    boundary_next_.assign(n, {-1, -1});
    for (const auto& [e, count] : edge_faces)
      if (count == 1) {
        fixed_[static_cast<size_t>(e.first)] = fixed_[static_cast<size_t>(e.second)] = 1;
        for (const auto& [a, b] : {e, std::make_pair(e.second, e.first)}) {
          auto& next = boundary_next_[static_cast<size_t>(a)];
          (next[0] < 0 ? next[0] : next[1]) = b;
        }
      }
    input_boundary_edges();
    interior_pairs(edge_faces);
    // Boundary samples may still go to their p^-1 references (which lie on the input's boundary).
    by_reference_.assign(n, 1);
    for (size_t v = 0; v < n; ++v)
      if (s_.kinds[v] == SampleKind::kPlaneFallback) fixed_[v] = 1, by_reference_[v] = 0;
    for (int v : keep)
      fixed_[static_cast<size_t>(v)] = 1, by_reference_[static_cast<size_t>(v)] = 0;
  }

  // The input's boundary edges, as (face, local edge k: vertices k, k + 1).
  void input_boundary_edges() {
    std::map<std::pair<int, int>, int> count;
    for (const Face& t : input_.faces)
      for (int k = 0; k < 3; ++k)
        ++count[std::minmax(t[static_cast<size_t>(k)], t[static_cast<size_t>((k + 1) % 3)])];
    for (size_t f = 0; f < input_.faces.size(); ++f)
      for (int k = 0; k < 3; ++k)
        if (count[std::minmax(input_.faces[f][static_cast<size_t>(k)],
                              input_.faces[f][static_cast<size_t>((k + 1) % 3)])] == 1)
          input_boundary_.emplace_back(static_cast<int>(f), k);
  }
  // The closest point of the input's boundary to `p` (face -1: the input has none).
  domain::SurfacePoint closest_boundary_point(const Vec3& p) const {
    domain::SurfacePoint best;
    for (const auto& [f, k] : input_boundary_) {
      const Face& t = input_.faces[static_cast<size_t>(f)];
      const Vec3& a = input_.positions[static_cast<size_t>(t[static_cast<size_t>(k)])];
      const Vec3& b = input_.positions[static_cast<size_t>(t[static_cast<size_t>((k + 1) % 3)])];
      const double len2 = (b - a).squaredNorm();
      const double u = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      const Vec3 q = a + u * (b - a);
      const double d = (p - q).norm();
      if (d >= best.distance) continue;
      best.face = f, best.position = q, best.distance = d;
      best.barycentric = Vec3::Zero();
      best.barycentric[k] = 1.0 - u, best.barycentric[(k + 1) % 3] = u;
    }
    return best;
  }
  // A boundary sample slides along the input's boundary: to the closest boundary point of the
  // midpoint of its two boundary neighbours, within their distance. False: stays.
  bool slide(const Eigen::MatrixX3d& x, int v, domain::SurfacePoint* out) const {
    const auto& next = boundary_next_[static_cast<size_t>(v)];
    if (!by_reference_[static_cast<size_t>(v)] || next[0] < 0 || next[1] < 0) return false;
    const Vec3 a = x.row(next[0]).transpose(), b = x.row(next[1]).transpose();
    *out = closest_boundary_point(0.5 * (a + b));
    return out->face >= 0 && out->distance <= 0.5 * (a - b).norm();
  }

  // The face pairs across interior edges (a dihedral fold can hide from the per-face test when
  // a sample sits where the input's normal is not the local one: a spike on a thin part).
  void interior_pairs(const std::map<std::pair<int, int>, int>& edge_faces) {
    std::map<std::pair<int, int>, int> first;
    for (size_t f = 0; f < faces_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto e = std::minmax(faces_[f][static_cast<size_t>(k)],
                                   faces_[f][static_cast<size_t>((k + 1) % 3)]);
        if (edge_faces.at(e) != 2) continue;
        const auto [it, inserted] = first.emplace(e, static_cast<int>(f));
        if (!inserted) pairs_.emplace_back(it->second, static_cast<int>(f));
      }
  }
  Vec3 position(int v) const { return s_.positions.row(v).transpose(); }
  Vec3 finest_normal(int f) const {
    const Face& t = faces_[static_cast<size_t>(f)];
    return (position(t[1]) - position(t[0])).cross(position(t[2]) - position(t[0])).normalized();
  }
  Vec3 face_normal(int f) const {
    const Face& t = input_.faces[static_cast<size_t>(f)];
    const Vec3& a = input_.positions[static_cast<size_t>(t[0])];
    return (input_.positions[static_cast<size_t>(t[1])] - a)
        .cross(input_.positions[static_cast<size_t>(t[2])] - a)
        .normalized();
  }
  Vec3 input_normal(int v) const { return face_normal(s_.faces[static_cast<size_t>(v)]); }
  // Bad: folded against the input's normals at its samples, or collapsed. `moved` replaces the
  // position of vertex `v` (a trial move).
  int badness(int f, int v = -1, const Vec3* moved = nullptr) const {
    const Face& t = faces_[static_cast<size_t>(f)];
    Vec3 q[3];
    for (int k = 0; k < 3; ++k)
      q[k] = t[static_cast<size_t>(k)] == v ? *moved : position(t[static_cast<size_t>(k)]);
    const Vec3 an = (q[1] - q[0]).cross(q[2] - q[0]);
    if (an.norm() <= min_double_area_) return 2;
    const Vec3 ref = input_normal(t[0]) + input_normal(t[1]) + input_normal(t[2]);
    return an.dot(ref) <= 0 ? 1 : 0;
  }
  // Samples at exactly the position of another sample (all but the first of each group).
  std::vector<int> coincident() const {
    std::vector<int> order(static_cast<size_t>(s_.positions.rows()));
    std::iota(order.begin(), order.end(), 0);
    auto key = [this](int a) {
      return std::array<double, 3>{s_.positions(a, 0), s_.positions(a, 1), s_.positions(a, 2)};
    };
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return key(a) != key(b) ? key(a) < key(b) : a < b; });
    std::vector<int> out;
    for (size_t i = 1; i < order.size(); ++i)
      if (key(order[i]) == key(order[i - 1])) out.push_back(order[i]);
    return out;
  }
  // Marks the faces of self-intersecting pairs (CGAL, libdomain's measure); the pair count, or -1
  // when not searched (too many faces, or not a manifold oriented mesh).
  int find_crossings() {
    crossing_.assign(faces_.size(), 0);
    if (static_cast<long>(faces_.size()) > max_crossing_faces_) return -1;
    domain::TriMesh m;
    m.positions.resize(static_cast<size_t>(s_.positions.rows()));
    for (size_t v = 0; v < m.positions.size(); ++v) m.positions[v] = position(static_cast<int>(v));
    m.faces = faces_;
    std::vector<std::pair<int, int>> pairs;
    if (!domain::find_self_intersections(m, &pairs)) return -1;
    for (const auto& [f, g] : pairs)
      crossing_[static_cast<size_t>(f)] = crossing_[static_cast<size_t>(g)] = 1;
    return static_cast<int>(pairs.size());
  }
  const std::vector<char>& crossings() const { return crossing_; }
  void set_crossings(const std::vector<char>& c) { crossing_ = c; }
  // Vertices of a face in a self-intersecting pair (as found by the last count).
  std::vector<char> crossing_vertices() const {
    std::vector<char> out(static_cast<size_t>(s_.positions.rows()), 0);
    for (size_t f = 0; f < faces_.size(); ++f)
      if (crossing_[f])
        for (int v : faces_[f]) out[static_cast<size_t>(v)] = 1;
    return out;
  }
  Counts count(std::vector<char>* bad_vertex) {
    Counts c;
    c.crossings = find_crossings();
    bad_vertex->assign(static_cast<size_t>(s_.positions.rows()), 0);
    const std::vector<int> co = coincident();
    c.coincident = static_cast<int>(co.size());
    std::vector<char> is_co(bad_vertex->size(), 0);
    for (int v : co) is_co[static_cast<size_t>(v)] = (*bad_vertex)[static_cast<size_t>(v)] = 1;
    for (size_t f = 0; f < faces_.size(); ++f) {
      const int b = badness(static_cast<int>(f));
      bool has_coincident = false;
      for (int v : faces_[f]) has_coincident = has_coincident || is_co[static_cast<size_t>(v)];
      if (b == 1) ++c.folded;
      if (b == 2) ++c.collapsed;
      if (b || has_coincident || crossing_[f]) {
        ++c.bad;
        for (int v : faces_[f]) (*bad_vertex)[static_cast<size_t>(v)] = 1;
      }
    }
    // Dihedral folds between two faces that each agree with the input's normals.
    for (const auto& [f, g] : pairs_)
      if (finest_normal(f).dot(finest_normal(g)) < kFoldCos) {
        ++c.dihedral;
        for (int h : {f, g})
          for (int v : faces_[static_cast<size_t>(h)]) (*bad_vertex)[static_cast<size_t>(v)] = 1;
      }
    c.bad += c.dihedral;
    return c;
  }
  // The untangling move of `v`: the closest input point of the centroid of its one-ring in the
  // positions `x` (Jacobi), within the one-ring's radius (not another sheet). False: stays.
  bool untangle(const domain::SurfaceQuery& query, const Eigen::MatrixX3d& x, int v,
                domain::SurfacePoint* out) const {
    const size_t s = static_cast<size_t>(v);
    if (boundary_next_[s][0] >= 0) return slide(x, v, out);
    if (fixed_[s]) return false;
    Vec3 centroid = Vec3::Zero();
    int n = 0;
    for (int k = start_[s]; k < start_[s + 1]; ++k)
      for (int u : faces_[static_cast<size_t>(incident_[static_cast<size_t>(k)])])
        if (u != v) centroid += x.row(u).transpose(), ++n;
    if (n == 0) return false;
    centroid /= n;
    double radius = 0;
    for (int k = start_[s]; k < start_[s + 1]; ++k)
      for (int u : faces_[static_cast<size_t>(incident_[static_cast<size_t>(k)])])
        radius = std::max(radius, (x.row(u).transpose() - centroid).norm());
    *out = query.closest_point(centroid, 0.5 * radius);
    // Thin parts: a projection onto the opposite sheet faces the other way than the input's
    // normals at the one-ring (not at the sample itself: a folded sample is often the one on the
    // wrong sheet, and must be able to come back).
    Vec3 ring_normal = Vec3::Zero();
    for (int k = start_[s]; k < start_[s + 1]; ++k)
      for (int u : faces_[static_cast<size_t>(incident_[static_cast<size_t>(k)])])
        if (u != v) ring_normal += input_normal(u);
    return out->face >= 0 && face_normal(out->face).dot(ring_normal) > 0;
  }
  void place(int v, const domain::SurfacePoint& sp, bool colors) {
    const size_t s = static_cast<size_t>(v);
    s_.positions.row(v) = sp.position.transpose();
    s_.faces[s] = sp.face;
    s_.surface_distance[s] = 0.0;
    if (colors) {
      const Face& t = input_.faces[static_cast<size_t>(sp.face)];
      domain::Color c{0.f, 0.f, 0.f};
      for (int k = 0; k < 3; ++k)
        for (int ch = 0; ch < 3; ++ch)
          c[static_cast<size_t>(ch)] +=
              static_cast<float>(sp.barycentric[k]) *
              input_
                  .colors[static_cast<size_t>(t[static_cast<size_t>(k)])][static_cast<size_t>(ch)];
      for (float& x : c) x = std::clamp(x, 0.f, 1.f);
      s_.colors[s] = c;
    }
  }
  // Bad faces among the one-ring of `v` with `v` at `moved` (null: where it is).
  int ring_badness(int v, const Vec3* moved) const {
    int b = 0;
    for (int k = start_[static_cast<size_t>(v)]; k < start_[static_cast<size_t>(v) + 1]; ++k)
      b += badness(incident_[static_cast<size_t>(k)], moved ? v : -1, moved) != 0;
    return b;
  }
  bool movable_by_reference(int v) const { return by_reference_[static_cast<size_t>(v)] != 0; }
  int num_samples() const { return static_cast<int>(s_.positions.rows()); }
  // The faces around `v` (indices into the finest faces).
  std::vector<int> incident(int v) const {
    return {incident_.begin() + start_[static_cast<size_t>(v)],
            incident_.begin() + start_[static_cast<size_t>(v) + 1]};
  }
  const std::vector<Face>& faces() const { return faces_; }
  // Interior edges turning by more than 120 degrees among the edges of the faces around `verts`.
  int dihedral_near(const std::vector<int>& verts) const {
    std::vector<char> near(faces_.size(), 0);
    for (int v : verts)
      for (int f : incident(v)) near[static_cast<size_t>(f)] = 1;
    int n = 0;
    for (const auto& [f, g] : pairs_)
      if ((near[static_cast<size_t>(f)] || near[static_cast<size_t>(g)]) &&
          finest_normal(f).dot(finest_normal(g)) < kFoldCos)
        ++n;
    return n;
  }
  // The one-ring of every marked vertex, marked too.
  void grow(std::vector<char>* mark) const {
    std::vector<char> out = *mark;
    for (size_t v = 0; v < mark->size(); ++v)
      if ((*mark)[v])
        for (int k = start_[v]; k < start_[v + 1]; ++k)
          for (int u : faces_[static_cast<size_t>(incident_[static_cast<size_t>(k)])])
            out[static_cast<size_t>(u)] = 1;
    mark->swap(out);
  }

 private:
  const domain::TriMesh& input_;
  const std::vector<Face>& faces_;
  ResampleResult& s_;
  double min_double_area_;
  long max_crossing_faces_ = 0;
  std::vector<int> start_, incident_;
  std::vector<char> fixed_, by_reference_, crossing_;
  std::vector<std::array<int, 2>> boundary_next_;    // a boundary sample's boundary neighbours
  std::vector<std::pair<int, int>> input_boundary_;  // the input's boundary edges (face, k)
  std::vector<std::pair<int, int>> pairs_;
};

// The untangling rounds (repair.hpp); returns the rounds run.
int untangle_rounds(const domain::SurfaceQuery& query, int rounds, bool colors, FoldState* st,
                    Counts* c, std::vector<char>* bad, ResampleResult* samples) {
  const Eigen::Index n = samples->positions.rows();
  int run = 0;
  // Round r smooths the bad samples and r + 1 rings around them (the rest fixed) with Jacobi
  // sweeps on the surface, like a Tutte embedding of the patch; a round that does not reduce
  // the bad faces is undone.
  for (int round = 0; round < rounds && c->bad > 0; ++round) {
    std::vector<char> region = *bad;
    for (int g = 0; g < round; ++g) st->grow(&region);
    std::vector<int> verts;
    for (Eigen::Index v = 0; v < n; ++v)
      if (region[static_cast<size_t>(v)]) verts.push_back(static_cast<int>(v));
    const ResampleResult saved = *samples;
    const std::vector<char> crossing = st->crossing_vertices(), crossing_faces = st->crossings();
    for (int sweep = 0; sweep < kSweeps; ++sweep) {
      // A coincident sample counts as one bad face more; a sample of a self-intersecting face
      // moves wherever its one-ring gets no more bad faces.
      std::vector<char> co(static_cast<size_t>(n), 0);
      for (int v : st->coincident()) co[static_cast<size_t>(v)] = 1;
      int accepted = 0;
      for (int v : verts) {
        domain::SurfacePoint sp;
        if (!st->untangle(query, samples->positions, v, &sp)) continue;
        const auto i = static_cast<size_t>(v);
        const int ring = st->ring_badness(v, nullptr), before = ring + co[i];
        const int after = st->ring_badness(v, &sp.position);
        if (after < before || (after == before && before > 0) ||
            (after == 0 && before == 0 && (round > 0 || crossing[i])) ||
            (crossing[i] && after <= ring)) {
          st->place(v, sp, colors);
          co[i] = 0;
          ++accepted;
        }
      }
      if (accepted == 0) break;
    }
    run = round + 1;
    std::vector<char> bad_now;
    const Counts now = st->count(&bad_now);
    // Fewer bad faces, and no more folded, collapsed, coincident or dihedral ones: a round must
    // not trade a fold for a crossing.
    if (now.bad < c->bad && local_bad(now) <= local_bad(*c)) {
      *c = now;
      bad->swap(bad_now);
    } else {
      *samples = saved;
      st->set_crossings(crossing_faces);
    }
  }
  return run;
}

// The connected pieces (across finest edges) of the marked samples.
std::vector<std::vector<int>> marked_pieces(const FoldState& st, const std::vector<char>& mark) {
  std::vector<int> piece(mark.size(), -1);
  std::vector<std::vector<int>> out;
  for (size_t s = 0; s < mark.size(); ++s) {
    if (!mark[s] || piece[s] >= 0) continue;
    out.emplace_back();
    std::vector<int> stack = {static_cast<int>(s)};
    piece[s] = static_cast<int>(out.size()) - 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      out.back().push_back(v);
      for (int f : st.incident(v))
        for (int u : st.faces()[static_cast<size_t>(f)])
          if (mark[static_cast<size_t>(u)] && piece[static_cast<size_t>(u)] < 0) {
            piece[static_cast<size_t>(u)] = piece[s];
            stack.push_back(u);
          }
    }
  }
  return out;
}

// Faces in self-intersecting pairs (as the last search found them) around a piece's samples.
int piece_crossings(const FoldState& st, const std::vector<int>& piece) {
  std::set<int> out;
  for (int v : piece)
    for (int f : st.incident(v))
      if (st.crossings()[static_cast<size_t>(f)]) out.insert(f);
  return static_cast<int>(out.size());
}

// Sample `v` back as it was in `saved`.
void restore(const ResampleResult& saved, int v, bool colors, ResampleResult* samples) {
  const auto s = static_cast<size_t>(v);
  samples->positions.row(v) = saved.positions.row(v);
  samples->faces[s] = saved.faces[s];
  samples->surface_distance[s] = saved.surface_distance[s];
  if (colors) samples->colors[s] = saved.colors[s];
}

// Bad faces (folded, collapsed) around a piece's samples and fold edges among their faces.
int piece_badness(const FoldState& st, const std::vector<int>& piece) {
  int b = st.dihedral_near(piece);
  for (int v : piece) b += st.ring_badness(v, nullptr);
  return b;
}

// The reference rounds (repair.hpp): the samples of the faces still in self-intersecting pairs
// and round + 1 rings around them go to their p^-1 references (on the input, in the domain's
// order; mushroom's reference mesh has no pair, cow's 5174). One CGAL search per round for the
// whole level, then one count; each connected piece is kept only if its pair faces and its
// pair + bad faces fall. Returns the rounds run.
int replace_from_references(const std::vector<domain::SurfacePoint>& references, int rounds,
                            bool colors, FoldState* st, Counts* c, ResampleResult* samples) {
  const auto n = static_cast<size_t>(st->num_samples());
  int run = 0;
  for (int round = 0; round < rounds && c->crossings > 0; ++round) {
    run = round + 1;
    std::vector<char> mark = st->crossing_vertices();
    for (int g = 0; g <= round; ++g) st->grow(&mark);
    for (size_t v = 0; v < n; ++v)
      if (!st->movable_by_reference(static_cast<int>(v)) || references[v].face < 0) mark[v] = 0;
    const std::vector<std::vector<int>> pieces = marked_pieces(*st, mark);
    if (pieces.empty()) break;
    const ResampleResult saved = *samples;
    const std::vector<char> crossing_faces = st->crossings();
    std::vector<int> bad_before(pieces.size()), crossed_before(pieces.size());
    for (size_t p = 0; p < pieces.size(); ++p) {
      bad_before[p] = piece_badness(*st, pieces[p]);
      crossed_before[p] = piece_crossings(*st, pieces[p]);
    }
    for (const auto& piece : pieces)
      for (int v : piece) st->place(v, references[static_cast<size_t>(v)], colors);
    st->find_crossings();
    for (size_t p = 0; p < pieces.size(); ++p) {
      const int crossed = piece_crossings(*st, pieces[p]), bad = piece_badness(*st, pieces[p]);
      if (crossed < crossed_before[p] && crossed + bad < crossed_before[p] + bad_before[p])
        continue;
      for (int v : pieces[p]) restore(saved, v, colors, samples);
    }
    std::vector<char> bad_now;
    const Counts now = st->count(&bad_now);
    if (now.crossings >= 0 && now.crossings < c->crossings && now.bad < c->bad) {
      *c = now;
    } else {
      *samples = saved;
      st->set_crossings(crossing_faces);
    }
  }
  return run;
}

}  // namespace

void RepairOptions::validate() const {
  if (iterations < 0 || iterations > 100)
    throw InvalidOptions("repair: option iterations = " + std::to_string(iterations) +
                         " breaks the rule [0, 100]");
  if (reference_rounds < 0 || reference_rounds > 100)
    throw InvalidOptions("repair: option reference_rounds = " + std::to_string(reference_rounds) +
                         " breaks the rule [0, 100]");
  if (crossing_max_faces < 0)
    throw InvalidOptions("repair: option crossing_max_faces = " +
                         std::to_string(crossing_max_faces) + " breaks the rule >= 0");
  if (!(min_area_relative >= 0.0 && min_area_relative <= 1e-3))
    throw InvalidOptions("repair: option min_area_relative = " + std::to_string(min_area_relative) +
                         " breaks the rule [0, 1e-3]");
}

std::string RepairReport::brief() const {
  char buf[480];
  std::snprintf(
      buf, sizeof buf,
      "fold repair: %d bad (%d folded, %d collapsed faces; %d coincident samples; %d fold edges; "
      "%d self-intersecting pairs) -> %d (%d, %d; %d; %d; %d), %d samples moved on the input in %d "
      "rounds (%d from their p^-1 references in %d more), %.2f s",
      bad_faces_before, folded_before, collapsed_before, coincident_before, fold_edges_before,
      crossings_before, bad_faces_after, folded_after, collapsed_after, coincident_after,
      fold_edges_after, crossings_after, num_repaired, iterations, from_reference, reference_rounds,
      seconds);
  return buf;
}

void repair_folds(const domain::TriMesh& input, const domain::SurfaceQuery& query,
                  const std::vector<Face>& faces, const RepairOptions& options,
                  ResampleResult* samples, RepairReport* report, const std::vector<int>& keep,
                  const std::vector<domain::SurfacePoint>& references) {
  Timer timer;
  options.validate();
  const Eigen::Index n = samples->positions.rows();
  for (const Face& t : faces)
    for (int v : t)
      if (v < 0 || v >= n)
        throw InvalidInput("repair: a finest face has vertex " + std::to_string(v) + " of " +
                           std::to_string(n) + " samples");
  for (int v : keep)
    if (v < 0 || v >= n)
      throw InvalidInput("repair: a kept sample " + std::to_string(v) + " of " + std::to_string(n) +
                         " samples");
  for (int f : samples->faces)
    if (f < 0 || f >= input.num_faces())
      throw InvalidInput("repair: a sample lies on no input face");
  if (!references.empty() && static_cast<Eigen::Index>(references.size()) != n)
    throw InvalidInput("repair: " + std::to_string(references.size()) + " references for " +
                       std::to_string(n) + " samples");
  for (const domain::SurfacePoint& r : references)
    if (r.face >= input.num_faces())
      throw InvalidInput("repair: a reference lies on no input face");
  const double diag = domain::bbox_diagonal(input);
  FoldState st(input, faces, samples, 2.0 * options.min_area_relative * diag * diag,
               options.crossings ? options.crossing_max_faces : -1, keep);
  const bool colors = !samples->colors.empty() && input.has_colors();
  RepairReport rep;
  std::vector<char> bad;
  Counts c = st.count(&bad);
  rep.bad_faces_before = c.bad, rep.folded_before = c.folded, rep.collapsed_before = c.collapsed;
  rep.coincident_before = c.coincident, rep.fold_edges_before = c.dihedral;
  rep.crossings_before = c.crossings;
  const ResampleResult start = *samples;
  std::vector<char> moved(static_cast<size_t>(n), 0);
  rep.iterations = untangle_rounds(query, options.iterations, colors, &st, &c, &bad, samples);
  // Reference rounds, then untangling rounds for what they leave, while the pairs fall.
  for (int pass = 0; pass < 4 && !references.empty() && c.crossings > 0; ++pass) {
    const ResampleResult before_references = *samples;
    const int pairs = c.crossings;
    rep.reference_rounds +=
        replace_from_references(references, options.reference_rounds, colors, &st, &c, samples);
    for (Eigen::Index v = 0; v < n; ++v)
      rep.from_reference += samples->positions.row(v) != before_references.positions.row(v);
    c = st.count(&bad);
    rep.iterations += untangle_rounds(query, options.iterations, colors, &st, &c, &bad, samples);
    if (c.crossings >= pairs) break;
  }
  for (Eigen::Index v = 0; v < n; ++v)
    moved[static_cast<size_t>(v)] = samples->positions.row(v) != start.positions.row(v);
  rep.bad_faces_after = c.bad, rep.folded_after = c.folded, rep.collapsed_after = c.collapsed;
  rep.coincident_after = c.coincident, rep.fold_edges_after = c.dihedral;
  rep.crossings_after = c.crossings;
  rep.num_repaired = static_cast<int>(std::count(moved.begin(), moved.end(), 1));
  rep.seconds = timer.seconds();
  if (report) *report = rep;
}

}  // namespace semireg::multires
