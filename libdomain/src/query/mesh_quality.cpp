// Fold statistics of a triangle mesh: edge turning angles, degenerate faces, coincident vertices,
// self-intersections (CGAL), faces against a reference normal.
#include "semireg/domain/query/mesh_quality.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "semireg/domain/core/error.hpp"

namespace semireg::domain {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;

Vec3 face_normal(const TriMesh& m, const Face& f) {  // area-weighted (twice the area)
  const Vec3& a = m.positions[static_cast<size_t>(f[0])];
  return (m.positions[static_cast<size_t>(f[1])] - a)
      .cross(m.positions[static_cast<size_t>(f[2])] - a);
}

void check_faces(const TriMesh& m) {
  const int nv = m.num_vertices();
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int v : m.faces[f])
      if (v < 0 || v >= nv)
        throw InvalidInput("mesh quality: face " + std::to_string(f) + " has vertex index " +
                           std::to_string(v) + " outside [0, " + std::to_string(nv) + ")");
}

// Interior edges: the turning angle between the two faces' normals. Edges as sorted
// (min, max, face) records: no hash map, deterministic, O(F log F).
void measure_edges(const TriMesh& m, const std::vector<Vec3>& normals, MeshQuality* q) {
  struct Rec {
    std::uint64_t key;
    int face;
  };
  std::vector<Rec> recs;
  recs.reserve(3 * m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(m.faces[f][static_cast<size_t>(k)]);
      const auto b = static_cast<std::uint64_t>(m.faces[f][static_cast<size_t>((k + 1) % 3)]);
      recs.push_back({std::min(a, b) << 32 | std::max(a, b), static_cast<int>(f)});
    }
  std::sort(recs.begin(), recs.end(), [](const Rec& x, const Rec& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  const double c90 = 0.0, c120 = -0.5, c150 = -std::sqrt(3.0) / 2.0;
  std::vector<char> touches(m.faces.size(), 0);
  for (size_t i = 0; i < recs.size();) {
    size_t j = i;
    while (j < recs.size() && recs[j].key == recs[i].key) ++j;
    const size_t n = j - i;
    if (n == 1) {
      ++q->boundary_edges;
    } else if (n > 2) {
      ++q->nonmanifold_edges;
    } else {
      ++q->interior_edges;
      const Vec3& n1 = normals[static_cast<size_t>(recs[i].face)];
      const Vec3& n2 = normals[static_cast<size_t>(recs[i + 1].face)];
      const double l = n1.norm() * n2.norm();
      // A zero-area face has no normal: it is counted as zero-area, not as a fold.
      if (l > 0) {
        const double c = n1.dot(n2) / l;
        if (c < c90) ++q->folds_90;
        if (c < c120) {
          ++q->folds_120;
          touches[static_cast<size_t>(recs[i].face)] = 1;
          touches[static_cast<size_t>(recs[i + 1].face)] = 1;
        }
        if (c < c150) ++q->folds_150;
      }
    }
    i = j;
  }
  q->faces_touching_fold = static_cast<int>(std::count(touches.begin(), touches.end(), 1));
}

int count_coincident(const TriMesh& m) {
  std::vector<int> order(m.positions.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto less = [&m](int a, int b) {
    const Vec3& p = m.positions[static_cast<size_t>(a)];
    const Vec3& r = m.positions[static_cast<size_t>(b)];
    return std::lexicographical_compare(p.data(), p.data() + 3, r.data(), r.data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  int n = 0;
  for (size_t i = 1; i < order.size(); ++i)
    if (m.positions[static_cast<size_t>(order[i])] ==
        m.positions[static_cast<size_t>(order[i - 1])])
      ++n;
  return n;
}

// CGAL's search needs a manifold, oriented polygon mesh; false for a soup that is not one. The
// Surface_mesh numbers its faces in the order they were added: face f is mesh.faces[f].
bool search_self_intersections(const TriMesh& m, std::vector<std::pair<int, int>>* pairs) {
  std::vector<Kernel::Point_3> pts;
  pts.reserve(m.positions.size());
  for (const Vec3& p : m.positions) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(m.faces.size());
  for (const Face& f : m.faces)
    polys.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                     static_cast<std::size_t>(f[2])});
  if (!PMP::is_polygon_soup_a_polygon_mesh(polys)) return false;
  CgalMesh cm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, cm);
  PMP::self_intersections(cm, boost::make_function_output_iterator([pairs](const auto& fp) {
                            pairs->emplace_back(static_cast<int>(fp.first.idx()),
                                                static_cast<int>(fp.second.idx()));
                          }));
  return true;
}

long count_self_intersections(const TriMesh& m, MeshQuality* q) {
  std::vector<std::pair<int, int>> pairs;
  if (!search_self_intersections(m, &pairs)) {
    q->warnings.push_back(
        "self-intersections not searched: the faces do not form a manifold "
        "oriented polygon mesh");
    return -1;
  }
  return static_cast<long>(pairs.size());
}

}  // namespace

void MeshQualityOptions::validate() const {
  if (!(zero_area_relative >= 0.0 && zero_area_relative <= 1e-3))
    throw InvalidOptions("mesh quality: option zero_area_relative = " +
                         std::to_string(zero_area_relative) + " breaks the rule [0, 1e-3]");
  if (self_intersection_max_faces < 0)
    throw InvalidOptions("mesh quality: option self_intersection_max_faces = " +
                         std::to_string(self_intersection_max_faces) + " breaks the rule >= 0");
}

std::string MeshQuality::brief() const {
  char buf[384];
  std::snprintf(buf, sizeof buf,
                "%d interior edges: %d fold > 90 deg, %d > 120 (%.3g %%), %d > 150; %d faces touch "
                "a fold; %d zero-area faces; %d coincident vertices",
                interior_edges, folds_90, folds_120, fold_percent(), folds_150, faces_touching_fold,
                zero_area_faces, coincident_vertices);
  std::string s = buf;
  s += self_intersecting_pairs >= 0
           ? "; " + std::to_string(self_intersecting_pairs) + " self-intersecting face pairs"
           : "; self-intersections not searched";
  if (faces_opposing_reference >= 0)
    s += "; " + std::to_string(faces_opposing_reference) + " faces oppose the limit normal";
  return s;
}

std::string MeshQuality::to_json() const {
  nlohmann::json j;
  j["faces"] = num_faces;
  j["interior_edges"] = interior_edges;
  j["boundary_edges"] = boundary_edges;
  j["nonmanifold_edges"] = nonmanifold_edges;
  j["folds"] = {{"over_90", folds_90},
                {"over_120", folds_120},
                {"over_150", folds_150},
                {"percent_over_120", fold_percent()}};
  j["faces_touching_fold"] = faces_touching_fold;
  j["zero_area_faces"] = zero_area_faces;
  j["coincident_vertices"] = coincident_vertices;
  j["self_intersecting_pairs"] = self_intersecting_pairs >= 0
                                     ? nlohmann::json(self_intersecting_pairs)
                                     : nlohmann::json(nullptr);
  j["faces_opposing_limit_normal"] = faces_opposing_reference >= 0
                                         ? nlohmann::json(faces_opposing_reference)
                                         : nlohmann::json(nullptr);
  j["warnings"] = warnings;
  return j.dump();
}

MeshQuality measure_mesh_quality(const TriMesh& mesh, const MeshQualityOptions& options,
                                 const std::vector<Vec3>* reference_normals) {
  options.validate();
  check_faces(mesh);
  if (reference_normals && reference_normals->size() != mesh.faces.size())
    throw InvalidInput("mesh quality: " + std::to_string(reference_normals->size()) +
                       " reference normals for " + std::to_string(mesh.faces.size()) + " faces");
  MeshQuality q;
  q.num_faces = mesh.num_faces();
  std::vector<Vec3> normals(mesh.faces.size());
  const double diag = bbox_diagonal(mesh);
  const double min_double_area = 2.0 * options.zero_area_relative * diag * diag;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    normals[f] = face_normal(mesh, mesh.faces[f]);
    if (normals[f].norm() <= min_double_area) ++q.zero_area_faces;
  }
  measure_edges(mesh, normals, &q);
  q.coincident_vertices = count_coincident(mesh);
  if (options.self_intersection_max_faces > 0 && q.num_faces <= options.self_intersection_max_faces)
    q.self_intersecting_pairs = count_self_intersections(mesh, &q);
  else if (options.self_intersection_max_faces > 0)
    q.warnings.push_back("self-intersections not searched: " + std::to_string(q.num_faces) +
                         " faces, more than the limit " +
                         std::to_string(options.self_intersection_max_faces));
  if (reference_normals) {
    q.faces_opposing_reference = 0;
    for (size_t f = 0; f < normals.size(); ++f)
      if (normals[f].dot((*reference_normals)[f]) < 0) ++q.faces_opposing_reference;
  }
  return q;
}

bool find_self_intersections(const TriMesh& mesh, std::vector<std::pair<int, int>>* pairs) {
  check_faces(mesh);
  pairs->clear();
  return search_self_intersections(mesh, pairs);
}

}  // namespace semireg::domain
