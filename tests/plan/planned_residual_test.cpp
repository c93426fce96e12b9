// Planned residuals against training residuals (paper Fig. 11 against Fig. 7) with the bundled
// Baxter design, and the pad offset δ along Z^F that places each tip on its contact area
// (PadPlacement::pressed): used alike by the cost, the residuals, the penetration, the pad opening
// of eq. 11 and the gripper pose.
//
// Bounds come from measurements (docs/verification.md, "Figures"): tip I (the corner cradle,
// training RMS 0.52–0.89 mm) plans with 0.9–1.2 mm on the training shapes and 0.8–1.7 mm on the
// YCB objects; with S = 0 at the contact point (the paper's placement, PadPlacement::contact_point)
// it planned with 3.0–4.4 mm on the sphere and the YCB objects, its rims 5 mm inside the object.

#include "expect_error.hpp"
#include "plan_test_support.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace tipforge {
namespace {

using plan_testing::baxter_gripper;
using plan_testing::bundled_design;
using plan_testing::bundled_tip;

/// Largest training RMS residual of a tip's members (design.json).
double training_rms(const std::string& tip) {
  double worst = 0;
  for (const MemberResidual& r : find_tip(bundled_design().design, tip).residual) worst = std::max(worst, r.rms_mm);
  return worst;
}

PlanOptions training_range_options() {
  PlanOptions o;
  o.threads = 2;
  o.min_opening_mm = 10;  // the job's range (examples/baxter/job.yaml)
  o.max_opening_mm = 75;
  return o;
}

TEST(PlannedResidual, CornerTipOnASmoothObjectIsOfTheOrderOfItsTraining) {
  // The training sphere has no corner: the cradle can only sit on it with its rims touching.
  const PlanObject sphere(make_training_shape("sphere").mesh, "sphere");
  const PlanTip corner = bundled_tip("I");
  const double trained = training_rms("I");
  const PlanOptions options = training_range_options();
  const GraspPlan plan = plan_grasp(sphere, corner, corner, nullptr, options);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  for (const PlannedFinger& f : plan.fingers) {
    // Measured 1.15 mm placed, 0.8 mm shape (0.89 mm training); 3.0–3.2 mm at δ = 0.
    EXPECT_LT(f.residual_rms_mm, 2.0 * trained) << "finger " << f.finger << ", training " << trained;
    EXPECT_LT(f.shape_rms_mm, 1.5 * trained) << "finger " << f.finger;
    EXPECT_LE(f.shape_rms_mm, f.residual_rms_mm + 1e-12);
    // The cradle's floor lies 1.5 mm and its rims up to 5 mm above F's origin: it sits back.
    EXPECT_LT(f.pad_offset_mm, -1.5);
    // Touching, then pressed by pad_press_mm: no deeper.
    EXPECT_LE(f.penetration_mm, options.pad_press_mm + 0.1);
  }
  // The paper's placement (S = 0 at the contact) leaves the bias this test guards against.
  PlanOptions paper = options;
  paper.placement = PadPlacement::contact_point;
  const GraspPlan biased = plan_grasp(sphere, corner, corner, nullptr, paper);
  ASSERT_TRUE(biased.feasible) << biased.reason;
  for (const PlannedFinger& f : biased.fingers) {
    EXPECT_EQ(f.pad_offset_mm, 0.0);
    EXPECT_GT(f.residual_rms_mm, 2.0 * trained);
  }
}

TEST(PlannedResidual, CornerTipOnATrainingCornerShapeMatchesItsTraining) {
  const PlanObject prism(make_training_shape("hexagonal_prism").mesh, "hexagonal_prism");
  const PlanTip corner = bundled_tip("I");
  const double trained = training_rms("I");
  const PlanOptions options = training_range_options();
  // Planned: shape RMS within issue 13's 1.5× of training (measured 0.88 / 1.08 mm against 0.89).
  // The placed RMS (pressed offset) was 0.82 / 1.06 mm with the 2 mm surface fall-off; the rim
  // fall-off's ramp stands where the prism's faces are and touches first, so the pad sits back
  // (offset −4.53 mm): 1.18 / 1.45 mm (docs/design-notes.md, "The fall-off from the rim").
  const GraspPlan plan = plan_grasp(prism, corner, corner, nullptr, options);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  for (const PlannedFinger& f : plan.fingers) {
    EXPECT_LT(f.shape_rms_mm, 1.5 * trained) << "finger " << f.finger;
    EXPECT_LT(f.residual_rms_mm, 1.75 * trained) << "finger " << f.finger;
  }
  // At the training grasp itself (opposite corners at opposite ends) the shape residual is the
  // fit's (measured 0.45 / 0.54 mm against 0.52 / 0.55 mm in design.json).
  const Grasp training{{23.094, 0, 25}, {-23.094, 0, -25}, {1, 0, 0}, {-1, 0, 0}, {0, -1, 0}, "corner", false};
  PlanOptions wide = options;
  wide.max_opening_mm = 90;
  const GraspPlan at = evaluate_grasp(prism, corner, corner, training, nullptr, wide);
  for (const PlannedFinger& f : at.fingers) {
    EXPECT_LT(f.shape_rms_mm, 1.25 * trained) << "finger " << f.finger;
    EXPECT_LT(f.residual_rms_mm, 1.5 * trained) << "finger " << f.finger;
  }
}

TEST(PlannedResidual, CurvedTipPlansAtItsTrainingResidualWhenItsContactsAreAdmitted) {
  // Tip III was fitted to contacts 32° (sphere) and 26° (cone) off the surface normal,
  // |n1 + n2| ≈ 1.05, which eq. 11 with the default ε = 0.35 never admits: planned there, its
  // shape RMS is about 2× training (measured 1.9–2.0 mm on the sphere). With an ε that admits
  // such contacts the planner finds them and the tip fits as in training (measured 0.85 / 0.96 mm
  // shape against 0.69–0.96 mm).
  const PlanObject sphere(make_training_shape("sphere").mesh, "sphere");
  const PlanTip curved = bundled_tip("III");
  const double trained = training_rms("III");
  PlanOptions options = training_range_options();
  const GraspPlan antipodal = plan_grasp(sphere, curved, curved, nullptr, options);
  ASSERT_TRUE(antipodal.feasible) << antipodal.reason;
  options.antipodal_tolerance = 1.1;
  const GraspPlan admitted = plan_grasp(sphere, curved, curved, nullptr, options);
  ASSERT_TRUE(admitted.feasible) << admitted.reason;
  EXPECT_GT(admitted.antipodal, 0.35);  // an off-normal grasp, as in training
  for (std::size_t i = 0; i < admitted.fingers.size(); ++i) {
    const PlannedFinger& f = admitted.fingers[i];
    EXPECT_LT(f.shape_rms_mm, 1.3 * trained) << "finger " << f.finger << ", training " << trained;
    EXPECT_LT(f.shape_rms_mm, antipodal.fingers[i].shape_rms_mm) << "finger " << f.finger;
  }
}

TEST(PlannedResidual, PadOffsetsSetTheOpeningAndTheGripperPose) {
  const PlanObject cylinder(make_training_shape("cylinder").mesh, "cylinder");
  const PlanTip corner = bundled_tip("I");
  const PlanTip edge = bundled_tip("II");
  const GripperSetup gripper = baxter_gripper(2);
  PlanOptions options;
  options.threads = 2;
  const GraspPlan plan = plan_grasp(cylinder, corner, edge, &gripper, options);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  const double d1 = plan.fingers[0].pad_offset_mm;
  const double d2 = plan.fingers[1].pad_offset_mm;
  EXPECT_NEAR(plan.pad_opening_mm, plan.width_mm - d1 - d2, 1e-9);
  // Eq. 11 holds for the pads' opening, not merely the contacts' distance.
  EXPECT_GE(plan.pad_opening_mm, plan.range.min_mm - 1e-9);
  EXPECT_LE(plan.pad_opening_mm, plan.range.max_mm + 1e-9);
  // The gripper puts each tip's contact reference (its F origin) at c_i + δ_i·Z^F_i along the axis.
  const Eigen::Vector3d axis = (plan.grasp.c2 - plan.grasp.c1).normalized();
  std::array<Eigen::Vector3d, 2> refs;
  for (int finger = 1; finger <= 2; ++finger) {
    const PlanTip& tip = finger == 1 ? corner : edge;
    refs[static_cast<std::size_t>(finger - 1)] =
        (plan.gripper_pose * tip_frame_in_gripper(gripper.model, gripper.configuration, finger, plan.finger_travel_mm) *
         tip.fingertip_to_tip)
            .translation;
  }
  const Eigen::Vector3d want1 = plan.grasp.c1 + d1 * axis;
  const Eigen::Vector3d want2 = plan.grasp.c2 - d2 * axis;
  EXPECT_NEAR((refs[1] - refs[0]).dot(axis), plan.pad_opening_mm, 1e-6);
  EXPECT_NEAR((refs[0] - want1).dot(axis), 0.0, 1e-6);
  EXPECT_NEAR((refs[1] - want2).dot(axis), 0.0, 1e-6);
  // The reported fingertip frames are the contact frames; the tips' own frames sit δ along Z^F.
  EXPECT_NEAR((plan.fingers[0].frame.translation - plan.grasp.c1).norm(), 0.0, 1e-9);
}

TEST(PlannedResidual, RejectsABadPressDepth) {
  const PlanObject sphere(make_sphere(15.0), "sphere");
  const PlanTip flat = bundled_tip("flat");
  PlanOptions options = training_range_options();
  options.pad_press_mm = -0.1;
  EXPECT_THROW_NAMING((void)plan_grasp(sphere, flat, flat, nullptr, options), InvalidInput, "pad_press_mm", "got -0.1");
}

}  // namespace
}  // namespace tipforge
