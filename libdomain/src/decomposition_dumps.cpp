// --dump-dir panels of the regions and curves stages (paper Figure 5 e-h) and partition.ply.
#include "semireg/domain/decomposition_dumps.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>

#include "semireg/domain/atomic_file.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/image_io.hpp"

namespace semireg::domain {
namespace {

Rgb hsv(double h, double s, double v) {
  h = h - std::floor(h);
  double i = std::floor(h * 6.0), f = h * 6.0 - i;
  double p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  double r, g, b;
  switch (static_cast<int>(i) % 6) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
}

Rgb scaled(const Rgb& c, float k) { return {c[0] * k, c[1] * k, c[2] * k}; }

void check_regions(const RegionMap& regions, const char* what) {
  if (regions.width <= 0 || regions.height <= 0 ||
      regions.label.size() != static_cast<size_t>(regions.width) * regions.height)
    throw InvalidInput(std::string(what) + ": region map has no pixels or inconsistent size");
}

}  // namespace

Color region_color(int region) {
  if (region < 0) return {0.5f, 0.5f, 0.5f};
  constexpr double kGolden = 0.618033988749895;
  double v = (region % 3 == 0) ? 0.95 : (region % 3 == 1 ? 0.75 : 0.55);
  double s = (region % 2 == 0) ? 0.70 : 0.50;
  return hsv(0.11 + region * kGolden, s, v);
}

void write_quantized_png(const std::string& path, const RegionMap& regions) {
  check_regions(regions, "quantized.png");
  if (regions.cluster.size() != regions.label.size())
    throw InvalidInput("quantized.png: region map has no cluster labels");
  std::vector<Rgb> rgb(regions.label.size(), Rgb{0.f, 0.f, 0.f});
  for (size_t i = 0; i < rgb.size(); ++i) {
    int c = regions.cluster[i];
    if (c < 0 || c >= static_cast<int>(regions.cluster_centers.size())) continue;
    Vec3 n = regions.cluster_centers[c];
    if (n.norm() > 0) n.normalize();
    for (int k = 0; k < 3; ++k) rgb[i][k] = static_cast<float>(0.5 * (n[k] + 1.0));
  }
  write_png(path, regions.width, regions.height, rgb);
}

void write_regions_png(const std::string& path, const RegionMap& regions) {
  check_regions(regions, "regions.png");
  std::vector<Rgb> rgb(regions.label.size(), Rgb{0.f, 0.f, 0.f});
  for (size_t i = 0; i < rgb.size(); ++i)
    if (regions.label[i] >= 0) rgb[i] = region_color(regions.label[i]);
  write_png(path, regions.width, regions.height, rgb);
}

void write_curves_png(const std::string& path, const RegionMap& regions, const ShapeImage& image,
                      const CurveNetwork& network, int scale) {
  check_regions(regions, "curves.png");
  if (scale < 1 || scale > 8)
    throw InvalidOptions("curves.png: scale = " + std::to_string(scale) + " must be in [1, 8]");
  RgbImage canvas(regions.width * scale, regions.height * scale);
  for (int y = 0; y < regions.height; ++y)
    for (int x = 0; x < regions.width; ++x) {
      int r = regions.label[regions.index(x, y)];
      if (r < 0) continue;
      Rgb c = scaled(region_color(r), 0.55f);
      for (int dy = 0; dy < scale; ++dy)
        for (int dx = 0; dx < scale; ++dx) canvas.set_pixel(x * scale + dx, y * scale + dy, c);
    }
  auto to_px = [&](const Vec2& uv) { return Vec2(image.uv_to_pixel(uv) * scale); };
  const Rgb white{1.f, 1.f, 1.f}, yellow{1.f, 0.9f, 0.1f}, cyan{0.1f, 0.9f, 1.f};
  // boundary first, region curves on top
  for (int pass = 0; pass < 2; ++pass)
    for (const EdgeCurve& c : network.curves) {
      bool region = c.kind == CurveKind::RegionBoundary;
      if (region != (pass == 1)) continue;
      Rgb col = region ? white : (c.kind == CurveKind::Seam ? cyan : yellow);
      for (size_t i = 0; i + 1 < c.uv.size(); ++i)
        canvas.draw_line(to_px(c.uv[i]), to_px(c.uv[i + 1]), col);
    }
  const Rgb red{1.f, 0.1f, 0.1f}, magenta{1.f, 0.2f, 1.f};
  for (const CurveNode& n : network.nodes)
    canvas.draw_dot(to_px(n.uv), scale, n.kind == NodeKind::Junction ? red : magenta);
  canvas.write(path);
}

void write_wireframe_obj(const std::string& path, const CurveNetwork& network, const CutMesh& cut,
                         const LiftFunction& lift) {
  const int nv = cut.mesh.num_vertices();
  auto vertex_pos = [&](int v) {
    if (v < 0 || v >= nv)
      throw InvalidInput("wireframe.obj: cut vertex " + std::to_string(v) + " out of range");
    return cut.mesh.positions[v];
  };
  std::vector<std::vector<Vec3>> lines;
  for (const EdgeCurve& c : network.curves) {
    if (c.kind == CurveKind::Seam && c.seam_side == 1 && c.twin >= 0) continue;  // one 3D curve
    std::vector<Vec3> pts;
    pts.reserve(c.uv.size());
    for (size_t i = 0; i < c.uv.size(); ++i) {
      int v = -1;
      if (c.cut_vertices.size() == c.uv.size()) {
        v = c.cut_vertices[i];
      } else if (i == 0 && c.from >= 0) {
        v = network.nodes.at(c.from).cut_vertex;
      } else if (i + 1 == c.uv.size() && c.to >= 0) {
        v = network.nodes.at(c.to).cut_vertex;
      }
      Vec3 p = v >= 0 ? vertex_pos(v) : lift(c.uv[i]);
      if (!p.allFinite())
        throw ProcessingError("wireframe.obj: p^-1 gave a non-finite point for curve point (" +
                              std::to_string(c.uv[i].x()) + ", " + std::to_string(c.uv[i].y()) +
                              ")");
      pts.push_back(p);
    }
    if (pts.size() >= 2) lines.push_back(std::move(pts));
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# semireg wireframe: " << lines.size() << " edge curves mapped to 3D with p^-1\n";
    out << std::setprecision(9);
    for (const auto& l : lines)
      for (const Vec3& p : l) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    size_t base = 1;
    for (const auto& l : lines) {
      out << 'l';
      for (size_t i = 0; i < l.size(); ++i) out << ' ' << base + i;
      out << '\n';
      base += l.size();
    }
  });
}

void write_partition_ply(const std::string& path, const TriMesh& input, const CutMesh& cut,
                         const RegionMap& regions) {
  const int nf = input.num_faces();
  if (regions.face_region.size() != cut.input_face.size())
    throw InvalidInput("partition.ply: " + std::to_string(regions.face_region.size()) +
                       " face regions for " + std::to_string(cut.input_face.size()) +
                       " cut-mesh faces");
  std::vector<int> region(nf, -1);
  for (size_t f = 0; f < cut.input_face.size(); ++f) {
    int g = cut.input_face[f];
    if (g < 0 || g >= nf)
      throw InvalidInput("partition.ply: cut face " + std::to_string(f) + " maps to input face " +
                         std::to_string(g) + " of " + std::to_string(nf));
    region[g] = regions.face_region[f];
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat ascii 1.0\ncomment semireg face clustering: one colour per region\n"
        << "element vertex " << input.num_vertices() << "\nproperty float x\nproperty float y\n"
        << "property float z\nelement face " << nf << "\nproperty list uchar int vertex_indices\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    out << std::setprecision(9);
    for (const Vec3& p : input.positions) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (int f = 0; f < nf; ++f) {
      Color c = region_color(region[f]);
      const Face& t = input.faces[f];
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2];
      for (int k = 0; k < 3; ++k)
        out << ' ' << static_cast<int>(std::lround(std::clamp(c[k], 0.f, 1.f) * 255.f));
      out << '\n';
    }
  });
}

}  // namespace semireg::domain
