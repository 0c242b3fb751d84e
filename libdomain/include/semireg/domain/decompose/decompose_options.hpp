#pragma once
//! \file decompose_options.hpp
//! The decomposition's user-facing options (paper §3), each described once (option_spec.hpp):
//! `semireg decompose`, `semireg convert --domain decompose`, the reports and the Python
//! keywords are generated from this table. To add an option: one entry in
//! decompose_option_specs() (decompose_options.cpp); docs/cli.md has the recipe.
#include <vector>

#include "semireg/domain/core/option_spec.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/query/creases.hpp"

namespace semireg::domain {

//! The table, in help order. Defaults are not in it: they are the fields of whatever options
//! struct a front end starts from (DecomposeOptions{}, multires::hierarchy_decompose_defaults()).
const std::vector<OptionSpec<DecomposeOptions>>& decompose_option_specs();
//! The same with `semireg decompose`'s --base-faces (DecomposeOptions::base_faces); convert's own
//! --base-faces sizes either domain. validate() checks this one.
const std::vector<OptionSpec<DecomposeOptions>>& decompose_command_option_specs();

//! `--creases auto|none` and `--crease-angle DEG` on the CreaseOptions that `field` picks out
//! of Options (`[](auto& o) -> auto& { return o.creases; }`): the decompose command's
//! DecomposeOptions::creases and convert's ConvertOptions::creases (one setting for both domains).
template <class Options, class Field>
std::vector<OptionSpec<Options>> crease_option_specs(Field field) {
  std::vector<OptionSpec<Options>> t;
  t.push_back(choice_option<Options>(
      "creases",
      "sharp features: auto (edges sharper than --crease-angle and the input's crease tags "
      "become creases of the base) or none",
      {"auto", "none"}, [field](const Options& o) { return to_string_creases(field(o).enabled); },
      [field](Options& o, const std::string& v) { field(o).enabled = parse_creases_mode(v); }));
  t.push_back(real_option<Options>(
      "crease-angle",
      "an edge whose faces turn by more than this many degrees is sharp (180: only the input's "
      "tags)",
      0, 180, true, [field](auto& o) -> auto& { return field(o).angle_deg; }));
  return t;
}

}  // namespace semireg::domain
