#pragma once
// Internal: a separable Gaussian over the valid pixels of an image only, shared by the shape
// image smoothing (quantize.cpp) and the stretch map of the zoom lens (zoom_lens.cpp).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace semireg::domain::detail {

//! Radius of OpenImageIO's "gaussian" of width 4 sigma (what the shape-image smoothing first
//! called): the taps |i| < 2 sigma.
inline int oiio_gaussian_radius(double sigma) {
  int r = static_cast<int>(std::ceil(2.0 * sigma)) - 1;
  if (r < 0) r = 0;
  while (r + 1 < 2.0 * sigma) ++r;
  return r;
}

//! Taps -radius..radius, weights exp(-i^2 / (2 sigma^2)) normalised to sum 1. \pre sigma > 0.
inline std::vector<double> gaussian_taps(double sigma, int radius) {
  std::vector<double> k(2 * radius + 1);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i)
    sum += k[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (double& x : k) x /= sum;
  return k;
}

//! Per pixel (row-major, width w): sum k * v * valid / sum k * valid over the kernel, as a row
//! pass then a column pass with zero outside the image, so the background does not bleed in.
//! Pixels whose blurred validity is 0 keep their value. Parallel over rows, deterministic.
//! \pre sigma > 0, radius >= 0, value.size() == valid.size() == w * h.
template <std::size_t C>
std::vector<std::array<double, C>> blur_valid(const std::vector<std::array<double, C>>& value,
                                              const std::vector<char>& valid, int w, int h,
                                              double sigma, int radius) {
  const std::vector<double> k = gaussian_taps(sigma, radius);
  const int r = static_cast<int>(k.size() / 2);
  using Px = std::array<double, C + 1>;  // channels, then the validity
  const std::size_t n = value.size();
  std::vector<Px> src(n), tmp(n), dst(n);
  for (std::size_t i = 0; i < n; ++i) {
    src[i].fill(0.0);
    if (!valid[i]) continue;
    for (std::size_t c = 0; c < C; ++c) src[i][c] = value[i][c];
    src[i][C] = 1.0;
  }
  auto pass = [&](const std::vector<Px>& in, std::vector<Px>& out, bool rows) {
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& range) {
      for (int y = range.begin(); y != range.end(); ++y)
        for (int x = 0; x < w; ++x) {
          Px acc;
          acc.fill(0.0);
          for (int t = -r; t <= r; ++t) {
            const int xx = rows ? x + t : x, yy = rows ? y : y + t;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
            const Px& v = in[static_cast<std::size_t>(yy) * w + xx];
            for (std::size_t c = 0; c <= C; ++c) acc[c] += k[t + r] * v[c];
          }
          out[static_cast<std::size_t>(y) * w + x] = acc;
        }
    });
  };
  pass(src, tmp, true);
  pass(tmp, dst, false);
  std::vector<std::array<double, C>> out(value);
  for (std::size_t i = 0; i < n; ++i)
    if (dst[i][C] > 0.0)
      for (std::size_t c = 0; c < C; ++c) out[i][c] = dst[i][c] / dst[i][C];
  return out;
}

}  // namespace semireg::domain::detail
