// Mesh file input and output: file checks, format dispatch, polygon triangulation, writers.
// The per-format parsers live in io_off.cpp, io_obj.cpp, io_ply.cpp, io_stl.cpp.
#include "semireg/domain/io/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "io/io_detail.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "semireg/domain/io/input_file.hpp"

namespace semireg::domain {
namespace detail {

std::string format_point(const Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

void check_soup(const std::string& file, const PolygonSoup& soup, const char* what_face) {
  const std::int64_t nv = static_cast<std::int64_t>(soup.positions.size());
  int num_nonfinite = 0, first_nonfinite = -1;
  for (std::size_t v = 0; v < soup.positions.size(); ++v)
    if (!soup.positions[v].allFinite()) {
      if (num_nonfinite++ == 0) first_nonfinite = static_cast<int>(v);
    }
  if (num_nonfinite > 0)
    fail(file, std::to_string(num_nonfinite) +
                   " vertices with non-finite coordinates (first: vertex " +
                   std::to_string(first_nonfinite) + " at " +
                   format_point(soup.positions[first_nonfinite]) + ")");

  std::int64_t num_negative = 0, num_range = 0, num_repeat = 0;
  std::string first_negative, first_range, first_repeat;
  std::vector<int> corners;
  for (std::int64_t p = 0; p < soup.num_polygons(); ++p) {
    const std::int64_t b = soup.offsets[p], e = soup.offsets[p + 1];
    bool bad = false;
    for (std::int64_t c = b; c < e; ++c) {
      const int i = soup.indices[c];
      if (i < 0) {
        if (num_negative++ == 0)
          first_negative = std::string(what_face) + " " + std::to_string(p) + " corner " +
                           std::to_string(c - b) + " = " + std::to_string(soup.written_index(c));
        bad = true;
      } else if (i >= nv) {
        if (num_range++ == 0)
          first_range = std::string(what_face) + " " + std::to_string(p) + " corner " +
                        std::to_string(c - b) + " = " + std::to_string(soup.written_index(c)) +
                        ", the file has " + std::to_string(nv) + " vertices";
        bad = true;
      }
    }
    if (bad) continue;
    corners.assign(soup.indices.begin() + b, soup.indices.begin() + e);
    std::sort(corners.begin(), corners.end());
    if (std::adjacent_find(corners.begin(), corners.end()) != corners.end() && num_repeat++ == 0) {
      first_repeat = std::string(what_face) + " " + std::to_string(p) + " = (";
      for (std::int64_t c = b; c < e; ++c)
        first_repeat += std::to_string(soup.indices[c]) + (c + 1 < e ? ", " : ")");
    }
  }
  if (num_negative > 0)
    fail(file,
         std::to_string(num_negative) + " negative vertex indices (first: " + first_negative + ")");
  if (num_range > 0)
    fail(file,
         std::to_string(num_range) + " vertex indices out of range (first: " + first_range + ")");
  if (num_repeat > 0)
    fail(file, std::to_string(num_repeat) + " " + what_face +
                   "s naming a vertex twice (first: " + first_repeat + ")");
}

namespace {

// Ear clipping in the polygon's best-fit plane (Newell normal). Falls back to a fan when the
// polygon is degenerate or self-intersecting (no ear found); returns false in that case.
bool triangulate_polygon(const std::vector<Vec3>& pos, const int* idx, int n,
                         std::vector<Face>& out) {
  auto fan = [&](const std::vector<int>& ring) {
    for (std::size_t k = 1; k + 1 < ring.size(); ++k)
      out.push_back({ring[0], ring[k], ring[k + 1]});
  };
  std::vector<int> ring(idx, idx + n);
  Vec3 normal = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3& a = pos[idx[i]];
    const Vec3& b = pos[idx[(i + 1) % n]];
    normal += a.cross(b);
  }
  if (!(normal.norm() > 0.0) || n > 4096) {
    fan(ring);
    return normal.norm() > 0.0;
  }
  int axis;
  normal.cwiseAbs().maxCoeff(&axis);
  const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  const double sign =
      normal[axis] > 0 ? 1.0 : -1.0;  // makes the projected polygon counter-clockwise
  std::vector<Vec2> p2(n);
  for (int i = 0; i < n; ++i) p2[i] = Vec2(pos[idx[i]][ua], sign * pos[idx[i]][va]);
  auto cross2 = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<int> rem(n);  // positions in the polygon still in the ring
  for (int i = 0; i < n; ++i) rem[i] = i;
  while (rem.size() > 3) {
    bool clipped = false;
    const std::size_t m = rem.size();
    for (std::size_t k = 0; k < m && !clipped; ++k) {
      const int ia = rem[(k + m - 1) % m], ib = rem[k], ic = rem[(k + 1) % m];
      const Vec2 &a = p2[ia], &b = p2[ib], &c = p2[ic];
      if (cross2(a, b, c) <= 0.0) continue;  // reflex or collinear corner
      bool empty = true;
      for (std::size_t q = 0; q < m && empty; ++q) {
        const int iq = rem[q];
        if (iq == ia || iq == ib || iq == ic) continue;
        const Vec2& x = p2[iq];
        if (x == a || x == b || x == c) continue;
        if (cross2(a, b, x) >= 0.0 && cross2(b, c, x) >= 0.0 && cross2(c, a, x) >= 0.0)
          empty = false;
      }
      if (!empty) continue;
      out.push_back({idx[ia], idx[ib], idx[ic]});
      rem.erase(rem.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) {
      std::vector<int> left;
      left.reserve(rem.size());
      for (int r : rem) left.push_back(idx[r]);
      fan(left);
      return false;
    }
  }
  out.push_back({idx[rem[0]], idx[rem[1]], idx[rem[2]]});
  return true;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string read_whole_file(const std::string& path) {
  InputFile in(path, "mesh file");  // refuses directories, FIFOs, devices without blocking
  std::string text = in.read_rest();
  if (text.empty()) fail(path, "empty file");
  return text;
}

}  // namespace
}  // namespace detail

TriMesh read_mesh(const std::string& path, ReadReport* report) {
  return read_mesh(path, ReadOptions{}, report);
}

TriMesh read_mesh(const std::string& path, const ReadOptions& options, ReadReport* report) {
  using namespace detail;
  const std::string ext = lower_extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    fail(path, "unsupported extension " + (ext.empty() ? std::string("(none)") : quote(ext)) +
                   " (supported: .obj .off .ply .stl)");
  const std::string text = read_whole_file(path);
  return read_mesh_text(path, ext, text, report, options);
}

namespace detail {

// The OBJ tags onto the triangulated mesh: every vertex in range, every crease an edge of the
// mesh (of its polygons or of their triangulation), named by the line of the first offender.
void attach_tags(const std::string& path, const PolygonSoup& soup, TriMesh* mesh) {
  const int nv = mesh->num_vertices();
  const auto line = [](std::int64_t l) { return " (line " + std::to_string(l) + ")"; };
  for (std::size_t i = 0; i < soup.corners.size(); ++i)
    if (soup.corners[i].v >= nv)
      fail(path, "'t corner' tag" + line(soup.corner_lines[i]) + ": vertex " +
                     std::to_string(soup.corners[i].v) + " >= " + std::to_string(nv) +
                     " vertices (tag indices count from 0)");
  if (!soup.creases.empty()) {
    std::unordered_set<std::uint64_t> edges;
    const auto key = [](int a, int b) {
      return (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
    };
    for (const Face& f : mesh->faces)
      for (int k = 0; k < 3; ++k) edges.insert(key(f[k], f[(k + 1) % 3]));
    for (std::size_t i = 0; i < soup.creases.size(); ++i) {
      const CreaseEdge& c = soup.creases[i];
      const std::string what = "'t crease' tag" + line(soup.crease_lines[i]) + ": (" +
                               std::to_string(c.v0) + ", " + std::to_string(c.v1) + ")";
      if (c.v0 >= nv || c.v1 >= nv)
        fail(path, what + " names a vertex >= " + std::to_string(nv) +
                       " vertices (tag indices count from 0)");
      if (!edges.count(key(c.v0, c.v1))) fail(path, what + " is not an edge of the mesh");
    }
  }
  mesh->creases = soup.creases;
  mesh->corners = soup.corners;
}

TriMesh read_mesh_text(const std::string& path, const std::string& ext, std::string_view text,
                       ReadReport* report, const ReadOptions& options) {
  if (text.empty()) fail(path, "empty file");
  if (ext == ".off" || ext == ".obj") {
    if (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF")
      fail(path, "UTF-16 text (byte order mark " +
                     std::string(text[0] == '\xFF' ? "FF FE" : "FE FF") +
                     "): save the file as ASCII or UTF-8");
    const void* nul = std::memchr(text.data(), 0, text.size());
    if (nul)
      fail(path, "not a text " + ext.substr(1) + " file: binary data (NUL byte at offset " +
                     std::to_string(static_cast<const char*>(nul) - text.data()) + ")");
  }
  // A UTF-8 byte order mark before a text header is not content. STL checks for it itself: a
  // binary STL's 80-byte header may start with any bytes.
  if (ext != ".stl" && has_utf8_bom(text)) text.remove_prefix(3);
  ReadReport rep;
  PolygonSoup soup;
  const char* what_face = "face";
  if (ext == ".off")
    soup = parse_off(path, text, rep);
  else if (ext == ".obj")
    soup = parse_obj(path, text, rep);
  else if (ext == ".ply")
    soup = parse_ply(path, text, rep);
  else {
    soup = parse_stl(path, text, rep);
    what_face = "facet";
  }
  if (!rep.trailing_content.empty()) {
    if (options.strict) fail(path, rep.trailing_content + " (strict reading)");
    // An ascii STL has no counts: there, the rest is a second solid.
    rep.warnings.push_back(coded_warning(
        "read.trailing-content",
        rep.trailing_content + "; ignored, so the mesh may be short" +
            (ext == ".stl" ? " (a second solid)" : " (the header's counts may be wrong)"),
        "Check the file's header counts; --strict refuses such a file"));
  }
  check_soup(path, soup, what_face);

  TriMesh mesh;
  mesh.positions = std::move(soup.positions);
  mesh.colors = std::move(soup.colors);
  rep.had_colors = !mesh.colors.empty();
  mesh.faces.reserve(static_cast<std::size_t>(soup.indices.size() / 3));
  int num_fallback = 0;
  for (std::int64_t p = 0; p < soup.num_polygons(); ++p) {
    const std::int64_t b = soup.offsets[p], e = soup.offsets[p + 1];
    const int n = static_cast<int>(e - b);
    if (n < 3)
      fail(path, std::string(what_face) + " " + std::to_string(p) + " has " + std::to_string(n) +
                     " vertices (at least 3 needed)");
    if (n == 3) {
      mesh.faces.push_back({soup.indices[b], soup.indices[b + 1], soup.indices[b + 2]});
      continue;
    }
    ++rep.num_polygons_triangulated;
    if (!triangulate_polygon(mesh.positions, soup.indices.data() + b, n, mesh.faces))
      ++num_fallback;
  }
  if (num_fallback > 0)
    rep.warnings.push_back(std::to_string(num_fallback) +
                           " degenerate or self-intersecting polygons triangulated as fans");
  attach_tags(path, soup, &mesh);
  if (report) *report = std::move(rep);
  return mesh;
}

}  // namespace detail

// ---- writers

namespace {

void put_double(std::string& out, double x) {
  char buf[64];
  auto [p, ec] =
      std::to_chars(buf, buf + sizeof buf, x);  // shortest representation that round-trips
  out.append(buf, ec == std::errc() ? p : buf);
}

void put_float(std::string& out, float x) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, ec == std::errc() ? p : buf);
}

int to_byte(float c) { return static_cast<int>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

template <class T>
void put_le(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t probe = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  if (!little) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

std::string off_text(const TriMesh& m) {
  std::string s = m.has_colors() ? "COFF\n" : "OFF\n";
  s += std::to_string(m.num_vertices()) + " " + std::to_string(m.num_faces()) + " 0\n";
  for (int v = 0; v < m.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) {
      put_double(s, m.positions[v][k]);
      s += k < 2 ? ' ' : (m.has_colors() ? ' ' : '\n');
    }
    if (m.has_colors()) {
      const Color& c = m.colors[v];
      s += std::to_string(to_byte(c[0])) + " " + std::to_string(to_byte(c[1])) + " " +
           std::to_string(to_byte(c[2])) + " 255\n";
    }
  }
  for (const Face& f : m.faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
         "\n";
  return s;
}

// `normals`: null, or #V unit vertex normals (`vn` lines, faces `f a//a b//b c//c`).
std::string obj_text(const TriMesh& m, const std::vector<Vec3>* normals) {
  std::string s = "# written by semireg\n";
  for (int v = 0; v < m.num_vertices(); ++v) {
    s += "v ";
    for (int k = 0; k < 3; ++k) {
      put_double(s, m.positions[v][k]);
      if (k < 2) s += ' ';
    }
    if (m.has_colors())
      for (int k = 0; k < 3; ++k) {
        s += ' ';
        put_float(s, m.colors[v][k]);
      }
    s += '\n';
  }
  if (normals)
    for (const Vec3& n : *normals) {
      s += "vn ";
      for (int k = 0; k < 3; ++k) {
        put_double(s, n[k]);
        s += k < 2 ? ' ' : '\n';
      }
    }
  for (const Face& f : m.faces) {
    s += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(f[k] + 1);
      s += ' ' + i;
      if (normals) s += "//" + i;
    }
    s += '\n';
  }
  // OpenSubdiv's shape-format tags: 0-based vertex indices, one sharpness each.
  for (const CreaseEdge& c : m.creases) {
    s += "t crease 2/1 " + std::to_string(c.v0) + " " + std::to_string(c.v1) + " ";
    put_double(s, c.sharpness);
    s += '\n';
  }
  for (const CornerVertex& c : m.corners) {
    s += "t corner 1/1 " + std::to_string(c.v) + " ";
    put_double(s, c.sharpness);
    s += '\n';
  }
  return s;
}

// `normals`: null, or #V unit vertex normals (float nx ny nz, the common PLY names).
std::string ply_bytes(const TriMesh& m, const std::vector<Vec3>* normals) {
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment written by semireg\n";
  s += "element vertex " + std::to_string(m.num_vertices()) + "\n";
  s += "property double x\nproperty double y\nproperty double z\n";
  if (normals) s += "property float nx\nproperty float ny\nproperty float nz\n";
  if (m.has_colors()) s += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  s += "element face " + std::to_string(m.num_faces()) + "\n";
  s += "property list uchar int vertex_indices\n";
  if (!m.creases.empty())  // the crease edges, as the PLY edge element (vertex1, vertex2)
    s += "element edge " + std::to_string(m.creases.size()) +
         "\nproperty int vertex1\nproperty int vertex2\nproperty double crease\n";
  s += "end_header\n";
  for (int v = 0; v < m.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) put_le<double>(s, m.positions[v][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) put_le<float>(s, static_cast<float>((*normals)[v][k]));
    if (m.has_colors())
      for (int k = 0; k < 3; ++k) s += static_cast<char>(to_byte(m.colors[v][k]));
  }
  for (const Face& f : m.faces) {
    s += static_cast<char>(3);
    for (int k = 0; k < 3; ++k) put_le<std::int32_t>(s, f[k]);
  }
  for (const CreaseEdge& c : m.creases) {
    put_le<std::int32_t>(s, c.v0);
    put_le<std::int32_t>(s, c.v1);
    put_le<double>(s, c.sharpness);
  }
  return s;
}

void write_mesh_impl(const TriMesh& mesh, const std::string& path,
                     const std::vector<Vec3>* normals) {
  const std::string ext = detail::lower_extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".ply")
    throw InvalidOptions(path + ": cannot write extension " +
                         detail::quote(ext.empty() ? "(none)" : ext) +
                         " (supported: .obj .off .ply)");
  if (mesh.has_colors() && mesh.colors.size() != mesh.positions.size())
    throw ProcessingError(path + ": mesh has " + std::to_string(mesh.colors.size()) +
                          " colours for " + std::to_string(mesh.positions.size()) + " vertices");
  if (normals && ext == ".off")
    throw InvalidOptions(path + ": OFF stores no vertex normals (use .obj or .ply)");
  if (normals && normals->size() != mesh.positions.size())
    throw ProcessingError(path + ": " + std::to_string(normals->size()) + " normals for " +
                          std::to_string(mesh.positions.size()) + " vertices");
  const std::string content = ext == ".off"   ? off_text(mesh)
                              : ext == ".obj" ? obj_text(mesh, normals)
                                              : ply_bytes(mesh, normals);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

}  // namespace

void write_mesh(const TriMesh& mesh, const std::string& path) {
  write_mesh_impl(mesh, path, nullptr);
}

void write_mesh(const TriMesh& mesh, const std::string& path, const std::vector<Vec3>& normals) {
  write_mesh_impl(mesh, path, &normals);
}

}  // namespace semireg::domain
