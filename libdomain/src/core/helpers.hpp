#pragma once
// Internal: the small helpers several stage files need, in one place.
#include <algorithm>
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

//! Distance from p to the segment [a, b] (to a when the segment has zero length).
inline double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

}  // namespace semireg::domain::detail
