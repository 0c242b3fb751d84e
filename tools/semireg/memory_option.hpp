#pragma once
// `--max-memory SIZE`, the same option on every command that can allocate a lot (docs/cli.md).
#include <CLI/CLI.hpp>

namespace semireg::tool {

//! Adds --max-memory to `sub`: sets the process-wide limit (semireg/domain/memory_budget.hpp)
//! that the stages check their estimates against; a malformed size is a usage error (exit 2).
void add_max_memory_option(CLI::App& sub);

}  // namespace semireg::tool
