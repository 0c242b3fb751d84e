// The decomposition base of convert() (paper §3 via semireg::domain::decompose).
#include "convert_base.hpp"

#include "semireg/domain/decompose.hpp"
#include "semireg/domain/error.hpp"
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
                              const domain::CreaseOptions& creases) {
  domain::DecomposeOptions o = options ? *options : hierarchy_decompose_defaults();
  o.creases = creases;
  domain::DecomposeReport rep;
  domain::BaseMesh bm;
  domain::InverseParameterization inverse;
  try {
    bm = domain::decompose(input, o, &rep, &inverse);
  } catch (const ProcessingError& e) {
    throw ProcessingError(std::string("convert: the domain decomposition failed: ") + e.what() +
                          " (use --domain simplify for a base by QEM simplification)");
  }
  DecomposedBase out;
  out.mesh = std::move(bm.mesh);
  out.face_uv = std::move(bm.face_uv);
  out.inverse = [inverse](const domain::Vec2& uv) {
    const domain::InputPoint p = inverse(uv);
    return ParamPoint{p.face, p.bary, p.position, p.on_boundary_map};
  };
  out.num_regions = rep.quantize.num_regions;
  out.brief = rep.brief();
  out.json = rep.to_json();
  out.warnings = rep.warnings;
  return out;
}

}  // namespace semireg::multires
