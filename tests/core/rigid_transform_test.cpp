#include "tipforge/core/rigid_transform.hpp"

#include "expect_error.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

namespace tipforge {
namespace {

TEST(RigidTransform, FrameFromZAndYIsRightHandedOrthonormal) {
  const RigidTransform f = frame_from_z_and_y({1, 2, 3}, {0, 0, 2}, {0.3, 1, 0.5});
  EXPECT_NEAR((f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.rotation.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(f.rotation.col(2).z(), 1.0, 1e-12);
  EXPECT_NEAR(f.rotation.col(1).z(), 0.0, 1e-12);
  const Eigen::Vector3d p(4, -1, 7);
  EXPECT_NEAR((f.apply(f.apply_inverse(p)) - p).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((f.inverse() * f).matrix() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-12);
}

TEST(RigidTransform, ParallelHintIsRejected) {
  EXPECT_THROW_NAMING((void)frame_from_z_and_y({0, 0, 0}, {0, 0, 1}, {0, 0, 3}), InvalidInput,
                      "frame: the finger pointing direction t is parallel");
  EXPECT_THROW_NAMING((void)frame_from_z_and_y({0, 0, 0}, {0, 0, 0}, {0, 1, 0}), InvalidInput,
                      "frame: the Z direction is zero");
}

}  // namespace
}  // namespace tipforge
