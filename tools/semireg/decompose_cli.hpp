#pragma once
// The decomposition's command-line options (paper §3), shared by `semireg decompose` and
// `semireg convert --domain decompose` so both spell, check and document them the same way.
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "semireg/domain/decompose.hpp"

namespace semireg::tool {

struct DecomposeCli {
  std::string dump_dir;
  std::string param;  // empty: the library default
  int image_size = domain::ShapeImageOptions{}.image_size;
  std::string shape = "normal";
  int clusters = domain::QuantizeOptions{}.num_clusters;
  double epsilon = domain::SimplifyCurvesOptions{}.epsilon_percent;
  double steiner = domain::TriangulateOptions{}.steiner_distance_factor;
  double steiner_flat = domain::TriangulateOptions{}.steiner_flat_factor;
  double fidelity = domain::TriangulateOptions{}.fidelity_factor;
  int min_component_faces = domain::DecomposeOptions{}.min_component_faces;
  int decompose_faces = domain::DecomposeOptions{}.decompose_faces;
  int augment_cut = domain::DecomposeOptions{}.augment_cut_iterations;
  double zoom_lens = domain::ZoomLensOptions{}.compression;
  std::string zoom_param = domain::to_string(domain::ZoomLensOptions{}.param_method);

  //! Adds the options to `sub`; `help_prefix` starts every help text (e.g. "decompose: ").
  void add_options(CLI::App& sub, const std::string& help_prefix = "");
  //! True when any option differs from its default (convert rejects them without --domain decompose).
  bool any_set() const;
  //! The library options (validated by the caller).
  domain::DecomposeOptions options() const;
  //! The options as given, for reports and provenance.
  nlohmann::json to_json() const;
};

}  // namespace semireg::tool
