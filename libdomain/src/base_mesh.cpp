// Paper §3.5: lift the planar triangulation, stitch the seams, clean and check the topology.
#include "semireg/domain/base_mesh.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "semireg/domain/error.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/topology.hpp"

namespace semireg::domain {

void BaseMeshOptions::validate() const {
  if (!(degenerate_area_tolerance >= 0.0) || !std::isfinite(degenerate_area_tolerance)) {
    std::ostringstream s;
    s << "base_mesh: degenerate_area_tolerance = " << degenerate_area_tolerance << " must be >= 0";
    throw InvalidOptions(s.str());
  }
}

std::string BaseMeshReport::brief() const {
  std::ostringstream s;
  s << num_vertices << " vertices, " << num_faces << " faces, chi " << euler_characteristic
    << ", " << num_boundary_loops << " boundary loops, " << num_stitched << " stitched, "
    << num_degenerate_removed << " degenerate removed, min angle " << min_angle_deg << " deg";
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

}  // namespace

BaseMesh build_base_mesh(const PlanarTriangulation& tri, const CutMesh& cut, const TriMesh& input,
                         const BaseMeshOptions& options, BaseMeshReport* report) {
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
        throw InvalidInput("base_mesh: cut vertex " + std::to_string(v.cut_vertex) + " out of range");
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
    why << bt.num_boundary_loops << " boundary loops instead of the input's " << in.num_boundary_loops;
  else if (in.num_boundary_loops == 0 && signed_volume(input) * signed_volume(out.mesh) <= 0.0)
    why << "orientation flipped (signed volume changed sign)";
  if (!why.str().empty())
    throw ProcessingError("base_mesh: the lifted triangulation is not a valid base mesh: " + why.str() +
                          " (" + std::to_string(out.mesh.num_faces()) + " faces)");

  rep.num_vertices = out.mesh.num_vertices();
  rep.num_faces = out.mesh.num_faces();
  rep.euler_characteristic = bt.euler_characteristic;
  rep.num_boundary_loops = bt.num_boundary_loops;
  rep.min_angle_deg = 180.0;
  for (const Face& f : out.mesh.faces)
    rep.min_angle_deg = std::min(rep.min_angle_deg,
                                 min_triangle_angle_deg(out.mesh.positions[f[0]], out.mesh.positions[f[1]],
                                                        out.mesh.positions[f[2]]));
  rep.seconds = timer.seconds();
  if (report) *report = std::move(rep);
  return out;
}

}  // namespace semireg::domain
