#pragma once
// The cells of a uniform uv grid that a triangle meets, row by row: a long thin triangle (the
// fan of a 100,000-gon) covers a strip of cells, not its whole bounding box (issue 16: the
// bounding boxes of such a fan filled GBs of cell lists). Shared by the shape image's and the
// triangulation's point-location grids.
#include <algorithm>
#include <limits>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain::detail {

//! Calls emit(j, i0, i1) for every row j of cells that triangle (a, b, c) meets, with the
//! cells i0..i1 of that row. The grid: cells of size `cell` from `lo`, `ny` rows; cx/cy map a
//! coordinate to its (clamped) cell. Padded by 1e-6 of the cell or triangle size, far more than
//! any barycentric tolerance of a point location, so no candidate is lost near an edge.
template <class CellX, class CellY, class Emit>
void for_triangle_cells(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& lo,
                        const Vec2& cell, int ny, const CellX& cx, const CellY& cy,
                        const Emit& emit) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const Vec2 lo_t = a.cwiseMin(b).cwiseMin(c), hi_t = a.cwiseMax(b).cwiseMax(c);
  const double pad = 1e-6 * std::max(cell.maxCoeff(), (hi_t - lo_t).maxCoeff());
  const Vec2 v[3] = {a, b, c};
  for (int j = cy(lo_t.y() - pad), j1 = cy(hi_t.y() + pad); j <= j1; ++j) {
    // The row's slab, open-ended at the first and last rows (cy clamps there).
    const double y0 = j == 0 ? -inf : lo.y() + j * cell.y() - pad;
    const double y1 = j == ny - 1 ? inf : lo.y() + (j + 1) * cell.y() + pad;
    double x_lo = inf, x_hi = -inf;
    auto take = [&](double x) {
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    };
    for (int k = 0; k < 3; ++k) {
      const Vec2 &p = v[k], &q = v[(k + 1) % 3];
      if (p.y() >= y0 && p.y() <= y1) take(p.x());
      for (double y : {y0, y1})
        if ((p.y() - y) * (q.y() - y) < 0)
          take(p.x() + (q.x() - p.x()) * (y - p.y()) / (q.y() - p.y()));
    }
    if (x_lo <= x_hi) emit(j, cx(x_lo - pad), cx(x_hi + pad));
  }
}

}  // namespace semireg::domain::detail
