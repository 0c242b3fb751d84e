#pragma once
//! \file decompose_options.hpp
//! The decomposition's user-facing options (paper §3), each described once (option_spec.hpp):
//! `semireg decompose`, `semireg convert --domain decompose`, the reports and the Python
//! keywords are generated from this table. To add an option: one entry in
//! decompose_option_specs() (decompose_options.cpp); docs/cli.md has the recipe.
#include <vector>

#include "semireg/domain/decompose.hpp"
#include "semireg/domain/option_spec.hpp"

namespace semireg::domain {

//! The table, in help order. Defaults are not in it: they are the fields of whatever options
//! struct a front end starts from (DecomposeOptions{}, multires::hierarchy_decompose_defaults()).
const std::vector<OptionSpec<DecomposeOptions>>& decompose_option_specs();
//! The same with `semireg decompose`'s --base-faces (DecomposeOptions::base_faces); convert's own
//! --base-faces sizes either domain. validate() checks this one.
const std::vector<OptionSpec<DecomposeOptions>>& decompose_command_option_specs();

}  // namespace semireg::domain
