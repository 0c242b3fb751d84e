// PNG output through OpenImageIO (in the module libsemireg_png.so, loaded on first use: see
// png_plugin.cpp), and the RgbImage canvas used by the dump panels.
#include "semireg/domain/dump/image_io.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/io/atomic_file.hpp"

namespace semireg::domain {

namespace {

std::uint8_t to_byte(float v) {
  if (!(v > 0.f)) return 0;  // also NaN
  if (v >= 1.f) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.f));
}

using PngWrite = int (*)(const char*, int, int, const unsigned char*, char*, size_t);

// The module sits beside this library (build tree and install tree alike).
PngWrite png_writer() {
  static std::once_flag once;
  static PngWrite fn = nullptr;
  static std::string error;
  std::call_once(once, [] {
    Dl_info info{};
    std::filesystem::path dir;
    if (dladdr(reinterpret_cast<void*>(&png_writer), &info) && info.dli_fname)
      dir = std::filesystem::path(info.dli_fname).parent_path();
    const std::string module = (dir / "libsemireg_png.so").string();
    void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = dlerror();
      error = "cannot load the PNG writer " + module + ": " + (e ? e : "unknown error");
      return;
    }
    fn = reinterpret_cast<PngWrite>(dlsym(handle, "semireg_png_write"));
    if (!fn) error = "the PNG writer " + module + " has no semireg_png_write";
  });
  if (!fn) throw IoError("write_png: " + error);
  return fn;
}

}  // namespace

void write_png(const std::string& path, int width, int height, const std::vector<Rgb>& rgb) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height))
    throw InvalidInput("write_png: " + path + ": " + std::to_string(rgb.size()) + " pixels for a " +
                       std::to_string(width) + "x" + std::to_string(height) + " image");
  // PNG rows run top to bottom; semireg rows run bottom (small v) to top: flip.
  std::vector<std::uint8_t> bytes(rgb.size() * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Rgb& c = rgb[static_cast<size_t>(height - 1 - y) * width + x];
      for (int k = 0; k < 3; ++k)
        bytes[(static_cast<size_t>(y) * width + x) * 3 + k] = to_byte(c[k]);
    }
  // OIIO wants a file name: it gets the exclusively created temporary's /proc/self/fd name, and
  // the rename (or the OutputBatch's commit) puts the file in place.
  write_file_atomically_named(path, [&](const std::string& name) {
    char error[1024] = {0};
    const PngWrite write = png_writer();  // throws IoError (no file written) if it cannot load
    if (write(name.c_str(), width, height, bytes.data(), error, sizeof error) != 0)
      throw IoError("write_png: " + path + ": " + error);
  });
}

RgbImage::RgbImage(int w, int h, Rgb background)
    : width(w),
      height(h),
      pixels(static_cast<size_t>(std::max(w, 0)) * std::max(h, 0), background) {}

void RgbImage::set_pixel(int x, int y, const Rgb& c) {
  if (contains(x, y)) pixels[static_cast<size_t>(y) * width + x] = c;
}

void RgbImage::draw_line(const Vec2& a, const Vec2& b, const Rgb& c, double dash_px) {
  // Bresenham between the pixels containing a and b; coordinates far outside are clamped so
  // that a wild point cannot make the loop run for ever.
  auto pix = [&](double v, int n) {
    const double lim = 4.0 * (n + 1);
    return static_cast<int>(std::floor(std::clamp(v, -lim, lim)));
  };
  int x0 = pix(a.x(), width), y0 = pix(a.y(), height);
  const int x1 = pix(b.x(), width), y1 = pix(b.y(), height);
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  int step = 0;
  while (true) {
    const bool on = dash_px <= 0.0 || static_cast<int>(step / dash_px) % 2 == 0;
    if (on) set_pixel(x0, y0, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
    ++step;
  }
}

void RgbImage::fill_triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Rgb& color) {
  const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (area == 0.0 || !std::isfinite(area)) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  auto edge = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Vec2 p(x + 0.5, y + 0.5);
      const double w0 = edge(b, c, p) / area, w1 = edge(c, a, p) / area, w2 = edge(a, b, p) / area;
      if (w0 >= 0 && w1 >= 0 && w2 >= 0) set_pixel(x, y, color);
    }
}

void RgbImage::draw_dot(const Vec2& p, int r, const Rgb& c) {
  const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x) set_pixel(x, y, c);
}

void RgbImage::write(const std::string& path) const { write_png(path, width, height, pixels); }

}  // namespace semireg::domain
