// The decomposition base of convert() (paper §3 via semireg::domain::decompose).
#include "convert_base.hpp"

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/multires/convert.hpp"

namespace semireg::multires {

domain::DecomposeOptions hierarchy_decompose_defaults() {
  domain::DecomposeOptions o;
  o.triangulate.fidelity_factor = 1.0;
  return o;
}

void validate_decompose_options(const domain::DecomposeOptions* options) {
  if (options) options->validate();
}

DecomposedBase decompose_base(const domain::TriMesh& input, const domain::DecomposeOptions* options,
                              const domain::CreaseOptions& creases, int base_faces) {
  domain::DecomposeOptions used = options ? *options : hierarchy_decompose_defaults();
  used.creases = creases;
  if (base_faces > 0) used.base_faces = base_faces;
  domain::DecomposeReport rep;
  domain::BaseMesh bm;
  domain::InverseParameterization inverse;
  try {
    bm = domain::decompose(input, used, &rep, &inverse);
  } catch (const ProcessingError& e) {
    throw ProcessingError(std::string("convert: the domain decomposition failed: ") + e.what() +
                          " (use --domain simplify for a base by QEM simplification)");
  }
  DecomposedBase out;
  out.mesh = std::move(bm.mesh);
  out.face_uv = std::move(bm.face_uv);
  out.inverse = std::move(inverse);
  out.num_regions = rep.quantize.num_regions;
  out.brief = rep.brief();
  out.json = rep.to_json();
  out.warnings = rep.warnings;
  return out;
}

}  // namespace semireg::multires
