// OpenSubdiv's shape-format tags in OBJ (`t crease`, `t corner`): read into TriMesh, validated
// with the line named, written back; the PLY edge element; the tags through validate_and_repair.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "support/temp_dir.hpp"

namespace semireg::domain {
namespace {

using test::TempDir;

// A unit square of two triangles, vertices 0..3, diagonal (0, 2).
const char* kSquare =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "f 1 2 3\nf 1 3 4\n";

TriMesh read_obj(const TempDir& dir, const std::string& text, ReadReport* rep = nullptr) {
  return read_mesh(dir.write("m.obj", text), rep);
}

void expect_refused(const TempDir& dir, const std::string& text, const std::string& needle) {
  try {
    read_obj(dir, text);
    ADD_FAILURE() << "accepted; expected: " << needle;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ObjTags, creases_and_corners_are_read_in_every_count_form) {
  TempDir dir;
  ReadReport rep;
  const TriMesh m = read_obj(dir,
                             std::string(kSquare) +
                                 "t crease 2/1 0 2 2.5\n"
                                 "t crease 2/1/0 1 2 10\n"
                                 "t crease 4/2 0 1 2 3 1 0.5\n"
                                 "t corner 2/1 1 3 4\n"
                                 "t interpolateboundary 1/0/0 1\n",
                             &rep);
  ASSERT_EQ(m.creases.size(), 4u);
  EXPECT_TRUE(m.creases[0].v0 == 0 && m.creases[0].v1 == 2 && m.creases[0].sharpness == 2.5);
  EXPECT_EQ(m.creases[1].sharpness, 10.0);
  EXPECT_TRUE(m.creases[2].v0 == 0 && m.creases[2].v1 == 1 && m.creases[2].sharpness == 1.0);
  EXPECT_TRUE(m.creases[3].v0 == 2 && m.creases[3].v1 == 3 && m.creases[3].sharpness == 0.5);
  ASSERT_EQ(m.corners.size(), 2u);
  EXPECT_TRUE(m.corners[1].v == 3 && m.corners[1].sharpness == 4.0);
  // Other tags are ignored and said so.
  bool warned = false;
  for (const auto& w : rep.warnings) warned |= w.find("'t interpolateboundary' x1") != w.npos;
  EXPECT_TRUE(warned);
}

TEST(ObjTags, bad_tags_are_refused_naming_the_line) {
  TempDir dir;
  const std::string sq = kSquare;  // 6 lines: tags start at line 7
  expect_refused(dir, sq + "t crease 2/1 1 3 1\n",
                 "'t crease' tag (line 7): (1, 3) is not an edge of the mesh");
  expect_refused(dir, sq + "t crease 2/1 0 9 1\n", "(line 7): (0, 9) names a vertex >= 4");
  expect_refused(dir, sq + "t crease 2/1 0 1 -1\n", "sharpness '-1' is not a finite number >= 0");
  expect_refused(dir, sq + "t crease 2/1 0 1 nan\n", "sharpness 'nan'");
  expect_refused(dir, sq + "t crease 3/1 0 1 2 1\n", "must be 2k/1 or 2k/k");
  expect_refused(dir, sq + "t crease 2/1 0 1\n", "has 2 values, its counts '2/1' say 3");
  expect_refused(dir, sq + "t crease two 0 1 1\n", "are not ni/nf[/ns]");
  expect_refused(dir, sq + "t corner 1/1 -1 1\n", "vertex '-1' is not a 0-based vertex index");
  expect_refused(dir, sq + "\nt corner 1/1 4 1\n", "'t corner' tag (line 8): vertex 4 >= 4");
}

TEST(ObjTags, written_tags_read_back_exactly_and_ply_has_an_edge_element) {
  TempDir dir;
  TriMesh m = read_obj(dir, std::string(kSquare) + "t crease 2/1 0 2 0.1\nt corner 1/1 3 10\n");
  write_mesh(m, dir.path("out.obj"));
  const TriMesh back = read_mesh(dir.path("out.obj"));
  ASSERT_EQ(back.creases.size(), 1u);
  EXPECT_EQ(back.creases[0].sharpness, 0.1);  // shortest round-trip digits
  ASSERT_EQ(back.corners.size(), 1u);
  EXPECT_EQ(back.corners[0].v, 3);
  std::ifstream in(dir.path("out.obj"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\nt crease 2/1 0 2 0.1\n"), std::string::npos);
  EXPECT_NE(text.find("\nt corner 1/1 3 10\n"), std::string::npos);

  write_mesh(m, dir.path("out.ply"));
  std::ifstream pin(dir.path("out.ply"), std::ios::binary);
  const std::string ply((std::istreambuf_iterator<char>(pin)), std::istreambuf_iterator<char>());
  EXPECT_NE(ply.find("element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                     "property double crease\nelement corner 1\nproperty int vertex\n"
                     "property double corner\nend_header\n"),
            std::string::npos);
  const TriMesh ply_back = read_mesh(dir.path("out.ply"));  // the tags come back exactly
  EXPECT_EQ(ply_back.num_faces(), 2);
  ASSERT_EQ(ply_back.creases.size(), 1u);
  EXPECT_EQ(std::minmax(ply_back.creases[0].v0, ply_back.creases[0].v1), std::minmax(0, 2));
  EXPECT_EQ(ply_back.creases[0].sharpness, 0.1);
  ASSERT_EQ(ply_back.corners.size(), 1u);
  EXPECT_EQ(ply_back.corners[0].v, 3);
  EXPECT_EQ(ply_back.corners[0].sharpness, kInfiniteSharpness);
}

// PLY edge / corner elements from other writers: ascii, sharpness 0 = no tag, a wireframe edge
// list (no crease property) skipped, a crease on no edge of the mesh refused naming the item.
TEST(ObjTags, ply_edge_and_corner_elements_read_as_tags) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\n";
  const std::string verts = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  const TriMesh m = read_mesh(dir.write(
      "a.ply", head +
                   "element edge 2\nproperty int vertex1\nproperty int vertex2\nproperty float "
                   "crease\nelement corner 1\nproperty uint vertex\nproperty double corner\n"
                   "end_header\n" +
                   verts + "0 2 2.5\n0 1 0\n1 10\n"));
  ASSERT_EQ(m.creases.size(), 1u);
  EXPECT_EQ(m.creases[0].sharpness, 2.5);
  ASSERT_EQ(m.corners.size(), 1u);
  EXPECT_EQ(m.corners[0].v, 1);
  const TriMesh wire = read_mesh(dir.write(
      "w.ply", head + "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n" +
                   verts + "0 2\n"));
  EXPECT_TRUE(wire.creases.empty());
  try {
    read_mesh(dir.write("bad.ply", head +
                                       "element edge 2\nproperty int vertex1\nproperty int "
                                       "vertex2\nproperty double crease\nend_header\n" +
                                       verts + "0 2 1\n1 3 1\n"));
    FAIL() << "a crease on a non-edge must be refused";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("PLY edge (item 1): (1, 3) is not an edge"),
              std::string::npos)
        << e.what();
  }
}

TEST(ObjTags, validation_keeps_tags_through_welding_and_vertex_removal) {
  TempDir dir;
  // Two triangles stored apart (vertex 3 duplicates 0, vertex 4 duplicates 2), an isolated
  // vertex 5 first in a second copy; the crease is on the shared diagonal (given on the second
  // triangle's copies), a corner on the duplicate of vertex 0.
  const TriMesh m =
      load_mesh(dir.write("w.obj",
                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\n"
                          "v 9 9 9\n"
                          "f 1 2 3\nf 4 5 6\n"
                          "t crease 2/1 3 4 10\nt corner 1/1 3 2\nt corner 1/1 6 1\n"));
  EXPECT_EQ(m.num_vertices(), 4);
  ASSERT_EQ(m.creases.size(), 1u);
  EXPECT_EQ(std::min(m.creases[0].v0, m.creases[0].v1), 0);
  EXPECT_EQ(std::max(m.creases[0].v0, m.creases[0].v1), 2);
  ASSERT_EQ(m.corners.size(), 1u);  // the corner on the isolated vertex is gone
  EXPECT_EQ(m.corners[0].v, 0);
}

}  // namespace
}  // namespace semireg::domain
