#pragma once
// Running the built `semireg` executable as a user does: exit code, stdout and stderr.
#include <string>

#include "support/temp_dir.hpp"

namespace semireg::test {

struct ToolRun {
  int code = -1;    //!< exit code; 128 + signal number when the tool was killed by a signal
  std::string out;  //!< stdout
  std::string err;  //!< stderr
};

//! Runs `semireg ARGS` through the shell (ARGS is pasted as is: quote paths with shell_quote),
//! capturing stdout and stderr in files inside `dir`.
ToolRun run_tool(const TempDir& dir, const std::string& args);

//! `s` in single quotes, safe to paste into a shell command.
std::string shell_quote(const std::string& s);

//! The whole file as bytes; empty if it cannot be read.
std::string slurp(const std::string& path);

}  // namespace semireg::test
