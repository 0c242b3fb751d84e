// Stage 3 (paper §3.1): shape image, p^-1 (point location + boundary map pi), dump panels.
#include "semireg/domain/decompose/shape_image.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "param_fixtures.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/dump/decomposition_dumps.hpp"
#include "semireg/domain/dump/image_io.hpp"
#include "support/shapes.hpp"

namespace semireg::domain {
namespace {

constexpr double kUvTol = 1e-6;        // pixel barycentrics are stored as float
constexpr double kPositionTol = 1e-9;  // relative to the bbox diagonal

struct Flattened {
  TriMesh input;
  CutMesh cut;
  Parameterization param;
};

const Flattened& mushroom() {
  static const Flattened f = [] {
    Flattened r;
    r.input = test::read_off_mesh("mushroom.off");
    r.cut = cut_to_disk(r.input);
    ParameterizeOptions o;
    o.method = ParamMethod::discrete_conformal;  // circle border: the image has background
    r.param = parameterize(r.cut, o);
    return r;
  }();
  return f;
}

const Flattened& sphere() {  // closed: exercises seams
  static const Flattened f = [] {
    Flattened r;
    r.input = test::icosphere(3);
    r.cut = cut_to_disk(r.input);
    r.param = parameterize(r.cut);
    return r;
  }();
  return f;
}

TEST(ShapeImage, p_of_p_inverse_is_identity_on_pixel_centres) {
  const Flattened& f = mushroom();
  ShapeImageOptions o;
  o.image_size = 256;
  ShapeImageReport r;
  const ShapeImage img = render_shape_image(f.cut, f.param, o, &r);
  const InverseMap map(f.cut, f.param);
  EXPECT_EQ(std::max(img.width, img.height), 256);
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (img.is_background(x, y)) continue;
      ++n;
      const SurfacePoint sp = map.locate_pixel(img, x, y);
      ASSERT_LT((map.uv_of(sp) - img.pixel_center(x, y)).norm(), kUvTol) << x << "," << y;
      const SurfacePoint direct = map.locate(img.pixel_center(x, y));
      EXPECT_FALSE(direct.on_boundary_map);
      EXPECT_LT((direct.position - sp.position).norm(), 1e-5 * bbox_diagonal(f.input));
    }
  EXPECT_EQ(n, r.num_foreground);
}

TEST(ShapeImage, p_inverse_of_p_is_identity_on_vertices) {
  for (const Flattened* f : {&mushroom(), &sphere()}) {
    const InverseMap map(f->cut, f->param);
    const double tol = kPositionTol * bbox_diagonal(f->input);
    for (int v = 0; v < f->cut.mesh.num_vertices(); ++v) {
      const SurfacePoint sp = map.locate(map.uv_of_vertex(v));
      ASSERT_GE(sp.face, 0);
      ASSERT_LT((sp.position - f->cut.mesh.positions[v]).norm(), tol) << "vertex " << v;
      EXPECT_LT((map.uv_of(sp) - f->param.uv[v]).norm(), 1e-12);
    }
  }
}

TEST(ShapeImage, outside_points_use_the_closest_boundary_point) {
  const Flattened& f = mushroom();
  const InverseMap map(f.cut, f.param);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-0.3, 1.3);
  int outside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 q(coord(rng), coord(rng));
    const SurfacePoint sp = map.locate(q);
    if (!sp.on_boundary_map) continue;
    ++outside;
    // brute force closest point on the boundary polygon
    double best = 1e300;
    const auto& b = f.cut.boundary;
    for (size_t e = 0; e < b.size(); ++e) {
      const Vec2 a = f.param.uv[b[e]], c = f.param.uv[b[(e + 1) % b.size()]];
      const double t = std::clamp((q - a).dot(c - a) / (c - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (c - a) - q).norm());
    }
    const Vec2 on = map.uv_of(sp);
    EXPECT_NEAR((on - q).norm(), best, 1e-12);
    // the 3D point lies on a boundary edge of M1: one barycentric is zero
    EXPECT_NEAR(std::min({sp.barycentric[0], sp.barycentric[1], sp.barycentric[2]}), 0.0, 1e-15);
    EXPECT_LT((sp.position - map.position(sp.face, sp.barycentric)).norm(), 1e-15);
  }
  EXPECT_GT(outside, 500);  // the disk covers about pi/4 of [0,1]^2 of the sampled [-0.3,1.3]^2
  // The corner of the square is outside the circle border.
  EXPECT_TRUE(map.locate(Vec2(0.0, 0.0)).on_boundary_map);
  EXPECT_TRUE(map.locate(Vec2(-100.0, 3.0)).on_boundary_map);
}

TEST(ShapeImage, background_is_marked) {
  const Flattened& f = mushroom();
  ShapeImageOptions o;
  o.image_size = 128;
  const ShapeImage img = render_shape_image(f.cut, f.param, o);
  ASSERT_EQ(img.num_pixels(), 128 * 128);
  EXPECT_TRUE(img.is_background(0, 0));
  EXPECT_TRUE(img.is_background(127, 127));
  EXPECT_FALSE(img.is_background(64, 64));
  int fg = 0;
  for (int i = 0; i < img.num_pixels(); ++i) {
    if (img.face[i] < 0) {
      EXPECT_EQ(img.values[i], (std::array<float, 3>{0.f, 0.f, 0.f}));
    } else {
      ++fg;
      const Vec3 n(img.values[i][0], img.values[i][1], img.values[i][2]);
      EXPECT_NEAR(n.norm(), 1.0, 1e-5);
    }
  }
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(fg / double(img.num_pixels()), pi / 4, 0.02);  // the circle border
}

TEST(ShapeImage, flat_grid_gives_a_constant_normal_and_no_background) {
  const CutMesh cut = cut_to_disk(test::grid(8, 8));
  ParameterizeOptions po;
  po.method = ParamMethod::tutte_square;  // reproduces the grid: the image is full
  const Parameterization p = parameterize(cut, po);
  ShapeImageOptions o;
  o.image_size = 64;
  const ShapeImage img = render_shape_image(cut, p, o);
  for (int i = 0; i < img.num_pixels(); ++i) {
    ASSERT_GE(img.face[i], 0);
    EXPECT_NEAR(img.values[i][0], 0.f, 1e-6);
    EXPECT_NEAR(img.values[i][1], 0.f, 1e-6);
    EXPECT_NEAR(img.values[i][2], 1.f, 1e-6);
  }
}

TEST(ShapeImage, seams_share_normals_and_rendering_is_deterministic) {
  const Flattened& f = sphere();
  const std::vector<Vec3> n = cut_vertex_normals(f.cut);
  for (const Seam& s : f.cut.seams)
    for (size_t i = 0; i < s.input_vertices.size(); ++i)
      EXPECT_EQ(n[s.sides[0][i]], n[s.sides[1][i]]);
  ShapeImageOptions o;
  o.image_size = 200;
  const ShapeImage a = render_shape_image(f.cut, f.param, o);
  const ShapeImage b = render_shape_image(f.cut, f.param, o);
  EXPECT_EQ(a.face, b.face);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.bary, b.bary);
}

TEST(ShapeImage, curvature_of_a_sphere_is_one_over_radius) {
  const CutMesh cut = cut_to_disk(test::icosphere(4, 2.0));
  const std::vector<double> h = cut_vertex_mean_curvature(cut);
  for (double v : h) EXPECT_NEAR(v, 0.5, 0.01);
  const Parameterization p = parameterize(cut);
  ShapeImageOptions o;
  o.image_size = 64;
  o.shape = ShapeDescriptor::curvature;
  ShapeImageReport r;
  const ShapeImage img = render_shape_image(cut, p, o, &r);
  EXPECT_NEAR(r.curvature_reference, 0.5, 0.01);
  // H = H_ref everywhere: t = (pi/2) tanh(1)
  const double t = 0.5 * 3.14159265358979323846 * std::tanh(1.0);
  for (int i = 0; i < img.num_pixels(); ++i) {
    if (img.face[i] >= 0) {
      EXPECT_NEAR(img.values[i][0], std::sin(t), 0.01);
    }
  }
}

TEST(ShapeImage, options_and_names) {
  ShapeImageOptions o;
  EXPECT_NO_THROW(o.validate());
  o.image_size = 4;
  EXPECT_THROW(o.validate(), InvalidOptions);
  EXPECT_EQ(parse_shape_descriptor("curvature"), ShapeDescriptor::curvature);
  EXPECT_THROW(parse_shape_descriptor("normals"), InvalidOptions);
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig + 1, 3) == "PNG";
}

TEST(DumpPanels, param_and_shape_png_are_written_atomically) {
  const auto dir = std::filesystem::temp_directory_path() / "semireg_param_panels";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Flattened& f = sphere();
  write_param_panel((dir / "param.png").string(), f.cut, f.param, 256);
  const ShapeImage img = render_shape_image(f.cut, f.param);
  write_shape_panel((dir / "shape.png").string(), img);
  EXPECT_TRUE(is_png((dir / "param.png").string()));
  EXPECT_TRUE(is_png((dir / "shape.png").string()));
  // a failed write leaves nothing behind
  EXPECT_THROW(write_png((dir / "bad.png").string(), 4, 4, std::vector<Rgb>(3)), InvalidInput);
  EXPECT_THROW(write_png((dir / "missing" / "x.png").string(), 2, 2, std::vector<Rgb>(4)), IoError);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 2);
  std::filesystem::remove_all(dir);
}

TEST(RgbImage, lines_triangles_and_bounds) {
  RgbImage img(10, 10);
  img.draw_line(Vec2(0.5, 0.5), Vec2(9.5, 0.5), {1, 0, 0});
  for (int x = 0; x < 10; ++x) EXPECT_EQ(img.pixel(x, 0)[0], 1.f);
  img.draw_line(Vec2(0.5, 5.5), Vec2(9.5, 5.5), {0, 1, 0}, 2.0);
  EXPECT_EQ(img.pixel(0, 5)[1], 1.f);
  EXPECT_EQ(img.pixel(2, 5)[1], 0.f);                                  // dash gap
  img.fill_triangle(Vec2(0, 0), Vec2(0, 10), Vec2(10, 0), {0, 0, 1});  // clockwise is fine too
  EXPECT_EQ(img.pixel(1, 1)[2], 1.f);
  EXPECT_EQ(img.pixel(9, 9)[2], 0.f);
  img.set_pixel(-1, 3, {1, 1, 1});                          // ignored
  img.draw_line(Vec2(-1e9, 0), Vec2(1e9, 1e9), {1, 1, 1});  // clipped, terminates
}

}  // namespace
}  // namespace semireg::domain
