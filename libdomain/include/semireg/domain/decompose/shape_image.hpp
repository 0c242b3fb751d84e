#pragma once
//! \file shape_image.hpp
//! Paper §3.1: the shape image of p(M1) and the maps p / p^-1 between image, uv and surface.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/parameterize.hpp"
#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/mesh/surface_point.hpp"

namespace semireg::domain {

//! A raster of the flat cut mesh. Pixel (x, y) has its centre at
//! uv_min + ((x + 0.5), (y + 0.5)) * uv_per_pixel; row y = 0 is the smallest v.
struct ShapeImage {
  int width = 0;
  int height = 0;
  Vec2 uv_min = Vec2::Zero();
  double uv_per_pixel = 1.0;
  std::vector<std::array<float, 3>>
      values;             //!< #pixels descriptor (unit normal, or curvature), 0 on background
  std::vector<int> face;  //!< #pixels face of M1 under the centre, -1 = background
  std::vector<std::array<float, 2>> bary;  //!< #pixels barycentrics of face vertices 1 and 2

  int index(int x, int y) const { return y * width + x; }
  bool is_background(int x, int y) const { return face[index(x, y)] < 0; }
  Vec2 pixel_center(int x, int y) const { return uv_min + Vec2(x + 0.5, y + 0.5) * uv_per_pixel; }
  //! uv -> continuous pixel coordinates (pixel (x, y) covers [x, x+1) x [y, y+1)).
  Vec2 uv_to_pixel(const Vec2& uv) const { return (uv - uv_min) / uv_per_pixel; }
  int num_pixels() const { return width * height; }
};

enum class ShapeDescriptor {
  normal,     //!< interpolated unit vertex normal (angle-weighted, shared across seams)
  curvature,  //!< mean curvature H (cotangent Laplacian) encoded as the unit vector
              //!< (sin t, cos t, 0), t = (pi/2) tanh(H / H_ref); see docs/parameterization.md
};

//! "normal", "curvature".
std::string to_string(ShapeDescriptor shape);
//! \throw InvalidOptions naming `--shape` and the accepted names.
ShapeDescriptor parse_shape_descriptor(const std::string& name);

struct ShapeImageOptions {
  int image_size = 512;  //!< pixels along the longest uv side; in [8, 16384]
  ShapeDescriptor shape = ShapeDescriptor::normal;  //!< per-pixel descriptor
  double curvature_percentile = 0.9;  //!< H_ref = this quantile of |H| over vertices; in (0, 1]
  void validate() const;              //!< throws InvalidOptions naming the field, value and rule
};

struct ShapeImageReport {
  int width = 0;
  int height = 0;
  int num_foreground = 0;            //!< pixels whose centre lies in p(M1)
  int num_faces_hit = 0;             //!< faces of M1 that own at least one pixel centre
  double curvature_reference = 0.0;  //!< H_ref (curvature descriptor only)
  double seconds = 0.0;
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! Per-vertex unit normals of M1, computed on the input connectivity (angle-weighted over the
//! whole fan of the input vertex), so both copies of a seam vertex get the same normal (#V(M1)).
std::vector<Vec3> cut_vertex_normals(const CutMesh& cut);

//! Per-vertex signed mean curvature of M1 (cotangent Laplacian on the input connectivity,
//! mixed Voronoi area; positive where convex for an outward-oriented mesh), #V(M1).
//! Real-boundary vertices get the average of their interior neighbours (0 if none).
std::vector<double> cut_vertex_mean_curvature(const CutMesh& cut);

//! p^-1 (uv -> M1: a SurfacePoint on a face of M1) and p (M1 -> uv) of one parameterization.
//! Built once (uniform grids over the uv triangles and over the boundary edges), then
//! read-only: safe for concurrent queries.
//! Copies share the built state.
class InverseMap {
 public:
  //! \pre uv.size() == #V(M1), the map is bijective (parameterize's postcondition).
  InverseMap(const CutMesh& cut, const Parameterization& param);

  //! p^-1(uv): the face containing uv (barycentric tolerance 1e-9) or, if none, the boundary
  //! map pi: the closest point on the boundary polygon dD, mapped to M1 along that edge.
  //! O(1) on average.
  SurfacePoint locate(const Vec2& uv) const;
  //! Only the point-location part: false (and `out` untouched) if uv is in no triangle.
  bool locate_inside(const Vec2& uv, SurfacePoint* out) const;
  //! The closest point of dD to uv: boundary edge index i (joining boundary[i], boundary[i+1])
  //! and the parameter t in [0, 1] along it. O(1) on average.
  Vec2 closest_boundary_point(const Vec2& uv, int* edge = nullptr, double* t = nullptr) const;
  //! O(1) lookup through the shape image's face/bary buffer. \pre pixel is not background.
  SurfacePoint locate_pixel(const ShapeImage& image, int x, int y) const;

  //! p(v) for a cut vertex.
  Vec2 uv_of_vertex(int cut_vertex) const;
  //! p of a surface point (barycentric interpolation of the face's uv).
  Vec2 uv_of(const SurfacePoint& point) const;
  //! 3D position of face f at barycentrics b.
  Vec3 position(int face, const Vec3& bary) const;

  int num_faces() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

//! Stage 3 (paper §3.1): rasterise p(M1) (pixel centres located with the InverseMap's grid, in
//! parallel over rows, deterministic) with the chosen descriptor; background has face -1 and
//! value 0. The image covers the uv bounding box: the longest side has `image_size` pixels.
//! \throw InvalidOptions; InvalidInput if param does not match cut.
ShapeImage render_shape_image(const CutMesh& cut, const Parameterization& param,
                              const ShapeImageOptions& options = {},
                              ShapeImageReport* report = nullptr);

}  // namespace semireg::domain
