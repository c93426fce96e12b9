#pragma once
/// \file
/// Triangle mesh: the one mesh type every module exchanges.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace tipforge {

/// Indexed triangle mesh. Vertices in millimetres (double); faces index `vertices`,
/// counter-clockwise seen from outside for closed meshes.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< positions, mm
  std::vector<std::array<int, 3>> faces;  ///< vertex indices of each triangle

  /// Position of corner `corner` (0..2) of face `face`.
  /// \pre face < faces.size(), corner < 3
  [[nodiscard]] const Eigen::Vector3d& corner(std::size_t face, int corner) const {
    return vertices[static_cast<std::size_t>(faces[face][static_cast<std::size_t>(corner)])];
  }
};

/// Unnormalised normal (b−a)×(c−a) of a face; its length is twice the face area (mm²).
[[nodiscard]] Eigen::Vector3d face_area_normal(const TriangleMesh& mesh, std::size_t face);

/// Unit outward normal of a face (zero vector for a degenerate face).
[[nodiscard]] Eigen::Vector3d face_normal(const TriangleMesh& mesh, std::size_t face);

/// Total surface area, mm².
[[nodiscard]] double surface_area(const TriangleMesh& mesh);

/// Signed volume by the divergence theorem, mm³; positive for a closed outward-oriented mesh.
[[nodiscard]] double signed_volume(const TriangleMesh& mesh);

/// Axis-aligned bounding box of the vertices, mm (empty box for an empty mesh).
[[nodiscard]] Eigen::AlignedBox3d bounding_box(const TriangleMesh& mesh);

/// Appends `other` to `mesh`, re-indexing its faces.
void append_mesh(TriangleMesh& mesh, const TriangleMesh& other);

/// Applies x ↦ rotation·x + translation to every vertex; flips face orientation when
/// det(rotation) < 0 so that outward normals stay outward.
void transform_mesh(TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

}  // namespace tipforge
