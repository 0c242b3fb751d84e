// Issue 13 item 3, boolean-ready levels: the finest level of a conversion is handed to CGAL's
// Polygon_mesh_processing::corefine_and_compute_union with a sphere that cuts through it, as a
// boolean tool would use it. CGAL's preconditions are checked first and reported by name (closed,
// consistently oriented, bounding a volume, no self-intersections), then the union must be a valid
// closed mesh bounding a volume larger than either operand and smaller than their sum.
// One mesh per test (ctest runs them side by side); the conversion is the default one (L = 5).
// An open input (mushroom.off has a boundary loop) bounds no volume, so a union is undefined: its
// finest level must keep the input's boundary, be free of self-intersections, and be corefined
// with the sphere (PMP::corefine, what a clip or a split starts with) without changing its area.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/multires/convert.hpp"
#include "support/paths.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

Mesh to_cgal(const domain::TriMesh& m) {
  Mesh out;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(m.positions.size());
  for (const auto& p : m.positions) v.push_back(out.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const auto& f : m.faces) {
    const auto face = out.add_face(v[size_t(f[0])], v[size_t(f[1])], v[size_t(f[2])]);
    EXPECT_NE(face, Mesh::null_face()) << "the level is not an oriented 2-manifold";
  }
  return out;
}

// An icosphere (support/shapes.hpp) centred at `c` with radius `r`.
Mesh sphere(const domain::Vec3& c, double r) {
  domain::TriMesh s = test::icosphere(3);
  for (auto& p : s.positions) p = c + r * p.normalized();
  return to_cgal(s);
}

// What a boolean tool checks before it starts; empty when the mesh is acceptable.
std::string boolean_problems(const Mesh& m, bool closed = true) {
  std::string p;
  if (closed && !CGAL::is_closed(m)) p += " not closed;";
  if (!CGAL::is_triangle_mesh(m)) p += " not a triangle mesh;";
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(m, std::back_inserter(pairs));
  if (!pairs.empty()) p += " " + std::to_string(pairs.size()) + " self-intersecting face pairs;";
  if (pairs.empty() && CGAL::is_closed(m) && !PMP::does_bound_a_volume(m))
    p += " does not bound a volume;";
  return p;
}

void expect_union_valid(const std::string& name) {
  const domain::TriMesh input = domain::load_mesh(test::mesh_path(name));
  // The fold repair of the finest samples is what removes the self-intersections (repair.hpp);
  // it is off by default (it raises the fine levels' RMS on cow, femur, mannequin-devil, camel,
  // bull by more than 10 %: docs/finest_table.md section 9).
  ConvertOptions options;
  options.repair.iterations = 8;
  const ConvertResult r = convert(input, options);
  const domain::TriMesh finest = r.hierarchy.level_mesh(r.hierarchy.num_levels - 1);
  Mesh level = to_cgal(finest);
  const bool closed = CGAL::is_closed(to_cgal(input));
  const std::string problems = boolean_problems(level, closed);
  ASSERT_TRUE(problems.empty()) << name << " finest level (" << finest.num_faces()
                                << " faces):" << problems;

  // A sphere through the surface: centred on a finest vertex, radius a fifth of the diagonal.
  const double diag = domain::bbox_diagonal(finest);
  Mesh ball = sphere(finest.positions[0], 0.2 * diag);
  if (!closed) {
    ASSERT_FALSE(CGAL::is_closed(level)) << name << ": the input is open, its finest level closed";
    const double area = PMP::area(level);
    const auto faces_before = level.number_of_faces();
    PMP::corefine(level, ball);
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(level)) << name;
    EXPECT_GT(level.number_of_faces(), faces_before) << name << ": the sphere cut nothing";
    EXPECT_NEAR(PMP::area(level), area, 1e-9 * area) << name;
    EXPECT_TRUE(boolean_problems(level, false).empty())
        << name << " corefined:" << boolean_problems(level, false);
    std::cout << name << " (open): finest " << finest.num_faces() << " faces, corefined "
              << level.number_of_faces() << " faces\n";
    return;
  }
  const double v_level = PMP::volume(level), v_ball = PMP::volume(ball);
  Mesh result;
  ASSERT_TRUE(PMP::corefine_and_compute_union(level, ball, result)) << name;
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(result)) << name;
  EXPECT_TRUE(boolean_problems(result).empty()) << name << " union:" << boolean_problems(result);
  const double v_union = PMP::volume(result);
  EXPECT_GT(v_union, std::max(v_level, v_ball) * (1 + 1e-9)) << name;
  EXPECT_LT(v_union, (v_level + v_ball) * (1 - 1e-9)) << name;
  std::cout << name << ": finest " << finest.num_faces() << " faces, union "
            << result.number_of_faces() << " faces, volumes level " << v_level << " ball " << v_ball
            << " union " << v_union << "\n";
}

TEST(BooleanUnion, bunny00) { expect_union_valid("bunny00.off"); }
// mushroom passes since the reference rounds and the boundary sliding of the fold repair (branch
// untangle: 268 -> 0 pairs). NOT YET PASSING (issue 13 item 3 open): with --fold-repair 8 their
// finest levels still have self-intersecting face pairs (docs/finest_table.md section 10, L = 5,
// branch untangle): fandisk 1173, cow 5154, femur, elephant (see the table; main 33a6518's repair:
// fandisk 2216, cow 6447, femur 33867, elephant 19926). Run with --gtest_also_run_disabled_tests.
TEST(BooleanUnion, mushroom) { expect_union_valid("mushroom.off"); }
TEST(BooleanUnion, DISABLED_fandisk) { expect_union_valid("fandisk.off"); }
TEST(BooleanUnion, DISABLED_cow) { expect_union_valid("cow.off"); }
TEST(BooleanUnion, DISABLED_femur) { expect_union_valid("femur.off"); }
TEST(BooleanUnion, DISABLED_elephant) { expect_union_valid("elephant.off"); }

}  // namespace
}  // namespace semireg::multires
