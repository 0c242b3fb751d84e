// Everything the decomposition draws: the --dump-dir panels, partition.ply, the DumpWriter.
#include "semireg/domain/dump/decomposition_dumps.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <ostream>
#include <set>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/decompose/base_mesh.hpp"
#include "semireg/domain/decompose/flat_domain.hpp"
#include "semireg/domain/dump/image_io.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "semireg/domain/io/mesh_io.hpp"

namespace semireg::domain {
namespace {

Rgb hsv(double h, double s, double v) {
  h = h - std::floor(h);
  double i = std::floor(h * 6.0), f = h * 6.0 - i;
  double p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  double r, g, b;
  switch (static_cast<int>(i) % 6) {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
      break;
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

// --- stages 2-3: param.png, shape.png

void write_param_panel(const std::string& path, const CutMesh& cut, const Parameterization& param,
                       int image_size) {
  if (image_size < 8 || image_size > 16384)
    throw InvalidOptions("param panel: image_size = " + std::to_string(image_size) +
                         ": must be in [8, 16384]");
  if (param.uv.size() != cut.mesh.positions.size())
    throw InvalidInput("param panel: uv size does not match the cut mesh");
  Vec2 hi = Vec2::Zero();
  for (const Vec2& p : param.uv) hi = hi.cwiseMax(p);
  const double longest = std::max({hi.x(), hi.y(), 1e-12});
  const double s = (image_size - 1) / longest;
  RgbImage img(static_cast<int>(std::ceil(hi.x() * s)) + 1,
               static_cast<int>(std::ceil(hi.y() * s)) + 1);
  auto px = [&](int v) { return Vec2(param.uv[v] * s + Vec2(0.5, 0.5)); };
  const Rgb wire{0.45f, 0.5f, 0.6f}, real{1.f, 1.f, 1.f};
  const Rgb seam_side[2] = {{1.f, 0.55f, 0.f}, {1.f, 0.2f, 0.65f}};
  for (const Face& t : cut.mesh.faces)
    for (int k = 0; k < 3; ++k) img.draw_line(px(t[k]), px(t[(k + 1) % 3]), wire);
  for (int i = 0; i < cut.num_boundary_edges(); ++i) {
    const auto e = cut.boundary_edge(i);
    Rgb c = real;
    if (cut.boundary_seam[i] >= 0) {
      const int side = cut.boundary_seam_side.empty() ? 0 : std::max(0, cut.boundary_seam_side[i]);
      c = seam_side[side];
    }
    for (const Vec2& d :
         {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)})  // 2 px wide: visible over the wireframe
      img.draw_line(px(e[0]) + d, px(e[1]) + d, c);
  }
  img.write(path);
}

void write_shape_panel(const std::string& path, const ShapeImage& image) {
  RgbImage img(image.width, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int idx = image.index(x, y);
      if (image.face[idx] < 0) continue;
      const auto& v = image.values[idx];
      img.set_pixel(x, y, {0.5f * (v[0] + 1.f), 0.5f * (v[1] + 1.f), 0.5f * (v[2] + 1.f)});
    }
  img.write(path);
}

// --- stage 4b: stretch.png, zoom_mask.png

void write_stretch_png(const std::string& path, const ShapeImage& image,
                       const ZoomLensResult& zoom) {
  std::vector<float> vals;
  for (int i = 0; i < image.num_pixels(); ++i)
    if (image.face[i] >= 0 && i < static_cast<int>(zoom.log_compression.size()))
      vals.push_back(zoom.log_compression[i]);
  float lo = 0.f, hi = 1.f;
  if (!vals.empty()) {
    std::sort(vals.begin(), vals.end());
    lo = vals[vals.size() / 100];
    hi = vals[vals.size() - 1 - vals.size() / 100];
    if (!(hi > lo)) hi = lo + 1.f;
  }
  std::vector<Rgb> rgb(image.num_pixels(), Rgb{0.05f, 0.05f, 0.2f});
  for (int i = 0; i < image.num_pixels(); ++i) {
    if (image.face[i] < 0 || i >= static_cast<int>(zoom.log_compression.size())) continue;
    const float t = std::clamp((zoom.log_compression[i] - lo) / (hi - lo), 0.f, 1.f);
    rgb[i] = {t, t, t};
  }
  write_png(path, image.width, image.height, rgb);
}

void write_zoom_mask_png(const std::string& path, const ShapeImage& image,
                         const ZoomLensResult& zoom) {
  std::vector<Rgb> rgb(image.num_pixels(), Rgb{0.f, 0.f, 0.f});
  for (int i = 0; i < image.num_pixels(); ++i) {
    const int f = image.face[i];
    if (f < 0) continue;
    if (!zoom.lens_of_face.empty() && zoom.lens_of_face[f] >= 0)
      rgb[i] = {0.9f, 0.1f, 0.1f};
    else if (i < static_cast<int>(zoom.mask.size()) && zoom.mask[i])
      rgb[i] = {1.f, 1.f, 1.f};
    else
      rgb[i] = {0.25f, 0.25f, 0.25f};
  }
  write_png(path, image.width, image.height, rgb);
}

// --- stage 7: triangulation.png

RgbImage draw_triangulation(const PlanarTriangulation& tri, int image_size) {
  if (tri.vertices.empty()) throw InvalidInput("triangulation.png: empty triangulation");
  Vec2 lo = tri.vertices[0].uv, hi = lo;
  for (const auto& v : tri.vertices) lo = lo.cwiseMin(v.uv), hi = hi.cwiseMax(v.uv);
  Vec2 ext = (hi - lo).cwiseMax(Vec2(1e-12, 1e-12));
  const int margin = 8;
  double scale = (image_size - 2 * margin) / std::max(ext.x(), ext.y());
  int w = static_cast<int>(std::ceil(ext.x() * scale)) + 2 * margin;
  int h = static_cast<int>(std::ceil(ext.y() * scale)) + 2 * margin;
  RgbImage img(w, h, {0.f, 0.f, 0.f});
  auto px = [&](const Vec2& p) -> Vec2 { return Vec2(margin, margin) + (p - lo) * scale; };
  for (size_t f = 0; f < tri.triangles.size(); ++f) {
    const Color c = region_color(tri.triangle_region.empty() ? -1 : tri.triangle_region[f]);
    Rgb dim{c[0] * 0.45f, c[1] * 0.45f, c[2] * 0.45f};
    const Face& t = tri.triangles[f];
    img.fill_triangle(px(tri.vertices[t[0]].uv), px(tri.vertices[t[1]].uv),
                      px(tri.vertices[t[2]].uv), dim);
  }
  std::set<std::pair<int, int>> constrained;
  for (auto [a, b] : tri.constraints) constrained.insert({std::min(a, b), std::max(a, b)});
  std::set<std::pair<int, int>> drawn;
  for (const Face& t : tri.triangles)
    for (int i = 0; i < 3; ++i) {
      int a = t[i], b = t[(i + 1) % 3];
      std::pair<int, int> e{std::min(a, b), std::max(a, b)};
      if (!drawn.insert(e).second || constrained.count(e)) continue;
      img.draw_line(px(tri.vertices[a].uv), px(tri.vertices[b].uv), {0.75f, 0.75f, 0.75f}, 4.0);
    }
  for (auto [a, b] : tri.constraints)
    img.draw_line(px(tri.vertices[a].uv), px(tri.vertices[b].uv), {1.f, 1.f, 1.f});
  for (size_t v = 0; v < tri.vertices.size(); ++v)
    if (!tri.steiner.empty() && tri.steiner[v])
      img.draw_dot(px(tri.vertices[v].uv), 2, {1.f, 0.2f, 0.2f});
  return img;
}

void write_triangulation_png(const std::string& path, const PlanarTriangulation& tri,
                             int image_size) {
  draw_triangulation(tri, image_size).write(path);
}

// --- the dump writer

DumpWriter::DumpWriter(std::string dir, const TriMesh& input)
    : dir_(std::move(dir)), input_(input) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw IoError("decompose: cannot create dump folder " + dir_ + ": " + ec.message());
}

template <class Write>
void DumpWriter::write(const std::string& name, const Write& write_file) {
  Timer t;
  const std::string path = (std::filesystem::path(dir_) / name).string();
  write_file(path);
  files_.push_back(path);
  seconds_ += t.seconds();
}

void DumpWriter::flattened(const FlatDomain& d) {
  write("param.png", [&](const std::string& p) { write_param_panel(p, d.cut, d.param); });
}

void DumpWriter::shape_image(const ShapeImage& image) {
  write("shape.png", [&](const std::string& p) { write_shape_panel(p, image); });
}

void DumpWriter::regions(const FlatDomain& d, const RegionMap& regions) {
  write("quantized.png", [&](const std::string& p) { write_quantized_png(p, regions); });
  write("regions.png", [&](const std::string& p) { write_regions_png(p, regions); });
  write("partition.ply",
        [&](const std::string& p) { write_partition_ply(p, input_, d.cut, regions); });
}

void DumpWriter::zoom_lens(const ShapeImage& image, const ZoomLensResult& zoom) {
  if (!zoom.log_compression.empty()) {
    write("stretch.png", [&](const std::string& p) { write_stretch_png(p, image, zoom); });
    write("zoom_mask.png", [&](const std::string& p) { write_zoom_mask_png(p, image, zoom); });
  }
  for (size_t k = 0; k < zoom.lenses.size(); ++k) {
    const auto& lens = zoom.lenses[k];
    const std::string stem = "lens_" + std::to_string(k);
    write(stem + "_shape.png", [&](const std::string& p) { write_shape_panel(p, lens.image); });
    write(stem + "_regions.png", [&](const std::string& p) { write_regions_png(p, lens.regions); });
    write(stem + "_curves.png", [&](const std::string& p) {
      write_curves_png(p, lens.regions, lens.image, lens.network);
    });
    write(stem + ".obj", [&](const std::string& p) { write_mesh(lens.mesh, p); });
  }
}

void DumpWriter::curves(const FlatDomain& d, const ShapeImage& image, const RegionMap& regions,
                        const CurveNetwork& network) {
  write("curves.png", [&](const std::string& p) { write_curves_png(p, regions, image, network); });
  write("wireframe.obj", [&](const std::string& p) {
    write_wireframe_obj(p, network, d.cut,
                        [&](const Vec2& uv) { return d.inverse.locate(uv).position; });
  });
}

void DumpWriter::triangulation(const PlanarTriangulation& tri) {
  write("triangulation.png", [&](const std::string& p) { write_triangulation_png(p, tri); });
}

void DumpWriter::base_mesh(const BaseMesh& base) {
  write("base.obj", [&](const std::string& p) { write_mesh(base.mesh, p); });
}

}  // namespace semireg::domain
