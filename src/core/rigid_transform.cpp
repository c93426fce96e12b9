#include "tipforge/core/rigid_transform.hpp"

#include "tipforge/core/errors.hpp"

namespace tipforge {

RigidTransform frame_from_z_and_y(const Eigen::Vector3d& origin, const Eigen::Vector3d& z,
                                  const Eigen::Vector3d& y_hint) {
  const double z_norm = z.norm();
  if (!(z_norm > 0.0)) throw InvalidInput("frame: the Z direction is zero");
  const Eigen::Vector3d z_axis = z / z_norm;
  Eigen::Vector3d y_axis = y_hint - y_hint.dot(z_axis) * z_axis;
  const double y_norm = y_axis.norm();
  if (!(y_norm > 1e-9 * std::max(1.0, y_hint.norm()))) {
    throw InvalidInput("frame: the finger pointing direction t is parallel to the pad normal");
  }
  y_axis /= y_norm;
  RigidTransform frame;
  frame.rotation.col(0) = y_axis.cross(z_axis);
  frame.rotation.col(1) = y_axis;
  frame.rotation.col(2) = z_axis;
  frame.translation = origin;
  return frame;
}

}  // namespace tipforge
