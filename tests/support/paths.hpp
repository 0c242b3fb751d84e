#pragma once
// Where the tests find the CGAL demo meshes and the semireg executable.
#include <string>

namespace semireg::test {

//! data/meshes/ of the source tree (filled by scripts/setup.sh).
std::string mesh_dir();
//! Full path of data/meshes/<name>.
std::string mesh_path(const std::string& name);
//! The built `semireg` executable.
std::string tool_path();

}  // namespace semireg::test
