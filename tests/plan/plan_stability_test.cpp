// The pull test on planned grasps: the adapter places the pads as the planner does (pad offset
// included), and on the bundled design with the YCB objects of ../shared/data (metres) every pull
// lies in [0, cap]; the designed-against-flat table is printed for the record (docs/stability.md).

#include "tipforge/plan/plan_stability.hpp"
#include "plan_test_support.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace tipforge {
namespace {

using plan_testing::baxter_gripper;
using plan_testing::bundled_tip;

void expect_sane(const StabilityResult& r, const std::string& what) {
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_GE(r.pull_n[k], 0) << what << " " << k;
    EXPECT_LE(r.pull_n[k], r.model.pull_cap_n) << what << " " << k;
    if (r.unbounded[k]) {
      EXPECT_DOUBLE_EQ(r.pull_n[k], r.model.pull_cap_n) << what;
    }
  }
  EXPECT_LE(r.min_all_n, r.min_n + 1e-12) << what;
}

TEST(PlanStability, FlatTipsOnABoxFaceHoldTwiceMuF) {
  // The flat tips through the centre of two opposite faces of a 50 mm cube, as the planner
  // evaluates that grasp (pads placed with its pad offset).
  const PlanObject object(make_box(50, 50, 50, 2.0), "box");
  const PlanTip flat = bundled_tip("flat");
  const GripperSetup gripper = baxter_gripper(3);
  Grasp grasp;
  grasp.c1 = Eigen::Vector3d(-25, 0, 0);
  grasp.c2 = Eigen::Vector3d(25, 0, 0);
  grasp.t = Eigen::Vector3d::UnitZ();
  const GraspPlan plan = evaluate_grasp(object, flat, flat, grasp, &gripper, plan_testing::fast_options());
  ASSERT_TRUE(plan.feasible) << plan.reason;
  const StabilityGrasp g = stability_grasp(plan, flat, flat);
  EXPECT_EQ(g.pads[0].points.size(), flat.sample_count());
  // The pads' references: c_i + δ_i·Z^F, and the pivot between them.
  const Eigen::Vector3d r1 = plan.fingers[0].frame.apply(Eigen::Vector3d(0, 0, plan.fingers[0].pad_offset_mm));
  const Eigen::Vector3d r2 = plan.fingers[1].frame.apply(Eigen::Vector3d(0, 0, plan.fingers[1].pad_offset_mm));
  EXPECT_NEAR((g.gripper_pose.translation - 0.5 * (r1 + r2)).norm(), 0, 1e-9);
  EXPECT_NEAR(g.gripper_pose.rotation.determinant(), 1, 1e-9);
  const StabilityObject solid(object.mesh());
  StabilityOptions o;
  o.pull_cap_n = 1000;
  RobustnessOptions ro;
  ro.samples = 4;
  const PlanStability s = plan_stability(solid, plan, flat, flat, o, ro);
  ASSERT_TRUE(s.computed);
  EXPECT_NEAR(s.stability.min_all_n, 2 * o.friction * o.grip_force_n, 0.02 * 2 * o.friction * o.grip_force_n);
  EXPECT_EQ(s.robustness.min_n.size(), 4U);
  // The JSON blocks carry the names.
  const nlohmann::json j = nlohmann::json::parse(stability_json(s.stability));
  for (const char* key : {"model", "pull_n", "unbounded", "min_n", "min_all_n", "contacts"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"friction", "grip_force_n", "compliance_mm", "cap_n"})
    EXPECT_TRUE(j["model"].contains(key)) << key;
  for (const char* key : {"+x", "-x", "+y", "-y", "+z", "-z"}) EXPECT_TRUE(j["pull_n"].contains(key)) << key;
  const nlohmann::json r = nlohmann::json::parse(robustness_json(s.robustness));
  for (const char* key :
       {"samples", "sigma_mm", "sigma_deg", "threshold_n", "hold_fraction", "mean_min_n", "p10_min_n"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
}

TEST(PlanStability, BundledDesignAgainstFlatOnTheYcbObjects) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const char* const objects[] = {"YcbBanana", "YcbGelatinBox", "YcbMustardBottle", "YcbPowerDrill", "YcbTomatoSoupCan"};
  const std::vector<std::pair<std::string, std::string>> pairs = {{"I", "I"}, {"I", "II"}, {"II", "III"}};
  const PlanTip flat = bundled_tip("flat");
  const GripperSetup gripper = baxter_gripper();
  PlanOptions options = plan_testing::fast_options(8, 3);
  RobustnessOptions ro;
  ro.samples = 8;
  int compared = 0;
  int designed_wins = 0;
  for (const char* name : objects) {
    const PlanObject object(load_mesh(data / "objects" / (std::string(name) + ".obj"), 1000.0).mesh, name);
    const StabilityObject solid(object.mesh());
    const GraspPlan flat_plan = plan_grasp(object, flat, flat, &gripper, options);
    const PlanStability f = plan_stability(solid, flat_plan, flat, flat, {}, ro);
    if (f.computed) expect_sane(f.stability, std::string(name) + " flat");
    for (const auto& [a_name, b_name] : pairs) {
      const PlanTip a = bundled_tip(a_name);
      const PlanTip b = bundled_tip(b_name);
      const GraspPlan plan = plan_grasp(object, a, b, &gripper, options);
      const PlanStability s = plan_stability(solid, plan, a, b, {}, ro);
      if (!s.computed) continue;
      expect_sane(s.stability, std::string(name) + " " + a_name + "," + b_name);
      EXPECT_GE(s.robustness.hold_fraction, 0);
      EXPECT_LE(s.robustness.hold_fraction, 1);
      std::printf(
          "[ info ] %-17s %-3s,%-3s min_n %6.2f min_all_n %6.2f hold %.2f | flat min_n %6.2f min_all_n %6.2f "
          "hold %.2f\n",
          name, a_name.c_str(), b_name.c_str(), s.stability.min_n, s.stability.min_all_n, s.robustness.hold_fraction,
          f.stability.min_n, f.stability.min_all_n, f.robustness.hold_fraction);
      if (f.computed) {
        ++compared;
        if (s.stability.min_n >= f.stability.min_n) ++designed_wins;
      }
    }
  }
  std::printf("[ info ] designed holds at least as much as flat in %d of %d (object, pair) cases\n", designed_wins,
              compared);
  EXPECT_GT(compared, 0);
}

}  // namespace
}  // namespace tipforge
