#pragma once
//! \file image_io.hpp
//! PNG output (OpenImageIO behind this header) and a small RGB canvas for the dump panels.
//! Convention everywhere in semireg: image row 0 = smallest v (like ShapeImage); the PNG writer
//! flips, so the PNG's top row is the largest v and the picture looks like the uv plot.
#include <array>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

using Rgb = std::array<float, 3>;  //!< components in [0, 1] (clamped on output)

//! Write `rgb` (#width*height, row 0 = smallest v / bottom) as an 8-bit RGB PNG. Atomic: a
//! temporary .png beside `path` is renamed on success and removed on failure.
//! \throw InvalidInput on a size mismatch; IoError if the file cannot be written.
void write_png(const std::string& path, int width, int height, const std::vector<Rgb>& rgb);

//! A canvas in pixel coordinates: pixel (x, y) covers [x, x+1) x [y, y+1), y up (row 0 bottom).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;  //!< #width*height, index y * width + x

  RgbImage() = default;
  RgbImage(int w, int h, Rgb background = {0.f, 0.f, 0.f});

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  //! Out-of-range pixels are ignored.
  void set_pixel(int x, int y, const Rgb& c);
  Rgb pixel(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
  //! Bresenham line between continuous pixel positions a and b (clipped to the canvas). With
  //! dash_px > 0 the line alternates dash_px pixels on / dash_px pixels off.
  void draw_line(const Vec2& a, const Vec2& b, const Rgb& c, double dash_px = 0.0);
  //! Fill the pixels whose centres lie in triangle abc (either orientation; edges inclusive).
  void fill_triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Rgb& color);
  //! A filled square of side 2r+1 around p (markers for junctions, Steiner points...).
  void draw_dot(const Vec2& p, int r, const Rgb& c);

  //! write_png(path, width, height, pixels).
  void write(const std::string& path) const;
};

}  // namespace semireg::domain
