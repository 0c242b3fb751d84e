#include "command.hpp"

#include <utility>

namespace semireg::tool {

std::vector<Command>& registry() {
  static std::vector<Command> commands;  // function-local: safe during static initialisation
  return commands;
}

Register::Register(std::string name, std::string description, Setup setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

}  // namespace semireg::tool
