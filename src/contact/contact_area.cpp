#include "tipforge/contact/contact_area.hpp"

#include "tipforge/core/errors.hpp"

#include <cmath>
#include <string>

namespace tipforge {

std::string ContactArea::describe() const {
  return "object '" + object + "' grasp " + std::to_string(grasp_index) + " finger " + std::to_string(finger);
}

ContactArea extract_contact_area(const PointCloud& cloud, const RigidTransform& frame, const PadBox& box) {
  if (cloud.normals.size() != cloud.points.size()) {
    throw InvalidInput("extract_contact_area: the cloud has " + std::to_string(cloud.points.size()) + " points but " +
                       std::to_string(cloud.normals.size()) + " normals (expected one unit normal per point)");
  }
  if (!(box.width_mm > 0.0) || !(box.length_mm > 0.0) || !(box.depth_mm > 0.0) || !std::isfinite(box.width_mm) ||
      !std::isfinite(box.length_mm) || !std::isfinite(box.depth_mm)) {
    throw InvalidInput("extract_contact_area: the pad box " + std::to_string(box.width_mm) + " x " +
                       std::to_string(box.length_mm) + " x " + std::to_string(box.depth_mm) +
                       " mm must have finite positive width, length and depth");
  }
  const double hx = 0.5 * box.width_mm;
  const double hy = 0.5 * box.length_mm;
  const double hz = 0.5 * box.depth_mm;
  const double radius_squared = hx * hx + hy * hy + hz * hz;
  const Eigen::Matrix3d to_local = frame.rotation.transpose();
  const Eigen::Vector3d z_axis = frame.rotation.col(2);

  ContactArea area;
  area.frame = frame;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d offset = cloud.points[i] - frame.translation;
    if (offset.squaredNorm() > radius_squared) continue;  // cheap rejection outside the cuboid's sphere
    if (!(cloud.normals[i].dot(z_axis) < 0.0)) continue;  // the normal must face the pad
    const Eigen::Vector3d local = to_local * offset;
    if (std::abs(local.x()) > hx || std::abs(local.y()) > hy || std::abs(local.z()) > hz) continue;
    area.points.push_back(local);
    area.normals.push_back(to_local * cloud.normals[i]);
  }
  return area;
}

}  // namespace tipforge
