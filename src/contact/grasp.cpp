#include "tipforge/contact/grasp.hpp"

#include "tipforge/core/errors.hpp"

#include <string>

namespace tipforge {

RigidTransform fingertip_frame(const Grasp& grasp, int finger) {
  if (finger != 1 && finger != 2) {
    throw InvalidInput("fingertip_frame: finger must be 1 or 2, got " + std::to_string(finger));
  }
  const Eigen::Vector3d axis = grasp.c2 - grasp.c1;
  if (!axis.allFinite() || !(axis.norm() > 0.0)) {
    throw InvalidInput("fingertip_frame: the contacts c1 and c2 coincide (expected two distinct finite points, mm)");
  }
  // Finger 1 at c1 looks toward c2: the object lies in +Z^F1; finger 2 looks back toward c1.
  const Eigen::Vector3d z = finger == 1 ? Eigen::Vector3d(axis) : Eigen::Vector3d(-axis);
  const Eigen::Vector3d& origin = finger == 1 ? grasp.c1 : grasp.c2;
  return frame_from_z_and_y(origin, z, grasp.t);
}

}  // namespace tipforge
