#pragma once
//! \file progress.hpp
//! Progress lines for long stages, and a wall-clock timer for the stage reports. The library
//! never prints: the lines go to the sink the tool sets (semireg prints them on stderr).
#include <chrono>
#include <functional>
#include <string>

namespace semireg {

//! Hand (stage, message) to the progress sink unless progress is silenced
//! (set_progress_enabled(false)) or no sink is set. Safe from several threads (calls to the sink
//! are serialised).
void progress(const std::string& stage, const std::string& message);

//! Receives every progress line. Empty (the default): lines are dropped.
using ProgressSink = std::function<void(const std::string& stage, const std::string& message)>;
void set_progress_sink(ProgressSink sink);
void set_progress_enabled(bool enabled);
bool progress_enabled();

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
