#pragma once
//! \file hierarchy.hpp
//! The Loop multiresolution hierarchy of one surface: base mesh (connectivity + level-0 control
//! points), local details of levels 1..L-1, optional finest-level colours, provenance. The
//! control points of every level are kept alongside (they follow from base + details by
//! synthesis, and are what level dumps and editing use). Stored as a .smr file (hierarchy_io).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/multires/analysis.hpp"
#include "semireg/multires/loop_refiner.hpp"

namespace semireg::multires {

//! Where a hierarchy came from (the .smr provenance JSON).
struct Provenance {
  std::string input_file;    //!< path of the converted input as given
  std::string input_hash;    //!< "fnv1a64:<16 hex>" of the input file's bytes, or empty
  std::string version;       //!< semireg version that wrote it
  std::string options_json;  //!< a JSON object with the options of the run (free-form), or empty
};

struct Hierarchy {
  domain::TriMesh base;                   //!< base connectivity; positions = p^0; no colours
  int num_levels = 0;                     //!< L
  std::vector<Eigen::MatrixX3d> details;  //!< [0]: 0 x 3; [j]: #V_j x 3 in (t, b, n)
  std::vector<Eigen::MatrixX3d> control;  //!< [j]: p^j, #V_j x 3 (world)
  std::vector<domain::Color> colors;      //!< empty or #V_{L-1} finest-level colours
  Provenance provenance;
  //! The refinement of `base` (shared, immutable). Set by every constructor function.
  std::shared_ptr<const LoopRefiner> refiner;

  const Eigen::MatrixX3d& finest() const { return control.back(); }
  //! Level j as a mesh (control points on the level's connectivity; colours on the finest).
  domain::TriMesh level_mesh(int level) const;
  //! The limit surface of the finest level (limit positions, finest connectivity, colours).
  domain::TriMesh limit_mesh() const;

  //! Multiresolution editing: replace the control points of `level` by `new_control`
  //! (#V_level x 3), keep the coarser levels, and rebuild every finer level with its details
  //! re-applied in the new local frames. The details of `level` itself are re-encoded.
  void edit(int level, const Eigen::MatrixX3d& new_control);
  //! Recompute `control` from base positions + details (after changing them directly).
  void resynthesize();
  //! Structural checks (counts, finiteness); throws InvalidInput naming `what` and the problem.
  void check(const std::string& what) const;
};

//! What a hierarchy's memory is needed for: reading it (refinement, details, control points,
//! level meshes: `semireg levels`) or building it (also samples, fit, errors: `convert`).
enum class HierarchyUse { read, convert };
//! Peak bytes for a hierarchy of `num_levels` levels over `base_faces` base faces, from the
//! F_{L-1} = F_0 4^(L-1) finest faces times the per-finest-face peak RSS measured on bunny00
//! (docs/cli.md, "Memory"): about 400 B to read, 560 B to convert.
std::uint64_t estimate_hierarchy_bytes(std::uint64_t base_faces, int num_levels, HierarchyUse use);
//! check_memory (semireg/domain/memory_budget.hpp) with that estimate, before the refiner is
//! built. \throws MemoryLimitExceeded naming `what` and `advice` (the option to change).
void check_hierarchy_memory(std::uint64_t base_faces, int num_levels, HierarchyUse use,
                            const std::string& what, const std::string& advice);

//! Builds the hierarchy of `finest_samples` (#V_{L-1} x 3, e.g. the resampled input) over the
//! refinement of `base`: analysis (eq. 1) for all levels, details, control points.
//! `refiner` must be a refinement of `base` (nullptr: built here with options_levels levels).
Hierarchy build_hierarchy_from_samples(std::shared_ptr<const LoopRefiner> refiner,
                                       const domain::TriMesh& base,
                                       const Eigen::MatrixX3d& finest_samples,
                                       const AnalysisOptions& options = {},
                                       AnalysisReport* report = nullptr,
                                       DirectFitter* fitter = nullptr);
//! Same, building the refiner for `num_levels` levels.
Hierarchy build_hierarchy_from_samples(const domain::TriMesh& base, int num_levels,
                                       const Eigen::MatrixX3d& finest_samples,
                                       const AnalysisOptions& options = {},
                                       AnalysisReport* report = nullptr);

//! A hierarchy from level-0 control points and details (e.g. read from a file): synthesis.
Hierarchy hierarchy_from_details(const domain::TriMesh& base, int num_levels,
                                 std::vector<Eigen::MatrixX3d> details);

}  // namespace semireg::multires
