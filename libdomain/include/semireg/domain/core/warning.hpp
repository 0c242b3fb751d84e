#pragma once
//! \file warning.hpp
//! A warning a non-expert can act on: what happened and what it means for the result, what to try,
//! and a stable code, carried as text in the stages' existing `warnings` lists so no report type
//! changes: "<what it means>. <advice> [<code>]". Stages prefix their name ("decompose: ..."); the
//! code stays last. docs/cli.md lists the codes.
#include <string>

namespace semireg {

inline std::string coded_warning(const std::string& code, const std::string& what,
                                 const std::string& advice) {
  return what + ". " + advice + " [" + code + "]";
}

//! The code of a warning made by coded_warning ("" for an uncoded one).
inline std::string warning_code(const std::string& warning) {
  if (warning.empty() || warning.back() != ']') return "";
  const size_t open = warning.rfind(" [");
  if (open == std::string::npos) return "";
  std::string code = warning.substr(open + 2, warning.size() - open - 3);  // moved out
  for (char c : code)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '-')) return "";
  return code;
}

//! The warning without its trailing code.
inline std::string warning_message(const std::string& warning) {
  const std::string code = warning_code(warning);
  return code.empty() ? warning : warning.substr(0, warning.size() - code.size() - 3);
}

}  // namespace semireg
