#include "semireg/domain/core/progress.hpp"

#include <atomic>
#include <mutex>
#include <utility>

namespace semireg {
namespace {
std::atomic<bool> g_enabled{true};
std::mutex g_sink_mutex;
ProgressSink g_sink;  // guarded by g_sink_mutex
}  // namespace

void set_progress_enabled(bool enabled) { g_enabled = enabled; }
bool progress_enabled() { return g_enabled; }

void set_progress_sink(ProgressSink sink) {
  std::lock_guard<std::mutex> lock(g_sink_mutex);
  g_sink = std::move(sink);
}

void progress(const std::string& stage, const std::string& message) {
  if (!g_enabled) return;
  std::lock_guard<std::mutex> lock(g_sink_mutex);
  if (g_sink) g_sink(stage, message);
}

}  // namespace semireg
