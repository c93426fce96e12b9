// The gripper templates on the maker's meshes and on YCB objects (../shared/data; skipped when
// absent): our flat tip on each maker's finger mesh (no intersection, the stated clearance, the
// opening range), a tip that collides is found, and the planner with the Franka hand and the
// Robotiq 2F-85 finds collision-free grasps within eq. 11 on the YCB objects.

#include "tipforge/plan/mount_check.hpp"
#include "plan_test_support.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tipforge {
namespace {

MountTemplate mount(const std::string& name) {
  return load_mount_template(testing::source_dir() / "templates" / "mounts" / (name + ".yaml"));
}

GripperModel gripper(const std::string& name) {
  return load_gripper_model(testing::source_dir() / "templates" / "grippers" / (name + ".yaml"));
}

struct FitCase {
  const char* name;
  const char* finger;  ///< under ../shared/data, metres
};

class MountFit : public ::testing::TestWithParam<FitCase> {};

TEST_P(MountFit, FlatTipClearsTheMakersFingerWithTheStatedClearance) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const FitCase c = GetParam();
  const TriangleMesh finger = load_mesh(data / c.finger, 1000.0).mesh;
  const MountTemplate m = mount(c.name);
  const GripperModel g = gripper(c.name);
  const MountCheckResult r = check_mount_fit(m, g, {}, finger);
  EXPECT_FALSE(r.collides()) << c.name << ": overlap " << r.overlap_mm << " mm";
  EXPECT_TRUE(r.clearance_kept) << c.name << ": clearance " << r.clearance_mm << " mm, overlap " << r.overlap_mm
                                << " mm, stated " << r.stated_clearance_mm;
  EXPECT_GT(r.kept_triangles, 0U) << c.name << ": nothing of the finger mesh was checked";
  if (m.fit.clearance_mm >= 0) {
    EXPECT_FALSE(r.intersects) << c.name;
    EXPECT_GE(r.clearance_mm, m.fit.clearance_mm - 0.01);
  } else {
    EXPECT_LE(r.overlap_mm, -m.fit.clearance_mm + 0.01) << c.name;
  }
  // Our flat pads keep the stock opening range (the pads' faces where the stock pads grasp).
  EXPECT_NEAR(r.range.max_mm - r.range.min_mm, 2 * (g.travel_max_mm - g.travel_min_mm), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Grippers, MountFit,
                         ::testing::Values(FitCase{"baxter_electric", "baxter/standard_narrow.STL"},
                                           FitCase{"robotiq_2f85", "robotiq_2f85/left_finger_tip.stl"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(MountFitCheck, ATipPushedIntoTheFingerCollides) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const TriangleMesh finger = load_mesh(data / "robotiq_2f85" / "left_finger_tip.stl", 1000.0).mesh;
  MountTemplate m = mount("robotiq_2f85");
  // The same plate 0.5 mm deeper into the link: it cuts into the link's front face.
  m.block.base_centre_mm.y() -= 0.5;
  m.fingertip_to_tip.translation.y() -= 0.5;
  m.block.holes.clear();
  const MountCheckResult r = check_mount_fit(m, gripper("robotiq_2f85"), {}, finger);
  EXPECT_TRUE(r.intersects);
  EXPECT_FALSE(r.clearance_kept);
}

// Baxter's slot is a press fit for TPU (slot.clearance_mm 0): the overlap mount-check measures is
// the rail's protrusion from the template's envelope (0.057 mm, docs/mounts.md) less the slot's
// clearance, so it grows one to one as the slot narrows, and a slot narrower than the stated press
// fit allows collides.
TEST(MountFitCheck, BaxterPressFitOverlapFollowsTheSlotClearance) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const TriangleMesh finger = load_mesh(data / "baxter" / "standard_narrow.STL", 1000.0).mesh;
  const auto check = [&](double slot_clearance) {
    MountTemplate m = mount("baxter_electric");
    apply_mount_overrides(m, {{"slot.clearance_mm", std::to_string(slot_clearance)}});
    return check_mount_fit(m, gripper("baxter_electric"), {}, finger);
  };
  const MountCheckResult rigid = check(0.2);
  EXPECT_FALSE(rigid.intersects);
  EXPECT_DOUBLE_EQ(rigid.overlap_mm, 0.0);
  EXPECT_GT(rigid.clearance_mm, 0.1);
  const MountCheckResult tpu = check(0.0);
  const MountCheckResult tight = check(-0.2);
  ASSERT_TRUE(tpu.intersects);
  ASSERT_TRUE(tight.intersects);
  EXPECT_GT(tpu.overlap_mm, 0.0);
  EXPECT_NEAR(tight.overlap_mm - tpu.overlap_mm, 0.2, 0.02);
  EXPECT_TRUE(tpu.clearance_kept);
  EXPECT_FALSE(tpu.collides());
  EXPECT_FALSE(tight.clearance_kept);
  EXPECT_TRUE(tight.collides());
}

TEST(MountFitCheck, TheFrankaFingerIsReplacedWhole) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const TriangleMesh finger = load_mesh(data / "franka_hand" / "finger.dae", 1000.0).mesh;
  const MountCheckResult r = check_mount_fit(mount("franka_hand"), gripper("franka_hand"), {}, finger);
  // Nothing of the stock finger stays, so nothing is measured; the stock pad-to-pad range stays.
  EXPECT_EQ(r.kept_triangles, 0U);
  EXPECT_FALSE(r.intersects);
  EXPECT_NEAR(r.range.min_mm, 0.0, 1e-9);
  EXPECT_NEAR(r.range.max_mm, 2 * (40.0 - 0.02), 1e-9);  // the xacro's rubber faces overlap by 0.02 mm each
}

const char* const kObjects[] = {"YcbBanana", "YcbGelatinBox", "YcbMustardBottle", "YcbPowerDrill", "YcbTomatoSoupCan"};

class GripperOnYcb : public ::testing::TestWithParam<const char*> {};

TEST_P(GripperOnYcb, FlatTipsPlanWithinTheGrippersRangeWithoutCollisions) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const std::string name = GetParam();
  const GripperSetup setup{gripper(name), {}};
  const MountTemplate m = mount(name);
  const PlanTip flat = flat_plan_tip(PadSize{m.pad.width_mm, m.pad.length_mm}, 10.0, m);
  PlanOptions options = plan_testing::fast_options(8, 4);
  int found = 0;
  std::string reasons;
  for (const char* object_name : kObjects) {
    const PlanObject object(load_mesh(data / "objects" / (std::string(object_name) + ".obj"), 1000.0).mesh,
                            object_name);
    const GraspPlan plan = plan_grasp(object, flat, flat, &setup, options);
    if (!plan.feasible) {
      reasons += std::string("\n  ") + object_name + ": " + plan.reason;
      continue;
    }
    ++found;
    EXPECT_GE(plan.pad_opening_mm, plan.range.min_mm - 1e-9) << object_name;
    EXPECT_LE(plan.pad_opening_mm, plan.range.max_mm + 1e-9) << object_name;
    EXPECT_TRUE(plan.collision.checked);
    EXPECT_FALSE(plan.collision.collides) << object_name;
    EXPECT_GE(plan.finger_travel_mm, setup.model.travel_min_mm - 1e-9) << object_name;
    EXPECT_LE(plan.finger_travel_mm, setup.model.travel_max_mm + 1e-9) << object_name;
    // The pads sit at the height the model gives for that travel (the 2F-85's pads move along the
    // finger with the opening): finger 1's contact reference lands on its contact, up to half the
    // pads' lateral misalignment (the 2F-85's pad centre is 0.8 mm off the link's mid-plane).
    const RigidTransform f1 = tip_frame_in_gripper(setup.model, {}, 1, plan.finger_travel_mm) * flat.fingertip_to_tip;
    const Eigen::Vector3d c1 = plan.gripper_pose.apply(f1.translation);
    EXPECT_LT(
        (c1 - (plan.grasp.c1 + plan.fingers[0].pad_offset_mm * (plan.grasp.c2 - plan.grasp.c1).normalized())).norm(),
        0.5 * std::abs(plan.range.misalignment_mm) + 1e-6)
        << object_name;
  }
  // Each gripper's stock-size flat pads hold every YCB object the Baxter ones do (all fit inside
  // an 80 mm opening somewhere).
  EXPECT_GE(found, 4) << name << reasons;
}

INSTANTIATE_TEST_SUITE_P(Grippers, GripperOnYcb, ::testing::Values("franka_hand", "robotiq_2f85"));

}  // namespace
}  // namespace tipforge
