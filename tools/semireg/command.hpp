#pragma once
// Subcommand registry of the `semireg` tool. Each cmd_*.cpp registers one subcommand with a
// static `Register` object, adds its options to the CLI11 sub-app and returns the function
// that runs it. Commands throw semireg::Error subclasses; main() maps them to exit codes.
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semireg/domain/io/atomic_file.hpp"
#include "semireg/domain/io/mesh_io.hpp"

namespace semireg::tool {

// Stable, documented exit codes (docs/cli.md).
enum ExitCode : int {
  kOk = 0,
  kInternalError = 1,
  kUsageError = 2,
  kInvalidInput = 3,
  kProcessingFailure = 4,
};

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;

struct Command {
  std::string name;
  std::string description;
  Setup setup;
};

std::vector<Command>& registry();

struct Register {
  Register(std::string name, std::string description, Setup setup);
};

//! JSON text that never throws on file names that are not UTF-8: invalid bytes become U+FFFD.
std::string json_text(const nlohmann::json& j, int indent = -1);
//! `s` with every invalid UTF-8 byte replaced by U+FFFD (for strings that reach JSON elsewhere).
std::string utf8_safe(const std::string& s);

//! A number above `low` (or at least, with `inclusive`), said in words: CLI11's PositiveNumber and
//! NonNegativeNumber print the range with DBL_MAX's 309 digits. Use these instead.
CLI::Validator number_above(double low, bool inclusive);

//! `--strict` on every command that reads a mesh: the same flag, help and meaning everywhere.
void add_strict_flag(CLI::App& sub, domain::ReadOptions& read);

//! The reading warnings of the mesh file `path` that put a command's result at risk (content
//! after what the header announced: the mesh may be short), prefixed by the file, followed by
//! `stage_warnings`. The other validation warnings stay in the report's `validation` (info
//! prints them all).
std::vector<std::string> with_reading_warnings(const std::string& path,
                                               const domain::ReadReport& input,
                                               const std::vector<std::string>& stage_warnings);

//! Prints each distinct warning once as "[command] warning: ..." unless --no-warnings.
void print_warnings(const std::string& command, const std::vector<std::string>& warnings);

//! `--no-warnings`: finish_command prints no warnings (they stay in the report).
void set_warnings_enabled(bool enabled);

//! The end of a command whose outputs wait in `outputs`: the `--report` JSON (if `report_path` is
//! not empty; with the tool's version and total time added) joins them, all are committed, then
//! the warnings and the total time are printed. Returns the report as written (or as it would
//! be: convert --html shows it without --report).
nlohmann::json finish_command(const std::string& command, const std::string& report_path,
                              nlohmann::json report, const std::vector<std::string>& warnings,
                              double seconds, OutputBatch& outputs);

}  // namespace semireg::tool
