#include "support/paths.hpp"

namespace semireg::test {

std::string mesh_dir() { return SEMIREG_MESH_DIR; }
std::string mesh_path(const std::string& name) { return mesh_dir() + "/" + name; }
std::string tool_path() { return SEMIREG_TOOL_PATH; }

}  // namespace semireg::test
