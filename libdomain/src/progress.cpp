#include "semireg/domain/progress.hpp"

#include <atomic>
#include <cstdio>

namespace semireg {
namespace {
std::atomic<bool> g_enabled{true};
std::atomic<bool> g_warnings{true};
}  // namespace

void set_progress_enabled(bool enabled) { g_enabled = enabled; }
bool progress_enabled() { return g_enabled; }

void set_warnings_enabled(bool enabled) { g_warnings = enabled; }

void warning(const std::string& stage, const std::string& message) {
  if (!g_warnings) return;
  std::fprintf(stderr, "[%s] warning: %s\n", stage.c_str(), message.c_str());
}

void progress(const std::string& stage, const std::string& message) {
  if (!g_enabled) return;
  std::fprintf(stderr, "[%s] %s\n", stage.c_str(), message.c_str());
}

}  // namespace semireg
