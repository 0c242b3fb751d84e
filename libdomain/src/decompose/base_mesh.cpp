// Paper §3.5: lift the planar triangulation, stitch the seams, clean and check the topology.
#include "semireg/domain/decompose/base_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/helpers.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/mesh/topology.hpp"

namespace semireg::domain {
using detail::cross2;

void BaseMeshOptions::validate() const {
  if (!(degenerate_area_tolerance >= 0.0) || !std::isfinite(degenerate_area_tolerance)) {
    std::ostringstream s;
    s << "base_mesh: degenerate_area_tolerance = " << degenerate_area_tolerance << " must be >= 0";
    throw InvalidOptions(s.str());
  }
  if (!(min_angle_deg >= 0.0 && min_angle_deg < 30.0)) {
    std::ostringstream s;
    s << "base_mesh: min_angle_deg = " << min_angle_deg << " must be in [0, 30)";
    throw InvalidOptions(s.str());
  }
}

std::string BaseMeshReport::brief() const {
  std::ostringstream s;
  s << num_vertices << " vertices, " << num_faces << " faces, chi " << euler_characteristic << ", "
    << num_boundary_loops << " boundary loops, " << num_stitched << " stitched, "
    << num_degenerate_removed << " degenerate removed, " << num_angle_repairs
    << " angle repairs, min angle " << min_angle_deg << " deg";
  return s.str();
}

namespace {

double signed_volume(const TriMesh& m) {
  double v = 0.0;
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : m.positions) c += p;
  if (!m.positions.empty()) c /= static_cast<double>(m.positions.size());
  for (const Face& f : m.faces)
    v += (m.positions[f[0]] - c).dot((m.positions[f[1]] - c).cross(m.positions[f[2]] - c));
  return v / 6.0;
}

double face_min_angle(const TriMesh& m, const Face& f) {
  return min_triangle_angle_deg(m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]);
}

// Base edges the repair must keep (sharp curves), with each vertex's number of kept edges.
class KeptEdges {
 public:
  void add(int a, int b) {
    if (a == b || !edges_.insert(key(a, b)).second) return;
    ++degree_[a];
    ++degree_[b];
  }
  bool contains(int a, int b) const { return edges_.count(key(a, b)) > 0; }
  bool on_curve(int v) const { return degree_.count(v) > 0; }
  //! u may go into w: u is on no kept edge, or an inner point (two kept edges) of one of which
  //! (u, w) is the first.
  bool may_collapse(int u, int w) const {
    const auto it = degree_.find(u);
    return it == degree_.end() || (it->second == 2 && contains(u, w));
  }
  void collapse(int u, int w) {
    if (!on_curve(u)) return;
    std::vector<int> others;
    for (const auto& e : edges_)
      if (e.first == u || e.second == u) others.push_back(e.first == u ? e.second : e.first);
    for (int x : others) remove(u, x);
    for (int x : others)
      if (x != w) add(w, x);
  }
  void split(int a, int b, int m) {
    if (!contains(a, b)) return;
    remove(a, b);
    add(a, m);
    add(m, b);
  }

 private:
  static std::pair<int, int> key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }
  void remove(int a, int b) {
    if (!edges_.erase(key(a, b))) return;
    for (int v : {a, b})
      if (--degree_[v] == 0) degree_.erase(v);
  }
  std::set<std::pair<int, int>> edges_;
  std::map<int, int> degree_;
};

// Local repair of faces with a small 3D angle (paper §3.6 leaves the base quality to the
// triangulation; the constraints can still force needles and caps): collapse the shortest edge
// of a needle into one of its endpoints, or flip the longest edge of a cap. Vertices never move
// (they stay exactly on the input surface); an operation is taken only if it keeps the topology
// (link condition, boundary untouched), keeps every touched face's 3D normal and uv orientation,
// and raises the smallest angle of the faces it touches. Returns the number of operations.
// Kept edges (the sharp curves' region boundaries) are never flipped; a vertex on them is never
// removed, and collapses only along its curve when it is an inner point of exactly one (the
// curve then follows the chord, still between the same regions).
class AngleRepair {
 public:
  AngleRepair(BaseMesh& b, std::vector<char>& on_boundary, const CutMesh& cut, KeptEdges& kept)
      : b_(b), bnd_(on_boundary), cut_(cut), kept_(kept) {
    // Real-boundary M1 vertices by input vertex (seam copies are not real boundary).
    const int nb = cut.num_boundary_edges();
    for (int i = 0; i < nb; ++i) {
      const bool real = cut.boundary_seam.empty() || cut.boundary_seam[i] < 0;
      const bool real_prev = cut.boundary_seam.empty() || cut.boundary_seam[(i + nb - 1) % nb] < 0;
      if (real && real_prev) loop_index_[cut.input_vertex[cut.boundary[i]]] = i;
    }
  }

  int run(double min_angle, int max_ops) {
    int ops = 0;
    std::vector<char> stuck;
    const Topology ref = analyze_topology(b_.mesh);
    while (ops < max_ops) {
      build();
      // Every operation is meant to keep the topology; one that does not anyway (a case the
      // local tests miss) is undone, and its face counts as stuck.
      const BaseMesh before = b_;
      const std::vector<char> bnd_before = bnd_;
      const KeptEdges kept_before = kept_;
      stuck.resize(b_.mesh.faces.size(), 0);
      int worst = -1;
      double worst_ang = min_angle;
      for (size_t f = 0; f < b_.mesh.faces.size(); ++f) {
        if (stuck[f]) continue;
        double a = face_min_angle(b_.mesh, b_.mesh.faces[f]);
        if (a < worst_ang) worst_ang = a, worst = static_cast<int>(f);
      }
      if (worst < 0) break;
      bool done = try_collapse(worst) || try_flip(worst) || try_split_boundary(worst) ||
                  try_remove_vertex(worst) || try_flip_collapse(worst, min_angle);
      if (!done) {
        // Last resort: let a changed face's normal turn by up to 90 degrees (not 60).
        min_normal_cos_ = 0.0;
        done = try_collapse(worst) || try_split_boundary(worst) || try_remove_vertex(worst) ||
               try_flip_collapse(worst, min_angle);
        min_normal_cos_ = 0.5;
        // Then two sharp-curve vertices joined by the face's edge merge (60 degrees again).
        if (!done) done = try_merge_kept(worst);
      }
      if (done) {
        const Topology now = analyze_topology(b_.mesh);
        if (!now.is_manifold() || !now.oriented ||
            now.euler_characteristic != ref.euler_characteristic ||
            now.num_boundary_loops != ref.num_boundary_loops ||
            now.num_components != ref.num_components) {
          b_ = before;
          bnd_ = bnd_before;
          kept_ = kept_before;
          ++num_undone_;
          stuck[worst] = 1;
          continue;
        }
        ++ops;
        stuck.assign(b_.mesh.faces.size(), 0);
      } else {
        stuck[worst] = 1;
      }
    }
    return ops;
  }

 private:
  void build() {
    const int nv = b_.mesh.num_vertices();
    vf_.assign(nv, {});
    for (size_t f = 0; f < b_.mesh.faces.size(); ++f)
      for (int v : b_.mesh.faces[f]) vf_[v].push_back(static_cast<int>(f));
  }
  const Vec3& xyz(int v) const { return b_.mesh.positions[v]; }
  Vec3 normal(const Face& f) const { return (xyz(f[1]) - xyz(f[0])).cross(xyz(f[2]) - xyz(f[0])); }
  static int corner(const Face& f, int v) {
    for (int i = 0; i < 3; ++i)
      if (f[i] == v) return i;
    return -1;
  }
  // Faces containing the directed or undirected edge (a, b).
  std::vector<int> edge_faces(int a, int b) const {
    std::vector<int> out;
    for (int f : vf_[a])
      if (corner(b_.mesh.faces[f], b) >= 0) out.push_back(f);
    return out;
  }
  std::set<int> neighbours(int v) const {
    std::set<int> n;
    for (int f : vf_[v])
      for (int w : b_.mesh.faces[f])
        if (w != v) n.insert(w);
    return n;
  }
  bool is_boundary_edge(int a, int b) const { return edge_faces(a, b).size() == 1; }

  // The valid collapse of a corner of the bad face with the best result.
  bool try_collapse(int f) {
    const Face t = b_.mesh.faces[f];
    const double old_min = face_min_angle(b_.mesh, t);
    double best = old_min;
    int bu = -1, bw = -1;
    // A corner of the bad face collapses into any neighbour: an edge of the face removes a
    // needle's short edge, another neighbour re-fans a cap's star without its flat vertex.
    for (int i = 0; i < 3; ++i)
      for (int w : neighbours(t[i])) {
        const int u = t[i];
        const double r = collapse(u, w, best, false);
        // Prefer removing a lifted region-curve point (no input vertex) on ties.
        if (r > best ||
            (bu >= 0 && r == best && b_.input_vertex[u] < 0 && b_.input_vertex[bu] >= 0))
          best = r, bu = u, bw = w;
      }
    return bu >= 0 && collapse(bu, bw, old_min, true) > old_min;
  }

  // Collapse u into w (u disappears).
  // Returns the smallest angle of the changed faces (-1 if the collapse is not valid or not
  // better than old_min); applies it only if `apply`.
  double collapse(int u, int w, double old_min, bool apply) {
    std::vector<int> shared = edge_faces(u, w);
    if (shared.empty() || shared.size() > 2) return -1.0;
    const bool edge_bnd = shared.size() == 1;
    if (bnd_[u] && !edge_bnd) return -1.0;  // the boundary must not move
    if (bnd_[u] && bnd_[w] && !edge_bnd) return -1.0;
    if (!bnd_[u] && bnd_[w] && edge_bnd) return -1.0;
    if (!kept_.may_collapse(u, w) && !(merge_kept_ && kept_.on_curve(w))) return -1.0;
    // Link condition.
    std::set<int> nu = neighbours(u), nw = neighbours(w), opp;
    for (int g : shared)
      for (int x : b_.mesh.faces[g])
        if (x != u && x != w) opp.insert(x);
    for (int x : nu)
      if (x != w && nw.count(x) && !opp.count(x)) return -1.0;
    if (static_cast<int>(b_.mesh.num_vertices()) <= 4) return -1.0;
    // uv copies of w (one per face corner).
    std::vector<Vec2> w_uv;
    for (int g : vf_[w]) w_uv.push_back(b_.face_uv[g][corner(b_.mesh.faces[g], w)]);
    // Candidate faces.
    std::vector<std::pair<int, Face>> changed;
    std::vector<std::array<Vec2, 3>> changed_uv;
    double new_min = 180.0;
    for (int g : vf_[u]) {
      if (std::find(shared.begin(), shared.end(), g) != shared.end()) continue;
      Face nf = b_.mesh.faces[g];
      const int cu = corner(nf, u);
      std::array<Vec2, 3> uv = b_.face_uv[g];
      const Vec2 from = uv[cu];
      double bd = 1e300;
      Vec2 to = from;
      for (const Vec2& q : w_uv)
        if ((q - from).squaredNorm() < bd) bd = (q - from).squaredNorm(), to = q;
      uv[cu] = to;
      const Vec3 n_old = normal(nf);
      nf[cu] = w;
      const Vec3 n_new = normal(nf);
      if (!(n_new.norm() > 0.0) ||
          n_new.dot(n_old) <= min_normal_cos_ * n_new.norm() * n_old.norm())
        return -1.0;
      if (!(cross2(uv[1] - uv[0], uv[2] - uv[0]) > 0.0)) return -1.0;
      new_min = std::min(new_min, face_min_angle(b_.mesh, nf));
      changed.emplace_back(g, nf);
      changed_uv.push_back(uv);
    }
    if (!(new_min > old_min)) return -1.0;
    if (!apply) return new_min;
    for (size_t i = 0; i < changed.size(); ++i) {
      b_.mesh.faces[changed[i].first] = changed[i].second;
      b_.face_uv[changed[i].first] = changed_uv[i];
    }
    std::vector<int> drop = shared;
    std::sort(drop.rbegin(), drop.rend());
    for (int g : drop) {
      b_.mesh.faces.erase(b_.mesh.faces.begin() + g);
      b_.face_uv.erase(b_.face_uv.begin() + g);
      b_.face_region.erase(b_.face_region.begin() + g);
    }
    kept_.collapse(u, w);
    // u stays as an unused vertex; build_base_mesh drops unused vertices afterwards.
    return new_min;
  }

  // Last resort with kept edges: a needle whose short edge joins two sharp-curve vertices that
  // may not collapse along one curve (two junctions, or points of two curves running close
  // together: anchor's 0.6 %-of-the-diagonal gap, on a flat face, between two curves' points).
  // The best collapse of one of the face's edges whose both ends are on kept curves; the kept
  // edges of the removed end then run to the other (the curves move by that edge's length),
  // under every test of collapse(). Only reached when no other step repairs the face.
  bool try_merge_kept(int f) {
    const Face t = b_.mesh.faces[f];
    const double old_min = face_min_angle(b_.mesh, t);
    double best = old_min;
    int bu = -1, bw = -1;
    merge_kept_ = true;
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 2; ++d) {
        const int u = t[(i + d) % 3], w = t[(i + 1 - d) % 3];
        if (!kept_.on_curve(u) || !kept_.on_curve(w)) continue;
        const double r = collapse(u, w, best, false);
        if (r > best) best = r, bu = u, bw = w;
      }
    const bool done = bu >= 0 && collapse(bu, bw, old_min, true) > old_min;
    merge_kept_ = false;
    return done;
  }

  // Every edge of the bad face: the valid flip with the best result.
  bool try_flip(int f) {
    double best = -1.0;
    int bk = -1;
    for (int k = 0; k < 3; ++k) {
      const double r = flip(f, k, false);
      if (r > best) best = r, bk = k;
    }
    return bk >= 0 && flip(f, bk, true) > 0.0;
  }

  // Remove an interior corner of the bad face and re-triangulate its star polygon with the
  // triangulation (over the polygon's diagonals, in uv) that maximises the smallest 3D angle.
  // A generalised collapse (a collapse is the fan from one neighbour): the star must not cross a
  // seam (one uv per vertex), every new triangle is positive in uv (so they tile the star
  // polygon, which is star-shaped around the removed vertex), no diagonal is an existing edge,
  // and no new normal turns more than allowed from the star's mean normal.
  bool try_remove_vertex(int f) {
    const Face t = b_.mesh.faces[f];
    const double old_min = face_min_angle(b_.mesh, t);
    double best = old_min;
    int best_u = -1;
    for (int u : t) {
      const double r = remove_vertex(u, false);
      if (r > best) best = r, best_u = u;
    }
    return best_u >= 0 && remove_vertex(best_u, true) > old_min;
  }

  double remove_vertex(int u, bool apply) {
    if (bnd_[u] || kept_.on_curve(u) || b_.mesh.num_vertices() <= 4) return -1.0;
    const std::vector<int> star = vf_[u];
    const int n = static_cast<int>(star.size());
    if (n < 3 || n > 24) return -1.0;
    // Link cycle (ccw) with one uv per vertex.
    std::unordered_map<int, std::pair<int, int>> next;  // a -> (b, face) for face (u, a, b)
    std::unordered_map<int, Vec2> uv_of;
    Vec2 uv_u = Vec2::Zero();
    Vec3 n_avg = Vec3::Zero();
    for (size_t s = 0; s < star.size(); ++s) {
      const int g = star[s];
      const Face& fg = b_.mesh.faces[g];
      const int c = corner(fg, u);
      const int a = fg[(c + 1) % 3], bb = fg[(c + 2) % 3];
      const auto& fu = b_.face_uv[g];
      if (s == 0) uv_u = fu[c];
      if ((fu[c] - uv_u).norm() > 1e-12) return -1.0;
      for (auto [x, q] :
           {std::pair<int, Vec2>{a, fu[(c + 1) % 3]}, std::pair<int, Vec2>{bb, fu[(c + 2) % 3]}}) {
        auto it = uv_of.find(x);
        if (it == uv_of.end())
          uv_of.emplace(x, q);
        else if ((it->second - q).norm() > 1e-12)
          return -1.0;
      }
      if (!next.emplace(a, std::make_pair(bb, g)).second) return -1.0;
      n_avg += normal(fg);
    }
    std::vector<int> poly, poly_face;
    int x = b_.mesh.faces[star[0]][(corner(b_.mesh.faces[star[0]], u) + 1) % 3];
    for (int s = 0; s < n; ++s) {
      auto it = next.find(x);
      if (it == next.end()) return -1.0;
      poly.push_back(x);
      poly_face.push_back(it->second.second);
      x = it->second.first;
    }
    if (x != poly[0]) return -1.0;
    {
      std::vector<int> sorted = poly;
      std::sort(sorted.begin(), sorted.end());
      if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return -1.0;
    }
    // best[i][j]: the best smallest angle triangulating poly[i..j] (closing edge j-i).
    std::vector<std::vector<double>> best(n, std::vector<double>(n, -1.0));
    std::vector<std::vector<int>> split(n, std::vector<int>(n, -1));
    auto diagonal_ok = [&](int i, int j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) return true;
      return neighbours(poly[i]).count(poly[j]) == 0;
    };
    for (int i = 0; i + 1 < n; ++i) best[i][i + 1] = 180.0;
    for (int len = 2; len < n; ++len)
      for (int i = 0; i + len < n; ++i) {
        const int j = i + len;
        if (!diagonal_ok(i, j)) continue;
        for (int k = i + 1; k < j; ++k) {
          if (best[i][k] < 0.0 || best[k][j] < 0.0) continue;
          const Vec2 &a = uv_of[poly[i]], &b = uv_of[poly[k]], &c = uv_of[poly[j]];
          if (!(cross2(b - a, c - a) > 0.0)) continue;
          const Vec3& pa = xyz(poly[i]);
          const Vec3 nn = (xyz(poly[k]) - pa).cross(xyz(poly[j]) - pa);
          if (!(nn.norm() > 0.0) || nn.dot(n_avg) <= min_normal_cos_ * nn.norm() * n_avg.norm())
            continue;
          const double r = std::min(
              {best[i][k], best[k][j], min_triangle_angle_deg(pa, xyz(poly[k]), xyz(poly[j]))});
          if (r > best[i][j]) best[i][j] = r, split[i][j] = k;
        }
      }
    const double result = best[0][n - 1];
    if (!(result > 0.0) || result >= 180.0) return -1.0;
    if (!apply) return result;
    std::vector<Face> nf;
    std::vector<std::array<Vec2, 3>> nuv;
    std::vector<int> nreg;
    std::vector<std::pair<int, int>> todo{{0, n - 1}};
    while (!todo.empty()) {
      auto [i, j] = todo.back();
      todo.pop_back();
      if (j - i < 2) continue;
      const int k = split[i][j];
      nf.push_back({poly[i], poly[k], poly[j]});
      nuv.push_back({uv_of[poly[i]], uv_of[poly[k]], uv_of[poly[j]]});
      nreg.push_back(b_.face_region[poly_face[i]]);
      todo.push_back({i, k});
      todo.push_back({k, j});
    }
    std::vector<int> slots = star;
    std::sort(slots.begin(), slots.end());
    for (size_t s = 0; s < nf.size(); ++s) {
      b_.mesh.faces[slots[s]] = nf[s];
      b_.face_uv[slots[s]] = nuv[s];
      b_.face_region[slots[s]] = nreg[s];
    }
    for (size_t s = slots.size(); s-- > nf.size();) {
      b_.mesh.faces.erase(b_.mesh.faces.begin() + slots[s]);
      b_.face_uv.erase(b_.face_uv.begin() + slots[s]);
      b_.face_region.erase(b_.face_region.begin() + slots[s]);
    }
    return result;
  }

  // Faces below min_angle and the smallest angle of the whole base.
  void stats(double min_angle, int* bad, double* smallest) const {
    *bad = 0;
    *smallest = 180.0;
    for (const Face& g : b_.mesh.faces) {
      const double a = face_min_angle(b_.mesh, g);
      *bad += a < min_angle;
      *smallest = std::min(*smallest, a);
    }
  }

  // Two steps when no single operation helps: a flip in the star of a corner of the bad face
  // (typically the face that would fold in uv or 3D) that need not raise its own two faces'
  // angles, then a collapse of a corner of the bad face. Kept only if, together, they reduce the
  // number of faces below min_angle and do not lower the smallest angle of the base; both steps
  // keep the topology (link condition, no existing edge re-created, no flip across a seam).
  bool try_flip_collapse(int f, double min_angle) {
    const Face t = b_.mesh.faces[f];
    // Costly (whole-base checks per candidate): tried at most once per face and normal limit,
    // and at most max_two_step_ times per run, so a base with hundreds of bad faces stays fast.
    std::array<int, 4> key{t[0], t[1], t[2], min_normal_cos_ > 0.25 ? 1 : 0};
    std::sort(key.begin(), key.begin() + 3);
    if (two_step_calls_ >= max_two_step_ || !two_step_failed_.insert(key).second) return false;
    ++two_step_calls_;
    int bad0 = 0;
    double small0 = 0.0;
    stats(min_angle, &bad0, &small0);
    const auto faces0 = b_.mesh.faces;
    const auto uv0 = b_.face_uv;
    const auto region0 = b_.face_region;
    const KeptEdges kept0 = kept_;
    auto restore = [&](const std::vector<Face>& fc, const std::vector<std::array<Vec2, 3>>& uv,
                       const std::vector<int>& rg, const KeptEdges& kp) {
      b_.mesh.faces = fc;
      b_.face_uv = uv;
      b_.face_region = rg;
      kept_ = kp;
      build();
    };
    std::set<std::pair<int, int>> tried;
    for (int i = 0; i < 3; ++i) {
      const std::vector<int> star = vf_[t[i]];
      for (int g : star)
        for (int k = 0; k < 3; ++k) {
          const Face& fg = b_.mesh.faces[g];
          const int a = fg[k], bb = fg[(k + 1) % 3];
          if (!tried.insert({std::min(a, bb), std::max(a, bb)}).second) continue;
          if (!(flip(g, k, true, false) > 0.0)) continue;
          build();
          const auto faces1 = b_.mesh.faces;
          const auto uv1 = b_.face_uv;
          const auto region1 = b_.face_region;
          const KeptEdges kept1 = kept_;
          auto better = [&]() {
            build();
            int bad1 = 0;
            double small1 = 0.0;
            stats(min_angle, &bad1, &small1);
            if (bad1 < bad0 && small1 >= small0) return true;
            restore(faces1, uv1, region1, kept1);
            return false;
          };
          for (int j = 0; j < 3; ++j) {
            const int u = t[j];
            for (int w : neighbours(u))
              if (collapse(u, w, -1.0, true) > -1.0 && better()) return true;
            if (remove_vertex(u, true) > 0.0 && better()) return true;
          }
          // Or a second flip in the same stars.
          for (int j = 0; j < 3; ++j) {
            const std::vector<int> star2 = vf_[t[j]];
            for (int g2 : star2)
              for (int k2 = 0; k2 < 3; ++k2)
                if (flip(g2, k2, true, false) > 0.0 && better()) return true;
          }
          restore(faces0, uv0, region0, kept0);
        }
    }
    return false;
  }

  // Flip edge k of face f (corners k, k+1); the new smallest angle, or -1 if not valid/better
  // (better is not asked when !require_better: the first step of try_flip_collapse).
  double flip(int f, int k, bool apply, bool require_better = true) {
    const Face t = b_.mesh.faces[f];
    const int a = t[k], bb = t[(k + 1) % 3], c = t[(k + 2) % 3];
    std::vector<int> sh = edge_faces(a, bb);
    if (sh.size() != 2) return -1.0;
    const int g = sh[0] == f ? sh[1] : sh[0];
    const Face& o = b_.mesh.faces[g];
    const int cb = corner(o, bb), ca = corner(o, a);
    if (ca < 0 || cb < 0 || (cb + 1) % 3 != ca) return -1.0;  // o must be (bb, a, d)
    const int d = o[(ca + 1) % 3];
    if (d == c || neighbours(c).count(d)) return -1.0;  // edge (c, d) exists already
    if (kept_.contains(a, bb)) return -1.0;             // a sharp curve stays
    // Both faces must see a and bb at the same uv (not across a seam).
    const auto& uf = b_.face_uv[f];
    const auto& ug = b_.face_uv[g];
    const Vec2 ua = uf[k], ub = uf[(k + 1) % 3], uc = uf[(k + 2) % 3], ud = ug[(ca + 1) % 3];
    if ((ug[ca] - ua).norm() > 1e-12 || (ug[cb] - ub).norm() > 1e-12) return -1.0;
    const Face n1{a, d, c}, n2{bb, c, d};
    const std::array<Vec2, 3> v1{ua, ud, uc}, v2{ub, uc, ud};
    if (!(cross2(v1[1] - v1[0], v1[2] - v1[0]) > 0.0) ||
        !(cross2(v2[1] - v2[0], v2[2] - v2[0]) > 0.0))
      return -1.0;
    const double old_min = std::min(face_min_angle(b_.mesh, t), face_min_angle(b_.mesh, o));
    const double new_min = std::min(face_min_angle(b_.mesh, n1), face_min_angle(b_.mesh, n2));
    if (require_better && !(new_min > old_min)) return -1.0;
    if (!(new_min > 0.0)) return -1.0;
    const Vec3 ref = normal(t).normalized() + normal(o).normalized();
    if (normal(n1).dot(ref) <= 0.0 || normal(n2).dot(ref) <= 0.0) return -1.0;
    if (!apply) return new_min;
    b_.mesh.faces[f] = n1;
    b_.face_uv[f] = v1;
    b_.mesh.faces[g] = n2;
    b_.face_uv[g] = v2;
    return new_min;
  }

  // A cap whose long edge is a real boundary edge: split that edge at the input boundary vertex
  // between its ends that gives the best angles (its uv goes on the uv chord at the same
  // arc-length fraction, like the rest of the base boundary, which follows chords in uv).
  bool try_split_boundary(int f) {
    const Face t = b_.mesh.faces[f];
    const double old_min = face_min_angle(b_.mesh, t);
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], bb = t[(k + 1) % 3], c = t[(k + 2) % 3];
      if (!is_boundary_edge(a, bb)) continue;
      const int ia = b_.input_vertex[a], ib = b_.input_vertex[bb];
      auto fa = loop_index_.find(ia), fb = loop_index_.find(ib);
      if (ia < 0 || ib < 0 || fa == loop_index_.end() || fb == loop_index_.end()) continue;
      const int nb = cut_.num_boundary_edges();
      // The shorter arc between them (the base edge's chain of input boundary vertices).
      const int fwd = (fb->second - fa->second + nb) % nb;
      const int dir = fwd <= nb - fwd ? 1 : -1;
      const int len = dir > 0 ? fwd : nb - fwd;
      if (len < 2) continue;
      std::vector<int> chain;  // M1 vertices from a to b
      for (int s = 0; s <= len; ++s)
        chain.push_back(cut_.boundary[((fa->second + dir * s) % nb + nb) % nb]);
      std::vector<double> arc(chain.size(), 0.0);
      for (size_t s = 1; s < chain.size(); ++s)
        arc[s] =
            arc[s - 1] + (cut_.mesh.positions[chain[s]] - cut_.mesh.positions[chain[s - 1]]).norm();
      if (!(arc.back() > 0.0)) continue;
      const Vec2 ua = b_.face_uv[f][k], ub = b_.face_uv[f][(k + 1) % 3],
                 uc = b_.face_uv[f][(k + 2) % 3];
      const Vec3 n_old = normal(t);
      double best = old_min;
      int best_s = -1;
      for (size_t s = 1; s + 1 < chain.size(); ++s) {
        const int iv = cut_.input_vertex[chain[s]];
        if (used_input(iv)) continue;
        const Vec3& m = cut_.mesh.positions[chain[s]];
        const Vec2 um = ua + (arc[s] / arc.back()) * (ub - ua);
        const Vec3 n1 = (m - xyz(a)).cross(xyz(c) - xyz(a)), n2 = (xyz(bb) - m).cross(xyz(c) - m);
        if (n1.dot(n_old) <= min_normal_cos_ * n1.norm() * n_old.norm() ||
            n2.dot(n_old) <= min_normal_cos_ * n2.norm() * n_old.norm())
          continue;
        if (!(cross2(um - ua, uc - ua) > 0.0) || !(cross2(ub - um, uc - um) > 0.0)) continue;
        const double r = std::min(min_triangle_angle_deg(xyz(a), m, xyz(c)),
                                  min_triangle_angle_deg(m, xyz(bb), xyz(c)));
        if (r > best) best = r, best_s = static_cast<int>(s);
      }
      if (best_s < 0) continue;
      const int mv = b_.mesh.num_vertices();
      b_.mesh.positions.push_back(cut_.mesh.positions[chain[best_s]]);
      b_.input_vertex.push_back(cut_.input_vertex[chain[best_s]]);
      bnd_.push_back(1);
      const Vec2 um = ua + (arc[best_s] / arc.back()) * (ub - ua);
      b_.mesh.faces[f] = {a, mv, c};
      b_.face_uv[f] = {ua, um, uc};
      b_.mesh.faces.push_back({mv, bb, c});
      b_.face_uv.push_back({um, ub, uc});
      b_.face_region.push_back(b_.face_region[f]);
      kept_.split(a, bb, mv);
      return true;
    }
    return false;
  }

  bool used_input(int iv) const {
    for (int v : b_.input_vertex)
      if (v == iv) return true;
    return false;
  }

  int num_undone_ = 0;
  bool merge_kept_ = false;  // collapse() may merge two kept-curve vertices (try_merge_kept)
  int two_step_calls_ = 0;
  static constexpr int max_two_step_ = 64;
  std::set<std::array<int, 4>> two_step_failed_;
  double min_normal_cos_ = 0.5;  // a changed face's normal may turn by at most acos(this)
  BaseMesh& b_;
  std::vector<char>& bnd_;
  const CutMesh& cut_;
  KeptEdges& kept_;
  std::unordered_map<int, int>
      loop_index_;  // input vertex -> index in cut.boundary (real boundary)
  std::vector<std::vector<int>> vf_;
};

// The small-angle repair of a freshly lifted base (`base_of`: triangulation vertex -> base
// vertex, for the kept edges); the number of operations.
int repair_small_angles(BaseMesh& out, const CutMesh& cut, const std::vector<int>& base_of,
                        const std::vector<std::array<int, 2>>& kept_edges, double min_angle) {
  const Topology t0 = analyze_topology(out.mesh);
  if (!t0.is_manifold() || !t0.oriented) return 0;
  std::vector<char> on_boundary(out.mesh.num_vertices(), 0);
  std::map<std::pair<int, int>, int> count;
  for (const Face& f : out.mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, n] : count)
    if (n == 1) on_boundary[e.first] = on_boundary[e.second] = 1;
  KeptEdges kept;
  const int nt = static_cast<int>(base_of.size());
  for (const auto& [a, b] : kept_edges) {
    if (a < 0 || b < 0 || a >= nt || b >= nt)
      throw InvalidInput("base_mesh: kept edge vertex out of range");
    if (base_of[a] >= 0 && base_of[b] >= 0) kept.add(base_of[a], base_of[b]);
  }
  AngleRepair repair(out, on_boundary, cut, kept);
  return repair.run(min_angle, 4 * static_cast<int>(out.mesh.faces.size()) + 16);
}

}  // namespace

BaseMesh build_base_mesh(const PlanarTriangulation& tri, const CutMesh& cut, const TriMesh& input,
                         const BaseMeshOptions& options, BaseMeshReport* report,
                         const std::vector<std::array<int, 2>>& kept_edges) {
  Timer timer;
  options.validate();
  const int nt = static_cast<int>(tri.vertices.size());
  if (tri.triangle_region.size() != tri.triangles.size())
    throw InvalidInput("base_mesh: triangle_region does not match the triangles");
  BaseMeshReport rep;

  // Stitch: one base vertex per input vertex (copies on the two sides of a seam merge), and one
  // per triangulation vertex without a cut vertex (region-curve points).
  std::vector<int> base_of(nt, -1);
  std::unordered_map<int, int> by_input;
  BaseMesh out;
  auto base_vertex = [&](int t) {
    if (base_of[t] >= 0) return base_of[t];
    const SimplifiedVertex& v = tri.vertices[t];
    int iv = -1;
    if (v.cut_vertex >= 0) {
      if (v.cut_vertex >= static_cast<int>(cut.input_vertex.size()))
        throw InvalidInput("base_mesh: cut vertex " + std::to_string(v.cut_vertex) +
                           " out of range");
      iv = cut.input_vertex[v.cut_vertex];
      auto it = by_input.find(iv);
      if (it != by_input.end()) {
        ++rep.num_stitched;
        return base_of[t] = it->second;
      }
    }
    int id = out.mesh.num_vertices();
    // Boundary (and Steiner) vertices sit exactly on M1 vertices.
    out.mesh.positions.push_back(v.cut_vertex >= 0 ? cut.mesh.positions[v.cut_vertex] : v.position);
    out.input_vertex.push_back(iv);
    if (iv >= 0) by_input.emplace(iv, id);
    return base_of[t] = id;
  };

  const double diag = bbox_diagonal(input);
  const double area_tol = options.degenerate_area_tolerance * diag * diag;
  for (size_t f = 0; f < tri.triangles.size(); ++f) {
    const Face& t = tri.triangles[f];
    for (int v : t)
      if (v < 0 || v >= nt) throw InvalidInput("base_mesh: triangle vertex out of range");
    Face b{base_vertex(t[0]), base_vertex(t[1]), base_vertex(t[2])};
    if (b[0] == b[1] || b[1] == b[2] || b[0] == b[2]) {
      ++rep.num_degenerate_removed;
      continue;
    }
    const Vec3 &p0 = out.mesh.positions[b[0]], &p1 = out.mesh.positions[b[1]],
               &p2 = out.mesh.positions[b[2]];
    if (0.5 * (p1 - p0).cross(p2 - p0).norm() <= area_tol) {
      ++rep.num_degenerate_removed;
      continue;
    }
    out.mesh.faces.push_back(b);
    out.face_region.push_back(tri.triangle_region[f]);
    out.face_uv.push_back({tri.vertices[t[0]].uv, tri.vertices[t[1]].uv, tri.vertices[t[2]].uv});
  }
  if (out.mesh.faces.empty()) throw ProcessingError("base_mesh: no face left after cleaning");

  // Small-angle repair (before unused vertices are dropped: collapses leave their vertex unused).
  if (options.min_angle_deg > 0.0)
    rep.num_angle_repairs =
        repair_small_angles(out, cut, base_of, kept_edges, options.min_angle_deg);

  // Drop vertices no face uses (e.g. a vertex whose faces were all degenerate).
  {
    std::vector<int> used(out.mesh.num_vertices(), -1);
    int n = 0;
    for (const Face& f : out.mesh.faces)
      for (int v : f)
        if (used[v] < 0) used[v] = n++;
    if (n != out.mesh.num_vertices()) {
      std::vector<Vec3> pos(n);
      std::vector<int> iv(n);
      for (int v = 0; v < out.mesh.num_vertices(); ++v)
        if (used[v] >= 0) pos[used[v]] = out.mesh.positions[v], iv[used[v]] = out.input_vertex[v];
      for (Face& f : out.mesh.faces)
        for (int& v : f) v = used[v];
      out.mesh.positions = std::move(pos);
      out.input_vertex = std::move(iv);
    }
  }

  // Checks: the base mesh must have the input's topology.
  Topology in = analyze_topology(input);
  Topology bt = analyze_topology(out.mesh);
  std::ostringstream why;
  if (!bt.is_manifold())
    why << bt.num_nonmanifold_edges << " non-manifold edges and " << bt.num_nonmanifold_vertices
        << " non-manifold vertices";
  else if (!bt.oriented)
    why << "faces are not consistently oriented";
  else if (bt.num_components != in.num_components)
    why << bt.num_components << " components instead of " << in.num_components;
  else if (bt.euler_characteristic != in.euler_characteristic)
    why << "Euler characteristic " << bt.euler_characteristic << " instead of the input's "
        << in.euler_characteristic;
  else if (bt.num_boundary_loops != in.num_boundary_loops)
    why << bt.num_boundary_loops << " boundary loops instead of the input's "
        << in.num_boundary_loops;
  else if (in.num_boundary_loops == 0 && signed_volume(input) * signed_volume(out.mesh) <= 0.0)
    why << "orientation flipped (signed volume changed sign)";
  if (why.str().empty() && options.min_angle_deg > 0.0) {
    int bad = 0;
    double worst = 180.0;
    for (const Face& f : out.mesh.faces) {
      double a = face_min_angle(out.mesh, f);
      bad += a < options.min_angle_deg;
      worst = std::min(worst, a);
    }
    if (bad > 0)
      why << bad << " faces keep a 3D angle below " << options.min_angle_deg
          << " degrees (smallest " << worst << ") after " << rep.num_angle_repairs
          << " collapses/flips";
  }
  if (!why.str().empty())
    throw ProcessingError("base_mesh: the lifted triangulation is not a valid base mesh: " +
                          why.str() + " (" + std::to_string(out.mesh.num_faces()) + " faces)");

  rep.num_vertices = out.mesh.num_vertices();
  rep.num_faces = out.mesh.num_faces();
  rep.euler_characteristic = bt.euler_characteristic;
  rep.num_boundary_loops = bt.num_boundary_loops;
  rep.min_angle_deg = 180.0;
  for (const Face& f : out.mesh.faces)
    rep.min_angle_deg =
        std::min(rep.min_angle_deg,
                 min_triangle_angle_deg(out.mesh.positions[f[0]], out.mesh.positions[f[1]],
                                        out.mesh.positions[f[2]]));
  rep.seconds = timer.seconds();
  if (report) *report = std::move(rep);
  return out;
}

}  // namespace semireg::domain
