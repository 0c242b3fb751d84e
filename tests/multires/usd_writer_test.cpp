// libmultires usd_writer: the .usda of a small hierarchy, read back by a reader written here
// from the USD text syntax (not from the writer): tokens, topology, points, variants, colours.
#include "semireg/multires/usd_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "support/shapes.hpp"

namespace semireg::multires {
namespace {

Hierarchy sample(bool colors) {
  domain::TriMesh base = test::torus(6, 5, 2.0, 0.7);
  auto r = std::make_shared<const LoopRefiner>(base, LoopOptions{3});
  Eigen::MatrixX3d finest = r->refine_to(0, 2, test::positions(base));
  for (Eigen::Index i = 0; i < finest.rows(); ++i)
    for (int k = 0; k < 3; ++k) finest(i, k) += 0.02 * std::cos(2.3 * double(i) + k);
  Hierarchy h = build_hierarchy_from_samples(r, base, finest);
  if (colors)
    for (Eigen::Index i = 0; i < finest.rows(); ++i)
      h.colors.push_back({float(i % 7) / 7.f, 0.5f, 1.f - float(i % 3) / 3.f});
  return h;
}

// --- a small USDA reader: the text between braces/brackets, quoted tokens, number arrays.
size_t matching(const std::string& t, size_t open) {  // t[open] is '{', '[' or '('
  const char o = t[open], c = o == '{' ? '}' : o == '[' ? ']' : ')';
  int depth = 0;
  for (size_t i = open; i < t.size(); ++i) {
    if (t[i] == '"')
      i = t.find('"', i + 1);
    else if (t[i] == o)
      ++depth;
    else if (t[i] == c && --depth == 0)
      return i;
  }
  ADD_FAILURE() << "unbalanced " << o;
  return t.size();
}

// `name = "value"` (metadata or a token attribute): the value, or "<none>".
std::string quoted(const std::string& t, const std::string& name) {
  const size_t at = t.find(name + " = \"");
  if (at == std::string::npos) return "<none>";
  const size_t b = at + name.size() + 4;
  return t.substr(b, t.find('"', b) - b);
}

// Every number in the array `decl = [...]` (tuples flattened); empty if it is absent.
std::vector<double> numbers(const std::string& t, const std::string& decl) {
  std::vector<double> out;
  const size_t at = t.find(decl + " = [");
  if (at == std::string::npos) return out;
  const size_t open = at + decl.size() + 3, close = matching(t, open);
  const char* p = t.c_str() + open + 1;
  const char* end = t.c_str() + close;
  while (p < end) {
    if (*p == '(' || *p == ')' || *p == ',' || std::isspace(static_cast<unsigned char>(*p))) {
      ++p;
      continue;
    }
    char* next = nullptr;
    out.push_back(std::strtod(p, &next));
    EXPECT_NE(next, p) << "not a number at: " << std::string(p, 20);
    if (next == p) break;
    p = next;
  }
  return out;
}

// The body of each variant of `variantSet "set"`, by variant name.
std::map<std::string, std::string> variants(const std::string& t, const std::string& set) {
  std::map<std::string, std::string> out;
  const size_t at = t.find("variantSet \"" + set + "\" = {");
  if (at == std::string::npos) return out;
  const size_t open = t.find('{', at), close = matching(t, open);
  for (size_t i = t.find('"', open); i < close; i = t.find('"', i)) {
    const size_t name_end = t.find('"', i + 1);
    const size_t b = t.find('{', name_end);
    const size_t e = matching(t, b);
    out[t.substr(i + 1, name_end - i - 1)] = t.substr(b + 1, e - b - 1);
    i = e;
  }
  return out;
}

std::string usda(const Hierarchy& h, const UsdExportOptions& o) {
  std::ostringstream s;
  write_usda(h, s, o);
  return s.str();
}

// The level's points, topology, extent as written: equal to the level's control mesh (points to
// float precision: point3f).
void expect_level(const Hierarchy& h, int j, const std::string& body) {
  const Eigen::MatrixX3d& p = h.control[size_t(j)];
  const std::vector<double> pts = numbers(body, "point3f[] points");
  ASSERT_EQ(pts.size(), size_t(3 * p.rows())) << "level " << j;
  double worst = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      worst = std::max(
          worst, std::abs(pts[size_t(3 * i + k)] - p(i, k)) / std::max(1.0, std::abs(p(i, k))));
  EXPECT_LT(worst, 1e-7) << "level " << j;
  const auto& faces = h.refiner->faces(j);
  const std::vector<double> counts = numbers(body, "int[] faceVertexCounts");
  const std::vector<double> idx = numbers(body, "int[] faceVertexIndices");
  ASSERT_EQ(counts.size(), faces.size());
  ASSERT_EQ(idx.size(), 3 * faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    EXPECT_EQ(counts[f], 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(idx[3 * f + size_t(k)], faces[f][size_t(k)]);
  }
  const std::vector<double> ext = numbers(body, "float3[] extent");
  ASSERT_EQ(ext.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(ext[size_t(k)], p.col(k).minCoeff(), 1e-7);
    EXPECT_NEAR(ext[size_t(3 + k)], p.col(k).maxCoeff(), 1e-7);
  }
  // rightHanded = counter-clockwise seen from outside: a closed surface's signed volume > 0.
  double volume = 0;
  for (size_t f = 0; f < faces.size(); ++f) {
    auto at = [&](int k) {
      const size_t v = size_t(idx[3 * f + size_t(k)]);
      return Eigen::Vector3d(pts[3 * v], pts[3 * v + 1], pts[3 * v + 2]);
    };
    volume += at(0).dot(at(1).cross(at(2))) / 6;
  }
  EXPECT_GT(volume, 0) << "level " << j;
}

TEST(UsdWriter, one_level_is_a_loop_mesh_prim_with_the_levels_control_mesh) {
  const Hierarchy h = sample(false);
  UsdExportOptions o;
  o.level = 1;
  o.up_axis = "Z";
  o.meters_per_unit = 0.01;
  const std::string t = usda(h, o);
  EXPECT_EQ(t.rfind("#usda 1.0\n", 0), 0u);
  EXPECT_EQ(quoted(t, "defaultPrim"), "mesh");
  EXPECT_EQ(quoted(t, "upAxis"), "Z");
  EXPECT_NE(t.find("metersPerUnit = 0.01\n"), std::string::npos);
  EXPECT_NE(t.find("def Mesh \"mesh\""), std::string::npos);
  EXPECT_EQ(quoted(t, "uniform token subdivisionScheme"), "loop");
  EXPECT_EQ(quoted(t, "token interpolateBoundary"), "edgeAndCorner");
  EXPECT_EQ(quoted(t, "uniform token orientation"), "rightHanded");
  EXPECT_EQ(t.find("variantSet"), std::string::npos);
  EXPECT_EQ(t.find("crease"), std::string::npos);  // the .smr has no creases (issue 12)
  EXPECT_EQ(t.find("corner"), std::string::npos);
  EXPECT_EQ(t.find("displayColor"), std::string::npos);  // no colours in this hierarchy
  expect_level(h, 1, t);
}

TEST(UsdWriter, all_levels_are_variants_of_the_set_level_defaulting_to_the_finest) {
  const Hierarchy h = sample(true);
  UsdExportOptions o;
  o.all_levels = true;
  const std::string t = usda(h, o);
  EXPECT_EQ(quoted(t, "string level"), usd_variant_name(h.num_levels - 1));
  EXPECT_NE(t.find("prepend variantSets = \"level\""), std::string::npos);
  EXPECT_EQ(quoted(t, "uniform token subdivisionScheme"), "loop");
  const auto vs = variants(t, "level");
  ASSERT_EQ(vs.size(), size_t(h.num_levels));
  for (int j = 0; j < h.num_levels; ++j) {
    ASSERT_EQ(vs.count("level_" + std::to_string(j)), 1u) << j;
    const std::string& body = vs.at("level_" + std::to_string(j));
    expect_level(h, j, body);
    // Colours belong to the finest level only, one per vertex.
    const std::vector<double> c = numbers(body, "color3f[] primvars:displayColor");
    if (j < h.num_levels - 1) {
      EXPECT_TRUE(c.empty()) << j;
      continue;
    }
    ASSERT_EQ(c.size(), 3 * h.colors.size());
    for (size_t i = 0; i < h.colors.size(); ++i)
      for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(c[3 * i + k], h.colors[i][k], 1e-7);
    EXPECT_EQ(quoted(body, "interpolation"), "vertex");
  }
}

TEST(UsdWriter, options_and_non_finite_points_are_refused) {
  Hierarchy h = sample(false);
  std::ostringstream s;
  UsdExportOptions o;
  o.level = h.num_levels;
  EXPECT_THROW(write_usda(h, s, o), InvalidOptions);
  o = {};
  o.up_axis = "X";
  EXPECT_THROW(write_usda(h, s, o), InvalidOptions);
  o = {};
  o.meters_per_unit = 0;
  EXPECT_THROW(write_usda(h, s, o), InvalidOptions);
  o = {};
  o.prim_name = "9 lives";
  EXPECT_THROW(write_usda(h, s, o), InvalidOptions);
  o = {};
  h.control[0](3, 1) = std::nan("");
  o.level = 0;
  try {
    write_usda(h, s, o);
    FAIL() << "a NaN point was written";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("level 0 vertex 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semireg::multires
