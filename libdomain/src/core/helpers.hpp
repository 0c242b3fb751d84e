#pragma once
// Internal: the small helpers several stage files need, in one place.
#include <sstream>
#include <string>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain::detail {

//! A number as the stream prints it (option values in error messages, timings in progress lines).
inline std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

//! z of the 2D cross product: twice the signed area of (0, a, b).
inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace semireg::domain::detail
