// The .smr file: exact write/read, and every kind of damage detected as InvalidInput.
#include "semireg/multires/hierarchy_io.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/mesh/mesh.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

namespace semireg::multires {
namespace {

using domain::TriMesh;

Hierarchy sample_hierarchy(bool colours, const TriMesh& base = test::torus(6, 5, 2.0, 0.7),
                           int levels = 3) {
  auto r = std::make_shared<const LoopRefiner>(base, LoopOptions{levels});
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.01);
  Eigen::MatrixX3d finest = r->refine_to(0, levels - 1, test::positions(base));
  for (Eigen::Index i = 0; i < finest.rows(); ++i)
    for (int c = 0; c < 3; ++c) finest(i, c) += n(rng);
  Hierarchy h = build_hierarchy_from_samples(r, base, finest);
  if (colours) {
    h.colors.resize(size_t(finest.rows()));
    for (size_t i = 0; i < h.colors.size(); ++i)
      h.colors[i] = {float(i % 7) / 7.f, 0.25f, float(i % 3) / 3.f};
  }
  h.provenance.input_file = "torus.obj";
  h.provenance.input_hash = "fnv1a64:0123456789abcdef";
  h.provenance.options_json = R"({"levels":3,"domain":"simplify"})";
  return h;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void expect_identical(const Hierarchy& a, const Hierarchy& b) {
  ASSERT_EQ(a.num_levels, b.num_levels);
  EXPECT_EQ(a.base.faces, b.base.faces);
  EXPECT_EQ(a.base.positions, b.base.positions);  // bitwise: == on doubles
  for (int j = 0; j < a.num_levels; ++j) {
    EXPECT_TRUE(a.details[size_t(j)] == b.details[size_t(j)]) << "details " << j;
    EXPECT_TRUE(a.control[size_t(j)] == b.control[size_t(j)]) << "control " << j;
  }
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.provenance.input_file, b.provenance.input_file);
  EXPECT_EQ(a.provenance.input_hash, b.provenance.input_hash);
  EXPECT_EQ(a.provenance.options_json, b.provenance.options_json);
}

void expect_invalid(const std::string& path, const std::string& needle) {
  try {
    read_hierarchy(path);
    ADD_FAILURE() << "read a damaged file; expected: " << needle;
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;  // names the file
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

TEST(HierarchyIo, write_then_read_is_exact) {
  test::TempDir dir;
  for (bool colours : {false, true}) {
    Hierarchy h = sample_hierarchy(colours);
    const std::string p = dir.path(colours ? "c.smr" : "p.smr");
    write_hierarchy(h, p);
    Hierarchy back = read_hierarchy(p);
    expect_identical(h, back);
    // Writing what was read gives the same bytes.
    write_hierarchy(back, dir.path("again.smr"));
    EXPECT_EQ(slurp(p), slurp(dir.path("again.smr")));
  }
}

TEST(HierarchyIo, without_control_points_the_reader_synthesises_them) {
  test::TempDir dir;
  Hierarchy h = sample_hierarchy(false, test::bumped(test::grid(3, 3)), 4);
  SmrWriteOptions o;
  o.include_control_points = false;
  write_hierarchy(h, dir.path("d.smr"), o);
  write_hierarchy(h, dir.path("full.smr"));
  EXPECT_LT(std::filesystem::file_size(dir.path("d.smr")),
            0.6 * std::filesystem::file_size(dir.path("full.smr")));
  Hierarchy back = read_hierarchy(dir.path("d.smr"));
  EXPECT_EQ(back.details.back(), h.details.back());
  const double d = (h.finest().colwise().maxCoeff() - h.finest().colwise().minCoeff()).norm();
  EXPECT_LE((back.finest() - h.finest()).rowwise().norm().maxCoeff(), 1e-12 * d);
}

TEST(HierarchyIo, truncated_and_flipped_files_are_rejected) {
  test::TempDir dir;
  Hierarchy h = sample_hierarchy(true);
  const std::string p = dir.path("h.smr");
  write_hierarchy(h, p);
  const std::string bytes = slurp(p);
  // Every truncation length tried at a few places, plus the empty file.
  for (size_t len : {size_t(0), size_t(5), size_t(12), size_t(40), bytes.size() / 2,
                     bytes.size() - 9, bytes.size() - 1}) {
    std::string cut = dir.write("t.smr", bytes.substr(0, len));
    expect_invalid(cut, len < 8 ? "bad magic" : len < 20 ? "truncated" : "checksum mismatch");
  }
  // A flipped byte anywhere after the magic and version is caught by the checksum.
  std::mt19937 rng(5);
  std::uniform_int_distribution<size_t> at(12, bytes.size() - 1);
  for (int k = 0; k < 25; ++k) {
    std::string bad = bytes;
    bad[at(rng)] ^= char(1 << (k % 8));
    expect_invalid(dir.write("f.smr", bad), "checksum mismatch");
  }
  std::string wrong_version = bytes;
  wrong_version[8] = 7;
  expect_invalid(dir.write("v.smr", wrong_version), "format version 7");
  std::string not_smr = bytes;
  not_smr[0] = 'X';
  expect_invalid(dir.write("m.smr", not_smr), "bad magic");
  expect_invalid(dir.path("missing.smr"), "cannot open");
}

// A header-consistent .smr of `base` with `levels` levels and no details (the allocation bomb of
// issue 16: the counts follow the Loop refinement, the checksum is valid, the body is missing).
// `face_count_1`/`vertex_count_1` override level 1's counts when not 0.
std::string forged_smr(const TriMesh& base, uint32_t levels, uint32_t face_count_1 = 0,
                       uint32_t vertex_count_1 = 0) {
  std::string b = "SEMIREGH";
  auto u32 = [&](uint64_t v) {
    for (int k = 0; k < 4; ++k) b += char((v >> (8 * k)) & 0xff);
  };
  for (uint64_t v : {1, 0, 1, 2, 1, 1})
    u32(v);  // version, flags, scheme, boundary, corners, frames
  u32(levels);
  u32(uint64_t(base.num_vertices()));
  u32(uint64_t(base.num_faces()));
  std::vector<uint64_t> nv, nf;
  uint64_t v = uint64_t(base.num_vertices()), e = uint64_t(domain::count_edges(base)),
           f = uint64_t(base.num_faces());
  for (uint32_t j = 0; j < levels; ++j, v += e, e = 2 * e + 3 * f, f *= 4) {
    nv.push_back(v);
    nf.push_back(f);
  }
  if (vertex_count_1) nv[1] = vertex_count_1;
  if (face_count_1) nf[1] = face_count_1;
  for (uint64_t n : nv) u32(n);
  for (uint64_t n : nf) u32(n);
  for (const auto& t : base.faces)
    for (int k = 0; k < 3; ++k) u32(uint64_t(t[k]));
  for (const auto& p : base.positions)
    for (int c = 0; c < 3; ++c) b.append(reinterpret_cast<const char*>(&p[c]), 8);
  u32(2);
  b += "{}";
  const uint64_t sum = fnv1a64(b.data(), b.size());
  for (int k = 0; k < 8; ++k) b += char((sum >> (8 * k)) & 0xff);
  return b;
}

TEST(HierarchyIo, counts_are_checked_against_the_file_size_before_the_refiner_is_built) {
  test::TempDir dir;
  const TriMesh base =
      test::torus(12, 10, 2.0, 0.7);  // 240 faces; 8 levels would be 3.9M finest faces
  // Without the check the reader refined the base to 8 levels (GBs for a real base) and only
  // then found the details missing.
  expect_invalid(dir.write("bomb.smr", forged_smr(base, 8)),
                 "the counts in the header (8 levels, 1966080 finest vertices) need");
  // A face count that breaks F_j = F_0 4^j, and a vertex count the base's refinement does not have.
  expect_invalid(dir.write("f.smr", forged_smr(base, 3, 241 * 4)),
                 "level 1 has 964 faces, not F_0 * 4^1 = 960");
  const std::string bad_v = forged_smr(base, 2, 0, 121);
  expect_invalid(dir.write("v.smr", bad_v), "need");  // still short of details
  // The same wrong vertex count in a file that holds enough bytes: refused from the base's edges.
  std::string padded = bad_v.substr(0, bad_v.size() - 8 - 6);
  padded += std::string(121 * 24, '\0');
  padded += std::string("\x02\0\0\0{}", 6);
  const uint64_t sum = fnv1a64(padded.data(), padded.size());
  for (int k = 0; k < 8; ++k) padded += char((sum >> (8 * k)) & 0xff);
  expect_invalid(dir.write("v2.smr", padded),
                 "level 1 has 121 vertices, the Loop refinement of the base has 480");
}

// docs/format.md: another version and unknown flag bits are refused, with a valid checksum too.
TEST(HierarchyIo, newer_version_and_unknown_flag_bits_are_refused) {
  test::TempDir dir;
  const std::string p = dir.path("h.smr");
  write_hierarchy(sample_hierarchy(false), p);
  auto resum = [](std::string b) {
    const uint64_t sum = fnv1a64(b.data(), b.size() - 8);
    for (int k = 0; k < 8; ++k) b[b.size() - 8 + size_t(k)] = char((sum >> (8 * k)) & 0xff);
    return b;
  };
  std::string newer = slurp(p);
  newer[8] = 3;
  expect_invalid(dir.write("n.smr", resum(newer)),
                 "format version 3 is not supported (this reads 1 to 2; a newer semireg wrote it)");
  std::string flagged = slurp(p);
  flagged[12] |= 4;
  expect_invalid(dir.write("f.smr", resum(flagged)), "unknown flag bits 00000004");
}

TEST(HierarchyIo, special_files_are_refused_without_reading_them) {
  test::TempDir dir;
  std::filesystem::create_directory(dir.path("folder.smr"));
  expect_invalid(dir.path("folder.smr"), "is a directory, not a hierarchy (.smr) file");
  // A FIFO without a writer: opening it used to block forever.
  ASSERT_EQ(mkfifo(dir.path("pipe.smr").c_str(), 0600), 0);
  expect_invalid(dir.path("pipe.smr"), "is a FIFO (named pipe), not a hierarchy (.smr) file");
  // /dev/zero used to be read to the end (GBs) before the magic was checked.
  expect_invalid("/dev/zero", "is a character device");
  // A large file of another kind is refused from its first bytes.
  std::string other(1 << 20, 'x');
  expect_invalid(dir.write("big.smr", other), "bad magic");
}

TEST(HierarchyIo, hash_file_is_fnv1a64) {
  test::TempDir dir;
  // FNV-1a 64 test vectors: "" -> cbf29ce484222325, "a" -> af63dc4c8601ec8c.
  EXPECT_EQ(hash_file(dir.write("e", "")), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(hash_file(dir.write("a", "a")), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_THROW(hash_file(dir.path("nope")), InvalidInput);
}

TEST(HierarchyIo, failed_write_leaves_no_file) {
  test::TempDir dir;
  Hierarchy h = sample_hierarchy(false);
  h.details[1](0, 0) = std::nan("");
  EXPECT_THROW(write_hierarchy(h, dir.path("x.smr")), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.smr")));
}

}  // namespace
}  // namespace semireg::multires
