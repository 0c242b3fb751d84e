#pragma once
// The decomposition's command-line options (paper §3), shared by `semireg decompose` and
// `semireg convert --domain decompose` so both spell, check and document them the same way.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "semireg/domain/decompose.hpp"

namespace semireg::tool {

struct DecomposeCli {
  //! `defaults`: what an option left unset means (decompose: domain::DecomposeOptions{}; convert:
  //! multires::hierarchy_decompose_defaults()); fields no option reaches keep it too.
  explicit DecomposeCli(const domain::DecomposeOptions& defaults = {});

  domain::DecomposeOptions defaults;
  std::string dump_dir;
  std::string param;  // empty: the library default
  int image_size;
  std::string shape;
  int clusters;
  double epsilon;
  double steiner;
  double steiner_flat;
  double fidelity;
  int min_component_faces;
  int decompose_faces;
  int augment_cut;
  double shape_angle;
  int base_faces;  // decompose's --base-faces (convert has its own, shared with simplify)
  double zoom_lens;
  std::string zoom_param;

  //! Adds the options to `sub`; `help_prefix` starts every help text (e.g. "decompose: ").
  //! `with_base_faces`: also --base-faces (convert declares its own for both domains).
  void add_options(CLI::App& sub, const std::string& help_prefix = "", bool with_base_faces = true);
  //! True when any option differs from its default (convert rejects them without --domain
  //! decompose).
  bool any_set() const;
  //! The library options (validated by the caller).
  domain::DecomposeOptions options() const;
  //! The options as given, for reports and provenance.
  nlohmann::json to_json() const;
};

}  // namespace semireg::tool
