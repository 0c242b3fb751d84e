// `semireg edit` as a user runs it (docs/editing.md): dump the levels, edit level 0 in "another
// tool" (here: this test), read it back with --replace-level; detail gain, motions, transfer.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/multires/hierarchy_io.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"
#include "support/tool_run.hpp"

namespace semireg::test {
namespace {

// A 4-level hierarchy of a torus with details in every direction (so frames matter).
multires::Hierarchy sample(double noise = 0.02, double phase = 0.0) {
  domain::TriMesh base = test::torus(6, 5, 2.0, 0.7);
  auto r = std::make_shared<const multires::LoopRefiner>(base, multires::LoopOptions{4});
  Eigen::MatrixX3d finest = r->refine_to(0, 3, test::positions(base));
  for (Eigen::Index i = 0; i < finest.rows(); ++i)
    for (int k = 0; k < 3; ++k) finest(i, k) += noise * std::sin(1.7 * double(i) + k + phase);
  return multires::build_hierarchy_from_samples(r, base, finest);
}

struct Edit {
  TempDir dir;
  multires::Hierarchy h = sample();
  std::string smr = dir.path("in.smr");
  std::string out = dir.path("out.smr");
  Edit() {
    multires::write_hierarchy(h, smr);
    h = multires::read_hierarchy(smr);  // what the tool starts from
  }
  // level_J.obj as `semireg levels` writes it.
  std::string level_obj(int j) {
    const ToolRun r =
        run_tool(dir, "levels " + shell_quote(smr) + " -o " + shell_quote(dir.path("lv")));
    EXPECT_EQ(r.code, 0) << r.err;
    return dir.path("lv") + "/level_" + std::to_string(j) + ".obj";
  }
  ToolRun edit(const std::string& ops) {
    return run_tool(dir, "edit " + shell_quote(smr) + " -o " + shell_quote(out) + " " + ops);
  }
  // Writes `m` (positions moved by `move`) next to the levels and returns its path.
  template <class F>
  std::string moved(const std::string& obj, const std::string& name, F move) {
    domain::TriMesh m = domain::read_mesh(obj);
    for (auto& p : m.positions) p = move(p);
    std::string p = dir.path(name);
    domain::write_mesh(m, p);
    return p;
  }
};

double diag(const Eigen::MatrixX3d& x) {
  return (x.colwise().maxCoeff() - x.colwise().minCoeff()).norm();
}

TEST(EditTool, replace_level_0_with_the_unchanged_level_reproduces_the_hierarchy) {
  Edit e;
  const ToolRun r = e.edit("--replace-level 0 " + shell_quote(e.level_obj(0)));
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  ASSERT_EQ(o.num_levels, 4);
  EXPECT_LE((o.finest() - e.h.finest()).cwiseAbs().maxCoeff(), 1e-12 * diag(e.h.finest()));
}

TEST(EditTool, translating_level_0_moves_every_finest_vertex_by_the_same_vector) {
  Edit e;
  const Eigen::Vector3d t(0.3, -1.25, 2.0);
  const std::string m = e.moved(e.level_obj(0), "moved.obj",
                                [&](const domain::Vec3& p) { return domain::Vec3(p + t); });
  const ToolRun r = e.edit("--replace-level 0 " + shell_quote(m));
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  const Eigen::MatrixX3d moved = e.h.finest().rowwise() + t.transpose();
  EXPECT_LE((o.finest() - moved).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(EditTool, rotating_level_0_rotates_the_finest_level) {
  Edit e;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const std::string m = e.moved(e.level_obj(0), "rot.obj",
                                [&](const domain::Vec3& p) { return domain::Vec3(R * p); });
  const ToolRun r = e.edit("--replace-level 0 " + shell_quote(m));
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  const Eigen::MatrixX3d rotated = e.h.finest() * R.transpose();
  EXPECT_LE((o.finest() - rotated).cwiseAbs().maxCoeff(), 1e-9 * diag(e.h.finest()));
  // The details are not zero: the rotation really had to carry them along.
  EXPECT_GT((e.h.finest() - e.h.refiner->refine_to(0, 3, e.h.control[0])).norm(), 1e-3);
}

TEST(EditTool, motion_options_move_every_level_by_the_similarity) {
  Edit e;
  const ToolRun r = e.edit("--rotate z,90 --scale 2.5 --translate 1,2,3 --rotate 1,1,0,-30");
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  const Eigen::Matrix3d R1 =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R2 =
      Eigen::AngleAxisd(-M_PI / 6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  for (int j = 0; j < 4; ++j) {
    const Eigen::MatrixX3d& before = e.h.control[size_t(j)];
    Eigen::MatrixX3d expect =
        ((2.5 * before * R1.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3)) * R2.transpose();
    EXPECT_LE((o.control[size_t(j)] - expect).cwiseAbs().maxCoeff(), 1e-9 * diag(expect))
        << "level " << j;
  }
  // The provenance lists the four edits in command-line order.
  const nlohmann::json p = nlohmann::json::parse(o.provenance.options_json);
  ASSERT_EQ(p["edits"].size(), 4u);
  EXPECT_EQ(p["edits"][0]["edit"]["op"], "rotate");
  EXPECT_EQ(p["edits"][1]["edit"]["op"], "scale");
  EXPECT_EQ(p["edits"][2]["edit"]["op"], "translate");
  EXPECT_EQ(p["edits"][3]["edit"]["by"], "1,1,0,-30");
}

TEST(EditTool, a_matrix_file_moves_every_level_and_a_shear_is_refused_with_exit_3) {
  Edit e;
  // 2 x (rotation by 90 degrees about z) + (1, 2, 3), row-major, with a comment and commas.
  const std::string m = e.dir.path("m.txt");
  std::ofstream(m) << "# similarity\n0,-2,0,1\n2 0 0 2\n0 0 2 3\n0 0 0 1\n";
  const ToolRun r = e.edit("--matrix " + shell_quote(m));
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  Eigen::Matrix3d A;
  A << 0, -2, 0, 2, 0, 0, 0, 0, 2;
  for (int j = 0; j < 4; ++j) {
    const Eigen::MatrixX3d expect =
        (e.h.control[size_t(j)] * A.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
    EXPECT_LE((o.control[size_t(j)] - expect).cwiseAbs().maxCoeff(), 1e-9 * diag(expect))
        << "level " << j;
  }
  const nlohmann::json p = nlohmann::json::parse(o.provenance.options_json);
  EXPECT_EQ(p["edits"][0]["edit"]["op"], "matrix");
  EXPECT_DOUBLE_EQ(p["edits"][0]["edit"]["scale"].get<double>(), 2.0);

  const std::string shear = e.dir.path("shear.txt");
  std::ofstream(shear) << "1 0.5 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n";
  const ToolRun bad = e.edit("--matrix " + shell_quote(shear));
  EXPECT_EQ(bad.code, 3) << bad.err;
  EXPECT_NE(bad.err.find("shear.txt"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("not a uniform scale times a rotation"), std::string::npos) << bad.err;
  const std::string short_file = e.dir.path("short.txt");
  std::ofstream(short_file) << "1 0 0\n";
  const ToolRun few = e.edit("--matrix " + shell_quote(short_file));
  EXPECT_EQ(few.code, 3) << few.err;
  EXPECT_NE(few.err.find("3 numbers, --matrix wants 16"), std::string::npos) << few.err;
}

TEST(EditTool, editing_an_edited_file_continues_the_edits_list) {
  // docs/editing.md / format.md: one entry per operation, appended by every further edit.
  Edit e;
  ASSERT_EQ(e.edit("--translate 1,0,0").code, 0);
  const std::string again = e.dir.path("again.smr");
  const ToolRun r =
      run_tool(e.dir, "edit " + shell_quote(e.out) + " -o " + shell_quote(again) + " --scale 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json first =
      nlohmann::json::parse(multires::read_hierarchy(e.out).provenance.options_json);
  const nlohmann::json p =
      nlohmann::json::parse(multires::read_hierarchy(again).provenance.options_json);
  ASSERT_EQ(p["edits"].size(), 2u) << p.dump(2);
  EXPECT_EQ(p["edits"][0], first["edits"][0]);
  EXPECT_EQ(p["edits"][0]["edit"]["op"], "translate");
  EXPECT_EQ(p["edits"][1]["edit"]["op"], "scale");
  EXPECT_NE(p["edits"][0].dump().find("in.smr"), std::string::npos) << p["edits"][0].dump();
  EXPECT_NE(p["edits"][1].dump().find("out.smr"), std::string::npos) << p["edits"][1].dump();
}

TEST(EditTool, detail_gain_all_0_gives_level_0_subdivided) {
  Edit e;
  const ToolRun r = e.edit("--detail-gain all=0");
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  const Eigen::MatrixX3d smooth = e.h.refiner->refine_to(0, 3, e.h.control[0]);
  EXPECT_LE((o.finest() - smooth).cwiseAbs().maxCoeff(), 1e-12 * diag(smooth));
  EXPECT_GT((e.h.finest() - smooth).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(EditTool, detail_gain_of_one_level_scales_only_its_details_and_applies_in_order) {
  Edit e;
  ToolRun r = e.edit("--detail-gain 2=3 --detail-gain 2=0.5");
  ASSERT_EQ(r.code, 0) << r.err;
  multires::Hierarchy o = multires::read_hierarchy(e.out);
  EXPECT_LE((o.details[2] - 1.5 * e.h.details[2]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(o.details[1], e.h.details[1]);
  EXPECT_EQ(o.details[3], e.h.details[3]);
  // Level 0 has no details; 0 = base, which is a usage error.
  r = e.edit("--detail-gain 0=2");
  EXPECT_EQ(r.code, 2) << r.err;
  r = e.edit("--detail-gain 7=2");
  EXPECT_EQ(r.code, 2) << r.err;
  r = e.edit("--detail-gain all");
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST(EditTool, replace_a_finer_level_keeps_coarser_levels_and_finer_details) {
  Edit e;
  const std::string m = e.moved(e.level_obj(2), "l2.obj", [](const domain::Vec3& p) {
    return domain::Vec3(p + domain::Vec3(0, 0, 0.05 * std::sin(4 * p.x())));
  });
  const ToolRun r = e.edit("--replace-level 2 " + shell_quote(m));
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  const domain::TriMesh edited = domain::read_mesh(m);
  for (int v = 0; v < edited.num_vertices(); ++v)
    ASSERT_LE((o.control[2].row(v).transpose() - edited.positions[size_t(v)]).norm(), 1e-12);
  EXPECT_LE((o.control[1] - e.h.control[1]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((o.details[3] - e.h.details[3]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((o.finest() - e.h.finest()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(EditTool, a_mesh_with_a_changed_face_or_reordered_vertices_is_refused) {
  Edit e;
  const std::string obj = e.level_obj(0);
  domain::TriMesh m = domain::read_mesh(obj);
  // One face changed: its corners 1 and 2 swapped (flipped).
  domain::TriMesh flipped = m;
  std::swap(flipped.faces[7][1], flipped.faces[7][2]);
  domain::write_mesh(flipped, e.dir.path("flipped.obj"));
  ToolRun r = e.edit("--replace-level 0 " + shell_quote(e.dir.path("flipped.obj")));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("flipped.obj: face 7 "), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(e.out));
  // Vertices 0 and 1 reordered (faces renumbered to match: the same surface, another order).
  domain::TriMesh reordered = m;
  std::swap(reordered.positions[0], reordered.positions[1]);
  for (auto& f : reordered.faces)
    for (int& v : f) v = v == 0 ? 1 : v == 1 ? 0 : v;
  domain::write_mesh(reordered, e.dir.path("reordered.obj"));
  r = e.edit("--replace-level 0 " + shell_quote(e.dir.path("reordered.obj")));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("reordered.obj: face "), std::string::npos) << r.err;
  // A corner rotation of a face is the same face: accepted.
  domain::TriMesh rotated = m;
  auto& f = rotated.faces[3];
  f = {f[1], f[2], f[0]};
  domain::write_mesh(rotated, e.dir.path("rotated.obj"));
  r = e.edit("--replace-level 0 " + shell_quote(e.dir.path("rotated.obj")));
  EXPECT_EQ(r.code, 0) << r.err;
  // Another level's mesh: the vertex count is named.
  r = e.edit("--replace-level 0 " + shell_quote(e.level_obj(1)));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("level_1.obj: 120 vertices, level 0 has 30"), std::string::npos) << r.err;
}

TEST(EditTool, transfer_details_takes_another_hierarchys_details_on_the_same_base) {
  Edit e;
  const multires::Hierarchy other = sample(0.01, 1.0);
  multires::write_hierarchy(other, e.dir.path("other.smr"));
  ToolRun r =
      e.edit("--transfer-details " + shell_quote(e.dir.path("other.smr")) + " --levels 2..3");
  ASSERT_EQ(r.code, 0) << r.err;
  const multires::Hierarchy o = multires::read_hierarchy(e.out);
  EXPECT_EQ(o.details[1], e.h.details[1]);
  EXPECT_EQ(o.details[2], other.details[2]);
  EXPECT_EQ(o.details[3], other.details[3]);
  EXPECT_LE((o.control[0] - e.h.control[0]).cwiseAbs().maxCoeff(), 0.0);
  // A hierarchy on another base is refused.
  domain::TriMesh base = test::torus(5, 6, 2.0, 0.7);
  auto rf = std::make_shared<const multires::LoopRefiner>(base, multires::LoopOptions{4});
  multires::write_hierarchy(
      multires::build_hierarchy_from_samples(rf, base, rf->refine_to(0, 3, test::positions(base))),
      e.dir.path("far.smr"));
  r = e.edit("--transfer-details " + shell_quote(e.dir.path("far.smr")));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("far.smr: base"), std::string::npos) << r.err;
}

// The output rules of every command (docs/cli.md): an -o that is the input or one of the edited
// meshes is refused before any work (exit 2) and the file is untouched; so is a wrong extension.
TEST(EditTool, an_output_equal_to_an_input_is_refused_and_the_input_kept) {
  Edit e;
  const auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = bytes(e.smr);
  ToolRun r = run_tool(
      e.dir, "edit " + shell_quote(e.smr) + " -o " + shell_quote(e.smr) + " --detail-gain all=0");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(bytes(e.smr), before);
  const std::string obj = e.level_obj(0);
  const std::string obj_before = bytes(obj);
  r = run_tool(e.dir, "edit " + shell_quote(e.smr) + " -o " + shell_quote(obj) +
                          " --force-name --replace-level 0 " + shell_quote(obj));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(bytes(obj), obj_before);
  r = run_tool(e.dir, "edit " + shell_quote(e.smr) + " -o " + shell_quote(e.dir.path("x.obj")));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--force-name"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(e.dir.path("x.obj")));
}

}  // namespace
}  // namespace semireg::test
