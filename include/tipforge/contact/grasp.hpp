#pragma once
/// \file
/// A parallel-gripper grasp (c1, c2, t) on an object and the fingertip frames it defines
/// (docs/architecture.md, "Frames"; paper §III-A).

#include "tipforge/core/rigid_transform.hpp"

#include <Eigen/Core>

#include <string>

namespace tipforge {

/// One example grasp of a parallel gripper, in the object's frame (mm), contacts on the surface.
struct Grasp {
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero();    ///< contact of finger 1 on the surface, mm
  Eigen::Vector3d c2 = Eigen::Vector3d::UnitX();   ///< contact of finger 2 on the surface, mm
  Eigen::Vector3d n1 = -Eigen::Vector3d::UnitX();  ///< unit outward surface normal at c1
  Eigen::Vector3d n2 = Eigen::Vector3d::UnitX();   ///< unit outward surface normal at c2
  Eigen::Vector3d t = Eigen::Vector3d::UnitZ();    ///< unit finger pointing direction, orthogonal to c2 − c1
  std::string label;       ///< free text from the job (edge, corner, ...); "auto" for planned grasps
  bool automatic = false;  ///< true when planned by automatic_grasps()
};

/// Fingertip frame F of finger `finger` (1 or 2) of a grasp, mapping F to the object frame (mm).
/// Finger 1: origin c1, Z^F1 = (c2 − c1)/|c2 − c1| (pad normal toward the object); finger 2:
/// origin c2, Z^F2 = −Z^F1. Both: Y^F = t made orthogonal to Z^F, X^F = Y^F × Z^F (right-handed).
/// \pre c1 ≠ c2, t not parallel to c2 − c1, finger ∈ {1, 2}
/// \throws InvalidInput when c1 = c2, t is (nearly) parallel to the grasp axis or finger is not 1 or 2
[[nodiscard]] RigidTransform fingertip_frame(const Grasp& grasp, int finger);

}  // namespace tipforge
