// Issue 5 (§5, decomposition on a simplified copy): closest-point projection onto the full
// input. Its own translation unit keeps Embree's surface queries out of the decomposition TU.
#include <functional>
#include <memory>

#include "semireg/domain/mesh.hpp"
#include "semireg/domain/surface_query.hpp"

namespace semireg::domain::detail {

//! A closest-point function on `mesh` (shared Embree scene; safe for concurrent calls).
std::function<void(const Vec3&, int*, Vec3*, Vec3*)> make_closest_point(const TriMesh& mesh) {
  auto query = std::make_shared<const SurfaceQuery>(mesh);
  return [query](const Vec3& p, int* face, Vec3* bary, Vec3* position) {
    const SurfacePoint s = query->closest_point(p);
    *face = s.face;
    *bary = s.barycentric;
    *position = s.position;
  };
}

}  // namespace semireg::domain::detail
