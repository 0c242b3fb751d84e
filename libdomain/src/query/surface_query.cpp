// Ray and closest-point queries on a triangle mesh, with Embree 3 doing the BVH traversal in
// single precision and every geometric answer recomputed in double on the input triangles.
#include "semireg/domain/query/surface_query.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <mutex>
#include <string>

#include "semireg/domain/core/error.hpp"

namespace semireg::domain {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Embree device: one per process, shared by every SurfaceQuery alive, released with the last.
// Errors: Embree calls the error function in the failing thread; we keep its message in a
// thread-local string and turn it into a ProcessingError right after the failing API call
// (throwing through Embree's C frames would be undefined).

thread_local std::string t_embree_message;

void embree_error_function(void* /*user*/, RTCError code, const char* str) {
  t_embree_message = std::string(code == RTC_ERROR_OUT_OF_MEMORY ? "out of memory: " : "") +
                     (str ? str : "unknown error");
}

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unknown error";
}

void check_embree(RTCDevice device, const char* what) {
  RTCError code = rtcGetDeviceError(device);
  if (code == RTC_ERROR_NONE) return;
  std::string msg =
      "surface query: Embree " + std::string(what) + " failed (" + error_name(code) + ")";
  if (!t_embree_message.empty()) msg += ": " + t_embree_message;
  t_embree_message.clear();
  throw ProcessingError(msg);
}

struct DeviceDeleter {
  void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};

std::shared_ptr<RTCDeviceTy> shared_device() {
  static std::mutex mutex;
  static std::weak_ptr<RTCDeviceTy> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto d = cache.lock()) return d;
  RTCDevice raw = rtcNewDevice(nullptr);
  if (!raw) check_embree(nullptr, "device creation");
  if (!raw) throw ProcessingError("surface query: Embree device creation failed");
  std::shared_ptr<RTCDeviceTy> d(raw, DeviceDeleter{});
  rtcSetDeviceErrorFunction(raw, embree_error_function, nullptr);
  cache = d;
  return d;
}

struct SceneDeleter {
  void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};

// ---------------------------------------------------------------------------------------------
// Geometry in double precision.

// Closest point on segment ab to p; barycentric weight of b in *t.
inline double segment_closest(const Vec3& p, const Vec3& a, const Vec3& b, double* t) {
  Vec3 ab = b - a;
  double len2 = ab.squaredNorm();
  double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  *t = s;
  return (p - (a + s * ab)).squaredNorm();
}

// Degenerate triangle: the closest point lies on one of its edges.
double degenerate_closest(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3* bary) {
  double t0, t1, t2;
  double d0 = segment_closest(p, a, b, &t0);
  double d1 = segment_closest(p, b, c, &t1);
  double d2 = segment_closest(p, c, a, &t2);
  if (d0 <= d1 && d0 <= d2) {
    *bary = Vec3(1.0 - t0, t0, 0.0);
    return d0;
  }
  if (d1 <= d2) {
    *bary = Vec3(0.0, 1.0 - t1, t1);
    return d1;
  }
  *bary = Vec3(t2, 0.0, 1.0 - t2);
  return d2;
}

// Ericson, Real-Time Collision Detection, §5.1.5: closest point on triangle abc to p, by Voronoi
// region. Returns the squared distance and the barycentric coordinates of the closest point.
double triangle_closest(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3* bary) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    *bary = Vec3(1, 0, 0);
    return ap.squaredNorm();
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    *bary = Vec3(0, 1, 0);
    return bp.squaredNorm();
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double den = d1 - d3;  // = |ab|^2
    if (!(den > 0.0)) return degenerate_closest(p, a, b, c, bary);
    const double v = d1 / den;
    *bary = Vec3(1.0 - v, v, 0.0);
    return (p - (a + v * ab)).squaredNorm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    *bary = Vec3(0, 0, 1);
    return cp.squaredNorm();
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double den = d2 - d6;  // = |ac|^2
    if (!(den > 0.0)) return degenerate_closest(p, a, b, c, bary);
    const double w = d2 / den;
    *bary = Vec3(1.0 - w, 0.0, w);
    return (p - (a + w * ac)).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double den = (d4 - d3) + (d5 - d6);  // = |bc|^2
    if (!(den > 0.0)) return degenerate_closest(p, a, b, c, bary);
    const double w = (d4 - d3) / den;
    *bary = Vec3(0.0, 1.0 - w, w);
    return (p - (b + w * (c - b))).squaredNorm();
  }
  const double sum = va + vb + vc;  // = |ab x ac|^2 for exact arithmetic
  if (!(sum > 0.0)) return degenerate_closest(p, a, b, c, bary);
  const double v = vb / sum, w = vc / sum;
  *bary = Vec3(1.0 - v - w, v, w);
  return (p - (a + v * ab + w * ac)).squaredNorm();
}

// Float radius >= r (culling bound handed to Embree).
inline float float_radius_above(double r) {
  if (!(r < static_cast<double>(FLT_MAX))) return std::numeric_limits<float>::infinity();
  float f = static_cast<float>(r);
  if (static_cast<double>(f) < r) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct SurfaceQuery::Impl {
  TriMesh mesh;
  std::shared_ptr<RTCDeviceTy> device;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene;
  // Embree's float frame: local = (p - center) * inv_scale puts the mesh in [-1, 1]^3, so float
  // traversal keeps its ~1e-7 relative precision wherever the mesh is (mushroom moved by 1e7 got
  // 0 ray hits in world coordinates: the float ulp there, 1, is the size of the mesh). Distances,
  // t and barycentrics are recomputed in double on the world triangles; scaling the ray direction
  // by inv_scale as well keeps t the same in both frames.
  Vec3 center = Vec3::Zero();
  double inv_scale = 1.0;
  double coord_scale = 0.0;  // max |local coordinate| of the mesh (1, or 0 for a single point)
  double frame_pad = 0.0;    // double rounding of the world -> local map, in local units

  Vec3 to_local(const Vec3& p) const { return (p - center) * inv_scale; }

  // The float frame: bounding-box centre, half the largest extent as the unit.
  void set_frame() {
    Vec3 lo = mesh.positions[mesh.faces[0][0]], hi = lo;
    for (const Vec3& p : mesh.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    center = 0.5 * lo + 0.5 * hi;  // no overflow near DBL_MAX
    const double half_extent = (0.5 * hi - 0.5 * lo).maxCoeff();
    // Squared world distances must stay finite: a 1e150 wide mesh is far beyond any real one.
    if (!(half_extent < 1e150))
      throw InvalidInput(
          "surface query: the mesh is wider than 1e150 (squared distances would overflow)");
    inv_scale = half_extent > 0.0 && std::isfinite(1.0 / half_extent) ? 1.0 / half_extent : 1.0;
    for (const Vec3& p : mesh.positions)
      coord_scale = std::max(coord_scale, to_local(p).cwiseAbs().maxCoeff());
    // p - center rounds by an ulp of |center|: up to 1e-7 local units at 1e9 diagonals out.
    frame_pad = 4.0 * DBL_EPSILON * center.cwiseAbs().maxCoeff() * inv_scale;
  }

  // State of one closest-point query, handed to the Embree callback through userPtr.
  struct PointContext {
    const Impl* impl;
    Vec3 p;
    double pad;     // added to every (local) culling radius: float rounding of BVH and query
    double limit2;  // accept only squared distances <= limit2
    double best2 = kInf;
    int best_face = -1;
    Vec3 best_bary = Vec3::Zero();
  };

  static bool point_query_callback(RTCPointQueryFunctionArguments* args) {
    auto* ctx = static_cast<PointContext*>(args->userPtr);
    const int f = static_cast<int>(args->primID);
    const Face& t = ctx->impl->mesh.faces[f];
    const auto& P = ctx->impl->mesh.positions;
    Vec3 bary;
    const double d2 = triangle_closest(ctx->p, P[t[0]], P[t[1]], P[t[2]], &bary);
    const bool better = ctx->best_face < 0
                            ? d2 <= ctx->limit2
                            : (d2 < ctx->best2 || (d2 == ctx->best2 && f < ctx->best_face));
    if (!better) return false;
    ctx->best2 = d2;
    ctx->best_face = f;
    ctx->best_bary = bary;
    const float r = float_radius_above(std::sqrt(d2) * ctx->impl->inv_scale + ctx->pad);
    if (r < args->query->radius) {
      args->query->radius = r;
      return true;
    }
    return false;
  }

  // Core closest-point query within `bound`; returns face -1 when nothing lies within it.
  // `hint` (or -1) is a face likely to be (near) the closest one, e.g. the answer for the
  // previous point of a batch: its exact distance is an upper bound on the answer, so Embree
  // only has to look inside that (usually tiny) ball. The result does not depend on the hint:
  // it is the lexicographic minimum of (distance, face) over all faces either way.
  SurfacePoint closest(const Vec3& p, double bound, int hint = -1) const {
    SurfacePoint out;
    if (!p.allFinite() || !(bound >= 0.0)) return out;
    PointContext ctx{this, p, 0.0, 0.0};
    const Vec3 local = to_local(p);
    const double scale = std::max(coord_scale, local.cwiseAbs().maxCoeff());
    // Embree's boxes bound the float-rounded triangles and it measures in float: a few ulps of
    // the coordinate scale cover both, so the culling never drops the double-closest face.
    ctx.pad = 64.0 * FLT_EPSILON * scale + frame_pad + DBL_MIN;
    ctx.limit2 = bound == kInf ? kInf : bound * bound;
    double radius = bound;
    if (hint >= 0) {
      const Face& t = mesh.faces[hint];
      Vec3 bary;
      const double d2 = triangle_closest(p, mesh.positions[t[0]], mesh.positions[t[1]],
                                         mesh.positions[t[2]], &bary);
      if (d2 <= ctx.limit2) {
        ctx.best2 = d2;
        ctx.best_face = hint;
        ctx.best_bary = bary;
        radius = std::sqrt(d2);
      }
    }
    RTCPointQuery query;
    query.x = static_cast<float>(local.x());
    query.y = static_cast<float>(local.y());
    query.z = static_cast<float>(local.z());
    query.time = 0.0f;
    query.radius = float_radius_above(radius * inv_scale + ctx.pad);
    RTCPointQueryContext qctx;
    rtcInitPointQueryContext(&qctx);
    rtcPointQuery(scene.get(), &query, &qctx, &Impl::point_query_callback, &ctx);
    if (ctx.best_face < 0) return out;
    const Face& t = mesh.faces[ctx.best_face];
    out.face = ctx.best_face;
    out.barycentric = ctx.best_bary;
    out.position = ctx.best_bary[0] * mesh.positions[t[0]] +
                   ctx.best_bary[1] * mesh.positions[t[1]] +
                   ctx.best_bary[2] * mesh.positions[t[2]];
    // Measured to the reported position, so |p - position| == distance exactly; it differs
    // from sqrt(best2) by an ulp at most.
    out.distance = (p - out.position).norm();
    return out;
  }

  template <class Store>
  void closest_batch(const std::vector<Vec3>& points, double max_distance, Store store) const {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                        int hint = -1;
                        for (size_t i = r.begin(); i != r.end(); ++i) {
                          SurfacePoint sp = closest(points[i], max_distance, hint);
                          if (sp.face >= 0) hint = sp.face;
                          store(i, sp);
                        }
                      });
  }

  // Embree hit, then Möller–Trumbore in double on the hit face for t and the barycentrics.
  std::optional<SurfacePoint> ray(const Vec3& origin, const Vec3& direction, double t_min,
                                  double t_max) const {
    if (!origin.allFinite() || !direction.allFinite() || std::isnan(t_min) || std::isnan(t_max) ||
        !(t_min <= t_max))
      return std::nullopt;
    const double dir_len = direction.norm();
    if (!(dir_len > 0.0)) return std::nullopt;
    const Vec3 local_origin = to_local(origin), local_dir = direction * inv_scale;
    // Embree wants tnear >= 0: shift the origin to the start of the segment when needed.
    double shift = 0.0;
    if (t_min < 0.0) {
      if (!std::isfinite(t_min)) {
        // A line unbounded behind the origin: start far enough back to see the whole mesh.
        const double reach =
            (coord_scale * 2.0 + local_origin.cwiseAbs().maxCoeff()) * 4.0 / local_dir.norm();
        shift = -reach;
      } else {
        shift = t_min;
      }
    }
    const Vec3 o = local_origin + shift * local_dir;
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(local_dir.x());
    rh.ray.dir_y = static_cast<float>(local_dir.y());
    rh.ray.dir_z = static_cast<float>(local_dir.z());
    rh.ray.tnear = static_cast<float>(std::max(0.0, t_min - shift));
    const double far = t_max - shift;
    rh.ray.tfar = far < static_cast<double>(FLT_MAX) ? float_radius_above(far)
                                                     : std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
    rtcIntersect1(scene.get(), &ictx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

    const int f = static_cast<int>(rh.hit.primID);
    const Face& tri = mesh.faces[f];
    const Vec3& a = mesh.positions[tri[0]];
    const Vec3& b = mesh.positions[tri[1]];
    const Vec3& c = mesh.positions[tri[2]];
    // Embree: hit = (1-u-v) v0 + u v1 + v v2, t relative to the shifted origin.
    double u = rh.hit.u, v = rh.hit.v, t = static_cast<double>(rh.ray.tfar) + shift;
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 pvec = direction.cross(e2);
    const double det = e1.dot(pvec);
    if (std::abs(det) > 0.0) {
      const Vec3 tvec = origin - a;
      const double inv = 1.0 / det;
      const double du = tvec.dot(pvec) * inv;
      const Vec3 qvec = tvec.cross(e1);
      const double dv = direction.dot(qvec) * inv;
      const double dt = e2.dot(qvec) * inv;
      // Keep the double answer unless it disagrees with Embree's (an ill-conditioned det).
      constexpr double kBaryTolerance = 1e-4;
      if (std::isfinite(du) && std::isfinite(dv) && std::isfinite(dt) && du >= -kBaryTolerance &&
          dv >= -kBaryTolerance && du + dv <= 1.0 + kBaryTolerance) {
        u = du;
        v = dv;
        t = dt;
      }
    }
    // Float traversal may accept a hit a hair outside the triangle: clamp onto it.
    u = std::max(u, 0.0);
    v = std::max(v, 0.0);
    if (u + v > 1.0) {
      const double s = u + v;
      u /= s;
      v /= s;
    }
    t = std::clamp(t, t_min, t_max);
    SurfacePoint sp;
    sp.face = f;
    sp.barycentric = Vec3(1.0 - u - v, u, v);
    sp.position = sp.barycentric[0] * a + sp.barycentric[1] * b + sp.barycentric[2] * c;
    sp.distance = t * dir_len;
    return sp;
  }
};

SurfaceQuery::SurfaceQuery(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.faces.empty()) throw InvalidInput("surface query: the mesh has no faces");
  const int nv = mesh.num_vertices();
  for (int v = 0; v < nv; ++v)
    if (!mesh.positions[v].allFinite())
      throw InvalidInput("surface query: vertex " + std::to_string(v) +
                         " has a non-finite coordinate");
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
        throw InvalidInput("surface query: face " + std::to_string(f) + " has vertex index " +
                           std::to_string(mesh.faces[f][k]) + " outside [0, " + std::to_string(nv) +
                           ")");
  Impl& im = *impl_;
  im.mesh.positions = mesh.positions;
  im.mesh.faces = mesh.faces;  // colours are not needed for queries
  im.set_frame();

  im.device = shared_device();
  RTCDevice dev = im.device.get();
  im.scene.reset(rtcNewScene(dev));
  check_embree(dev, "scene creation");
  if (!im.scene) throw ProcessingError("surface query: Embree scene creation failed");
  // Robust traversal: rays through shared edges and vertices never slip between triangles.
  rtcSetSceneFlags(im.scene.get(), RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(im.scene.get(), RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  check_embree(dev, "geometry creation");
  struct GeomGuard {
    RTCGeometry g;
    ~GeomGuard() {
      if (g) rtcReleaseGeometry(g);
    }
  } guard{geom};
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  check_embree(dev, "vertex buffer allocation");
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.faces.size()));
  check_embree(dev, "index buffer allocation");
  if (!vb || !ib) throw ProcessingError("surface query: Embree buffer allocation failed");
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      vb[3 * v + k] = static_cast<float>(im.to_local(mesh.positions[v])[k]);
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(mesh.faces[f][k]);
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  check_embree(dev, "geometry commit");
  rtcAttachGeometryByID(im.scene.get(), geom, 0);
  check_embree(dev, "geometry attach");
  rtcCommitScene(im.scene.get());
  check_embree(dev, "BVH build");
}

SurfaceQuery::~SurfaceQuery() = default;
SurfaceQuery::SurfaceQuery(SurfaceQuery&&) noexcept = default;
SurfaceQuery& SurfaceQuery::operator=(SurfaceQuery&&) noexcept = default;

SurfacePoint SurfaceQuery::closest_point(const Vec3& p, double max_distance) const {
  return impl_->closest(p, max_distance);
}

std::vector<SurfacePoint> SurfaceQuery::closest_points(const std::vector<Vec3>& points,
                                                       double max_distance) const {
  std::vector<SurfacePoint> out(points.size());
  impl_->closest_batch(points, max_distance,
                       [&](size_t i, const SurfacePoint& sp) { out[i] = sp; });
  return out;
}

std::vector<double> SurfaceQuery::distances(const std::vector<Vec3>& points,
                                            double max_distance) const {
  std::vector<double> out(points.size(), kInf);
  impl_->closest_batch(points, max_distance,
                       [&](size_t i, const SurfacePoint& sp) { out[i] = sp.distance; });
  return out;
}

std::optional<SurfacePoint> SurfaceQuery::intersect(const Vec3& origin, const Vec3& direction,
                                                    double t_min, double t_max) const {
  return impl_->ray(origin, direction, t_min, t_max);
}

std::optional<SurfacePoint> SurfaceQuery::intersect_both_ways(const Vec3& origin,
                                                              const Vec3& direction,
                                                              double max_abs_t) const {
  if (std::isnan(max_abs_t) || max_abs_t < 0.0) return std::nullopt;
  std::optional<SurfacePoint> front = impl_->ray(origin, direction, 0.0, max_abs_t);
  // Behind the origin: shoot the reversed ray, only as far as the front hit.
  const double back_limit = front ? front->distance / direction.norm() : max_abs_t;
  std::optional<SurfacePoint> back = impl_->ray(origin, -direction, 0.0, back_limit);
  if (back && (!front || back->distance < front->distance)) {
    back->distance = -back->distance;
    return back;
  }
  return front;
}

std::vector<std::optional<SurfacePoint>> SurfaceQuery::intersect_all(
    const std::vector<Vec3>& origins, const std::vector<Vec3>& directions, double t_min,
    double t_max) const {
  if (origins.size() != directions.size())
    throw InvalidInput("surface query: intersect_all got " + std::to_string(origins.size()) +
                       " origins but " + std::to_string(directions.size()) + " directions");
  std::vector<std::optional<SurfacePoint>> out(origins.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, origins.size(), 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i)
                        out[i] = impl_->ray(origins[i], directions[i], t_min, t_max);
                    });
  return out;
}

const TriMesh& SurfaceQuery::mesh() const { return impl_->mesh; }

}  // namespace semireg::domain
