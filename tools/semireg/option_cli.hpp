#pragma once
// Command-line options generated from the library's option tables (domain/option_spec.hpp):
// each description becomes one CLI11 option with its type, range check, default and help, and
// the JSON object of the report. No option is spelled here; the tables are the one place.
#include <CLI/CLI.hpp>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "semireg/domain/core/option_spec.hpp"

namespace semireg::tool {

//! JSON of one value (a flag as true/false, a number, a name).
inline nlohmann::json option_json(const OptionValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

//! {key: value} of every option of `o` (`shaping_only`: only those that shape the result).
template <class Options>
nlohmann::json options_json(const std::vector<OptionSpec<Options>>& specs, const Options& o,
                            bool shaping_only = false) {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionSpec<Options>& s : specs)
    if (!shaping_only || s.shapes_result) j[s.key()] = option_json(s.get(o));
  return j;
}

//! The CLI11 check of a description's range or choices (the help shows its description).
template <class Options>
CLI::Validator option_validator(const OptionSpec<Options>& s) {
  if (s.kind == OptionKind::choice) return CLI::IsMember(s.choices);
  if (s.kind == OptionKind::integer)
    return CLI::Range(static_cast<long long>(s.low), static_cast<long long>(s.high));
  if (std::isinf(s.high)) return number_above(s.low, !s.low_open);
  return CLI::Range(s.low, s.high);
}

template <class Options>
class CliOptions {
 public:
  //! `defaults`: what an option left off the command line means.
  CliOptions(const std::vector<OptionSpec<Options>>& specs, Options defaults)
      : specs_(specs), defaults_(std::move(defaults)) {}

  //! Adds one CLI11 option per description to `sub`; `help_prefix` starts every help text.
  void add_to(CLI::App& sub, const std::string& help_prefix = "") {
    for (const OptionSpec<Options>& s : specs_) {
      Slot& slot = slots_.emplace_back();
      slot.spec = &s;
      add_slot(sub, help_prefix, slot);
    }
  }

  //! The defaults with every option the user gave applied (call after parsing).
  Options values() const {
    Options o = defaults_;
    for (const Slot& slot : slots_)
      if (slot.option->count() > 0) slot.spec->set(o, slot.value());
    return o;
  }
  //! The user gave `name` (as typed, without "--").
  bool given(const std::string& name) const {
    for (const Slot& slot : slots_)
      if (slot.spec->name == name) return slot.option->count() > 0;
    return false;
  }
  //! Some option's value differs from its default.
  bool changed() const {
    const Options o = values();
    for (const OptionSpec<Options>& s : specs_)
      if (s.get(o) != s.get(defaults_)) return true;
    return false;
  }
  //! {key: value} of every option as given.
  nlohmann::json to_json() const { return options_json(specs_, values()); }

 private:
  struct Slot {
    const OptionSpec<Options>* spec = nullptr;
    CLI::Option* option = nullptr;
    bool flag = false;
    long long integer = 0;
    double real = 0;
    std::string text;
    OptionValue value() const {
      switch (spec->kind) {
        case OptionKind::flag:
          return flag;
        case OptionKind::integer:
          return integer;
        case OptionKind::real:
          return real;
        default:
          return text;
      }
    }
  };

  void add_slot(CLI::App& sub, const std::string& prefix, Slot& slot) {
    const OptionSpec<Options>& s = *slot.spec;
    const std::string name = "--" + s.name, help = prefix + s.help;
    const OptionValue d = s.get(defaults_);
    switch (s.kind) {
      case OptionKind::flag:
        slot.flag = std::get<bool>(d);
        slot.option = sub.add_flag(name, slot.flag, help);
        return;
      case OptionKind::integer:
        slot.integer = std::get<long long>(d);
        slot.option = sub.add_option(name, slot.integer, help);
        break;
      case OptionKind::real:
        slot.real = std::get<double>(d);
        slot.option = sub.add_option(name, slot.real, help);
        break;
      case OptionKind::choice:
      case OptionKind::text:
        slot.text = std::get<std::string>(d);
        slot.option = sub.add_option(name, slot.text, help);
        break;
    }
    if (s.kind != OptionKind::text) slot.option->check(option_validator(s));
    if (s.show_default) slot.option->capture_default_str();
  }

  const std::vector<OptionSpec<Options>>& specs_;
  Options defaults_;
  std::deque<Slot> slots_;  // stable addresses: CLI11 writes into them while parsing
};

}  // namespace semireg::tool
