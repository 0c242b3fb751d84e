#pragma once
namespace semireg {
//! The library version, "MAJOR.MINOR.PATCH" (recorded in every .smr file's provenance).
const char* version();
}  // namespace semireg
