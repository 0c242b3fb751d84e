// semireg: turn an irregular triangle mesh into a Loop multiresolution hierarchy.
// Thin driver: parse arguments, run one subcommand, map errors to exit codes.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <new>
#include <string>
#include <utility>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "command.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "threads_option.hpp"

namespace {

// A convert allocates and frees arrays of every sample (255k x 3 doubles for bunny00 at L = 6)
// dozens of times. glibc hands such blocks back to the kernel (mmap above its threshold, heap
// trimming) and every reuse then page-faults fresh zeroed pages: ~1/3 of the minor faults and
// of the system time of `convert bunny00.off --levels 6`. Keep freed memory in the process
// instead (its peak RSS is unchanged: the same blocks are reused).
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  using namespace semireg::tool;
  keep_freed_memory();
  CLI::App app{
      "semireg: irregular triangle meshes to Loop multiresolution hierarchies "
      "(Boier-Martin, SGP 2003)"};
  app.require_subcommand(1);
  app.fallthrough();  // -q / --no-warnings also after the subcommand
  app.set_version_flag("--version", semireg::version());
  bool quiet = false, no_warnings = false;
  app.add_flag("-q,--quiet", quiet, "No progress messages on stderr (warnings still show)");
  app.add_flag("--no-warnings", no_warnings, "No warnings on stderr (reports still list them)");
  add_threads_option(app);
  // One line, in the documented form: "semireg: error: <command>: <what>; see --help".
  app.failure_message([](const CLI::App* top, const CLI::Error& e) {
    std::string where = "semireg";
    for (const CLI::App* sub : top->get_subcommands()) where += " " + sub->get_name();
    // CLI's PositiveNumber / NonNegativeNumber print DBL_MAX's 309 digits (std::to_string):
    // options should use number_above (command.hpp); this keeps any that do not to one short line.
    std::string what = e.what();
    const std::string dbl_max = std::to_string(std::numeric_limits<double>::max());
    for (std::size_t at; (at = what.find(dbl_max)) != std::string::npos;)
      what.replace(at, dbl_max.size(), "any");
    return "semireg: error: " + what + " (see " + where + " --help)\n";
  });

  auto commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, Runner>> runners;
  for (const Command& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runners.emplace_back(sub, c.setup(*sub));
  }

  // CLI11 calls an unknown command "a subcommand is required": name it instead.
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--threads") ++i;  // the one top-level option with a separate value
    if (word.empty() || word[0] == '-') continue;
    if (std::none_of(commands.begin(), commands.end(),
                     [&](const Command& c) { return c.name == word; })) {
      std::string names;
      for (const Command& c : commands) names += (names.empty() ? "" : ", ") + c.name;
      std::fprintf(stderr,
                   "semireg: error: unknown command '%s' (commands: %s; see semireg --help)\n",
                   word.c_str(), names.c_str());
      return kUsageError;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);  // prints help / version / the usage error
    return rc == 0 ? kOk : kUsageError;
  } catch (const std::exception& e) {  // a conversion CLI11 does not wrap: still a usage error
    std::fprintf(stderr, "semireg: error: %s (see semireg --help)\n", e.what());
    return kUsageError;
  }
  semireg::set_progress_enabled(!quiet);
  set_warnings_enabled(!no_warnings);
  apply_threads();
  semireg::install_temporary_cleanup();
  // The library reports, the tool prints.
  semireg::set_progress_sink([](const std::string& stage, const std::string& message) {
    std::fprintf(stderr, "[%s] %s\n", stage.c_str(), message.c_str());
  });

  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
    return kUsageError;
  } catch (const semireg::InvalidOptions& e) {
    std::fprintf(stderr, "semireg: error: %s\n", e.what());
    return kUsageError;
  } catch (const semireg::InvalidInput& e) {
    std::fprintf(stderr, "semireg: error: %s\n", e.what());
    return kInvalidInput;
  } catch (const semireg::ProcessingError& e) {
    std::fprintf(stderr, "semireg: error: %s\n", e.what());
    return kProcessingFailure;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "semireg: error: out of memory\n");
    return kProcessingFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semireg: internal error: %s\n", e.what());
    return kInternalError;
  }
}
