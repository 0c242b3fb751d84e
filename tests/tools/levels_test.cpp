// `semireg levels` as a user runs it: a small hierarchy written here, every level dumped.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "support/loop_masks.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

namespace semireg::test {
namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ToolRun {
  int code = -1;
  std::string err;
};

ToolRun run(const TempDir& dir, const std::string& args) {
  const std::string err = dir.path("stderr.txt");
  const std::string cmd =
      shell_quote(tool_path()) + " " + args + " >/dev/null 2>" + shell_quote(err);
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

// A 3-level hierarchy of a noisy torus, with colours.
std::string write_sample(const TempDir& dir, multires::Hierarchy* out = nullptr) {
  domain::TriMesh base = test::torus(6, 5, 2.0, 0.7);
  auto r = std::make_shared<const multires::LoopRefiner>(base, multires::LoopOptions{3});
  Eigen::MatrixX3d finest = r->refine_to(0, 2, test::positions(base));
  for (Eigen::Index i = 0; i < finest.rows(); ++i) finest(i, 2) += 0.01 * std::sin(double(i));
  multires::Hierarchy h = multires::build_hierarchy_from_samples(r, base, finest);
  h.colors.resize(size_t(finest.rows()));
  for (size_t i = 0; i < h.colors.size(); ++i) h.colors[i] = {float(i % 5) / 4.f, 0.5f, 1.0f};
  std::string p = dir.path("torus.smr");
  multires::write_hierarchy(h, p);
  if (out) *out = h;
  return p;
}

TEST(LevelsTool, writes_every_level_with_four_times_the_faces) {
  TempDir dir;
  multires::Hierarchy h;
  const std::string smr = write_sample(dir, &h);
  const std::string out = dir.path("obj");
  ToolRun r = run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(out) + " --limit");
  ASSERT_EQ(r.code, 0) << r.err;
  int faces = -1;
  for (int j = 0; j < 3; ++j) {
    const std::string p = out + "/level_" + std::to_string(j) + ".obj";
    ASSERT_TRUE(std::filesystem::exists(p)) << p;
    domain::TriMesh m = domain::read_mesh(p);
    if (j == 0) {
      EXPECT_EQ(m.num_faces(), 60);
    } else {
      EXPECT_EQ(m.num_faces(), 4 * faces);
    }
    faces = m.num_faces();
    EXPECT_EQ(m.num_vertices(), h.refiner->num_vertices(j));
    for (int v = 0; v < m.num_vertices(); ++v)
      ASSERT_LE((m.positions[size_t(v)] - h.control[size_t(j)].row(v).transpose()).norm(), 1e-12);
  }
  // limit.obj: the Loop limit of the finest control mesh, each position checked against the hand
  // limit mask (every vertex of the torus is interior: (1 - n x) v + x sum, x = 1/(n + 3/(8 b)))
  // on the dumped level_2.obj, not only its face count.
  domain::TriMesh lim = domain::read_mesh(out + "/limit.obj");
  const domain::TriMesh fin = domain::read_mesh(out + "/level_2.obj");
  EXPECT_EQ(lim.num_faces(), faces);
  ASSERT_EQ(lim.num_vertices(), fin.num_vertices());
  EXPECT_EQ(lim.faces, fin.faces);
  const Combinatorics c(fin);
  for (int v = 0; v < fin.num_vertices(); ++v) {
    domain::Vec3 want = domain::Vec3::Zero();
    for (const auto& [u, w] : limit_mask(c, v)) want += w * fin.positions[size_t(u)];
    ASSERT_LE((lim.positions[size_t(v)] - want).norm(), 1e-12) << "limit vertex " << v;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/level_3.obj"));
}

TEST(LevelsTool, ply_keeps_the_colours) {
  TempDir dir;
  multires::Hierarchy h;
  const std::string smr = write_sample(dir, &h);
  ToolRun r = run(
      dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("ply")) + " --format ply");
  ASSERT_EQ(r.code, 0) << r.err;
  domain::TriMesh fine = domain::read_mesh(dir.path("ply/level_2.ply"));
  ASSERT_EQ(fine.colors.size(), h.colors.size());
  for (size_t i = 0; i < h.colors.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(fine.colors[i][k], h.colors[i][k], 1.0 / 255.0);
  EXPECT_FALSE(std::filesystem::exists(dir.path("ply/limit.ply")));
}

TEST(LevelsTool, damaged_file_exits_three_and_names_it) {
  TempDir dir;
  const std::string smr = write_sample(dir);
  std::ifstream in(smr, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes[bytes.size() / 2] ^= 0x10;
  const std::string bad = dir.write("bad.smr", bytes);
  ToolRun r = run(dir, "levels " + shell_quote(bad) + " -o " + shell_quote(dir.path("x")));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("x/level_0.obj")));
  EXPECT_EQ(run(dir, "levels " + shell_quote(dir.write("short.smr", bytes.substr(0, 30))) + " -o " +
                         shell_quote(dir.path("y")))
                .code,
            3);
  EXPECT_EQ(
      run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("z")) + " --format stl")
          .code,
      2);
}

// Issue 16 item 7: a directory gave exit 1, a FIFO without a writer blocked `levels` and `info`
// forever, /dev/zero was read to the end. All three are refused at once with exit 3.
TEST(LevelsTool, special_files_exit_three_at_once) {
  TempDir dir;
  std::filesystem::create_directory(dir.path("folder.smr"));
  ASSERT_EQ(mkfifo(dir.path("pipe.smr").c_str(), 0600), 0);
  ASSERT_EQ(mkfifo(dir.path("pipe.off").c_str(), 0600), 0);
  for (const std::string& input :
       {dir.path("folder.smr"), dir.path("pipe.smr"), std::string("/dev/zero")}) {
    ToolRun r = run(dir, "levels " + shell_quote(input) + " -o " + shell_quote(dir.path("x")));
    EXPECT_EQ(r.code, 3) << input << ": " << r.err;
    EXPECT_NE(r.err.find("not a hierarchy (.smr) file"), std::string::npos) << r.err;
  }
  ToolRun info = run(dir, "info " + shell_quote(dir.path("pipe.off")));
  EXPECT_EQ(info.code, 3) << info.err;
  EXPECT_NE(info.err.find("is a FIFO (named pipe), not a mesh file"), std::string::npos)
      << info.err;
}

// The `vn` lines of an OBJ file, in order.
std::vector<domain::Vec3> obj_normals(const std::string& path) {
  std::ifstream in(path);
  std::vector<domain::Vec3> out;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("vn ", 0) == 0) {
      std::istringstream ls(line.substr(3));
      domain::Vec3 n;
      ls >> n[0] >> n[1] >> n[2];
      out.push_back(n);
    }
  return out;
}

// Every file carries the limit normals of its level (OBJ vn, faces v//vn; PLY float nx ny nz):
// unit, equal to the refiner's limit normals, facing like the limit surface's own faces.
TEST(LevelsTool, writes_the_limit_normals) {
  TempDir dir;
  multires::Hierarchy h;
  const std::string smr = write_sample(dir, &h);
  const std::string out = dir.path("n");
  ToolRun r = run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(out) + " --limit");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int j = 0; j < 3; ++j) {
    Eigen::MatrixX3d lim, nrm;
    h.refiner->limit_at(j, h.control[size_t(j)], &lim, &nrm);
    for (const std::string stem : {"level_", "limit_"}) {
      const std::string p = out + "/" + stem + std::to_string(j) + ".obj";
      const std::vector<domain::Vec3> n = obj_normals(p);
      ASSERT_EQ(n.size(), size_t(nrm.rows())) << p;
      for (size_t v = 0; v < n.size(); ++v) {
        ASSERT_NEAR(n[v].norm(), 1.0, 1e-12) << p << " vn " << v;
        ASSERT_LE((n[v] - nrm.row(Eigen::Index(v)).transpose()).norm(), 1e-12) << p;
      }
      // Faces reference their vertices' normals, and the file still reads back.
      std::ifstream in(p);
      std::stringstream text;
      text << in.rdbuf();
      EXPECT_NE(text.str().find("f 1//1 "), std::string::npos) << p;
      EXPECT_EQ(domain::read_mesh(p).num_faces(), h.refiner->num_faces(j));
    }
    // Outward: the vertex normals agree with the limit mesh's angle-weighted normals.
    const std::vector<domain::Vec3> mesh_n = domain::vertex_normals(h.refiner->mesh(j, lim));
    for (Eigen::Index v = 0; v < nrm.rows(); ++v)
      ASSERT_GT(nrm.row(v).dot(mesh_n[size_t(v)].transpose()), 0.5) << "level " << j << " " << v;
  }
  EXPECT_EQ(obj_normals(out + "/limit.obj").size(), size_t(h.refiner->num_vertices(2)));
  // PLY: float nx ny nz after the double coordinates (level 0 has no colours: 36-byte records).
  ASSERT_EQ(run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("p")) +
                         " --format ply --level 0")
                .code,
            0);
  std::ifstream ply(dir.path("p/level_0.ply"), std::ios::binary);
  std::stringstream bytes;
  bytes << ply.rdbuf();
  const std::string b = bytes.str();
  const size_t body = b.find("end_header\n") + 11;
  ASSERT_NE(b.find("property float nx\nproperty float ny\nproperty float nz\n"), std::string::npos);
  Eigen::MatrixX3d nrm0;
  h.refiner->limit_at(0, h.control[0], nullptr, &nrm0);
  for (Eigen::Index v = 0; v < nrm0.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      float f;
      std::memcpy(&f, b.data() + body + size_t(v) * 36 + 24 + size_t(k) * 4, 4);
      ASSERT_NEAR(f, nrm0(v, k), 1e-6) << "ply vertex " << v;
    }
  // --no-normals: plain files.
  ASSERT_EQ(run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("plain")) +
                         " --no-normals --limit")
                .code,
            0);
  EXPECT_TRUE(obj_normals(dir.path("plain/level_1.obj")).empty());
  EXPECT_TRUE(obj_normals(dir.path("plain/limit.obj")).empty());
}

}  // namespace
}  // namespace semireg::test

namespace semireg::test {
namespace {

// Issue 11 item 4: one level with --level J, and the limit surface of every written level.
TEST(LevelsTool, one_level_and_its_limit_surface) {
  TempDir dir;
  multires::Hierarchy h;
  const std::string smr = write_sample(dir, &h);
  const std::string out = dir.path("one");
  ToolRun r =
      run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(out) + " --level 1 --limit");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/level_1.obj"));
  EXPECT_FALSE(std::filesystem::exists(out + "/level_0.obj"));
  EXPECT_FALSE(std::filesystem::exists(out + "/level_2.obj"));
  EXPECT_FALSE(std::filesystem::exists(out + "/limit.obj"));  // the finest level's only
  const domain::TriMesh lim = domain::read_mesh(out + "/limit_1.obj");
  Eigen::MatrixX3d expect;
  h.refiner->limit_at(1, h.control[1], &expect, nullptr);
  ASSERT_EQ(lim.num_vertices(), int(expect.rows()));
  ASSERT_EQ(lim.num_faces(), h.refiner->num_faces(1));
  double moved = 0;
  for (int v = 0; v < lim.num_vertices(); ++v) {
    ASSERT_LE((lim.positions[size_t(v)] - expect.row(v).transpose()).norm(), 1e-12);
    moved = std::max(moved, (lim.positions[size_t(v)] - h.control[1].row(v).transpose()).norm());
  }
  EXPECT_GT(moved, 1e-6);  // a limit surface, not the control mesh again
  // Every level with --limit: limit_0 .. limit_2 and limit.obj.
  ASSERT_EQ(
      run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("all")) + " --limit")
          .code,
      0);
  for (int j = 0; j < 3; ++j)
    EXPECT_TRUE(std::filesystem::exists(dir.path("all/limit_" + std::to_string(j) + ".obj")));
  EXPECT_TRUE(std::filesystem::exists(dir.path("all/limit.obj")));
  // A level the file does not have is a usage error naming the range.
  r = run(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("bad")) + " --level 3");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("levels 0 to 2"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace semireg::test
