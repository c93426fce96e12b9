#include "tipforge/core/mesh.hpp"

namespace tipforge {

Eigen::Vector3d face_area_normal(const TriangleMesh& mesh, std::size_t face) {
  const Eigen::Vector3d& a = mesh.corner(face, 0);
  return (mesh.corner(face, 1) - a).cross(mesh.corner(face, 2) - a);
}

Eigen::Vector3d face_normal(const TriangleMesh& mesh, std::size_t face) {
  const Eigen::Vector3d n = face_area_normal(mesh, face);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) area += 0.5 * face_area_normal(mesh, f).norm();
  return area;
}

double signed_volume(const TriangleMesh& mesh) {
  // Origin-anchored tetrahedra; accurate enough when the mesh is near the origin, and we shift
  // by the first vertex to keep cancellation small for meshes far from it.
  if (mesh.vertices.empty()) return 0.0;
  const Eigen::Vector3d o = mesh.vertices.front();
  double six_volume = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - o;
    const Eigen::Vector3d b = mesh.corner(f, 1) - o;
    const Eigen::Vector3d c = mesh.corner(f, 2) - o;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

Eigen::AlignedBox3d bounding_box(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  return box;
}

void append_mesh(TriangleMesh& mesh, const TriangleMesh& other) {
  const int offset = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  mesh.faces.reserve(mesh.faces.size() + other.faces.size());
  for (const auto& f : other.faces) mesh.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
}

void transform_mesh(TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  for (auto& v : mesh.vertices) v = rotation * v + translation;
  if (rotation.determinant() < 0.0) {
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  }
}

}  // namespace tipforge
