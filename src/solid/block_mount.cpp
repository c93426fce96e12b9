// The meshes of a block mount (templates/mounts/, `kind: block`; docs/mounts.md, "Block mounts"):
// its extra boxes, its screw holes as stepped cylinders, and the link-frame export of a solid.
// No CGAL here: the booleans are in cgal_solid.cpp.

#include "solid_internal.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/solid/mount.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace tipforge {
namespace solid_detail {
namespace {

/// Sides of the polygon that stands in for a hole's circle. The polygon is circumscribed (its
/// edges touch the circle), so a screw of the stated diameter still fits.
constexpr int hole_sides = 24;

/// A closed solid of revolution about +z: rings of radius r_k at height z_k (z increasing), capped
/// at both ends; `sides` vertices per ring, outward-oriented.
TriangleMesh revolved(const std::vector<Eigen::Vector2d>& rings, int sides) {
  TriangleMesh mesh;
  const double circumscribe = 1.0 / std::cos(pi / sides);
  for (const Eigen::Vector2d& ring : rings) {
    for (int k = 0; k < sides; ++k) {
      const double a = 2 * pi * k / sides;
      mesh.vertices.emplace_back(ring.x() * circumscribe * std::cos(a), ring.x() * circumscribe * std::sin(a),
                                 ring.y());
    }
  }
  const int n = static_cast<int>(rings.size());
  for (int r = 0; r + 1 < n; ++r) {
    for (int k = 0; k < sides; ++k) {
      const int a = r * sides + k, b = r * sides + (k + 1) % sides;
      const int c = b + sides, d = a + sides;
      mesh.faces.push_back({a, b, c});
      mesh.faces.push_back({a, c, d});
    }
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, rings.front().y());
  const int top = bottom + 1;
  mesh.vertices.emplace_back(0, 0, rings.back().y());
  for (int k = 0; k < sides; ++k) {
    const int k1 = (k + 1) % sides;
    mesh.faces.push_back({bottom, k1, k});
    mesh.faces.push_back({top, (n - 1) * sides + k, (n - 1) * sides + k1});
  }
  return mesh;
}

/// Any rotation taking +z to `axis`.
Eigen::Matrix3d frame_along(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
}

TriangleMesh transformed(TriangleMesh mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  for (Eigen::Vector3d& v : mesh.vertices) v = rotation * v + translation;
  return mesh;
}

}  // namespace

TriangleMesh oriented_box_mesh(const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                               const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d h = 0.5 * size;
  TriangleMesh box = make_grid_box(
      {std::vector<double>{-h.x(), h.x()}, std::vector<double>{-h.y(), h.y()}, std::vector<double>{-h.z(), h.z()}});
  return transformed(std::move(box), rotation, centre);
}

std::vector<TriangleMesh> block_box_meshes(const MountTemplate& mount) {
  std::vector<TriangleMesh> out;
  for (const MountBox& box : mount.block.boxes)
    out.push_back(oriented_box_mesh(box.centre_mm, box.size_mm, box.rotation));
  return out;
}

std::vector<TriangleMesh> block_hole_meshes(const MountTemplate& mount, double overshoot_mm) {
  std::vector<TriangleMesh> out;
  for (const MountHole& h : mount.block.holes) {
    // Start `overshoot_mm` outside the entry so the cut never leaves a face coplanar with the body's.
    std::vector<Eigen::Vector2d> rings;
    const double r = 0.5 * h.diameter_mm;
    if (h.counterbore_diameter_mm > 0) {
      const double rc = 0.5 * h.counterbore_diameter_mm;
      rings = {{rc, -overshoot_mm}, {rc, h.counterbore_depth_mm}, {r, h.counterbore_depth_mm}, {r, h.depth_mm}};
    } else {
      rings = {{r, -overshoot_mm}, {r, h.depth_mm}};
    }
    out.push_back(transformed(revolved(rings, hole_sides), frame_along(h.axis), h.start_mm));
  }
  return out;
}

}  // namespace solid_detail

TriangleMesh mesh_in_link_frame(const MountTemplate& mount, TriangleMesh mesh_in_tip) {
  for (Eigen::Vector3d& v : mesh_in_tip.vertices) v = mount.link_frame.apply(v);
  return mesh_in_tip;
}

TriangleMesh mesh_in_tip_frame(const MountTemplate& mount, TriangleMesh mesh_in_link) {
  for (Eigen::Vector3d& v : mesh_in_link.vertices) v = mount.link_frame.apply_inverse(v);
  return mesh_in_link;
}

}  // namespace tipforge
