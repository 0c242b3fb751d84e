#pragma once
//! \file convert_options.hpp
//! The conversion's user-facing options, each described once (domain/option_spec.hpp):
//! `semireg convert`, its report, the .smr provenance and the Python keywords come from this
//! table and the decomposition's (domain/decompose_options.hpp). To add an option: one entry in
//! convert_option_specs() (convert_options.cpp); docs/cli.md has the recipe.
#include <string>
#include <vector>

#include "semireg/domain/core/option_spec.hpp"
#include "semireg/multires/convert.hpp"

namespace semireg::domain {
struct DecomposeOptions;
}

namespace semireg::multires {

//! The table, in help order (the decomposition's options are not in it).
const std::vector<OptionSpec<ConvertOptions>>& convert_option_specs();

//! The rules between options the tables cannot say, with the command line's words:
//! --base-faces needs --domain simplify; the decomposition's options need --domain decompose
//! (`decomposition_changed`: any of them differs from its default).
//! \throw InvalidOptions
void check_option_combination(const ConvertOptions& options, bool decomposition_changed);

//! The options that shape the hierarchy as a JSON object (keys: the tables' keys;
//! "base_faces_used": the base size the run chose; "decompose": the decomposition's options,
//! with --domain decompose), the text the .smr provenance records. The command line and the
//! Python bindings both write it, so the same options give the same file.
std::string provenance_options_json(const ConvertOptions& options, const ConvertReport& report);

//! Fills hierarchy.provenance: version, options (provenance_options_json) and, if `input_path`
//! is not empty, the input's name and hash (hash_file).
void record_provenance(Hierarchy& hierarchy, const ConvertOptions& options,
                       const ConvertReport& report, const std::string& input_path);

}  // namespace semireg::multires
