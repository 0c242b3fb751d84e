#pragma once
// Base size control (issue 12): the curve tolerance epsilon searched so that the decomposition's
// base has about DecomposeOptions::base_faces faces.
#include "semireg/domain/decompose/decompose.hpp"

namespace semireg::domain::detail {

//! decompose() with options.base_faces > 0: runs decompose() (base_faces = 0) with several
//! epsilons and returns the run closest to the target (within the tolerance when reachable).
//! \throw ProcessingError when the target is outside the reachable range (the message gives the
//!        range found and its epsilons) or every try failed.
BaseMesh decompose_to_size(const TriMesh& input, const DecomposeOptions& options,
                           DecomposeReport* report, InverseParameterization* inverse_out);

}  // namespace semireg::domain::detail
