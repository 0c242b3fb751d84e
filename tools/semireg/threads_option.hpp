#pragma once
// `semireg --threads T COMMAND ...`: one cap on the worker threads of any command (TBB's
// max_allowed_parallelism: the parallel loops and Embree's BVH builds and queries).
// `semireg batch --jobs N` divides it between its N conversions.
#include <CLI/CLI.hpp>

namespace semireg::tool {

//! Adds `--threads T` (T >= 1; default: every core) to the top-level app.
void add_threads_option(CLI::App& app);
//! The parsed --threads, or 0 when it was not given.
int requested_threads();
//! The thread count a command may use: --threads, else the machine's cores (at least 1).
int available_threads();
//! Caps TBB at --threads for the rest of the process (no effect without --threads).
void apply_threads();

}  // namespace semireg::tool
