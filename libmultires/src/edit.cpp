#include "semireg/multires/edit.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "semireg/domain/core/error.hpp"

namespace semireg::multires {

namespace {
std::string face_text(const domain::Face& f) {
  return "(" + std::to_string(f[0]) + ", " + std::to_string(f[1]) + ", " + std::to_string(f[2]) +
         ")";
}
bool same_oriented_face(const domain::Face& a, const domain::Face& b) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
  return false;
}
void check_level(const Hierarchy& h, int level, const std::string& what) {
  if (level < 0 || level >= h.num_levels)
    throw InvalidOptions(what + ": level " + std::to_string(level) + " outside [0, " +
                         std::to_string(h.num_levels - 1) + "]");
}
}  // namespace

Eigen::MatrixX3d level_control_from_mesh(const Hierarchy& h, int level, const domain::TriMesh& mesh,
                                         const std::string& what) {
  h.check(what);
  check_level(h, level, what);
  const domain::TriMesh expected = h.level_mesh(level);
  const std::string lvl = "level " + std::to_string(level);
  if (mesh.num_vertices() != expected.num_vertices())
    throw InvalidInput(what + ": " + std::to_string(mesh.num_vertices()) + " vertices, " + lvl +
                       " has " + std::to_string(expected.num_vertices()));
  if (mesh.num_faces() != expected.num_faces())
    throw InvalidInput(what + ": " + std::to_string(mesh.num_faces()) + " faces, " + lvl + " has " +
                       std::to_string(expected.num_faces()));
  // A modelling tool that re-ordered vertices or re-triangulated changes some face: the first one
  // is named, with 0-based vertex indices.
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (!same_oriented_face(mesh.faces[size_t(f)], expected.faces[size_t(f)]))
      throw InvalidInput(what + ": face " + std::to_string(f) + " has vertices " +
                         face_text(mesh.faces[size_t(f)]) + ", " + lvl + " has " +
                         face_text(expected.faces[size_t(f)]) +
                         " (0-based): vertices re-ordered or faces changed");
  Eigen::MatrixX3d x(mesh.num_vertices(), 3);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const domain::Vec3& p = mesh.positions[size_t(v)];
    if (!p.allFinite())
      throw InvalidInput(what + ": vertex " + std::to_string(v) + " is not finite");
    x.row(v) = p.transpose();
  }
  return x;
}

void scale_details(Hierarchy* h, int level, double gain) {
  if (!std::isfinite(gain)) throw InvalidOptions("detail gain: gain must be finite");
  if (level != -1 && (level < 1 || level >= h->num_levels))
    throw InvalidOptions("detail gain: level " + std::to_string(level) + " outside [1, " +
                         std::to_string(h->num_levels - 1) + "] (level 0 has no details)");
  for (int j = 1; j < h->num_levels; ++j)
    if (level == -1 || j == level) h->details[size_t(j)] *= gain;
  h->resynthesize();
}

void Similarity::validate() const {
  if (!std::isfinite(scale) || scale <= 0)
    throw InvalidOptions("similarity: scale must be finite and > 0");
  if (!rotation.allFinite() || !translation.allFinite())
    throw InvalidOptions("similarity: rotation and translation must be finite");
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      rotation.determinant() < 0)
    throw InvalidOptions("similarity: rotation must be orthonormal with determinant +1");
}

Similarity Similarity::after(const Similarity& first) const {
  Similarity s;
  s.scale = scale * first.scale;
  s.rotation = rotation * first.rotation;
  s.translation = scale * (rotation * first.translation) + translation;
  return s;
}

Similarity similarity_from_matrix(const Eigen::Matrix4d& matrix, const std::string& what) {
  if (!matrix.allFinite()) throw InvalidOptions(what + ": the matrix has a non-finite entry");
  if (matrix.row(3).head<3>().cwiseAbs().maxCoeff() > 1e-12 || std::abs(matrix(3, 3) - 1) > 1e-12)
    throw InvalidOptions(what + ": the last row must be 0 0 0 1 (no projective part)");
  const Eigen::Matrix3d a = matrix.topLeftCorner<3, 3>();
  const double det = a.determinant();
  if (!(det > 0))
    throw InvalidOptions(what + ": the 3x3 part has determinant " + std::to_string(det) +
                         " (a mirror or a collapse, not a similarity)");
  Similarity s;
  s.scale = std::cbrt(det);
  s.rotation = a / s.scale;
  s.translation = matrix.topRightCorner<3, 1>();
  const double off = (s.rotation.transpose() * s.rotation - Eigen::Matrix3d::Identity()).norm();
  if (off > 1e-9)
    throw InvalidOptions(what +
                         ": the 3x3 part is not a uniform scale times a rotation (|R^T R - "
                         "I| = " +
                         std::to_string(off) + "; a shear or a non-uniform scale)");
  // Re-orthonormalise the last rounding bits so validate()'s 1e-9 rule holds after composition.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(s.rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  s.rotation = svd.matrixU() * svd.matrixV().transpose();
  s.validate();
  return s;
}

Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double degrees) {
  if (!axis.allFinite() || !(axis.norm() > 0) || !std::isfinite(degrees))
    throw InvalidOptions("rotation: the axis must be non-zero and the angle finite");
  return Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

void transform_hierarchy(Hierarchy* h, const Similarity& motion) {
  motion.validate();
  h->check("transform");
  for (auto& p : h->base.positions) p = motion.apply(p);
  // Frames are unit and rotate with the mesh, so only the scale reaches the local details.
  for (int j = 1; j < h->num_levels; ++j) h->details[size_t(j)] *= motion.scale;
  h->resynthesize();
}

void transfer_details(Hierarchy* target, const Hierarchy& source, int first, int last,
                      const std::string& source_name) {
  source.check(source_name);
  if (first < 1 || last < first || last >= target->num_levels)
    throw InvalidOptions("transfer details: levels " + std::to_string(first) + ".." +
                         std::to_string(last) + " outside [1, " +
                         std::to_string(target->num_levels - 1) + "]");
  if (last >= source.num_levels)
    throw InvalidInput(source_name + ": " + std::to_string(source.num_levels) + " levels, level " +
                       std::to_string(last) + " needed");
  if (source.base.num_vertices() != target->base.num_vertices() ||
      source.base.num_faces() != target->base.num_faces())
    throw InvalidInput(
        source_name + ": base mesh has " + std::to_string(source.base.num_vertices()) +
        " vertices, " + std::to_string(source.base.num_faces()) +
        " faces; the edited hierarchy's has " + std::to_string(target->base.num_vertices()) + ", " +
        std::to_string(target->base.num_faces()));
  for (int f = 0; f < source.base.num_faces(); ++f)
    if (source.base.faces[size_t(f)] != target->base.faces[size_t(f)])
      throw InvalidInput(source_name + ": base face " + std::to_string(f) + " is " +
                         face_text(source.base.faces[size_t(f)]) + ", the edited hierarchy's is " +
                         face_text(target->base.faces[size_t(f)]) +
                         ": not the same base connectivity");
  for (int j = first; j <= last; ++j) target->details[size_t(j)] = source.details[size_t(j)];
  target->resynthesize();
}

}  // namespace semireg::multires
