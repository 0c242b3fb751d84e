#pragma once
//! \file shape_image.hpp
//! Paper §3.1: the shape image of p(M1) and the maps p / p^-1 between image, uv and surface.
//! (Owner: decomposition stage 3. Fields may be added; the ones below are relied on downstream.)
#include <array>
#include <vector>

#include "semireg/domain/mesh.hpp"

namespace semireg::domain {

//! A raster of the flat cut mesh. Pixel (x, y) has its centre at
//! uv_min + ((x + 0.5), (y + 0.5)) * uv_per_pixel; row y = 0 is the smallest v.
struct ShapeImage {
  int width = 0;
  int height = 0;
  Vec2 uv_min = Vec2::Zero();
  double uv_per_pixel = 1.0;
  std::vector<std::array<float, 3>> values;  //!< #pixels descriptor (unit normal, or curvature), 0 on background
  std::vector<int> face;                     //!< #pixels face of M1 under the centre, -1 = background
  std::vector<std::array<float, 2>> bary;    //!< #pixels barycentrics of face vertices 1 and 2

  int index(int x, int y) const { return y * width + x; }
  bool is_background(int x, int y) const { return face[index(x, y)] < 0; }
  Vec2 pixel_center(int x, int y) const {
    return uv_min + Vec2(x + 0.5, y + 0.5) * uv_per_pixel;
  }
};

}  // namespace semireg::domain
