#pragma once
// Synthetic inputs for the quantize and edge-curve tests: a flat n x n grid (support/shapes.hpp's
// grid) over the unit uv square (optionally embedded non-uniformly in 3D, optionally with its left
// and right columns paired as the two sides of a seam, like an open cylinder cut along a line), and
// a shape image of it with a chosen normal field.
#include <cmath>
#include <functional>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "support/shapes.hpp"

namespace semireg::test {

using domain::Vec2;
using domain::Vec3;

struct GridDomain {
  int n = 0;
  domain::CutMesh cut;
  std::vector<Vec2> uv;
  int vertex(int i, int j) const { return j * (n + 1) + i; }
};

//! n x n grid, vertex (i, j) at uv (i/n, j/n) and 3D embed(uv). Faces (v00, v10, v11) and
//! (v00, v11, v01) per cell (counter-clockwise in uv). With `cylinder_seam`, the right column
//! (side 0) and the left column (side 1) are the two sides of seam 0.
inline GridDomain make_grid(int n, const std::function<Vec3(const Vec2&)>& embed,
                            bool cylinder_seam = false) {
  GridDomain g;
  g.n = n;
  auto& m = g.cut.mesh;
  m = grid(n, n);  // vertex (i, j) at (i/n, j/n, 0): its uv, then embedded
  for (Vec3& p : m.positions) {
    g.uv.emplace_back(p.x(), p.y());
    p = embed(g.uv.back());
  }
  g.cut.input_vertex.resize(m.positions.size());
  for (int v = 0; v < m.num_vertices(); ++v) g.cut.input_vertex[v] = v;
  g.cut.input_face.resize(m.faces.size());
  for (int f = 0; f < m.num_faces(); ++f) g.cut.input_face[f] = f;
  // counter-clockwise loop: bottom, right, top, left
  auto& b = g.cut.boundary;
  for (int i = 0; i < n; ++i) b.push_back(g.vertex(i, 0));
  for (int j = 0; j < n; ++j) b.push_back(g.vertex(n, j));
  for (int i = n; i > 0; --i) b.push_back(g.vertex(i, n));
  for (int j = n; j > 0; --j) b.push_back(g.vertex(0, j));
  const int nb = static_cast<int>(b.size());
  g.cut.boundary_seam.assign(nb, -1);
  g.cut.boundary_seam_side.assign(nb, -1);
  g.cut.boundary_seam_index.assign(nb, -1);
  if (cylinder_seam) {
    domain::Seam s;
    for (int j = 0; j <= n; ++j) {
      s.input_vertices.push_back(g.vertex(0, j));
      s.sides[0].push_back(g.vertex(n, j));
      s.sides[1].push_back(g.vertex(0, j));
      g.cut.input_vertex[g.vertex(n, j)] = g.vertex(0, j);
    }
    g.cut.seams.push_back(s);
    for (int j = 0; j < n; ++j) {  // right column edges n + j, left column edges 3n + (n-1-j)
      int e_right = n + j, e_left = 3 * n + (n - 1 - j);
      g.cut.boundary_seam[e_right] = 0;
      g.cut.boundary_seam_side[e_right] = 0;
      g.cut.boundary_seam_index[e_right] = j;
      g.cut.boundary_seam[e_left] = 0;
      g.cut.boundary_seam_side[e_left] = 1;
      g.cut.boundary_seam_index[e_left] = j;
    }
  }
  g.cut.num_input_vertices = m.num_vertices();
  return g;
}

//! A size x size shape image of the grid's uv square plus `pad` background pixels on every
//! side; the value of a foreground pixel is normal(uv of its centre).
inline domain::ShapeImage rasterize(const GridDomain& g, int size,
                                    const std::function<Vec3(const Vec2&)>& normal, int pad = 2) {
  domain::ShapeImage im;
  im.width = im.height = size + 2 * pad;
  im.uv_per_pixel = 1.0 / size;
  im.uv_min = Vec2(-pad * im.uv_per_pixel, -pad * im.uv_per_pixel);
  const int np = im.width * im.height;
  im.values.assign(np, {0.f, 0.f, 0.f});
  im.face.assign(np, -1);
  im.bary.assign(np, {0.f, 0.f});
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      Vec2 p = im.pixel_center(x, y);
      if (p.x() < 0 || p.y() < 0 || p.x() > 1 || p.y() > 1) continue;
      int i = std::min(g.n - 1, static_cast<int>(p.x() * g.n));
      int j = std::min(g.n - 1, static_cast<int>(p.y() * g.n));
      double s = p.x() * g.n - i, t = p.y() * g.n - j;
      int f = 2 * (j * g.n + i) + (s >= t ? 0 : 1);
      const auto& tri = g.cut.mesh.faces[f];
      Vec2 a = g.uv[tri[0]], e1 = g.uv[tri[1]] - a, e2 = g.uv[tri[2]] - a, d = p - a;
      double det = e1.x() * e2.y() - e1.y() * e2.x();
      double b1 = (d.x() * e2.y() - d.y() * e2.x()) / det;
      double b2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
      int k = im.index(x, y);
      im.face[k] = f;
      im.bary[k] = {static_cast<float>(b1), static_cast<float>(b2)};
      Vec3 nv = normal(p).normalized();
      im.values[k] = {static_cast<float>(nv.x()), static_cast<float>(nv.y()),
                      static_cast<float>(nv.z())};
    }
  return im;
}

//! A RegionMap straight from a label function over the foreground of `im` (no quantization),
//! with face_region the label at each face's centroid.
inline domain::RegionMap label_map(const GridDomain& g, const domain::ShapeImage& im,
                                   const std::function<int(const Vec2&)>& label) {
  domain::RegionMap r;
  r.width = im.width;
  r.height = im.height;
  r.label.assign(static_cast<size_t>(im.width) * im.height, -1);
  r.cluster.assign(r.label.size(), -1);
  int max_label = -1;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      int k = im.index(x, y);
      if (im.face[k] < 0) continue;
      r.label[k] = label(im.pixel_center(x, y));
      r.cluster[k] = r.label[k];
      max_label = std::max(max_label, r.label[k]);
    }
  r.num_regions = max_label + 1;
  for (const auto& t : g.cut.mesh.faces)
    r.face_region.push_back(label((g.uv[t[0]] + g.uv[t[1]] + g.uv[t[2]]) / 3.0));
  r.mean_normal.assign(r.num_regions, Vec3::UnitZ());
  r.area_3d.assign(r.num_regions, 1.0);
  r.region_cluster.resize(r.num_regions);
  for (int i = 0; i < r.num_regions; ++i) r.region_cluster[i] = i;
  r.cluster_centers.assign(r.num_regions, Vec3::UnitZ());
  return r;
}

}  // namespace semireg::test
