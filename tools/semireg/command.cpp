#include "command.hpp"

#include <utility>

#include "semireg/domain/atomic_file.hpp"
#include "semireg/domain/progress.hpp"
#include "semireg/domain/version.hpp"

namespace semireg::tool {

std::vector<Command>& registry() {
  static std::vector<Command> commands;  // function-local: safe during static initialisation
  return commands;
}

Register::Register(std::string name, std::string description, Setup setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

void finish_command(const std::string& command, const std::string& report_path, nlohmann::json report,
                    const std::vector<std::string>& warnings, double seconds) {
  if (!report_path.empty()) {
    report["version"] = version();
    report["tool_seconds"] = seconds;  // reading, the stages and writing
    const std::string text = report.dump(2) + "\n";
    write_file_atomically(report_path, [&](std::ostream& out) { out << text; });
  }
  for (const std::string& w : warnings) progress(command, "warning: " + w);
  progress(command, "done in " + std::to_string(seconds) + " s");
}

}  // namespace semireg::tool
