// Gripper models: the Baxter template (travel, slots, finger types, boxes), opening ranges with the
// tips' pad height, the loader's errors, and collision boxes (libccd) against meshes.

#include "expect_error.hpp"
#include "plan_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/plan/collision.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tipforge {
namespace {

using plan_testing::baxter_gripper;
using plan_testing::baxter_mount;

const std::filesystem::path& template_file() {
  static const std::filesystem::path file = testing::source_dir() / "templates" / "grippers" / "baxter_electric.yaml";
  return file;
}

TEST(Gripper, BaxterTemplateMatchesTheXacroFiles) {
  const GripperModel model = load_gripper_model(template_file());
  EXPECT_EQ(model.name, "baxter_electric");
  EXPECT_EQ(model.mount, "baxter_electric");
  EXPECT_DOUBLE_EQ(model.travel_min_mm, 0.0);
  EXPECT_DOUBLE_EQ(model.travel_max_mm, 20.833);
  EXPECT_DOUBLE_EQ(model.grip_force_n, 20.0);  // the xacro's finger joint effort limit
  EXPECT_EQ(model.slot_count, 4);
  EXPECT_DOUBLE_EQ(model.slot_step_mm, 9.5);
  EXPECT_EQ(model.default_slot, 2);
  EXPECT_EQ(model.default_fingers, "narrow");
  ASSERT_EQ(model.fingers.size(), 2U);
  EXPECT_EQ(finger_type(model, {0, "wide"}).name, "wide");
  // Slot s, travel q: the tip frames are 2·(6.25 + 9.5 (s − 1) + q) apart (narrow), the stroke 41.67 mm
  // and the slots 19 mm apart (shared/data/README.md).
  for (int slot = 1; slot <= 4; ++slot) {
    const RigidTransform t1 = tip_frame_in_gripper(model, {slot, "narrow"}, 1, 3.0);
    const RigidTransform t2 = tip_frame_in_gripper(model, {slot, "narrow"}, 2, 3.0);
    EXPECT_NEAR(t2.translation.y() - t1.translation.y(), 2 * (6.25 + 9.5 * (slot - 1) + 3.0), 1e-12);
    // Finger 2's tip frame is finger 1's turned half a turn about z: both look at the mid-plane.
    EXPECT_NEAR((t1.rotation.col(1) + t2.rotation.col(1)).norm(), 0.0, 1e-12);
    EXPECT_GT(t1.rotation.col(1).y(), 0.0);
  }
  EXPECT_NEAR(tip_frame_offset(model, {1, "wide"}, 0) - tip_frame_offset(model, {1, "narrow"}, 0), 44.03 - 6.25, 1e-12);
}

TEST(Gripper, OpeningRangeAccountsForThePadHeight) {
  const GripperSetup g = baxter_gripper(2);
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const OpeningRange range = opening_range(g.model, g.configuration, flat.fingertip_to_tip, flat.fingertip_to_tip);
  // Pads at y = 9.2 mm in each tip frame: 2·(6.25 + 9.5) − 2·9.2 = 13.1 … + 2·20.833.
  EXPECT_NEAR(range.min_mm, 13.1, 1e-9);
  EXPECT_NEAR(range.max_mm, 13.1 + 2 * 20.833, 1e-9);
  EXPECT_NEAR(range.misalignment_mm, 2 * 0.545, 1e-9);  // the rails sit 0.545 mm off the fingers' mid-plane
  EXPECT_NEAR(travel_for_opening(range, 30.0), (30.0 - 13.1) / 2, 1e-12);
  // A pad shifted outward by 2 mm closes the range by 2 mm; slot 1 closes to touching pads.
  PlanTip shifted = flat;
  shifted.fingertip_to_tip.translation.y() += 2.0;
  const OpeningRange closer = opening_range(g.model, g.configuration, shifted.fingertip_to_tip, flat.fingertip_to_tip);
  EXPECT_NEAR(closer.max_mm, range.max_mm - 2.0, 1e-9);
  const GripperSetup slot1 = baxter_gripper(1);
  const OpeningRange first =
      opening_range(slot1.model, slot1.configuration, flat.fingertip_to_tip, flat.fingertip_to_tip);
  EXPECT_EQ(first.min_mm, 0.0);
  EXPECT_LT(first.closed_opening_mm, 0.0);
}

TEST(Gripper, LoaderErrorsNameFileLineAndKey) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::string good = read_file(template_file());
  const auto expect_error = [&](const std::string& text, const std::string& words) {
    const std::filesystem::path file = dir / "g.yaml";
    write_text_file_atomically(file, text);
    EXPECT_THROW_NAMING((void)load_gripper_model(file), InvalidInput, file.string(), words);
  };
  std::string typo = good;
  typo.replace(typo.find("\nfinger_travel_mm") + 1, 16, "finger_travle_mm");
  expect_error(typo, "unknown key");
  expect_error(typo, "did you mean 'finger_travel_mm'");
  std::string bad_value = good;
  bad_value.replace(bad_value.find("step_mm: 9.5"), 12, "step_mm: abc");
  expect_error(bad_value, "slots.step_mm");
  std::string bad_force = good;
  bad_force.replace(bad_force.find("grip_force_n: 20"), 16, "grip_force_n: -3");
  expect_error(bad_force, "grip_force_n");
  std::string no_force = good;
  no_force.replace(no_force.find("grip_force_n: 20"), 16, "grip_force_n: x");
  expect_error(no_force, "grip_force_n");
  std::string bad_default = good;
  bad_default.replace(bad_default.find("default: 2"), 10, "default: 7");
  expect_error(bad_default, "slots.default");
  std::string bad_box = good;
  bad_box.replace(bad_box.find("size_mm: [10, 13.5, 75]"), 23, "size_mm: [10, -1, 75]");
  expect_error(bad_box, "size_mm");
  expect_error("tipforge_gripper: 2\nname: x\n", "version");
  expect_error("name: x\n", "tipforge_gripper");
  // Lines are reported: the typo is on the line of finger_travel_mm.
  const auto key = static_cast<std::ptrdiff_t>(good.find("\nfinger_travel_mm") + 1);
  const auto line = static_cast<std::size_t>(std::count(good.begin(), good.begin() + key, '\n')) + 1;
  expect_error(typo, ":" + std::to_string(line) + ":");
  const GripperModel model = load_gripper_model(template_file());
  EXPECT_THROW_NAMING((void)resolved_slot(model, {5, ""}), InvalidInput, "baxter_electric.yaml",
                      "slot 5 does not exist");
  EXPECT_THROW_NAMING((void)finger_type(model, {0, "medium"}), InvalidInput, "no finger type 'medium'");
}

TEST(Collision, BoxesAgainstAMesh) {
  const CollisionMesh mesh(make_box(20, 20, 20));
  OrientedBox box;
  box.half_extents_mm = Eigen::Vector3d(2, 2, 2);
  box.pose.translation = Eigen::Vector3d(0, 0, 12.5);  // 0.5 mm above the top face
  EXPECT_FALSE(mesh.test(box).intersects);
  box.pose.translation = Eigen::Vector3d(0, 0, 11.0);  // 1 mm into the top face
  const BoxCollision hit = mesh.test(box, true);
  EXPECT_TRUE(hit.intersects);
  EXPECT_NEAR(hit.depth_mm, 1.0, 0.05);
  // Turned 45° about x: the corner reaches 2·√2 below the centre.
  box.pose.rotation = Eigen::AngleAxisd(0.25 * 3.14159265358979, Eigen::Vector3d::UnitX()).toRotationMatrix();
  box.pose.translation = Eigen::Vector3d(0, 0, 10 + 2.9);
  EXPECT_FALSE(mesh.test(box).intersects);
  box.pose.translation = Eigen::Vector3d(0, 0, 10 + 2.7);
  EXPECT_TRUE(mesh.test(box).intersects);
  // A box deep inside meets no triangle (containment is the caller's test).
  box.pose = RigidTransform{};
  EXPECT_FALSE(mesh.test(box).intersects);
  box.half_extents_mm = Eigen::Vector3d(0, 1, 1);
  EXPECT_THROW_NAMING((void)mesh.test(box), InvalidInput, "collision: box", "positive extents");
}

TEST(Collision, GripperPiecesFollowThePose) {
  const GripperSetup g = baxter_gripper(2);
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const std::vector<OrientedBox> pieces = gripper_pieces(g, flat, flat, RigidTransform{}, 5.0);
  ASSERT_EQ(pieces.size(), 2U * 3U + 1U);  // per finger: tip body, finger, knuckle; then the base
  // Finger 1 sits on −y of G, finger 2 on +y; the tip bodies straddle the opening.
  const double offset = tip_frame_offset(g.model, g.configuration, 5.0);
  EXPECT_NEAR(pieces[0].pose.translation.y(), -offset + flat.body_box_tip.center().y(), 1e-9);
  EXPECT_NEAR(pieces[3].pose.translation.y(), offset - flat.body_box_tip.center().y(), 1e-9);
  EXPECT_NE(pieces[0].name.find("finger 1"), std::string::npos);
  EXPECT_NE(pieces.back().name.find("base"), std::string::npos);
}

TEST(Collision, PlannedGraspsAvoidTheGripper) {
  // A long bar: grasped across its middle, the knuckles and base must stay clear of it.
  const PlanObject bar(make_box(24, 24, 200, 2.0), "bar");
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const GripperSetup g = baxter_gripper(2);
  const GraspPlan plan = plan_grasp(bar, flat, flat, &g, plan_testing::fast_options(6, 2));
  ASSERT_TRUE(plan.feasible) << plan.reason;
  EXPECT_FALSE(plan.collision.collides);
  for (const OrientedBox& piece : gripper_pieces(g, flat, flat, plan.gripper_pose, plan.finger_travel_mm)) {
    EXPECT_FALSE(CollisionMesh(bar.mesh()).test(piece).intersects) << piece.name;
  }
  // Flat tips take the bar across two parallel faces.
  EXPECT_NEAR(plan.width_mm, 24.0, 0.5);
  // Fingers pointing along the bar put the knuckles into it: rejected.
  Grasp along;
  along.c1 = Eigen::Vector3d(-12, 0, 0);
  along.c2 = Eigen::Vector3d(12, 0, 0);
  along.t = Eigen::Vector3d(0, 0, 1);
  const GraspPlan bad = evaluate_grasp(bar, flat, flat, along, &g, plan_testing::fast_options());
  EXPECT_FALSE(bad.feasible);
  EXPECT_TRUE(bad.collision.collides);
  EXPECT_NE(bad.collision.piece.find("knuckle"), std::string::npos) << bad.collision.piece;
  EXPECT_GT(bad.collision.depth_mm, 0.0);
  // Across the bar it is fine.
  along.t = Eigen::Vector3d(0, 1, 0);
  const GraspPlan good = evaluate_grasp(bar, flat, flat, along, &g, plan_testing::fast_options());
  EXPECT_TRUE(good.feasible) << good.reason;
  EXPECT_NEAR(good.fingers[0].contact_fraction, 1.0, 1e-9);
  EXPECT_NEAR(good.fingers[0].penetration_mm, 0.0, 1e-9);
  EXPECT_NEAR(good.cost_mm2, 0.0, 1e-12);
}

}  // namespace
}  // namespace tipforge
