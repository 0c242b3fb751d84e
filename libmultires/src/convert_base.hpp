#pragma once
// Private to convert.cpp: the decomposition base, in its own TU (the decomposition headers stay
// out of the resampling and analysis code).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "semireg/domain/creases.hpp"
#include "semireg/domain/mesh.hpp"

namespace semireg::domain {
struct DecomposeOptions;
}

namespace semireg::multires {

//! domain::InputPoint, mirrored (decompose.hpp cannot be included next to surface_query.hpp).
struct ParamPoint {
  int face = -1;
  domain::Vec3 bary = domain::Vec3::Zero();
  domain::Vec3 position = domain::Vec3::Zero();
  bool on_boundary_map = false;
};

struct DecomposedBase {
  domain::TriMesh mesh;
  std::vector<std::array<domain::Vec2, 3>> face_uv;  //!< BaseMesh::face_uv
  std::function<ParamPoint(const domain::Vec2&)>
      inverse;  //!< p^-1 (domain::InverseParameterization)
  int num_regions = 0;
  std::string brief, json;
  std::vector<std::string> warnings;
};

//! Throws InvalidOptions when `options` (null = defaults) is invalid.
void validate_decompose_options(const domain::DecomposeOptions* options);

//! domain::decompose(input, options or defaults); a ProcessingError is rethrown with the
//! stage's message and a hint to use `--domain simplify`. `creases` replaces options->creases
//! (ConvertOptions::creases is the one setting for both domains).
DecomposedBase decompose_base(const domain::TriMesh& input, const domain::DecomposeOptions* options,
                              const domain::CreaseOptions& creases);

}  // namespace semireg::multires
