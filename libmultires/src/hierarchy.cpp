#include "semireg/multires/hierarchy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/memory_budget.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/multires/synthesis.hpp"

namespace semireg::multires {

namespace {
Eigen::MatrixX3d base_positions(const domain::TriMesh& base) {
  Eigen::MatrixX3d x(base.num_vertices(), 3);
  for (int i = 0; i < base.num_vertices(); ++i)
    x.row(i) = base.positions[static_cast<size_t>(i)].transpose();
  return x;
}
void set_base_positions(domain::TriMesh* base, const Eigen::MatrixX3d& x) {
  for (int i = 0; i < base->num_vertices(); ++i)
    base->positions[static_cast<size_t>(i)] = x.row(i).transpose();
}
}  // namespace

void Hierarchy::check(const std::string& what) const {
  auto fail = [&](const std::string& msg) { throw InvalidInput(what + ": " + msg); };
  if (!refiner) fail("hierarchy has no refinement");
  if (num_levels != refiner->num_levels())
    fail("num_levels " + std::to_string(num_levels) + " differs from the refinement's " +
         std::to_string(refiner->num_levels()));
  if (base.num_vertices() != refiner->num_vertices(0) || base.num_faces() != refiner->num_faces(0))
    fail("base mesh does not match the refinement");
  if (static_cast<int>(details.size()) != num_levels)
    fail("details for " + std::to_string(details.size()) + " levels");
  for (int j = 1; j < num_levels; ++j) {
    const auto& d = details[static_cast<size_t>(j)];
    if (d.rows() != refiner->num_vertices(j))
      fail("level " + std::to_string(j) + " has " + std::to_string(d.rows()) + " details for " +
           std::to_string(refiner->num_vertices(j)) + " vertices");
    if (!d.allFinite()) fail("level " + std::to_string(j) + " has non-finite details");
  }
  for (const auto& p : base.positions)
    if (!p.allFinite()) fail("base mesh has non-finite positions");
  if (!colors.empty() && static_cast<int>(colors.size()) != refiner->num_vertices(num_levels - 1))
    fail(std::to_string(colors.size()) + " colours for " +
         std::to_string(refiner->num_vertices(num_levels - 1)) + " finest-level vertices");
}

domain::TriMesh Hierarchy::level_mesh(int level) const {
  if (level < 0 || level >= num_levels)
    throw InvalidOptions("hierarchy: level " + std::to_string(level) + " outside [0, " +
                         std::to_string(num_levels - 1) + "]");
  domain::TriMesh m = refiner->mesh(level, control[static_cast<size_t>(level)]);
  if (level == num_levels - 1) m.colors = colors;
  return m;
}

domain::TriMesh Hierarchy::limit_mesh() const {
  Eigen::MatrixX3d pos;
  refiner->limit(finest(), &pos, nullptr);
  domain::TriMesh m = refiner->mesh(num_levels - 1, pos);
  m.colors = colors;
  return m;
}

void Hierarchy::resynthesize() {
  check("hierarchy");
  control = synthesize(*refiner, base_positions(base), details);
}

void Hierarchy::edit(int level, const Eigen::MatrixX3d& new_control) {
  check("hierarchy edit");
  if (level < 0 || level >= num_levels)
    throw InvalidOptions("hierarchy edit: level " + std::to_string(level) + " outside [0, " +
                         std::to_string(num_levels - 1) + "]");
  if (new_control.rows() != refiner->num_vertices(level) || !new_control.allFinite())
    throw InvalidInput("hierarchy edit: level " + std::to_string(level) + " needs " +
                       std::to_string(refiner->num_vertices(level)) +
                       " finite control points, got " + std::to_string(new_control.rows()));
  if (level == 0) {
    set_base_positions(&base, new_control);
  } else {
    details[static_cast<size_t>(level)] =
        encode_details(*refiner, level, control[static_cast<size_t>(level - 1)], new_control);
  }
  control[static_cast<size_t>(level)] = new_control;
  for (int j = level + 1; j < num_levels; ++j)
    control[static_cast<size_t>(j)] = decode_level(*refiner, j, control[static_cast<size_t>(j - 1)],
                                                   details[static_cast<size_t>(j)]);
}

std::uint64_t estimate_hierarchy_bytes(std::uint64_t base_faces, int num_levels, HierarchyUse use) {
  // Peak RSS per finest face, bunny00 (498 base faces) at L = 5 -> 6: `levels` 218 - 64 MB,
  // `convert --errors none` 328 - 113 MB over 382k more finest faces; rounded up.
  const double per_face = use == HierarchyUse::read ? 450.0 : 600.0;
  const double finest =
      static_cast<double>(base_faces) * std::pow(4.0, std::max(0, num_levels - 1));
  return static_cast<std::uint64_t>(std::min(finest * per_face, 1.8e19));
}

void check_hierarchy_memory(std::uint64_t base_faces, int num_levels, HierarchyUse use,
                            const std::string& what, const std::string& advice) {
  const double finest =
      static_cast<double>(base_faces) * std::pow(4.0, std::max(0, num_levels - 1));
  char how[160];
  std::snprintf(how, sizeof how, "%d levels over %llu base faces: %.3g finest faces", num_levels,
                static_cast<unsigned long long>(base_faces), finest);
  check_memory(estimate_hierarchy_bytes(base_faces, num_levels, use), what, how, advice);
}

Hierarchy build_hierarchy_from_samples(std::shared_ptr<const LoopRefiner> refiner,
                                       const domain::TriMesh& base,
                                       const Eigen::MatrixX3d& finest_samples,
                                       const AnalysisOptions& options, AnalysisReport* report,
                                       DirectFitter* fitter) {
  if (!refiner) throw InvalidOptions("build_hierarchy_from_samples: no refiner given");
  Hierarchy h;
  h.refiner = std::move(refiner);
  h.num_levels = h.refiner->num_levels();
  h.base.faces = base.faces;
  h.base.positions = base.positions;
  h.base.creases = base.creases;
  h.base.corners = base.corners;
  h.control = fit_levels(*h.refiner, finest_samples, options, report, fitter);
  set_base_positions(&h.base, h.control[0]);
  Timer t;
  h.details = analyze_details(*h.refiner, h.control);
  progress("analysis", "details of " + std::to_string(h.num_levels - 1) + " levels in " +
                           std::to_string(t.seconds()) + " s");
  h.provenance.version = semireg::version();
  h.check("build_hierarchy_from_samples");
  return h;
}

Hierarchy build_hierarchy_from_samples(const domain::TriMesh& base, int num_levels,
                                       const Eigen::MatrixX3d& finest_samples,
                                       const AnalysisOptions& options, AnalysisReport* report) {
  LoopOptions lo;
  lo.num_levels = num_levels;
  auto refiner = std::make_shared<const LoopRefiner>(base, lo);
  return build_hierarchy_from_samples(std::move(refiner), base, finest_samples, options, report);
}

Hierarchy hierarchy_from_details(const domain::TriMesh& base, int num_levels,
                                 std::vector<Eigen::MatrixX3d> details) {
  LoopOptions lo;
  lo.num_levels = num_levels;
  Hierarchy h;
  h.refiner = std::make_shared<const LoopRefiner>(base, lo);
  h.num_levels = num_levels;
  h.base.faces = base.faces;
  h.base.positions = base.positions;
  h.base.creases = base.creases;
  h.base.corners = base.corners;
  h.details = std::move(details);
  if (!h.details.empty()) h.details[0].resize(0, 3);
  h.resynthesize();
  return h;
}

}  // namespace semireg::multires
