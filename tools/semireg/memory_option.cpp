#include "memory_option.hpp"

#include <string>

#include "semireg/domain/core/memory_budget.hpp"

namespace semireg::tool {

void add_max_memory_option(CLI::App& sub) {
  sub.add_option_function<std::string>(
         "--max-memory",
         [](const std::string& text) {
           try {
             set_memory_limit(parse_byte_size(text));
           } catch (const InvalidOptions& e) {
             throw CLI::ValidationError(e.what());  // reported as a usage error by main
           }
         },
         "Refuse (exit 2) a run whose memory estimate exceeds SIZE (e.g. 8G, 512M; default: the "
         "available memory)")
      ->type_name("SIZE");
}

}  // namespace semireg::tool
