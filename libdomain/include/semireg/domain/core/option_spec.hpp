#pragma once
//! \file option_spec.hpp
//! One description per user-facing option: the name the user types, the kind, the range, the
//! help and how it reads and writes the options struct. The command line (CLI11), the JSON
//! report, the .smr provenance, the Python keywords and validate() are all generated from these
//! tables (decompose_options.hpp, multires/convert_options.hpp), so an option is declared once.
//! Standard library only: front ends map the descriptions onto their own parsers.
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "semireg/domain/core/error.hpp"

namespace semireg {

//! `high` of a range without an upper bound.
inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

enum class OptionKind {
  flag,     //!< bool, given without a value (`--robust`)
  integer,  //!< a whole number in [low, high]
  real,     //!< a finite number in [low, high] (or (low, high] with low_open)
  choice,   //!< one of `choices`
  text,     //!< free text (a path)
};

//! flag: bool; integer: long long; real: double; choice and text: std::string.
using OptionValue = std::variant<bool, long long, double, std::string>;

template <class Options>
struct OptionSpec {
  std::string name;  //!< as the user types it, without "--": "min-component-faces"
  OptionKind kind = OptionKind::integer;
  std::string help;
  //! integer and real: the range; high = infinity means "no upper bound".
  double low = -std::numeric_limits<double>::infinity();
  double high = kNoLimit;
  bool low_open = false;             //!< real: the range is (low, high]
  std::vector<std::string> choices;  //!< choice
  //! A rule inside the range the range alone cannot say (0 = off, else >= 100): returns the
  //! rule text ("must be 0 (off) or in [100, 10000000]") when `value` breaks it, else "".
  std::function<std::string(const OptionValue& value)> rule;
  std::function<OptionValue(const Options&)> get;
  std::function<void(Options&, const OptionValue&)> set;
  bool show_default = true;  //!< the help shows the default value
  //! The option shapes the result, so the .smr provenance records it (measurement options such
  //! as `--errors` are in the report only: the same hierarchy gives the same file).
  bool shapes_result = true;

  //! The JSON key and the Python keyword: the name with '-' -> '_'.
  std::string key() const {
    std::string k = name;
    for (char& c : k)
      if (c == '-') c = '_';
    return k;
  }
};

//! Readable value: 1.5, 14, "abf", true.
inline std::string format_option_value(const OptionValue& v) {
  std::ostringstream s;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          s << (x ? "true" : "false");
        else
          s << x;
      },
      v);
  return s.str();
}

//! Rule text of the range alone: "in [1, 64]", "> 0", ">= 0".
template <class Options>
std::string option_range_text(const OptionSpec<Options>& spec) {
  std::ostringstream s;
  if (std::isinf(spec.high))
    s << (spec.low_open ? "> " : ">= ") << spec.low;
  else
    s << "in " << (spec.low_open ? "(" : "[") << spec.low << ", " << spec.high << "]";
  return s.str();
}

//! "" when `value` is acceptable for `spec`, else the rule it breaks ("must be in [1, 64]").
template <class Options>
std::string option_value_problem(const OptionSpec<Options>& spec, const OptionValue& value) {
  if (spec.kind == OptionKind::integer || spec.kind == OptionKind::real) {
    const double x = std::holds_alternative<long long>(value)
                         ? static_cast<double>(std::get<long long>(value))
                     : std::holds_alternative<double>(value) ? std::get<double>(value)
                                                             : std::nan("");
    const bool above = spec.low_open ? x > spec.low : x >= spec.low;
    if (!std::isfinite(x) || !above || x > spec.high) return "must be " + option_range_text(spec);
  }
  if (spec.kind == OptionKind::choice) {
    const std::string* s = std::get_if<std::string>(&value);
    bool known = false;
    for (const std::string& c : spec.choices) known = known || (s && *s == c);
    if (!known) {
      std::string list;
      for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      return "must be one of " + list;
    }
  }
  return spec.rule ? spec.rule(value) : std::string();
}

//! Checks every option of `options` against its description.
//! \throw InvalidOptions "<context>: --clusters = 100: must be in [1, 64]" for the first option
//!        that breaks its rule (in table order), naming the option as the user types it.
template <class Options>
void validate_options(const std::vector<OptionSpec<Options>>& specs, const Options& options,
                      const std::string& context) {
  for (const OptionSpec<Options>& spec : specs) {
    const OptionValue v = spec.get(options);
    const std::string problem = option_value_problem(spec, v);
    if (!problem.empty())
      throw InvalidOptions(context + ": --" + spec.name + " = " + format_option_value(v) + ": " +
                           problem);
  }
}

//! Sets one option after checking `value` against its description (a front end that receives
//! values without a parser of its own: the Python keywords).
//! \throw InvalidOptions with the message validate_options gives.
template <class Options>
void set_option(const OptionSpec<Options>& spec, Options& options, const OptionValue& value,
                const std::string& context) {
  const std::string problem = option_value_problem(spec, value);
  if (!problem.empty())
    throw InvalidOptions(context + ": --" + spec.name + " = " + format_option_value(value) + ": " +
                         problem);
  spec.set(options, value);
}

//! The description named `name` (as typed, or as the key with '_'), or null.
template <class Options>
const OptionSpec<Options>* find_option(const std::vector<OptionSpec<Options>>& specs,
                                       const std::string& name) {
  for (const OptionSpec<Options>& spec : specs)
    if (spec.name == name || spec.key() == name) return &spec;
  return nullptr;
}

//! Helpers for the tables: `field` is a generic lambda giving the member,
//! `[](auto& o) -> auto& { return o.quantize.num_clusters; }`, so one accessor serves get and set.
template <class Options, class Field>
OptionSpec<Options> integer_option(const std::string& name, const std::string& help, double low,
                                   double high, Field field) {
  OptionSpec<Options> s;
  s.name = name;
  s.kind = OptionKind::integer;
  s.help = help;
  s.low = low;
  s.high = high;
  s.get = [field](const Options& o) { return OptionValue(static_cast<long long>(field(o))); };
  s.set = [field](Options& o, const OptionValue& v) {
    using T = std::decay_t<decltype(field(o))>;
    field(o) = static_cast<T>(std::get<long long>(v));
  };
  return s;
}

template <class Options, class Field>
OptionSpec<Options> real_option(const std::string& name, const std::string& help, double low,
                                double high, bool low_open, Field field) {
  OptionSpec<Options> s;
  s.name = name;
  s.kind = OptionKind::real;
  s.help = help;
  s.low = low;
  s.high = high;
  s.low_open = low_open;
  s.get = [field](const Options& o) { return OptionValue(static_cast<double>(field(o))); };
  s.set = [field](Options& o, const OptionValue& v) { field(o) = std::get<double>(v); };
  return s;
}

template <class Options, class Field>
OptionSpec<Options> flag_option(const std::string& name, const std::string& help, Field field) {
  OptionSpec<Options> s;
  s.name = name;
  s.kind = OptionKind::flag;
  s.help = help;
  s.show_default = false;
  s.get = [field](const Options& o) { return OptionValue(static_cast<bool>(field(o))); };
  s.set = [field](Options& o, const OptionValue& v) { field(o) = std::get<bool>(v); };
  return s;
}

//! A choice stored as an enum: `to_text` and `from_text` convert (from_text may throw
//! InvalidOptions; validate_options checks the name first).
template <class Options, class Get, class Set>
OptionSpec<Options> choice_option(const std::string& name, const std::string& help,
                                  const std::vector<std::string>& choices, Get get, Set set) {
  OptionSpec<Options> s;
  s.name = name;
  s.kind = OptionKind::choice;
  s.help = help;
  s.choices = choices;
  s.get = [get](const Options& o) { return OptionValue(std::string(get(o))); };
  s.set = [set](Options& o, const OptionValue& v) { set(o, std::get<std::string>(v)); };
  return s;
}

}  // namespace semireg
