#include "threads_option.hpp"

#include <tbb/global_control.h>

#include <memory>
#include <thread>

namespace semireg::tool {
namespace {
int g_threads = 0;  // 0: not given
}  // namespace

void add_threads_option(CLI::App& app) {
  app.add_option("--threads", g_threads,
                 "Worker threads for the command (default: every core); batch divides them "
                 "between its --jobs")
      ->check(CLI::Range(1, 1024));
}

int requested_threads() { return g_threads; }

int available_threads() {
  if (g_threads > 0) return g_threads;
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void apply_threads() {
  if (g_threads <= 0) return;
  // Lives until exit: the cap holds for every parallel loop of the command.
  static std::unique_ptr<tbb::global_control> cap = std::make_unique<tbb::global_control>(
      tbb::global_control::max_allowed_parallelism, static_cast<size_t>(g_threads));
}

}  // namespace semireg::tool
