#pragma once
//! \file mesh.hpp
//! The indexed triangle mesh passed between stages, and a few geometric helpers on it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <utility>
#include <vector>

namespace semireg::domain {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;
using Color = std::array<float, 3>;  //!< RGB in [0, 1]

//! OpenSubdiv's sharpness of an infinitely sharp crease or corner
//! (Sdc::Crease::SHARPNESS_INFINITE).
constexpr double kInfiniteSharpness = 10.0;

//! A sharp edge: the undirected edge {v0, v1} of the mesh, tagged with an OpenSubdiv crease
//! sharpness (kInfiniteSharpness: infinitely sharp; in (0, 10): semi-sharp, decays by 1 per level).
struct CreaseEdge {
  int v0 = 0;
  int v1 = 0;
  double sharpness = kInfiniteSharpness;
};

//! A sharp vertex (OpenSubdiv corner sharpness): the limit surface interpolates it.
struct CornerVertex {
  int v = 0;
  double sharpness = kInfiniteSharpness;
};

//! An indexed triangle mesh. Faces are counter-clockwise seen from outside (right-hand normal).
//! This plain struct is the artefact between stages; halfedge structures (OpenMesh, CGAL) are
//! built inside the stages that need them.
struct TriMesh {
  std::vector<Vec3> positions;  //!< #V vertex positions
  std::vector<Face> faces;      //!< #F triangles, indices into positions
  std::vector<Color> colors;    //!< empty, or #V per-vertex colours
  //! Sharp features as OpenSubdiv tags (OBJ `t crease` / `t corner`): edges of the mesh and
  //! vertices with a sharpness; empty for a smooth mesh. Code that renumbers vertices or edges
  //! must carry them (or drop them on purpose).
  std::vector<CreaseEdge> creases;
  std::vector<CornerVertex> corners;

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(faces.size()); }
  bool has_colors() const { return !colors.empty(); }
  bool has_creases() const { return !creases.empty() || !corners.empty(); }
};

//! Axis-aligned bounding box (min, max) of the vertices. \pre at least one vertex.
std::pair<Vec3, Vec3> bounding_box(const TriMesh& mesh);

//! Length of the bounding-box diagonal; the unit of every relative tolerance in semireg.
double bbox_diagonal(const TriMesh& mesh);

//! Unnormalised normal of face f: (b - a) x (c - a), whose length is twice the area.
Vec3 face_normal_area(const TriMesh& mesh, int f);

//! Unit normal of face f, or zero for a degenerate face.
Vec3 face_normal(const TriMesh& mesh, int f);

double face_area(const TriMesh& mesh, int f);
double surface_area(const TriMesh& mesh);

//! Per-vertex unit normals, angle-weighted average of the incident face normals (#V).
std::vector<Vec3> vertex_normals(const TriMesh& mesh);

//! Number of distinct undirected edges.
int count_edges(const TriMesh& mesh);

}  // namespace semireg::domain
