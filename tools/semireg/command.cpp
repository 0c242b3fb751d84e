#include "command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/core/warning.hpp"
#include "semireg/domain/io/atomic_file.hpp"

namespace semireg::tool {

namespace {
bool g_warnings_enabled = true;  // --no-warnings; -q silences progress only
}  // namespace

void set_warnings_enabled(bool enabled) { g_warnings_enabled = enabled; }

CLI::Validator number_above(double low, bool inclusive) {
  const std::string rule =
      std::string(inclusive ? ">= " : "> ") + (low == 0 ? "0" : std::to_string(low));
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v))
          return "'" + text + "' is not a number";
        return (inclusive ? v >= low : v > low) ? "" : "must be " + rule + ", got " + text;
      },
      "NUMBER " + rule);
}

void add_strict_flag(CLI::App& sub, domain::ReadOptions& read) {
  sub.add_flag("--strict", read.strict,
               "Reject content after what a mesh file's header announces (default: a warning)");
}

std::vector<std::string> with_reading_warnings(const std::string& path,
                                               const domain::ReadReport& input,
                                               const std::vector<std::string>& stage_warnings) {
  std::vector<std::string> out;
  for (const std::string& w : input.warnings)
    if (warning_code(w) == "read.trailing-content") out.push_back(path + ": " + w);
  out.insert(out.end(), stage_warnings.begin(), stage_warnings.end());
  return out;
}

std::vector<Command>& registry() {
  static std::vector<Command> commands;  // function-local: safe during static initialisation
  return commands;
}

Register::Register(std::string name, std::string description, Setup setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string utf8_safe(const std::string& s) {
  return nlohmann::json::parse(json_text(nlohmann::json(s))).get<std::string>();
}

namespace {

//! Each distinct warning once, in the order given.
std::vector<std::string> distinct(const std::vector<std::string>& ws) {
  std::vector<std::string> out;
  for (const std::string& w : ws)
    if (std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
  return out;
}

//! A report's warning list as objects: {"code": stable code or "", "message": the text}.
nlohmann::json coded_list(const std::vector<std::string>& ws) {
  nlohmann::json a = nlohmann::json::array();
  for (const std::string& w : distinct(ws))
    a.push_back({{"code", warning_code(w)}, {"message", warning_message(w)}});
  return a;
}

}  // namespace

void print_warnings(const std::string& command, const std::vector<std::string>& warnings) {
  if (g_warnings_enabled)
    for (const std::string& w : distinct(warnings))
      std::fprintf(stderr, "[%s] warning: %s\n", command.c_str(), w.c_str());
}

nlohmann::json finish_command(const std::string& command, const std::string& report_path,
                              nlohmann::json report, const std::vector<std::string>& warnings,
                              double seconds, OutputBatch& outputs) {
  if (report.is_object() || !report_path.empty()) {
    report["version"] = version();
    report["tool_seconds"] = seconds;  // reading, the stages and writing
    report["warnings"] = coded_list(warnings);
    if (report.contains("notes") && report["notes"].is_array())
      report["notes"] = coded_list(report["notes"].get<std::vector<std::string>>());
  }
  if (!report_path.empty()) {
    const std::string text = json_text(report, 2) + "\n";
    write_file_atomically(report_path, [&](std::ostream& out) { out << text; });
  }
  outputs.commit();
  print_warnings(command, warnings);
  progress(command, "done in " + std::to_string(seconds) + " s");
  return report;
}

}  // namespace semireg::tool
