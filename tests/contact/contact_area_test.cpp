#include "tipforge/contact/contact_area.hpp"

#include "contact_test_support.hpp"
#include "expect_error.hpp"
#include "tipforge/contact/difference.hpp"
#include "tipforge/contact/grasp.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/kd_tree.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

namespace tipforge {
namespace {

using testing::sampled_object;

Grasp make_grasp(const Eigen::Vector3d& c1, const Eigen::Vector3d& c2, const Eigen::Vector3d& t) {
  Grasp grasp;
  grasp.c1 = c1;
  grasp.c2 = c2;
  grasp.t = t;
  return grasp;
}

TEST(FingertipFrame, OrthonormalRightHandedAndAsDesigned) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d c1(30 * u(rng), 30 * u(rng), 30 * u(rng));
    const Eigen::Vector3d c2 = c1 + Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * (10 + 40 * std::abs(u(rng)));
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    const Grasp grasp = make_grasp(c1, c2, t);
    const Eigen::Vector3d axis = (c2 - c1).normalized();
    const RigidTransform f1 = fingertip_frame(grasp, 1);
    const RigidTransform f2 = fingertip_frame(grasp, 2);
    for (const RigidTransform* f : {&f1, &f2}) {
      EXPECT_NEAR((f->rotation.transpose() * f->rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(f->rotation.determinant(), 1.0, 1e-12);
      EXPECT_NEAR((f->rotation.col(1).cross(f->rotation.col(2)) - f->rotation.col(0)).norm(), 0.0, 1e-12);
      // Y^F is t made orthogonal to Z^F, pointing the same way as t.
      EXPECT_NEAR(f->rotation.col(1).dot(f->rotation.col(2)), 0.0, 1e-12);
      EXPECT_GT(f->rotation.col(1).dot(t), 0.0);
    }
    EXPECT_NEAR((f1.rotation.col(2) - axis).norm(), 0.0, 1e-12);                // Z^F1 toward c2
    EXPECT_NEAR((f2.rotation.col(2) + axis).norm(), 0.0, 1e-12);                // Z^F2 = −Z^F1
    EXPECT_NEAR((f1.rotation.col(1) - f2.rotation.col(1)).norm(), 0.0, 1e-12);  // same t
    EXPECT_NEAR((f1.translation - c1).norm(), 0.0, 1e-12);
    EXPECT_NEAR((f2.translation - c2).norm(), 0.0, 1e-12);
  }
}

TEST(FingertipFrame, BadGraspsAreRejected) {
  EXPECT_THROW_NAMING((void)fingertip_frame(make_grasp({0, 0, 0}, {0, 0, 0}, {0, 1, 0}), 1), InvalidInput,
                      "fingertip_frame", "c1 and c2 coincide");
  EXPECT_THROW_NAMING((void)fingertip_frame(make_grasp({0, 0, 0}, {0, 0, 5}, {0, 0, 1}), 1), InvalidInput,
                      "finger pointing direction t is parallel");
  EXPECT_THROW_NAMING((void)fingertip_frame(make_grasp({0, 0, 0}, {0, 0, 5}, {0, 1, 0}), 3), InvalidInput,
                      "fingertip_frame: finger must be 1 or 2, got 3");
}

TEST(ContactArea, FlatFaceLiesInThePadPlane) {
  const LoadedObject box = sampled_object("box", make_box(40, 30, 50));
  const Grasp grasp = make_grasp({-20, 0, 0}, {20, 0, 0}, {0, 0, 1});
  for (int finger : {1, 2}) {
    const ContactArea area = extract_contact_area(box.cloud, fingertip_frame(grasp, finger));
    // 15 × 20 mm of face at 4 points per mm².
    EXPECT_GT(area.size(), 900U);
    EXPECT_LT(area.size(), 1500U);
    ASSERT_EQ(area.normals.size(), area.size());
    for (std::size_t i = 0; i < area.size(); ++i) {
      const Eigen::Vector3d& p = area.points[i];
      EXPECT_NEAR(p.z(), 0.0, 1e-9);
      EXPECT_LE(std::abs(p.x()), 7.5);
      EXPECT_LE(std::abs(p.y()), 10.0);
      EXPECT_NEAR(area.normals[i].z(), -1.0, 1e-9);  // the face looks at the pad
    }
  }
}

TEST(ContactArea, ConvexEdgeRisesAwayFromTheEdge) {
  // Finger 1 on the edge x = −20, y = −15 of the box, finger 2 on the opposite edge; t along the
  // edges. The two faces rise with slopes 0.6/0.8 = 0.75 (x > 0) and 0.8/0.6 ≈ 1.33 (x < 0).
  const LoadedObject box = sampled_object("box", make_box(40, 30, 50));
  const Grasp grasp = make_grasp({-20, -15, 0}, {20, 15, 0}, {0, 0, 1});
  for (int finger : {1, 2}) {
    const ContactArea area = extract_contact_area(box.cloud, fingertip_frame(grasp, finger));
    ASSERT_GT(area.size(), 500U);
    double highest = 0.0;
    bool left = false;
    bool right = false;
    for (const Eigen::Vector3d& p : area.points) {
      EXPECT_GE(p.z(), -1e-9);
      EXPECT_GE(p.z(), 0.75 * std::abs(p.x()) - 1e-6);
      EXPECT_LE(p.z(), (4.0 / 3.0) * std::abs(p.x()) + 1e-6);
      highest = std::max(highest, p.z());
      left = left || p.x() < -2.0;
      right = right || p.x() > 2.0;
    }
    EXPECT_GT(highest, 4.0);  // rises to the cuboid's top h/2 = 5 mm
    EXPECT_TRUE(left && right);
  }
}

TEST(ContactArea, ThinPlateGivesOnlyTheFacingSide) {
  const LoadedObject plate = sampled_object("plate", make_box(40, 40, 2));
  const Grasp grasp = make_grasp({0, 0, 1}, {0, 0, -1}, {0, 1, 0});
  std::size_t far_side_in_box = 0;  // the far side is inside the cuboid (|z| ≤ 5): only the normal test removes it
  const RigidTransform frame = fingertip_frame(grasp, 1);
  for (const Eigen::Vector3d& p : plate.cloud.points) {
    const Eigen::Vector3d local = frame.apply_inverse(p);
    if (std::abs(local.x()) <= 7.5 && std::abs(local.y()) <= 10 && std::abs(local.z() - 2.0) < 1e-6) ++far_side_in_box;
  }
  EXPECT_GT(far_side_in_box, 900U);
  for (int finger : {1, 2}) {
    const ContactArea area = extract_contact_area(plate.cloud, fingertip_frame(grasp, finger));
    EXPECT_GT(area.size(), 900U);
    for (std::size_t i = 0; i < area.size(); ++i) {
      EXPECT_NEAR(area.points[i].z(), 0.0, 1e-9);
      EXPECT_LT(area.normals[i].z(), 0.0);
    }
  }
}

TEST(ContactArea, CuboidBoundsAreRespected) {
  const LoadedObject sphere = sampled_object("sphere", make_sphere(22), 0.5);
  const Grasp grasp = make_grasp({-22, 0, 0}, {22, 0, 0}, {0, 1, 1});
  PadBox pad;
  pad.width_mm = 10;
  pad.length_mm = 6;
  pad.depth_mm = 2;
  const ContactArea area = extract_contact_area(sphere.cloud, fingertip_frame(grasp, 1), pad);
  ASSERT_GT(area.size(), 50U);
  for (const Eigen::Vector3d& p : area.points) {
    EXPECT_LE(std::abs(p.x()), 5.0);
    EXPECT_LE(std::abs(p.y()), 3.0);
    EXPECT_LE(std::abs(p.z()), 1.0);
    EXPECT_GE(p.z(), -0.05);  // a convex surface lies above the pad
  }
}

TEST(ContactArea, BadInputIsRejected) {
  PointCloud cloud;
  cloud.points = {{0, 0, 0}};
  EXPECT_THROW_NAMING((void)extract_contact_area(cloud, RigidTransform{}), InvalidInput, "extract_contact_area",
                      "normals");
  cloud.normals = {{0, 0, -1}};
  PadBox pad;
  pad.depth_mm = 0;
  EXPECT_THROW_NAMING((void)extract_contact_area(cloud, RigidTransform{}, pad), InvalidInput,
                      "extract_contact_area: the pad box", "depth");
  EXPECT_EQ(extract_contact_area(cloud, RigidTransform{}).size(), 1U);
}

TEST(ContactArea, InvariantUnderARigidMotionOfObjectAndGrasp) {
  const LoadedObject cylinder = sampled_object("cylinder", make_cylinder(20, 50));
  const Grasp grasp = make_grasp({-14.1421356, -14.1421356, 25}, {14.1421356, 14.1421356, -25}, {1, -1, 0});
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d translation(120, -35, 8);
  PointCloud moved;
  for (std::size_t i = 0; i < cylinder.cloud.size(); ++i) {
    moved.points.push_back(rotation * cylinder.cloud.points[i] + translation);
    moved.normals.push_back(rotation * cylinder.cloud.normals[i]);
  }
  Grasp moved_grasp = grasp;
  moved_grasp.c1 = rotation * grasp.c1 + translation;
  moved_grasp.c2 = rotation * grasp.c2 + translation;
  moved_grasp.t = rotation * grasp.t;
  std::vector<ContactArea> original;
  std::vector<ContactArea> transformed;
  for (int finger : {1, 2}) {
    original.push_back(extract_contact_area(cylinder.cloud, fingertip_frame(grasp, finger)));
    transformed.push_back(extract_contact_area(moved, fingertip_frame(moved_grasp, finger)));
  }
  for (int a = 0; a < 2; ++a) {
    ASSERT_GT(original[a].size(), 300U);
    // Points exactly on the cuboid's boundary may flip; everything else matches point for point.
    EXPECT_NEAR(static_cast<double>(original[a].size()), static_cast<double>(transformed[a].size()), 3.0);
    const KdTree tree(transformed[a].points);
    for (const Eigen::Vector3d& p : original[a].points) EXPECT_LT(tree.nearest(p).squared_distance, 1e-16);
  }
  const Eigen::MatrixXd d0 = difference_matrix(original);
  const Eigen::MatrixXd d1 = difference_matrix(transformed);
  EXPECT_NEAR(d0(0, 1), d1(0, 1), 1e-3 * std::max(1.0, d0(0, 1)));
}

}  // namespace
}  // namespace tipforge
