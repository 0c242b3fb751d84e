// Validation and repair of an input mesh (docs/io.md describes each check and why).
#include "semireg/domain/mesh/validate.hpp"

#include <cmath>
#include <cstdio>
#include <deque>
#include <nlohmann/json.hpp>
#include <set>
#include <unordered_map>

#include "io/io_detail.hpp"
#include "mesh/mesh_graph.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/position_key.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/warning.hpp"

namespace semireg::domain {

void ValidateOptions::validate() const {
  if (!std::isfinite(zero_area_tolerance) || zero_area_tolerance < 0.0)
    throw InvalidOptions("ValidateOptions.zero_area_tolerance = " +
                         std::to_string(zero_area_tolerance) + ": must be finite and >= 0");
}

namespace {

using detail::format_point;

// A working copy that remembers, for every vertex and face, its index in the caller's mesh,
// so that messages name elements the user can find in the file.
struct Work {
  TriMesh mesh;
  std::vector<int> vertex_origin;
  std::vector<int> face_origin;
};

std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string vertex_name(const Work& w, int v) {
  return "vertex " + std::to_string(w.vertex_origin[v]) + " at " +
         format_point(w.mesh.positions[v]);
}

// Removes faces that repeat the vertex set of an earlier face; returns how many.
int remove_duplicate_faces(Work& w) {
  std::vector<std::pair<std::array<int, 3>, int>> keys(w.mesh.faces.size());
  for (std::size_t f = 0; f < w.mesh.faces.size(); ++f) {
    std::array<int, 3> k = w.mesh.faces[f];
    std::sort(k.begin(), k.end());
    keys[f] = {k, static_cast<int>(f)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<char> drop(w.mesh.faces.size(), 0);
  int n = 0;
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) {
      drop[keys[i].second] = 1;  // the later face of the pair (sorted by index within equal keys)
      ++n;
    }
  if (n == 0) return 0;
  std::size_t out = 0;
  for (std::size_t f = 0; f < w.mesh.faces.size(); ++f)
    if (!drop[f]) {
      w.mesh.faces[out] = w.mesh.faces[f];
      w.face_origin[out] = w.face_origin[f];
      ++out;
    }
  w.mesh.faces.resize(out);
  w.face_origin.resize(out);
  return n;
}

// Drops vertices no face references, renumbering faces; returns how many.
int remove_unreferenced_vertices(Work& w) {
  const int nv = w.mesh.num_vertices();
  std::vector<int> remap(static_cast<std::size_t>(nv), -1);
  for (const Face& t : w.mesh.faces)
    for (int v : t) remap[v] = 0;
  int next = 0;
  for (int v = 0; v < nv; ++v)
    if (remap[v] == 0) {
      remap[v] = next;
      w.mesh.positions[next] = w.mesh.positions[v];
      if (w.mesh.has_colors()) w.mesh.colors[next] = w.mesh.colors[v];
      w.vertex_origin[next] = w.vertex_origin[v];
      ++next;
    }
  for (Face& t : w.mesh.faces)
    for (int& v : t) v = remap[v];
  w.mesh.positions.resize(next);
  if (w.mesh.has_colors()) w.mesh.colors.resize(next);
  w.vertex_origin.resize(next);
  return nv - next;
}

struct NonManifoldEdges {
  int count = 0;
  int first = -1;  // edge id in the table
  detail::EdgeTable table;
};

NonManifoldEdges find_nonmanifold_edges(const TriMesh& m) {
  NonManifoldEdges r;
  r.table = detail::build_edge_table(m);
  for (int e = 0; e < r.table.num_edges(); ++e)
    if (r.table.num_faces(e) > 2 && r.count++ == 0) r.first = e;
  return r;
}

// Welds vertices with bit-identical positions (-0 == +0) into the first of them. Faces that
// then repeat a vertex (they had a zero-length edge) are dropped. Returns the number of welded
// vertices; `collapsed` gets the number of dropped faces, `first_collapsed` the input index of
// the first of them.
int weld_coincident(Work& w, int& collapsed, int& first_collapsed) {
  PositionMap<int> first;
  first.reserve(w.mesh.positions.size());
  std::vector<int> rep(w.mesh.positions.size());
  int welded = 0;
  for (std::size_t v = 0; v < w.mesh.positions.size(); ++v) {
    const Vec3& p = w.mesh.positions[v];
    auto [it, inserted] = first.emplace(position_key(p.x(), p.y(), p.z()), static_cast<int>(v));
    rep[v] = it->second;
    if (!inserted) ++welded;
  }
  collapsed = 0;
  if (welded == 0) return 0;
  // Tags move to the vertex their vertex merges into (still an input index: remap_tags).
  const int n = static_cast<int>(rep.size());
  auto to_rep = [&](int v) { return v >= 0 && v < n ? rep[static_cast<std::size_t>(v)] : v; };
  for (CreaseEdge& c : w.mesh.creases) c.v0 = to_rep(c.v0), c.v1 = to_rep(c.v1);
  for (CornerVertex& c : w.mesh.corners) c.v = to_rep(c.v);
  std::size_t out = 0;
  for (std::size_t f = 0; f < w.mesh.faces.size(); ++f) {
    Face t = w.mesh.faces[f];
    for (int& v : t) v = rep[v];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      if (collapsed++ == 0) first_collapsed = w.face_origin[f];
      continue;
    }
    w.mesh.faces[out] = t;
    w.face_origin[out] = w.face_origin[f];
    ++out;
  }
  w.mesh.faces.resize(out);
  w.face_origin.resize(out);
  return welded;
}

// Gives every fan of a pinched vertex but the first its own copy. Returns #pinched vertices;
// `added` gets the number of new vertices.
int split_pinched(Work& w, int& added) {
  const detail::EdgeTable et = detail::build_edge_table(w.mesh);
  detail::UnionFind fans = detail::corner_fans(w.mesh, et);
  const int nv = w.mesh.num_vertices();
  std::vector<int> vertex_of_root(w.mesh.faces.size() * 3, -1);
  std::vector<char> has_fan(static_cast<std::size_t>(nv), 0),
      pinched(static_cast<std::size_t>(nv), 0);
  int num_pinched = 0;
  added = 0;
  for (std::size_t f = 0; f < w.mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = w.mesh.faces[f][k];
      const int r = fans.find(static_cast<int>(3 * f + k));
      if (vertex_of_root[r] < 0) {
        if (!has_fan[v]) {
          has_fan[v] = 1;
          vertex_of_root[r] = v;
        } else {
          if (!pinched[v]) {
            pinched[v] = 1;
            ++num_pinched;
          }
          vertex_of_root[r] = w.mesh.num_vertices();
          w.mesh.positions.push_back(w.mesh.positions[v]);
          if (w.mesh.has_colors()) w.mesh.colors.push_back(w.mesh.colors[v]);
          w.vertex_origin.push_back(w.vertex_origin[v]);
          ++added;
        }
      }
      w.mesh.faces[f][k] = vertex_of_root[r];
    }
  return num_pinched;
}

// Flips faces so that each component is consistently oriented, keeping the orientation of the
// majority of its faces. Returns #flipped; `nonorientable` / `first_bad_face` report failures.
int orient(Work& w, bool apply, int& nonorientable, int& first_bad_face) {
  const detail::EdgeTable et = detail::build_edge_table(w.mesh);
  const int nf = w.mesh.num_faces();
  std::vector<signed char> flip(static_cast<std::size_t>(nf), -1);
  nonorientable = 0;
  first_bad_face = -1;
  int flipped = 0;
  std::vector<int> members;
  std::deque<int> queue;
  for (int seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    members.clear();
    bool ok = true;
    flip[seed] = 0;
    queue.push_back(seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int h = 3 * f + k, e = et.edge_of[h];
        if (et.num_faces(e) != 2) continue;
        const int h0 = et.halfedges[et.start[e]], h1 = et.halfedges[et.start[e] + 1];
        const int h2 = h0 == h ? h1 : h0, g = h2 / 3;
        const bool same_dir = detail::halfedge_from(w.mesh, h) == detail::halfedge_from(w.mesh, h2);
        const signed char want = static_cast<signed char>(flip[f] ^ (same_dir ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want && ok) {
          ok = false;
          if (nonorientable++ == 0) first_bad_face = g;
        }
      }
    }
    if (!ok) continue;
    std::size_t num_flip = 0;
    for (int f : members) num_flip += flip[f];
    const bool invert = 2 * num_flip > members.size();
    for (int f : members) {
      if ((flip[f] != 0) != invert) {
        if (apply) std::swap(w.mesh.faces[f][1], w.mesh.faces[f][2]);
        ++flipped;
      }
    }
  }
  return flipped;
}

// The input's crease and corner tags (indices of the caller's mesh) on the repaired mesh: a
// welded vertex keeps the tags of all it merged, a split one gives them to every copy; a crease
// whose edge the repairs removed is dropped (counted). Returns the number dropped.
int remap_tags(Work& w) {
  TriMesh& m = w.mesh;
  if (!m.has_creases()) return 0;
  std::vector<std::vector<int>> now(w.vertex_origin.size());
  int max_origin = -1;
  for (int v : w.vertex_origin) max_origin = std::max(max_origin, v);
  now.assign(static_cast<std::size_t>(max_origin) + 1, {});
  for (std::size_t v = 0; v < w.vertex_origin.size(); ++v)
    if (w.vertex_origin[v] >= 0)
      now[static_cast<std::size_t>(w.vertex_origin[v])].push_back(int(v));
  std::set<std::pair<int, int>> edges;
  for (const Face& t : m.faces)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  auto copies = [&](int v) -> const std::vector<int>& {
    static const std::vector<int> none;
    return v >= 0 && v < static_cast<int>(now.size()) ? now[static_cast<std::size_t>(v)] : none;
  };
  std::vector<CreaseEdge> creases;
  int dropped = 0;
  for (const CreaseEdge& c : m.creases) {
    const std::size_t before = creases.size();
    for (int a : copies(c.v0))
      for (int b : copies(c.v1))
        if (edges.count(std::minmax(a, b))) creases.push_back({a, b, c.sharpness});
    dropped += creases.size() == before ? 1 : 0;
  }
  std::vector<CornerVertex> corners;
  for (const CornerVertex& c : m.corners) {
    for (int v : copies(c.v)) corners.push_back({v, c.sharpness});
    dropped += copies(c.v).empty() ? 1 : 0;
  }
  m.creases = std::move(creases);
  m.corners = std::move(corners);
  return dropped;
}

// validate_and_repair() as a short driver over its named checks and repairs (issue 14). A
// check that no repair can fix ends in fail(), which stores the report and throws.
class Validator {
 public:
  Validator(const std::string& name, const ValidateOptions& options, ValidationReport* report)
      : name_(name), options_(options), report_(report) {
    if (report_) rep_.read = report_->read;
    rep_.name = name;
  }

  TriMesh run(TriMesh input) {
    rep_.num_input_vertices = input.num_vertices();
    rep_.num_input_faces = input.num_faces();
    check_elements(input);
    count_input(input);
    Work w = start_work(std::move(input));
    weld_and_remove_duplicates(w);
    remove_unreferenced(w);
    check_nonmanifold_edges(w);
    split_pinched_vertices(w);
    orient_faces(w);
    check_zero_area(w);
    if (const int dropped = remap_tags(w))
      rep_.warnings.push_back(coded_warning(
          "validate.tags-dropped",
          std::to_string(dropped) +
              " crease/corner tags dropped: the repairs above removed their edge or vertex",
          "Try tagging the repaired mesh (semireg info lists the repairs)"));
    rep_.topology = analyze_topology(w.mesh);
    finish();
    return std::move(w.mesh);
  }

 private:
  void finish() {
    rep_.seconds = timer_.seconds();
    if (report_) *report_ = rep_;
  }
  [[noreturn]] void fail(const std::string& message) {
    rep_.errors.push_back(message);
    finish();
    throw InvalidInput(name_ + ": " + message);
  }

  // Element checks that no repair can fix.
  void check_elements(const TriMesh& input) {
    const int nv = input.num_vertices();
    if (input.faces.empty())
      fail(nv == 0 ? std::string("no vertices and no faces")
                   : "no faces (" + std::to_string(nv) + " vertices only: a point cloud?)");
    if (input.has_colors() && input.colors.size() != input.positions.size())
      fail(std::to_string(input.colors.size()) + " colours for " + std::to_string(nv) +
           " vertices");
    check_coordinates(input);
    check_indices(input);
    check_repeated_vertices(input);
  }

  void check_coordinates(const TriMesh& input) {
    int first = -1;
    for (int v = 0; v < input.num_vertices(); ++v)
      if (!input.positions[v].allFinite() && rep_.num_nonfinite_coordinates++ == 0) first = v;
    if (rep_.num_nonfinite_coordinates > 0)
      fail(std::to_string(rep_.num_nonfinite_coordinates) +
           " vertices with non-finite coordinates (first: vertex " + std::to_string(first) +
           " at " + format_point(input.positions[first]) + ")");
  }

  void check_indices(const TriMesh& input) {
    const int nv = input.num_vertices();
    std::string first_text;
    for (int f = 0; f < input.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int i = input.faces[f][k];
        if ((i < 0 || i >= nv) && rep_.num_out_of_range_indices++ == 0)
          first_text = "face " + std::to_string(f) + " corner " + std::to_string(k) + " = " +
                       std::to_string(i) + ", the mesh has " + std::to_string(nv) + " vertices";
      }
    if (rep_.num_out_of_range_indices > 0)
      fail(std::to_string(rep_.num_out_of_range_indices) +
           " vertex indices out of range (first: " + first_text + ")");
  }

  void check_repeated_vertices(const TriMesh& input) {
    std::string first_text;
    for (int f = 0; f < input.num_faces(); ++f) {
      const Face& t = input.faces[f];
      if ((t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) && rep_.num_repeated_vertex_faces++ == 0)
        first_text = "face " + std::to_string(f) + " = (" + std::to_string(t[0]) + ", " +
                     std::to_string(t[1]) + ", " + std::to_string(t[2]) + ")";
    }
    if (rep_.num_repeated_vertex_faces > 0)
      fail(std::to_string(rep_.num_repeated_vertex_faces) +
           " faces naming a vertex twice (first: " + first_text + ")");
  }

  void count_input(const TriMesh& input) {
    rep_.num_input_components = analyze_topology(input).num_components;
    std::vector<char> referenced(static_cast<std::size_t>(input.num_vertices()), 0);
    for (const Face& t : input.faces)
      for (int v : t) referenced[v] = 1;
    for (char r : referenced) rep_.num_isolated_vertices += r ? 0 : 1;
  }

  static Work start_work(TriMesh input) {
    Work w;
    const int nv = input.num_vertices();
    w.mesh = std::move(input);
    w.vertex_origin.resize(static_cast<std::size_t>(nv));
    std::iota(w.vertex_origin.begin(), w.vertex_origin.end(), 0);
    w.face_origin.resize(w.mesh.faces.size());
    std::iota(w.face_origin.begin(), w.face_origin.end(), 0);
    return w;
  }

  // Welding stitches exactly coincident vertices (separately stored patches, seams). It is
  // undone if it would create non-manifold edges the unwelded mesh does not have: then the
  // coincidence is a touching of distinct sheets, not a seam.
  void weld_and_remove_duplicates(Work& w) {
    int num_dup = 0;
    if (options_.weld_coincident_vertices) {
      Work welded = w;
      int collapsed = 0, first_collapsed = -1;
      const int num_welded = weld_coincident(welded, collapsed, first_collapsed);
      if (num_welded > 0)
        num_dup = keep_weld_or_not(w, std::move(welded), num_welded, collapsed, first_collapsed);
      else if (options_.remove_duplicate_faces)
        num_dup = remove_duplicate_faces(w);
    } else if (options_.remove_duplicate_faces) {
      num_dup = remove_duplicate_faces(w);
    }
    rep_.num_duplicate_faces = num_dup;
    if (num_dup > 0)
      rep_.repairs.push_back("removed " + std::to_string(num_dup) + " duplicate faces");
  }

  // w becomes the welded or the plain mesh, both without duplicate faces; returns how many
  // duplicates the chosen one had.
  int keep_weld_or_not(Work& w, Work welded, int num_welded, int collapsed, int first_collapsed) {
    const int dup_welded = options_.remove_duplicate_faces ? remove_duplicate_faces(welded) : 0;
    Work plain = w;
    const int dup_plain = options_.remove_duplicate_faces ? remove_duplicate_faces(plain) : 0;
    const int nm_welded = find_nonmanifold_edges(welded.mesh).count;
    const int nm_plain = find_nonmanifold_edges(plain.mesh).count;
    if (nm_welded > nm_plain) {
      rep_.warnings.push_back("not welded: welding " + std::to_string(num_welded) +
                              " coincident vertices would create " +
                              std::to_string(nm_welded - nm_plain) + " non-manifold edges");
      w = std::move(plain);
      return dup_plain;
    }
    rep_.num_coincident_vertices = num_welded;
    pinched_before_weld_ = analyze_topology(w.mesh).num_nonmanifold_vertices;  // for the split line
    std::string r = "welded " + std::to_string(num_welded) + " coincident vertices";
    if (collapsed > 0)
      r += " (dropped " + std::to_string(collapsed) + " faces that collapsed to an edge)";
    // Nothing left to repair: the file has no surface (all its faces were edges or points).
    if (welded.mesh.faces.empty())
      fail("all " + std::to_string(rep_.num_input_faces) +
           " faces collapse to an edge or a point when the coincident vertices are welded "
           "(first: face " +
           std::to_string(first_collapsed) + "): no surface");
    rep_.repairs.push_back(r);
    w = std::move(welded);
    return dup_welded;
  }

  // Unreferenced vertices: the isolated ones of the input plus those welding emptied.
  void remove_unreferenced(Work& w) {
    if (!options_.remove_isolated_vertices && rep_.num_coincident_vertices == 0) return;
    remove_unreferenced_vertices(w);
    if (rep_.num_isolated_vertices > 0)
      rep_.repairs.push_back("removed " + std::to_string(rep_.num_isolated_vertices) +
                             " isolated vertices");
  }

  void check_nonmanifold_edges(const Work& w) {
    const NonManifoldEdges nm = find_nonmanifold_edges(w.mesh);
    rep_.num_nonmanifold_edges = nm.count;
    if (nm.count > 0) {
      const int e = nm.first;
      fail(std::to_string(nm.count) + " non-manifold edges (first: the edge between " +
           vertex_name(w, nm.table.v0[e]) + " and " + vertex_name(w, nm.table.v1[e]) +
           ", shared by " + std::to_string(nm.table.num_faces(e)) + " faces)");
    }
  }

  void split_pinched_vertices(Work& w) {
    if (!options_.split_pinched_vertices) {
      const Topology t = analyze_topology(w.mesh);
      rep_.num_nonmanifold_vertices = t.num_nonmanifold_vertices;
      return;
    }
    int added = 0;
    rep_.num_nonmanifold_vertices = split_pinched(w, added);
    rep_.num_vertices_added_by_split = added;
    if (rep_.num_nonmanifold_vertices > 0)
      rep_.repairs.push_back(
          "split " + std::to_string(rep_.num_nonmanifold_vertices) +
          " pinched (non-manifold) vertices into " + std::to_string(added) + " new vertices" +
          (pinched_before_weld_ >= 0 && rep_.num_nonmanifold_vertices > pinched_before_weld_
               ? " (" + std::to_string(rep_.num_nonmanifold_vertices - pinched_before_weld_) +
                     " of them pinched by the welding above: sheets that only touch there stay "
                     "apart)"
               : ""));
  }

  void orient_faces(Work& w) {
    int bad = 0, first_bad = -1;
    const int flipped = orient(w, options_.fix_orientation, bad, first_bad);
    rep_.num_nonorientable_components = bad;
    if (bad > 0)
      fail(std::to_string(bad) + " non-orientable components (first: the one with face " +
           std::to_string(w.face_origin[first_bad]) + "), e.g. a Moebius strip");
    if (options_.fix_orientation) {
      rep_.num_flipped_faces = flipped;
      if (flipped > 0)
        rep_.repairs.push_back("flipped " + std::to_string(flipped) +
                               " faces to make the orientation consistent");
    } else if (flipped > 0) {
      rep_.num_flipped_faces = 0;
      rep_.warnings.push_back(std::to_string(flipped) +
                              " faces inconsistently oriented (not fixed)");
    }
  }

  void check_zero_area(const Work& w) {
    const double diag = bbox_diagonal(w.mesh);
    const double threshold = options_.zero_area_tolerance * diag * diag;
    int first_zero = -1;
    for (int f = 0; f < w.mesh.num_faces(); ++f)
      if (face_area(w.mesh, f) <= threshold && rep_.num_zero_area_faces++ == 0) first_zero = f;
    // Kept when some faces have area (docs/io.md), but a mesh of zero-area faces only has no
    // surface: every later stage would fail on it with a message from the wrong stage.
    if (rep_.num_zero_area_faces == w.mesh.num_faces())
      fail("all " + std::to_string(rep_.num_zero_area_faces) + " faces have zero area (area <= " +
           short_number(options_.zero_area_tolerance) + " x bounding-box diagonal^2; first: face " +
           std::to_string(w.face_origin[first_zero]) + "): no surface");
    if (rep_.num_zero_area_faces > 0)
      rep_.warnings.push_back(std::to_string(rep_.num_zero_area_faces) +
                              " zero-area faces kept (first: face " +
                              std::to_string(w.face_origin[first_zero]) + ")");
  }

  const std::string& name_;
  const ValidateOptions& options_;
  ValidationReport* report_;
  Timer timer_;
  ValidationReport rep_;
  int pinched_before_weld_ = -1;  // -1: no welding
};

}  // namespace

TriMesh validate_and_repair(TriMesh input, const std::string& name, const ValidateOptions& options,
                            ValidationReport* report) {
  options.validate();
  return Validator(name, options, report).run(std::move(input));
}

TriMesh load_mesh(const std::string& path, ValidationReport* report) {
  return load_mesh(path, {}, report);
}

TriMesh load_mesh(const std::string& path, const ReadOptions& read_options,
                  ValidationReport* report) {
  ValidationReport rep;
  rep.name = path;
  TriMesh mesh;
  try {
    mesh = read_mesh(path, read_options, &rep.read);
  } catch (const InvalidInput& e) {
    std::string message = e.what();  // "<path>: <problem>"; errors hold the problem only
    if (message.rfind(path + ": ", 0) == 0) message.erase(0, path.size() + 2);
    rep.errors.push_back(message);
    if (report) *report = rep;
    throw;
  }
  try {
    mesh = validate_and_repair(std::move(mesh), path, {}, &rep);
  } catch (...) {
    rep.warnings.insert(rep.warnings.begin(), rep.read.warnings.begin(), rep.read.warnings.end());
    if (report) *report = rep;
    throw;
  }
  rep.warnings.insert(rep.warnings.begin(), rep.read.warnings.begin(), rep.read.warnings.end());
  if (report) *report = std::move(rep);
  return mesh;
}

// ---- report output

std::string ValidationReport::brief() const {
  std::string s = name + ": ";
  if (!errors.empty()) return s + "rejected: " + errors.front();
  s += std::to_string(topology.num_vertices) + " vertices, " + std::to_string(topology.num_faces) +
       " faces, " + std::to_string(topology.num_components) + " components, " +
       std::to_string(topology.num_boundary_loops) + " boundary loops, euler " +
       std::to_string(topology.euler_characteristic) + ", genus " + std::to_string(topology.genus);
  if (!repairs.empty()) {
    s += "; repairs:";
    for (std::size_t i = 0; i < repairs.size(); ++i) s += (i ? ", " : " ") + repairs[i];
  }
  if (!warnings.empty()) s += "; " + std::to_string(warnings.size()) + " warnings";
  return s;
}

std::string ValidationReport::to_text() const {
  std::string s;
  auto line = [&](const std::string& k, const std::string& v) {
    s += k + std::string(k.size() < 22 ? 22 - k.size() : 1, ' ') + v + "\n";
  };
  line("file", name);
  if (!read.format.empty())
    line("format",
         read.format + " (" + std::to_string(read.num_input_vertices) + " vertices, " +
             std::to_string(read.num_input_polygons) + " polygons" +
             (read.num_polygons_triangulated
                  ? ", " + std::to_string(read.num_polygons_triangulated) + " triangulated"
                  : "") +
             (read.num_welded_vertices
                  ? ", " + std::to_string(read.num_welded_vertices) + " corners welded"
                  : "") +
             (read.had_colors ? ", vertex colours" : "") + ")");
  if (!errors.empty()) {
    for (const auto& e : errors) line("error", e);
    return s;
  }
  line("vertices", std::to_string(topology.num_vertices));
  line("faces", std::to_string(topology.num_faces));
  line("edges", std::to_string(topology.num_edges));
  line("components", std::to_string(topology.num_components) +
                         (num_input_components != topology.num_components
                              ? " (" + std::to_string(num_input_components) + " before repair)"
                              : ""));
  line("boundary loops", std::to_string(topology.num_boundary_loops));
  line("euler characteristic", std::to_string(topology.euler_characteristic));
  line("genus", std::to_string(topology.genus));
  const std::size_t shown = std::min<std::size_t>(topology.components.size(), 10);
  for (std::size_t c = 0; c < shown; ++c) {
    const ComponentTopology& ct = topology.components[c];
    line("  component " + std::to_string(c),
         std::to_string(ct.num_vertices) + " V, " + std::to_string(ct.num_edges) + " E, " +
             std::to_string(ct.num_faces) + " F, " + std::to_string(ct.num_boundary_loops) +
             " boundary loops, euler " + std::to_string(ct.euler_characteristic) + ", genus " +
             std::to_string(ct.genus));
  }
  if (shown < topology.components.size())
    line("  ...", std::to_string(topology.components.size() - shown) +
                      " more components (--json lists all)");
  line("non-manifold vertices",
       std::to_string(num_nonmanifold_vertices) + (num_nonmanifold_vertices ? " (split)" : ""));
  line("zero-area faces", std::to_string(num_zero_area_faces));
  line("duplicate faces", std::to_string(num_duplicate_faces));
  line("isolated vertices", std::to_string(num_isolated_vertices));
  line("coincident vertices", std::to_string(num_coincident_vertices));
  line("flipped faces", std::to_string(num_flipped_faces));
  if (repairs.empty()) line("repairs", "none");
  for (const auto& r : repairs) line("repair", r);
  for (const auto& w : warnings) line("warning", w);
  return s;
}

std::string ValidationReport::to_json() const {
  using nlohmann::json;
  json j;
  j["file"] = name;
  j["valid"] = errors.empty();
  j["read"] = {{"format", read.format},
               {"vertices", read.num_input_vertices},
               {"polygons", read.num_input_polygons},
               {"polygons_triangulated", read.num_polygons_triangulated},
               {"welded_vertices", read.num_welded_vertices},
               {"colors", read.had_colors}};
  j["input"] = {{"vertices", num_input_vertices},
                {"faces", num_input_faces},
                {"components", num_input_components}};
  j["vertices"] = topology.num_vertices;
  j["faces"] = topology.num_faces;
  j["edges"] = topology.num_edges;
  j["components"] = topology.num_components;
  j["boundary_loops"] = topology.num_boundary_loops;
  j["euler_characteristic"] = topology.euler_characteristic;
  j["genus"] = topology.genus;
  j["oriented"] = topology.oriented;
  json comps = json::array();
  for (const ComponentTopology& ct : topology.components)
    comps.push_back({{"vertices", ct.num_vertices},
                     {"edges", ct.num_edges},
                     {"faces", ct.num_faces},
                     {"boundary_loops", ct.num_boundary_loops},
                     {"euler_characteristic", ct.euler_characteristic},
                     {"genus", ct.genus}});
  j["per_component"] = comps;
  j["checks"] = {{"nonfinite_coordinates", num_nonfinite_coordinates},
                 {"out_of_range_indices", num_out_of_range_indices},
                 {"repeated_vertex_faces", num_repeated_vertex_faces},
                 {"nonmanifold_edges", num_nonmanifold_edges},
                 {"nonmanifold_vertices", num_nonmanifold_vertices},
                 {"vertices_added_by_split", num_vertices_added_by_split},
                 {"coincident_vertices", num_coincident_vertices},
                 {"duplicate_faces", num_duplicate_faces},
                 {"isolated_vertices", num_isolated_vertices},
                 {"flipped_faces", num_flipped_faces},
                 {"nonorientable_components", num_nonorientable_components},
                 {"zero_area_faces", num_zero_area_faces}};
  j["repairs"] = repairs;
  j["warnings"] = warnings;
  j["errors"] = errors;
  j["seconds"] = seconds;
  return j.dump(2, ' ', false, json::error_handler_t::replace);  // file names need not be UTF-8
}

}  // namespace semireg::domain
