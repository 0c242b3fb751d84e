// Diagnosis of the finest control mesh's self-intersecting face pairs (issue 11 item 2, issue 13
// item 3; docs/finest_table.md section 10). Not a test: `finest_pairs_diagnosis MESH [L]` converts
// MESH with the defaults (decomposition base) and with `--resample param` (whose finest control
// points are the p^-1 references of the same samples), and classes every self-intersecting pair
// of the default finest level by what happened to its samples.
#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/domain/query/surface_query.hpp"
#include "semireg/multires/convert.hpp"

using namespace semireg;
using domain::Face;
using domain::Vec3;

namespace {

const char* kind_name(multires::SampleKind k) {
  switch (k) {
    case multires::SampleKind::kHit:
      return "hit";
    case multires::SampleKind::kWrongSheetFar:
      return "far";
    case multires::SampleKind::kWrongSheetFacing:
      return "facing";
    case multires::SampleKind::kPlaneFallback:
      return "plane";
    case multires::SampleKind::kClosestFallback:
      return "closest";
    case multires::SampleKind::kNoNormal:
      return "nonormal";
    case multires::SampleKind::kParametric:
      return "param";
    case multires::SampleKind::kOffSheet:
      return "offsheet";
  }
  return "?";
}

int count_pairs(const std::vector<Face>& faces, const Eigen::MatrixX3d& x) {
  domain::TriMesh m;
  for (Eigen::Index v = 0; v < x.rows(); ++v) m.positions.push_back(x.row(v).transpose());
  m.faces = faces;
  std::vector<std::pair<int, int>> p;
  domain::find_self_intersections(m, &p);
  return static_cast<int>(p.size());
}

void tally(std::map<std::string, int>* t, const std::string& k) { ++(*t)[k]; }

void print(const char* title, const std::map<std::string, int>& t, int total) {
  std::printf("%s\n", title);
  for (const auto& [k, n] : t)
    std::printf("  %-28s %7d  %5.1f %%\n", k.c_str(), n, 100.0 * n / total);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const domain::TriMesh input = domain::load_mesh(argv[1]);
  multires::ConvertOptions o;
  if (argc > 2) o.num_levels = std::stoi(argv[2]);
  if (argc > 3) o.repair.iterations = std::stoi(argv[3]);
  const multires::ConvertResult r = multires::convert(input, o);
  multires::ConvertOptions po = o;
  po.resample_mode = multires::ResampleMode::param;
  po.repair.iterations = 0;  // the references as p^-1 placed them
  const multires::ConvertResult rp = multires::convert(input, po);
  const auto& ref = rp.hierarchy.control.back();
  const auto& x = r.hierarchy.control.back();
  const auto& s = r.samples;
  const int L = r.hierarchy.num_levels;
  const auto& faces = r.hierarchy.refiner->faces(L - 1);
  const auto& base = r.hierarchy.refiner->faces(0);
  const auto n = static_cast<size_t>(x.rows());
  std::printf("finest control mesh == samples: %s (max |control - sample| %.3g)\n",
              (x - s.positions).cwiseAbs().maxCoeff() == 0 ? "yes" : "no",
              (x - s.positions).cwiseAbs().maxCoeff());
  // Spacing (largest reference edge at the sample), boundary samples.
  std::vector<double> spacing(n, 0.0);
  std::map<std::pair<int, int>, int> edges;
  for (const Face& t : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = t[size_t(k)], b = t[size_t((k + 1) % 3)];
      const double d = (ref.row(a) - ref.row(b)).norm();
      spacing[size_t(a)] = std::max(spacing[size_t(a)], d);
      spacing[size_t(b)] = std::max(spacing[size_t(b)], d);
      ++edges[std::minmax(a, b)];
    }
  std::vector<char> boundary(n, 0), crease(n, 0);
  for (const auto& [e, c] : edges)
    if (c == 1) boundary[size_t(e.first)] = boundary[size_t(e.second)] = 1;
  for (const auto& e : r.hierarchy.refiner->creases(L - 1))
    crease[size_t(e.v0)] = crease[size_t(e.v1)] = 1;
  domain::TriMesh fm;
  for (size_t v = 0; v < n; ++v) fm.positions.push_back(x.row(Eigen::Index(v)).transpose());
  fm.faces = faces;
  std::vector<std::pair<int, int>> pairs;
  domain::find_self_intersections(fm, &pairs);
  std::printf("pairs %zu, reference (p^-1) mesh pairs %d\n", pairs.size(), count_pairs(faces, ref));
  const domain::SurfaceQuery query(input);
  const double diag = domain::bbox_diagonal(input);
  // Thickness at a sample: the first input hit along the inward input normal.
  auto thickness = [&](int v) {
    const domain::Face& t = input.faces[size_t(s.faces[size_t(v)])];
    const Vec3 nn = (input.positions[size_t(t[1])] - input.positions[size_t(t[0])])
                        .cross(input.positions[size_t(t[2])] - input.positions[size_t(t[0])])
                        .normalized();
    const Vec3 p = x.row(v).transpose();
    auto h = query.intersect(p, -nn, 1e-7 * diag);
    return h ? h->distance : 1e30;
  };
  const int shift = 2 * (L - 1);
  std::map<std::string, int> by_kind, by_domain, by_sheet, by_thick, by_special, by_combo;
  std::set<int> pair_samples;
  int fixed_by_ref = 0;
  for (const auto& [f, g] : pairs) {
    std::set<int> vs;
    for (int v : faces[size_t(f)]) vs.insert(v);
    for (int v : faces[size_t(g)]) vs.insert(v);
    pair_samples.insert(vs.begin(), vs.end());
    std::string worst = "all hit";
    bool special = false, wrong_sheet = false;
    double thin = 1e30, sp = 0;
    for (int v : vs) {
      const auto k = s.kinds[size_t(v)];
      if (k != multires::SampleKind::kHit) worst = std::string("has ") + kind_name(k);
      special = special || boundary[size_t(v)] || crease[size_t(v)];
      const double d = (x.row(v) - ref.row(v)).norm();
      wrong_sheet = wrong_sheet || d > 3.0 * spacing[size_t(v)];
      thin = std::min(thin, thickness(v));
      sp = std::max(sp, spacing[size_t(v)]);
    }
    tally(&by_kind, worst);
    const int bf = f >> shift, bg = g >> shift;
    int shared = 0;
    for (int a : base[size_t(bf)])
      for (int b : base[size_t(bg)]) shared += a == b;
    int fine_shared = 0;
    for (int a : faces[size_t(f)])
      for (int b : faces[size_t(g)]) fine_shared += a == b;
    const std::string dom = bf == bg     ? "same base face"
                            : shared > 0 ? "neighbour base faces"
                                         : "far";
    tally(&by_domain, dom + (fine_shared ? " (finest faces touch)" : ""));
    tally(&by_sheet,
          wrong_sheet ? "a sample > 3 spacings from its p^-1 point" : "all within 3 spacings");
    const double rel = thin / sp;
    tally(&by_thick, rel < 2   ? "thickness < 2 spacings"
                     : rel < 8 ? "2-8 spacings"
                               : "> 8 spacings");
    tally(&by_special, special ? "boundary/crease sample" : "none");
    tally(&by_combo, worst + ", " + (wrong_sheet ? "wrong sheet" : "right sheet") + ", " +
                         (fine_shared ? "touch" : "apart"));
    // The pair with its samples at their p^-1 points (the rest as they are).
    Eigen::MatrixX3d y = x;
    for (int v : vs) y.row(v) = ref.row(v);
    std::vector<Face> two = {faces[size_t(f)], faces[size_t(g)]};
    (void)two;
    domain::TriMesh pm;
    std::map<int, int> idx;
    for (int v : vs)
      idx[v] = static_cast<int>(pm.positions.size()), pm.positions.push_back(y.row(v).transpose());
    for (int h : {f, g}) {
      Face t;
      for (int k = 0; k < 3; ++k) t[size_t(k)] = idx[faces[size_t(h)][size_t(k)]];
      pm.faces.push_back(t);
    }
    std::vector<std::pair<int, int>> pp;
    if (fine_shared == 0 && domain::find_self_intersections(pm, &pp) && pp.empty()) ++fixed_by_ref;
  }
  const int total = static_cast<int>(pairs.size());
  print("worst sample kind in the pair", by_kind, total);
  print("domain distance", by_domain, total);
  print("sheet (sample vs its p^-1 point)", by_sheet, total);
  print("local thickness (ray along the inward normal) / spacing", by_thick, total);
  print("special samples", by_special, total);
  print("combined", by_combo, total);
  std::printf("apart pairs whose two faces separate with their samples at p^-1: %d\n",
              fixed_by_ref);
  // All samples of every pair at their p^-1 points at once.
  Eigen::MatrixX3d y = x;
  for (int v : pair_samples) y.row(v) = ref.row(v);
  std::printf("samples in pairs %zu of %zu; all at p^-1: pairs %d\n", pair_samples.size(), n,
              count_pairs(faces, y));
  // Experiments: the facing-guard samples at p^-1; the pairs' samples and k rings around them.
  {
    Eigen::MatrixX3d z = x;
    for (size_t v = 0; v < n; ++v)
      if (s.kinds[v] == multires::SampleKind::kWrongSheetFacing)
        z.row(Eigen::Index(v)) = ref.row(Eigen::Index(v));
    std::printf("facing samples at p^-1: pairs %d\n", count_pairs(faces, z));
  }
  std::vector<std::vector<int>> ring(n);
  for (const Face& t : faces)
    for (int a : t)
      for (int b : t)
        if (a != b) ring[size_t(a)].push_back(b);
  for (int k = 1; k <= 4; ++k) {
    std::vector<char> mark(n, 0);
    for (int v : pair_samples) mark[size_t(v)] = 1;
    for (int g = 0; g < k; ++g) {
      std::vector<char> m2 = mark;
      for (size_t v = 0; v < n; ++v)
        if (mark[v])
          for (int u : ring[v]) m2[size_t(u)] = 1;
      mark.swap(m2);
    }
    Eigen::MatrixX3d z = x;
    int moved = 0;
    for (size_t v = 0; v < n; ++v)
      if (mark[v]) z.row(Eigen::Index(v)) = ref.row(Eigen::Index(v)), ++moved;
    std::printf("pair samples + %d rings at p^-1 (%d samples): pairs %d\n", k, moved,
                count_pairs(faces, z));
  }
  std::map<std::string, int> kinds_all;
  for (size_t v = 0; v < n; ++v) tally(&kinds_all, kind_name(s.kinds[v]));
  print("sample kinds, all samples", kinds_all, static_cast<int>(n));
  return 0;
}
