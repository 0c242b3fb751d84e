#include "semireg/multires/frames.hpp"

#include <cmath>

namespace semireg::multires {

Frame make_frame(const Vec3& normal, const Vec3& reference) {
  Frame f;
  double len = normal.norm();
  f.normal = len > 0.0 && std::isfinite(len) ? Vec3(normal / len) : Vec3::UnitZ();
  Vec3 t = reference - reference.dot(f.normal) * f.normal;
  // Relative test: a reference within ~1e-6 rad of the normal gives no stable tangent.
  if (!(t.norm() > 1e-6 * reference.norm())) {
    Vec3 a = f.normal.cwiseAbs();
    Vec3 axis = a.x() <= a.y() && a.x() <= a.z() ? Vec3::UnitX()
                : a.y() <= a.z()                 ? Vec3::UnitY()
                                                 : Vec3::UnitZ();
    t = axis - axis.dot(f.normal) * f.normal;
  }
  f.tangent = t.normalized();
  f.bitangent = f.normal.cross(f.tangent);
  return f;
}

}  // namespace semireg::multires
