// The bundled Baxter design (examples/baxter/job.yaml) on the YCB objects of ../shared/data (metres):
// a feasible grasp for the paper's pairs (I,I), (I,II), (II,III) in a Baxter configuration whose
// opening range allows it, with eq. 11 (on the pads' opening) and the collision check holding, and
// planned residuals of the same order as the training residuals (paper Fig. 11 vs Fig. 7).

#include "plan_test_support.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace tipforge {
namespace {

using plan_testing::baxter_gripper;
using plan_testing::bundled_design;
using plan_testing::bundled_tip;

const char* const kObjects[] = {"YcbBanana", "YcbGelatinBox", "YcbMustardBottle", "YcbPowerDrill", "YcbTomatoSoupCan"};

/// Largest training RMS residual of a tip's members (design.json).
double training_rms(const std::string& tip) {
  double worst = 0;
  for (const MemberResidual& r : find_tip(bundled_design().design, tip).residual) worst = std::max(worst, r.rms_mm);
  return worst;
}

bool range_problem(const GraspPlan& plan) {
  return plan.reason.find("too large") != std::string::npos || plan.reason.find("too small") != std::string::npos;
}

class Ycb : public ::testing::TestWithParam<const char*> {};

TEST_P(Ycb, PaperPairsHaveAFeasibleGraspInSomeBaxterConfiguration) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const std::filesystem::path file = data / "objects" / (std::string(GetParam()) + ".obj");
  const PlanObject object(load_mesh(file, 1000.0).mesh, GetParam());
  PlanOptions options;
  options.iterations = 8;
  options.threads = 2;
  const std::vector<std::pair<std::string, std::string>> pairs = {{"I", "I"}, {"I", "II"}, {"II", "III"}};
  for (const auto& [a_name, b_name] : pairs) {
    const PlanTip a = bundled_tip(a_name);
    const PlanTip b = bundled_tip(b_name);
    bool allowed = false;
    bool found = false;
    std::string reasons;
    for (const char* fingers : {"narrow", "wide"}) {
      for (int slot = 1; slot <= 4 && !found; ++slot) {
        const GripperSetup gripper = baxter_gripper(slot, fingers);
        const GraspPlan plan = plan_grasp(object, a, b, &gripper, options);
        if (!plan.feasible) {
          if (!range_problem(plan)) allowed = true;
          reasons += "\n  slot " + std::to_string(slot) + " " + fingers + ": " + plan.reason;
          continue;
        }
        allowed = found = true;
        // Eq. 11 and the collision check hold for the reported grasp.
        EXPECT_GE(plan.pad_opening_mm, plan.range.min_mm - 1e-9);
        EXPECT_LE(plan.pad_opening_mm, plan.range.max_mm + 1e-9);
        EXPECT_LE(plan.antipodal, options.antipodal_tolerance + 1e-12);
        EXPECT_TRUE(plan.collision.checked);
        EXPECT_FALSE(plan.collision.collides);
        EXPECT_GE(plan.finger_travel_mm, gripper.model.travel_min_mm - 1e-9);
        EXPECT_LE(plan.finger_travel_mm, gripper.model.travel_max_mm + 1e-9);
        // Residuals of the same order as in training (docs/verification.md, "Figures"): measured
        // at most 2.2× the tip's largest training RMS for tips I and II (placed pad) and 1.9× for
        // their shape residual; tip I at S = 0 on the contact (the old placement) planned with
        // 3.8–5×. Tip III's training contacts were 26–32° off the surface normal, which eq. 11's
        // antipodal test never admits: measured 4.7× placed, 3.1× shape.
        for (const PlannedFinger& f : plan.fingers) {
          const double trained = training_rms(f.tip);
          const bool off_normal = f.tip == "III";
          const std::string what = std::string(GetParam()) + " " + a_name + "," + b_name + " tip " + f.tip +
                                   " (training RMS " + std::to_string(trained) + " mm)";
          EXPECT_LT(f.residual_rms_mm, (off_normal ? 6.0 : 3.0) * trained) << what;
          EXPECT_LT(f.shape_rms_mm, (off_normal ? 4.0 : 2.5) * trained) << what;
          // Touching, then pressed by pad_press_mm; where δ reaches its h/2 bound a rim may press
          // deeper (measured at most 2.7 mm; 4.4–6.7 mm with S = 0 at the contact).
          EXPECT_LE(f.penetration_mm, 3.5) << what;
          std::cout << "[ info ] " << what << ": slot " << slot << " " << fingers << ", planned RMS "
                    << f.residual_rms_mm << " mm, shape RMS " << f.shape_rms_mm << " mm, δ " << f.pad_offset_mm
                    << " mm\n";
        }
      }
    }
    if (!allowed) {
      std::cout << "[ info ] " << GetParam() << " (" << a_name << "," << b_name
                << "): no Baxter configuration's opening range fits the object" << reasons << "\n";
      continue;
    }
    EXPECT_TRUE(found) << GetParam() << " (" << a_name << "," << b_name << "): no feasible grasp" << reasons;
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, Ycb, ::testing::ValuesIn(kObjects));

}  // namespace
}  // namespace tipforge
