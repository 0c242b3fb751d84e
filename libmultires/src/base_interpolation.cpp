// The base interpolation: control points whose level-0 limit surface passes through (or, with
// the tangential cap, along the normals near) the base vertices.
#include "base_interpolation.hpp"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "semireg/multires/loop_refiner.hpp"

namespace semireg::multires {
namespace {

struct VertexFrame {
  Eigen::MatrixX3d normal;              //!< area-weighted base vertex normal (unit, or 0)
  std::vector<double> edge;             //!< mean incident edge length
  std::vector<char> free;               //!< boundary, crease vertex or tip: no cap
  std::vector<std::vector<int>> faces;  //!< the faces around each vertex
};

VertexFrame vertex_frame(const domain::TriMesh& base, const Eigen::MatrixX3d& pos) {
  const auto n = static_cast<size_t>(base.num_vertices());
  VertexFrame f{Eigen::MatrixX3d::Zero(pos.rows(), 3), std::vector<double>(n, 0.0),
                std::vector<char>(n, 0), std::vector<std::vector<int>>(n)};
  std::vector<int> count(n, 0);
  std::map<std::pair<int, int>, int> edge_faces;
  for (size_t i = 0; i < base.faces.size(); ++i)
    for (const int v : base.faces[i])
      f.faces[static_cast<size_t>(v)].push_back(static_cast<int>(i));
  for (const domain::Face& t : base.faces) {
    const Eigen::RowVector3d a = pos.row(t[0]), b = pos.row(t[1]), c = pos.row(t[2]);
    const Eigen::RowVector3d area_normal = (b - a).cross(c - a);
    for (size_t k = 0; k < 3; ++k) {
      const int u = t[k], v = t[(k + 1) % 3];
      f.normal.row(u) += area_normal;
      const double len = (pos.row(u) - pos.row(v)).norm();
      f.edge[static_cast<size_t>(u)] += len;
      f.edge[static_cast<size_t>(v)] += len;
      ++count[static_cast<size_t>(u)];
      ++count[static_cast<size_t>(v)];
      ++edge_faces[{std::min(u, v), std::max(u, v)}];
    }
  }
  for (size_t v = 0; v < n; ++v) {
    f.edge[v] /= std::max(1, count[v]);
    const double len = f.normal.row(static_cast<Eigen::Index>(v)).norm();
    if (len > 0) f.normal.row(static_cast<Eigen::Index>(v)) /= len;
  }
  for (const auto& [e, faces] : edge_faces)
    if (faces == 1)
      f.free[static_cast<size_t>(e.first)] = f.free[static_cast<size_t>(e.second)] = 1;
  return f;
}

// Clamps the tangential part of p - b (row v of pos); returns whether it was clamped.
bool cap_tangent(const Eigen::RowVector3d& b, const Eigen::RowVector3d& normal, double cap,
                 Eigen::MatrixX3d& pos, Eigen::Index v) {
  const Eigen::RowVector3d d = pos.row(v) - b;
  const Eigen::RowVector3d along = d.dot(normal) * normal;
  const Eigen::RowVector3d tangent = d - along;
  const double t = tangent.norm();
  if (t <= cap) return false;
  pos.row(v) = b + along + tangent * (cap / t);
  return true;
}

// Whether every face around a vertex (`faces`) keeps its base orientation: the face's normal
// with the control points `pos` makes less than 90 degrees with its normal on `target`.
bool faces_oriented(const domain::TriMesh& base, const Eigen::MatrixX3d& target,
                    const Eigen::MatrixX3d& pos, const std::vector<int>& faces) {
  for (const int i : faces) {
    const domain::Face& t = base.faces[static_cast<size_t>(i)];
    const auto normal = [&t](const Eigen::MatrixX3d& x) -> Eigen::RowVector3d {
      return (x.row(t[1]) - x.row(t[0])).cross(x.row(t[2]) - x.row(t[0]));
    };
    if (normal(pos).dot(normal(target)) <= 0) return false;
  }
  return true;
}

// The neighbours' part of the cap: where the move of capped vertex v turns one of its control
// faces against the base face, its tangential part is halved (normal part kept) until none is
// turned, at most 8 times. Where that does not help (the neighbours' moves turn the face), v
// keeps its move: dropping it raised elephant's finest limit RMS by 30 %. Tips are not pulled
// back (mushroom's worst base vertex -> sample went 1.75 -> 3.52 % of the diagonal): their
// capped neighbours are. Returns whether v was pulled back.
bool keep_faces_oriented(const domain::TriMesh& base, const Eigen::MatrixX3d& target,
                         const VertexFrame& frame, Eigen::MatrixX3d& pos, Eigen::Index v) {
  const std::vector<int>& faces = frame.faces[static_cast<size_t>(v)];
  if (faces_oriented(base, target, pos, faces)) return false;
  const Eigen::RowVector3d b = target.row(v), normal = frame.normal.row(v);
  const Eigen::RowVector3d d = pos.row(v) - b;
  const Eigen::RowVector3d along = d.dot(normal) * normal, tangent = d - along;
  double scale = 0.5;
  for (int k = 0; k < 8; ++k, scale *= 0.5) {
    pos.row(v) = b + along + scale * tangent;
    if (faces_oriented(base, target, pos, faces)) return true;
  }
  pos.row(v) = b + d;  // the neighbours turn it: the pull-back does not help
  return false;
}

}  // namespace

Eigen::MatrixX3d interpolate_base(const LoopRefiner& refiner, const domain::TriMesh& base,
                                  const Eigen::MatrixX3d& target,
                                  const BaseInterpolationOptions& options, double tol,
                                  BaseInterpolationReport* report) {
  const double tangent_cap = options.tangent_cap;
  Eigen::MatrixX3d pos = target, lim;
  VertexFrame frame = tangent_cap > 0 ? vertex_frame(base, target) : VertexFrame{};
  // Crease vertices are free like the rim: their limit follows the crease curve's B-spline and
  // shrinks along it (capped, fandisk's finest limit missed a 90 degree edge by 0.26 %).
  if (tangent_cap > 0)
    for (const auto& c : base.creases)
      frame.free[static_cast<size_t>(c.v0)] = frame.free[static_cast<size_t>(c.v1)] = 1;
  BaseInterpolationReport rep;
  for (int it = 0; it < options.iterations; ++it) {
    refiner.limit_at(0, pos, &lim, nullptr);
    const Eigen::MatrixX3d r = target - lim;
    rep.residual = r.rowwise().norm().maxCoeff();
    if (rep.residual <= tol) break;
    if (it == 0 && tangent_cap > 0 && options.tip_gap > 0)  // the tips: no cap either
      for (Eigen::Index v = 0; v < pos.rows(); ++v)
        if (r.row(v).norm() > options.tip_gap * frame.edge[static_cast<size_t>(v)]) {
          rep.tips += frame.free[static_cast<size_t>(v)] == 0;
          frame.free[static_cast<size_t>(v)] = 1;
        }
    pos += r;
    if (tangent_cap <= 0) continue;
    rep.capped = 0;
    for (Eigen::Index v = 0; v < pos.rows(); ++v)
      if (!frame.free[static_cast<size_t>(v)])
        rep.capped += cap_tangent(target.row(v), frame.normal.row(v),
                                  tangent_cap * frame.edge[static_cast<size_t>(v)], pos, v);
    rep.pulled_back = 0;
    for (Eigen::Index v = 0; v < pos.rows(); ++v)
      if (!frame.free[static_cast<size_t>(v)])
        rep.pulled_back += keep_faces_oriented(base, target, frame, pos, v);
  }
  for (size_t i = 0; i < base.faces.size(); ++i)
    rep.turned += !faces_oriented(base, target, pos, {static_cast<int>(i)});
  for (const char f : frame.free) rep.free += f;
  if (report) *report = rep;
  return pos;
}

}  // namespace semireg::multires
