#pragma once
// Private to convert.cpp: the decomposition base, in its own TU (the decomposition headers stay
// out of the resampling and analysis code).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/mesh/surface_point.hpp"
#include "semireg/domain/query/creases.hpp"

namespace semireg::domain {
struct DecomposeOptions;
}

namespace semireg::multires {

struct DecomposedBase {
  domain::TriMesh mesh;
  std::vector<std::array<domain::Vec2, 3>> face_uv;  //!< BaseMesh::face_uv
  //! p^-1 (domain::InverseParameterization, spelled out: decompose.hpp stays in convert_base.cpp)
  std::function<domain::SurfacePoint(const domain::Vec2&)> inverse;
  int num_regions = 0;
  std::string brief, json;
  std::vector<std::string> warnings;
};

//! Throws InvalidOptions when `options` (null = defaults) is invalid.
void validate_decompose_options(const domain::DecomposeOptions* options);

//! domain::decompose(input, options or defaults); a ProcessingError is rethrown with the
//! stage's message and a hint to use `--domain simplify`. `creases` replaces options->creases
//! (ConvertOptions::creases is the one setting for both domains); `base_faces` > 0 overrides
//! DecomposeOptions::base_faces (the epsilon search for a base size).
DecomposedBase decompose_base(const domain::TriMesh& input, const domain::DecomposeOptions* options,
                              const domain::CreaseOptions& creases, int base_faces = 0);

}  // namespace semireg::multires
