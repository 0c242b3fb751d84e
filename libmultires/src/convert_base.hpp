#pragma once
// Private to convert.cpp: the decomposition base, in its own TU (see convert.hpp on SurfacePoint).
#include <string>
#include <vector>

#include "semireg/domain/mesh.hpp"

namespace semireg::domain {
struct DecomposeOptions;
}

namespace semireg::multires {

struct DecomposedBase {
  domain::TriMesh mesh;
  int num_regions = 0;
  std::string brief, json;
  std::vector<std::string> warnings;
};

//! Throws InvalidOptions when `options` (null = defaults) is invalid.
void validate_decompose_options(const domain::DecomposeOptions* options);

//! domain::decompose(input, options or defaults); a ProcessingError is rethrown with the
//! stage's message and a hint to use `--domain simplify`.
DecomposedBase decompose_base(const domain::TriMesh& input, const domain::DecomposeOptions* options);

}  // namespace semireg::multires
