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

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string utf8_safe(const std::string& s) {
  return nlohmann::json::parse(json_text(nlohmann::json(s))).get<std::string>();
}

void finish_command(const std::string& command, const std::string& report_path,
                    nlohmann::json report, const std::vector<std::string>& warnings, double seconds,
                    OutputBatch& outputs) {
  if (!report_path.empty()) {
    report["version"] = version();
    report["tool_seconds"] = seconds;  // reading, the stages and writing
    const std::string text = json_text(report, 2) + "\n";
    write_file_atomically(report_path, [&](std::ostream& out) { out << text; });
  }
  outputs.commit();
  for (const std::string& w : warnings) warning(command, w);
  progress(command, "done in " + std::to_string(seconds) + " s");
}

}  // namespace semireg::tool
