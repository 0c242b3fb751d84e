// The option tables (domain/option_spec.hpp; docs/cli.md "Options: declared once"): every option
// of the decomposition and the conversion is checked by validate() with the name the user
// types, its default passes its own rule, and the provenance records what shapes the result.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/decompose_options.hpp"
#include "semireg/multires/convert_options.hpp"

namespace semireg {
namespace {

// A value just outside the range (below it, or above a finite upper bound), or a bad name.
template <class Options>
bool bad_value(const OptionSpec<Options>& s, OptionValue* v) {
  if (s.kind == OptionKind::integer) {
    *v = static_cast<long long>(s.low) - 1;
    return true;
  }
  if (s.kind == OptionKind::real) {
    *v = s.low_open ? s.low : s.low - 1;
    return true;
  }
  if (s.kind == OptionKind::choice) {
    *v = std::string("no-such-choice");
    return true;
  }
  return false;
}

template <class Options>
void check_table(const std::vector<OptionSpec<Options>>& specs, const Options& defaults,
                 const std::function<void(const Options&)>& validate) {
  std::set<std::string> names;
  for (const OptionSpec<Options>& s : specs) {
    SCOPED_TRACE(s.name);
    EXPECT_TRUE(names.insert(s.name).second) << "declared twice";
    EXPECT_EQ(s.name.find('_'), std::string::npos) << "names are typed with '-'";
    EXPECT_FALSE(s.help.empty());
    EXPECT_EQ(option_value_problem(s, s.get(defaults)), "") << "the default breaks its own rule";
    // The setter reaches the field the getter reads.
    Options o = defaults;
    s.set(o, s.get(defaults));
    EXPECT_EQ(s.get(o), s.get(defaults));
    OptionValue bad;
    if (!bad_value(s, &bad)) continue;
    EXPECT_THROW(set_option(s, o, bad, "test"), InvalidOptions);
    if (s.kind == OptionKind::choice) continue;  // an enum cannot hold a bad name
    s.set(o, bad);
    try {
      validate(o);
      ADD_FAILURE() << "validate() accepted " << format_option_value(bad);
    } catch (const InvalidOptions& e) {
      EXPECT_NE(std::string(e.what()).find("--" + s.name + " = "), std::string::npos) << e.what();
    }
  }
}

TEST(OptionTables, DecompositionOptionsAreCheckedUnderTheirTypedNames) {
  check_table<domain::DecomposeOptions>(domain::decompose_option_specs(), {},
                                        [](const domain::DecomposeOptions& o) { o.validate(); });
}

TEST(OptionTables, ConversionOptionsAreCheckedUnderTheirTypedNames) {
  check_table<multires::ConvertOptions>(multires::convert_option_specs(), {},
                                        [](const multires::ConvertOptions& o) { o.validate(); });
}

// `semireg convert` and the Python convert() take both tables: a name in both would be one
// command-line option with two meanings (CLI11 refuses it when the command is registered).
TEST(OptionTables, NoNameInBothTables) {
  for (const auto& c : multires::convert_option_specs())
    EXPECT_EQ(find_option(domain::decompose_option_specs(), c.name), nullptr) << c.name;
}

TEST(OptionTables, RulesInsideTheRangeNameTheOption) {
  domain::DecomposeOptions d;
  d.decompose_faces = 50;
  try {
    d.validate();
    FAIL();
  } catch (const InvalidOptions& e) {
    EXPECT_STREQ(e.what(),
                 "decompose: --decompose-faces = 50: must be 0 (off) or in [100, 10000000]");
  }
  d = {};
  d.zoom.compression = 1.0;
  EXPECT_THROW(d.validate(), InvalidOptions);
  multires::ConvertOptions c;
  c.domain = multires::BaseDomain::simplify;
  c.base_faces = 3;
  EXPECT_THROW(c.validate(), InvalidOptions);
  c.base_faces = 4;
  EXPECT_NO_THROW(c.validate());
  // The rules between options, in the command line's words.
  // --base-faces sizes either domain (with decompose: the epsilon search).
  c.domain = multires::BaseDomain::decompose;
  EXPECT_NO_THROW(multires::check_option_combination(c, false));
  c.base_faces = 0;
  EXPECT_NO_THROW(multires::check_option_combination(c, false));
  c.domain = multires::BaseDomain::simplify;
  EXPECT_THROW(multires::check_option_combination(c, true), InvalidOptions);
}

TEST(OptionTables, ProvenanceHoldsWhatShapesTheHierarchy) {
  multires::ConvertOptions o;
  multires::ConvertReport rep;
  rep.base_faces = 123;
  const nlohmann::json j = nlohmann::json::parse(multires::provenance_options_json(o, rep));
  for (const auto& s : multires::convert_option_specs())
    EXPECT_EQ(j.contains(s.key()), s.shapes_result) << s.name;
  EXPECT_EQ(j.at("base_faces_used"), 123);
  EXPECT_EQ(j.at("levels"), 5);
  ASSERT_TRUE(j.contains("decompose"));
  EXPECT_EQ(j["decompose"].at("fidelity"), 1.0);  // hierarchy_decompose_defaults()
  EXPECT_FALSE(j["decompose"].contains("dump_dir"));
  o.domain = multires::BaseDomain::simplify;
  EXPECT_FALSE(
      nlohmann::json::parse(multires::provenance_options_json(o, rep)).contains("decompose"));
}

}  // namespace
}  // namespace semireg
