#pragma once
//! \file progress.hpp
//! Progress lines on stderr for long stages, and a wall-clock timer for the stage reports.
#include <chrono>
#include <string>

namespace semireg {

//! Print "[stage] message" on stderr unless progress is silenced (set_progress_enabled(false)).
void progress(const std::string& stage, const std::string& message);
void set_progress_enabled(bool enabled);
bool progress_enabled();

//! Print "[stage] warning: message" on stderr unless warnings are silenced (`--no-warnings`;
//! `-q` silences progress only).
void warning(const std::string& stage, const std::string& message);
void set_warnings_enabled(bool enabled);

//! Seconds since construction (steady clock).
class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace semireg
