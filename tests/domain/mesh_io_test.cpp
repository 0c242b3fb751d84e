// Readers and writers: round trips in every format, polygon triangulation, STL welding, and every
// bad input of issue 2 (each must give InvalidInput with a message starting with the file name).
#include "semireg/domain/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

namespace semireg::domain {
namespace {

using test::TempDir;

constexpr float kColorTolerance = 1e-6f;

TriMesh colored_sphere() {
  TriMesh m = test::icosphere(2);
  for (int v = 0; v < m.num_vertices(); ++v)  // multiples of 1/255: exact in every format
    m.colors.push_back({static_cast<float>((v * 7 % 256) / 255.0),
                        static_cast<float>((v * 13 % 256) / 255.0),
                        static_cast<float>((v * 29 % 256) / 255.0)});
  return m;
}

void expect_same(const TriMesh& a, const TriMesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (int v = 0; v < a.num_vertices(); ++v)
    ASSERT_EQ(a.positions[v], b.positions[v]) << "vertex " << v;
  for (int f = 0; f < a.num_faces(); ++f) ASSERT_EQ(a.faces[f], b.faces[f]) << "face " << f;
  ASSERT_EQ(a.has_colors(), b.has_colors());
  for (std::size_t v = 0; v < a.colors.size(); ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(a.colors[v][k], b.colors[v][k], kColorTolerance) << "vertex " << v;
}

// Little- or big-endian byte serialisation for hand-made binary files.
template <class T>
void put(std::string& s, T x, bool big = false) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(reinterpret_cast<const char*>(b), sizeof(T));
}

const char* kTetraOff =
    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// ---------------------------------------------------------------- round trips

TEST(MeshIo, RoundTripEveryWritableFormatWithAndWithoutColours) {
  TempDir dir;
  for (const std::string ext : {".off", ".obj", ".ply"})
    for (bool with_colors : {false, true}) {
      SCOPED_TRACE(ext + (with_colors ? " colours" : ""));
      TriMesh m = with_colors ? colored_sphere() : test::icosphere(2);
      // Coordinates that do not print short: the writers must keep every bit.
      for (Vec3& p : m.positions) p *= 1.0 / 3.0;
      const std::string path = dir.path(std::string("m") + (with_colors ? "c" : "") + ext);
      write_mesh(m, path);
      ReadReport rep;
      TriMesh back = read_mesh(path, &rep);
      expect_same(m, back);
      EXPECT_EQ(rep.had_colors, with_colors);
      EXPECT_EQ(rep.num_polygons_triangulated, 0);
    }
}

TEST(MeshIo, WriteRejectsUnknownExtensionAndBadDirectory) {
  TempDir dir;
  TriMesh m = test::icosphere(0);
  EXPECT_THROW(write_mesh(m, dir.path("m.stl")), InvalidOptions);
  EXPECT_THROW(write_mesh(m, dir.path("m.xyz")), InvalidOptions);
  EXPECT_THROW(write_mesh(m, dir.path("no/such/dir/m.off")), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir.path("no/such/dir/m.off")));
}

TEST(MeshIo, ReadsCoffColoursIntegerAndFloat) {
  TempDir dir;
  ReadReport rep;
  TriMesh a = read_mesh(
      dir.write("a.off",
                "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n"),
      &rep);
  EXPECT_EQ(rep.format, "coff");
  ASSERT_TRUE(a.has_colors());
  EXPECT_FLOAT_EQ(a.colors[0][0], 1.0f);
  EXPECT_FLOAT_EQ(a.colors[1][1], 1.0f);
  EXPECT_FLOAT_EQ(a.colors[2][0], 0.0f);
  TriMesh b = read_mesh(dir.write("b.off",
                                  "COFF\n3 1 0\n0 0 0 0.5 0 0\n1 0 0 0 0.25 0\n0 1 0 0 0 1.0 # "
                                  "blue\n3 0 1 2 0.1 0.2 0.3\n"),
                        &rep);
  EXPECT_FLOAT_EQ(b.colors[0][0], 0.5f);
  EXPECT_FLOAT_EQ(b.colors[1][1], 0.25f);
  ASSERT_EQ(rep.warnings.size(), 1u);  // the face colour
}

TEST(MeshIo, ReadsAsciiPlyWithColoursQuadsAndExtraElements) {
  TempDir dir;
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment a unit square as one quad\n"
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nproperty int label\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
      "0 0 0 9 255 0 0\n1 0 0 9 0 255 0\n1 1 0 9 0 0 255\n0 1 0 9 255 255 255\n4 0 1 2 3 7\n0 1\n";
  ReadReport rep;
  TriMesh m = read_mesh(dir.write("q.ply", ply), &rep);
  EXPECT_EQ(rep.format, "ply-ascii");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(rep.num_polygons_triangulated, 1);
  EXPECT_TRUE(rep.had_colors);
  EXPECT_FLOAT_EQ(m.colors[3][2], 1.0f);
  EXPECT_NEAR(surface_area(m), 1.0, 1e-12);
}

TEST(MeshIo, PlyElementWithoutPropertiesAndAHugeCountIsSkippedAtOnce) {
  // Found by fuzz_ply: "element vertexe 0367236804" (no properties) spun for > 10 s, one
  // iteration per declared item. The file has no vertex element: an error, right away.
  TempDir dir;
  const std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertexe 0367236804 z\nelement face 3\n"
      "property list uchar uint vertex_indiceN\nend_header\n" +
      std::string(16, '\0') + " fl";
  EXPECT_THROW(read_mesh(dir.write("huge.ply", ply)), InvalidInput);
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement marker 2000000000\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ReadReport rep;
  EXPECT_EQ(read_mesh(dir.write("marker.ply", ascii), &rep).num_faces(), 1);
}

TEST(MeshIo, ReadsBinaryPlyBothEndiannesses) {
  TempDir dir;
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    std::string s =
        std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
    const double xyz[3][3] = {{0, 0, 0}, {1.0 / 3.0, 0, 0}, {0, 2, 0.1}};
    for (const auto& p : xyz) {
      for (double c : p) put<double>(s, c, big);
      s += static_cast<char>(255);
      s += static_cast<char>(0);
      s += static_cast<char>(51);
    }
    s += static_cast<char>(3);
    for (std::uint32_t i : {0u, 1u, 2u}) put<std::uint32_t>(s, i, big);
    ReadReport rep;
    TriMesh m = read_mesh(dir.write(big ? "be.ply" : "le.ply", s), &rep);
    EXPECT_EQ(rep.format, "ply-binary");
    ASSERT_EQ(m.num_faces(), 1);
    EXPECT_EQ(m.positions[1].x(), 1.0 / 3.0);
    EXPECT_EQ(m.positions[2].z(), 0.1);
    EXPECT_FLOAT_EQ(m.colors[0][2], 0.2f);
  }
}

std::string tetra_stl_ascii() {
  const Vec3 p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string s = "solid tetra\n";
  for (const auto& t : f) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int k : t)
      s += "      vertex " + std::to_string(p[k].x()) + " " + std::to_string(p[k].y()) + " " +
           std::to_string(p[k].z()) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid tetra\n";
}

std::string tetra_stl_binary(bool header_says_solid) {
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string s(80, ' ');
  if (header_says_solid) s.replace(0, 11, "solid tetra");
  put<std::uint32_t>(s, 4);
  for (const auto& t : f) {
    for (int k = 0; k < 3; ++k) put<float>(s, 0.0f);
    for (int k : t)
      for (int c = 0; c < 3; ++c) put<float>(s, p[k][c]);
    put<std::uint16_t>(s, 0);
  }
  return s;
}

TEST(MeshIo, StlAsciiAndBinaryAreWelded) {
  TempDir dir;
  struct Case {
    std::string name, content, format;
  };
  for (const Case& c : {Case{"a.stl", tetra_stl_ascii(), "stl-ascii"},
                        Case{"b.stl", tetra_stl_binary(false), "stl-binary"},
                        Case{"c.STL", tetra_stl_binary(true), "stl-binary"}}) {
    SCOPED_TRACE(c.name);
    ReadReport rep;
    TriMesh m = read_mesh(dir.write(c.name, c.content), &rep);
    EXPECT_EQ(rep.format, c.format);
    EXPECT_EQ(rep.num_input_vertices, 12);
    EXPECT_EQ(rep.num_welded_vertices, 8);
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_EQ(m.num_faces(), 4);
    ValidationReport vr;
    validate_and_repair(m, c.name, {}, &vr);
    EXPECT_EQ(vr.topology.num_components, 1);
    EXPECT_EQ(vr.topology.num_boundary_loops, 0);
    EXPECT_EQ(vr.topology.euler_characteristic, 2);
    EXPECT_EQ(vr.num_flipped_faces, 0);
  }
}

TEST(MeshIo, NonConvexPolygonIsEarClipped) {
  TempDir dir;
  // An L-shaped hexagon (area 3) and a square, both counter-clockwise seen from +z.
  const std::string off =
      "OFF\n10 2 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n"
      "5 0 0\n6 0 0\n6 1 0\n5 1 0\n6 0 1 2 3 4 5\n4 6 7 8 9\n";
  ReadReport rep;
  TriMesh m = read_mesh(dir.write("l.off", off), &rep);
  EXPECT_EQ(rep.num_input_polygons, 2);
  EXPECT_EQ(rep.num_polygons_triangulated, 2);
  ASSERT_EQ(m.num_faces(), 4 + 2);
  EXPECT_NEAR(surface_area(m), 3.0 + 1.0, 1e-12);
  for (int f = 0; f < m.num_faces(); ++f) EXPECT_GT(face_normal(m, f).z(), 0.99) << "face " << f;
  EXPECT_TRUE(rep.warnings.empty());
}

TEST(MeshIo, ObjIndicesSlashesNegativeAndIgnoredStatements) {
  TempDir dir;
  const std::string obj =
      "# comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
      "f 1/1/1 2/1/1 3/1/1\nv 1 1 0\nf -3//1 -1//1 -2//1\n";
  ReadReport rep;
  TriMesh m = read_mesh(dir.write("a.obj", obj), &rep);
  ASSERT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.faces[1], (Face{1, 3, 2}));
  EXPECT_EQ(rep.format, "obj");
  EXPECT_FALSE(rep.warnings.empty());  // the ignored statements are listed
}

// Issue 16 item 10: a UTF-8 byte order mark dropped an OBJ's first `v` line (every index then
// shifted by one: a wrong mesh, exit 0) and CR-only line ends made one huge line. Every text
// reader must read these variants as the plain LF file.
std::string with_line_ends(const std::string& text, const std::string& eol) {
  std::string out;
  for (char c : text) out += c == '\n' ? eol : std::string(1, c);
  return out;
}

TEST(MeshIo, Utf8BomAndCrOnlyOrCrLfLineEndsInEveryTextReader) {
  TempDir dir;
  const std::string bom = "\xEF\xBB\xBF";
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  struct Case {
    std::string ext, text;
  };
  for (const Case& c : {Case{".off", kTetraOff}, Case{".obj", obj}, Case{".ply", ply},
                        Case{".stl", tetra_stl_ascii()}}) {
    const TriMesh plain = read_mesh(dir.write("plain" + c.ext, c.text));
    ASSERT_EQ(plain.num_vertices(), 4) << c.ext;
    for (const std::string& eol : {std::string("\n"), std::string("\r"), std::string("\r\n")})
      for (bool with_bom : {false, true}) {
        const std::string ends = eol == "\r" ? "_cr" : eol == "\n" ? "_lf" : "_crlf";
        const std::string name = (with_bom ? "bom" : "nobom") + ends + c.ext;
        SCOPED_TRACE(name);
        ReadReport rep;
        const TriMesh m =
            read_mesh(dir.write(name, (with_bom ? bom : "") + with_line_ends(c.text, eol)), &rep);
        expect_same(plain, m);
        EXPECT_TRUE(rep.warnings.empty()) << rep.warnings.front();
      }
  }
}

TEST(MeshIo, BinaryPlyAfterBomAndCrOnlyHeaderKeepsADataByte0x0A) {
  // "end_header\r" then binary data whose first byte is 0x0A: that byte is data, not the second
  // half of a "\r\n" (the header's lines end in a lone CR, as its first line shows).
  TempDir dir;
  for (const std::string& eol : {std::string("\r"), std::string("\r\n"), std::string("\n")}) {
    SCOPED_TRACE(eol == "\r" ? "CR" : eol == "\n" ? "LF" : "CRLF");
    std::string s = "\xEF\xBB\xBF" + with_line_ends(
                                         "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                         "property float x\nproperty float y\nproperty float z\n"
                                         "element face 1\nproperty list uchar int vertex_indices\n"
                                         "end_header\n",
                                         eol);
    std::uint32_t bits = 0x3F80000Au;  // 1.0000012f, first byte 0x0A in little-endian order
    float x0;
    std::memcpy(&x0, &bits, 4);
    for (float c : {x0, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) put<float>(s, c);
    s += static_cast<char>(3);
    for (std::int32_t i : {0, 1, 2}) put<std::int32_t>(s, i);
    ReadReport rep;
    const TriMesh m = read_mesh(dir.write("b.ply", s), &rep);
    ASSERT_EQ(m.num_faces(), 1);
    EXPECT_EQ(m.positions[0].x(), static_cast<double>(x0));
    EXPECT_EQ(m.positions[2], Vec3(0, 0, 1));
    EXPECT_TRUE(rep.warnings.empty());
  }
}

TEST(MeshIo, BinaryStlWhoseHeaderStartsLikeABomIsStillBinary) {
  TempDir dir;
  std::string s = tetra_stl_binary(false);
  s.replace(0, 3, "\xEF\xBB\xBF");
  ReadReport rep;
  EXPECT_EQ(read_mesh(dir.write("bom.stl", s), &rep).num_faces(), 4);
  EXPECT_EQ(rep.format, "stl-binary");
}

// Issue 16 item 11: an OFF with more faces than its header announces was read silently short (a
// closed sphere became open). Content after what the header announced is a warning in the
// validation report, or with ReadOptions::strict an InvalidInput naming the first extra line.
TEST(MeshIo, ContentAfterTheAnnouncedFacesWarnsOrFailsWhenStrict) {
  TempDir dir;
  const TriMesh sphere = test::icosphere(1);
  std::string off = "OFF\n" + std::to_string(sphere.num_vertices()) + " " +
                    std::to_string(sphere.num_faces() - 1) + " 0\n";
  for (const Vec3& p : sphere.positions)
    off += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  for (const Face& f : sphere.faces)
    off += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  const std::string path = dir.write("short_header.off", off);
  const int first_extra_line = 3 + sphere.num_vertices() + sphere.num_faces() - 1;
  const std::string expected = "1 more line after the " + std::to_string(sphere.num_faces() - 1) +
                               " faces the OFF header announces (first: line " +
                               std::to_string(first_extra_line) + ")";

  ValidationReport rep;
  const TriMesh m = load_mesh(path, &rep);
  EXPECT_EQ(m.num_faces(), sphere.num_faces() - 1);
  EXPECT_EQ(rep.topology.num_boundary_loops, 1);
  EXPECT_EQ(rep.read.trailing_content, expected);
  ASSERT_FALSE(rep.warnings.empty());
  EXPECT_NE(rep.warnings.front().find(expected), std::string::npos) << rep.warnings.front();

  ReadOptions strict;
  strict.strict = true;
  try {
    load_mesh(path, strict);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), path + ": " + expected + " (strict reading)");
  }
  // Blank lines and comments after the faces are not content.
  ReadReport plain;
  read_mesh(dir.write("tail.off", std::string(kTetraOff) + "\n\n# the end\n"), strict, &plain);
  EXPECT_TRUE(plain.trailing_content.empty());
  EXPECT_TRUE(plain.warnings.empty());
}

TEST(MeshIo, PlyDataAfterTheLastElementAndStlAfterEndsolidWarnOrFailWhenStrict) {
  TempDir dir;
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n";
  const std::string stl = tetra_stl_ascii() + tetra_stl_ascii();  // a second solid
  ReadOptions strict;
  strict.strict = true;
  struct Case {
    std::string name, text, needle;
  };
  for (const Case& c :
       {Case{"extra.ply", ply, "8 bytes after the last element the PLY header announces"},
        Case{"two.stl", stl, "bytes after 'endsolid' (first: 'solid')"}}) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.text);
    ReadReport rep;
    read_mesh(path, &rep);
    EXPECT_NE(rep.trailing_content.find(c.needle), std::string::npos) << rep.trailing_content;
    ASSERT_EQ(rep.warnings.size(), 1u);
    EXPECT_NE(rep.warnings[0].find(c.needle), std::string::npos) << rep.warnings[0];
    EXPECT_THROW(read_mesh(path, strict), InvalidInput);
  }
}

// ---------------------------------------------------------------- bad input

// Every bad input gives InvalidInput whose message starts with the file and contains `needle`.
void expect_invalid(const std::string& path, const std::string& needle, bool through_load = true) {
  SCOPED_TRACE(path);
  try {
    if (through_load)
      load_mesh(path);
    else
      read_mesh(path);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

TEST(MeshIoBadInput, MissingFileDirectoryEmpty) {
  TempDir dir;
  expect_invalid(dir.path("missing.off"), "no such file");
  std::filesystem::create_directories(dir.path("folder.off"));
  expect_invalid(dir.path("folder.off"), "is a directory");
  for (const char* name : {"e.off", "e.obj", "e.ply", "e.stl"})
    expect_invalid(dir.write(name, ""), "empty file");
}

TEST(MeshIoBadInput, RandomBytesInEveryFormat) {
  TempDir dir;
  std::mt19937 rng(20260613);
  for (int trial = 0; trial < 8; ++trial)
    for (const char* ext : {".off", ".obj", ".ply", ".stl"}) {
      std::string bytes(1000 + 37 * trial, '\0');
      for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
      expect_invalid(dir.write("r" + std::to_string(trial) + ext, bytes), "");
    }
}

TEST(MeshIoBadInput, TruncatedFiles) {
  TempDir dir;
  const std::string off(kTetraOff);
  expect_invalid(dir.write("t1.off", off.substr(0, off.size() - 20)), "truncated");
  expect_invalid(dir.write("t2.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"), "truncated");
  expect_invalid(dir.write("t3.off", "OFF\n"), "truncated");
  // PLY: a valid binary file cut short, and a header without end_header.
  TempDir out;
  write_mesh(test::icosphere(1), out.path("s.ply"));
  std::ifstream in(out.path("s.ply"), std::ios::binary);
  std::string full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expect_invalid(dir.write("t4.ply", full.substr(0, full.size() - 7)), "truncated");
  expect_invalid(dir.write("t5.ply", full.substr(0, 60)), "truncated");
  const std::string stl = tetra_stl_binary(false);
  expect_invalid(dir.write("t6.stl", stl.substr(0, stl.size() - 10)), "size mismatch");
  expect_invalid(dir.write("t7.stl", stl.substr(0, 50)), "too short");
  const std::string astl = tetra_stl_ascii();
  expect_invalid(dir.write("t8.stl", astl.substr(0, astl.size() / 2)), "truncated");
}

TEST(MeshIoBadInput, LyingCountsDoNotAllocate) {
  TempDir dir;
  // A billion vertices announced, three present: must fail fast without reserving 24 GB.
  expect_invalid(
      dir.write("big.off", "OFF\n1000000000 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      "truncated");
  expect_invalid(dir.write("big2.off", "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "truncated");
  expect_invalid(dir.write("huge.off", "OFF\n99999999999 1 0\n"), "more than semireg can index");
  expect_invalid(
      dir.write(
          "big.ply",
          "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
          "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
          "vertex_indices\n"
          "end_header\n" +
              std::string(36, '\0')),
      "truncated");
  // A binary STL header announcing more triangles than the file holds.
  std::string stl = tetra_stl_binary(false);
  const std::uint32_t lie = 4000000000u;
  std::memcpy(stl.data() + 80, &lie, 4);
  expect_invalid(dir.write("big.stl", stl), "size mismatch");
}

TEST(MeshIoBadInput, NonFiniteCoordinates) {
  TempDir dir;
  expect_invalid(dir.write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"),
                 "non-finite");
  expect_invalid(dir.write("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"), "vertex 2");
  expect_invalid(dir.write("big.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n"), "non-finite");
  std::string stl = tetra_stl_binary(false);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(stl.data() + 84 + 12, &nan, 4);
  expect_invalid(dir.write("nan.stl", stl), "non-finite");
}

TEST(MeshIoBadInput, BadIndices) {
  TempDir dir;
  expect_invalid(dir.write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                 "out of range (first: face 0 corner 2 = 3");
  expect_invalid(dir.write("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                 "negative vertex indices (first: face 0 corner 1 = -1)");
  expect_invalid(dir.write("rep.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"),
                 "naming a vertex twice (first: face 0");
  expect_invalid(dir.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "out of range");
  expect_invalid(dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "index 0");
  expect_invalid(dir.write("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "at least 3");
  expect_invalid(dir.write("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"),
                 "announces 4 vertices");
  expect_invalid(dir.write("word.off", "OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n"),
                 "not a number");
}

// Issue 16 item 15: indices beyond int were clamped before the range check and reported as
// 2000000000; every reader must quote the value as written.
TEST(MeshIoBadInput, HugeIndicesQuotedAsWritten) {
  TempDir dir;
  const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
  expect_invalid(dir.write("huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483648\n"),
                 "out of range (first: face 0 corner 2 = 2147483648, the file has 3 vertices)");
  // OBJ counts from 1: the message quotes the file, not the 0-based value.
  expect_invalid(dir.write("four.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                 "corner 2 = 4, the file");
  expect_invalid(dir.write("huge.off", "OFF\n3 1 0\n" + tri + "3 0 1 2147483648\n"),
                 "out of range (first: face 0 corner 2 = 2147483648, the file has 3 vertices)");
  expect_invalid(dir.write("low.off", "OFF\n3 1 0\n" + tri + "3 0 -2147483649 2\n"),
                 "negative vertex indices (first: face 0 corner 1 = -2147483649)");
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\n";
  expect_invalid(
      dir.write("huge.ply", header + "property list uchar uint vertex_indices\nend_header\n" + tri +
                                "3 0 1 4294967295\n"),
      "out of range (first: face 0 corner 2 = 4294967295, the file has 3 vertices)");
  // Beyond 64 bits: quoted, and called out of range rather than "not an integer".
  expect_invalid(dir.write("huger.off", "OFF\n3 1 0\n" + tri + "3 0 1 99999999999999999999\n"),
                 "index '99999999999999999999' is out of range");
  expect_invalid(
      dir.write("huger.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999/1\n"),
      "index '99999999999999999999/1' is out of range");
  expect_invalid(dir.write("word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"),
                 "index 'x' is not an integer");
  // Binary: the same uint32 index as raw bytes.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar uint vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  bin.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  bin.push_back(3);
  const std::uint32_t idx[3] = {0, 1, 3000000000u};
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  expect_invalid(dir.write("huge_bin.ply", bin),
                 "face 0 corner 2 = 3000000000, the file has 3 vertices");
}

TEST(MeshIoBadInput, NonManifoldEdge) {
  TempDir dir;
  // Three triangles on the edge 0-1.
  expect_invalid(
      dir.write("fin.off",
                "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"),
      "non-manifold edges (first: the edge between vertex 0");
}

TEST(MeshIoBadInput, NoFacesAndUnsupportedExtension) {
  TempDir dir;
  expect_invalid(dir.write("pts.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no faces");
  expect_invalid(dir.write("mesh.xyz", kTetraOff), "unsupported extension");
  expect_invalid(dir.write("mesh", kTetraOff), "unsupported extension");
  expect_invalid(dir.write("binary.off", "OFF BINARY\n"), "binary OFF");
  expect_invalid(dir.write("notply.ply", kTetraOff), "not a PLY file");
  expect_invalid(dir.write("notoff.off", "hello world\n"), "not an OFF file");
  expect_invalid(dir.write("utf16.obj", std::string("\xFF\xFE"
                                                    "v\0 \0"
                                                    "1\0",
                                                    8)),
                 "UTF-16");
}

}  // namespace
}  // namespace semireg::domain
