// The hierarchical planner (Algorithm 2) on analytic shapes: antipodal axes on a sphere, a matched
// cap tip, edge tips on a box, eq. 11 for every reported grasp, thread-count independence.

#include "expect_error.hpp"
#include "plan_test_support.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tipforge {
namespace {

using plan_testing::baxter_gripper;
using plan_testing::baxter_mount;
using plan_testing::fast_options;
using plan_testing::fit_tip;

/// Eq. 11 and the basic geometry of a feasible plan.
void expect_valid(const GraspPlan& plan, const PlanOptions& options) {
  ASSERT_TRUE(plan.feasible) << plan.reason;
  EXPECT_GE(plan.width_mm, plan.range.min_mm - 1e-9);
  EXPECT_LE(plan.width_mm, plan.range.max_mm + 1e-9);
  EXPECT_LE(plan.antipodal, options.antipodal_tolerance + 1e-12);
  EXPECT_NEAR((plan.grasp.n1 + plan.grasp.n2).norm(), plan.antipodal, 1e-12);
  EXPECT_NEAR(plan.grasp.t.dot(plan.grasp.c2 - plan.grasp.c1), 0.0, 1e-6);
  EXPECT_NEAR(plan.cost_mm2, plan.fingers[0].gamma_mm2 + plan.fingers[1].gamma_mm2, 1e-9);
  for (const PlannedFinger& f : plan.fingers) {
    EXPECT_GT(f.area_points, 0U);
    EXPECT_GE(f.contact_fraction, 0.0);
    EXPECT_LE(f.contact_fraction, 1.0);
    EXPECT_GE(f.penetration_mm, 0.0);
  }
}

PlanOptions ranged(PlanOptions o, double lo, double hi) {
  o.min_opening_mm = lo;
  o.max_opening_mm = hi;
  return o;
}

TEST(Planner, SphereFlatTipsFindAnAntipodalAxisThroughTheCentre) {
  const PlanObject sphere(make_sphere(20.0), "sphere");
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const PlanOptions options = ranged(fast_options(), 10, 60);
  const GraspPlan plan = plan_grasp(sphere, flat, flat, nullptr, options);
  expect_valid(plan, options);
  // The axis passes (nearly) through the centre: c1, c2 antipodal on the sphere.
  const Eigen::Vector3d axis = (plan.grasp.c2 - plan.grasp.c1).normalized();
  EXPECT_LT(plan.grasp.c1.cross(axis).norm(), 2.5);  // the sphere's centre is (nearly) on the grasp axis
  EXPECT_NEAR(plan.width_mm, 40.0, 0.6);
  EXPECT_LT(plan.antipodal, 0.15);
  EXPECT_GT(-plan.grasp.c1.normalized().dot(plan.grasp.c2.normalized()), std::cos(10.0 * 3.14159265 / 180));
  ASSERT_EQ(plan.diagnostics.levels.size(), 3U);
  for (const SearchLevel& level : plan.diagnostics.levels) EXPECT_FALSE(level.lines.empty());
}

TEST(Planner, TipFittedToASphericalCapMatchesTheSphere) {
  const TriangleMesh mesh = make_sphere(20.0);
  const Grasp training{{-20, 0, 0}, {20, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, "curved", false};
  const PlanTip cap = plan_tip_from_patch("cap", fit_tip(mesh, {training}), 10.0, baxter_mount());
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const PlanObject sphere(mesh, "sphere");
  const PlanOptions options = ranged(fast_options(), 10, 60);
  const GraspPlan plan = plan_grasp(sphere, cap, cap, nullptr, options);
  expect_valid(plan, options);
  const GraspPlan baseline = plan_grasp(sphere, flat, flat, nullptr, options);
  expect_valid(baseline, options);
  for (int f = 0; f < 2; ++f) {
    EXPECT_LT(plan.fingers[f].residual_rms_mm, 0.15) << "finger " << f + 1;
    EXPECT_LT(plan.fingers[f].residual_rms_mm, 0.2 * baseline.fingers[f].residual_rms_mm);
    EXPECT_GT(plan.fingers[f].contact_fraction, baseline.fingers[f].contact_fraction);
  }
  EXPECT_LT(plan.cost_mm2, 0.05);
}

TEST(Planner, EdgeTipsLandOnTheEdgesOfABox) {
  // A 30 x 30 x 60 box; the edge tip is fitted to the box's vertical edges seen along their bisector.
  const TriangleMesh mesh = make_box(30, 30, 60);
  const Eigen::Vector3d diagonal = Eigen::Vector3d(1, 1, 0).normalized();
  const Grasp edge_grasp{{-15, -15, 5}, {15, 15, 5}, -diagonal, diagonal, {0, 0, 1}, "edge", false};
  const PlanTip edge = plan_tip_from_patch("edge", fit_tip(mesh, {edge_grasp}), 10.0, baxter_mount());
  const PlanObject box(mesh, "box");
  PlanOptions options = ranged(fast_options(8, 2), 10, 80);
  const GraspPlan plan = plan_grasp(box, edge, edge, nullptr, options);
  expect_valid(plan, options);
  // Distance of a point to the nearest of the box's 12 edges.
  const auto edge_distance = [](const Eigen::Vector3d& p) {
    const Eigen::Vector3d half(15, 15, 30);
    double best = 1e9;
    for (int axis = 0; axis < 3; ++axis) {
      const int a = (axis + 1) % 3;
      const int b = (axis + 2) % 3;
      for (const double sa : {-1.0, 1.0}) {
        for (const double sb : {-1.0, 1.0}) {
          const double along = std::clamp(p[axis], -half[axis], half[axis]);
          Eigen::Vector3d q;
          q[axis] = along;
          q[a] = sa * half[a];
          q[b] = sb * half[b];
          best = std::min(best, (p - q).norm());
        }
      }
    }
    return best;
  };
  // Within a sixth of the pad width: each tip is placed at its own pad offset along the axis, so a
  // contact a little off the edge sees the same edge under the pad.
  EXPECT_LT(edge_distance(plan.grasp.c1), 2.5) << plan.grasp.c1.transpose();
  EXPECT_LT(edge_distance(plan.grasp.c2), 2.5) << plan.grasp.c2.transpose();
  // The flat baseline prefers the faces.
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const GraspPlan baseline = plan_grasp(box, flat, flat, nullptr, options);
  expect_valid(baseline, options);
  EXPECT_GT(edge_distance(baseline.grasp.c1), 3.0);
}

TEST(Planner, DeterministicWhateverTheThreadCount) {
  const TriangleMesh mesh = make_cylinder(18, 50);
  const PlanObject object(mesh, "cylinder");
  const Grasp g{{-18, 0, 0}, {18, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, "curved", false};
  const PlanTip a = plan_tip_from_patch("a", fit_tip(mesh, {g}), 10.0, baxter_mount());
  const PlanTip b = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const GripperSetup gripper = baxter_gripper(2);
  PlanOptions options = fast_options(6, 3);
  options.threads = 1;
  const GraspPlan one = plan_grasp(object, a, b, &gripper, options);
  options.threads = 2;
  const GraspPlan two = plan_grasp(object, a, b, &gripper, options);
  options.threads = 5;
  const GraspPlan five = plan_grasp(object, a, b, &gripper, options);
  expect_valid(one, options);
  for (const GraspPlan* other : {&two, &five}) {
    EXPECT_EQ(one.cost_mm2, other->cost_mm2);
    EXPECT_EQ(one.grasp.c1, other->grasp.c1);
    EXPECT_EQ(one.grasp.c2, other->grasp.c2);
    EXPECT_EQ(one.grasp.t, other->grasp.t);
    EXPECT_EQ(one.swapped, other->swapped);
    EXPECT_EQ(one.diagnostics.evaluations, other->diagnostics.evaluations);
    ASSERT_EQ(one.diagnostics.levels.size(), other->diagnostics.levels.size());
    for (std::size_t l = 0; l < one.diagnostics.levels.size(); ++l) {
      EXPECT_EQ(one.diagnostics.levels[l].pruned, other->diagnostics.levels[l].pruned);
      EXPECT_EQ(one.diagnostics.levels[l].lines.size(), other->diagnostics.levels[l].lines.size());
    }
  }
}

TEST(Planner, ObjectTooLargeOrTooSmallIsAResultWithAReason) {
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const PlanOptions options = ranged(fast_options(5, 1), 20, 50);
  const GraspPlan large = plan_grasp(PlanObject(make_sphere(40.0), "big"), flat, flat, nullptr, options);
  EXPECT_FALSE(large.feasible);
  EXPECT_NE(large.reason.find("too large"), std::string::npos) << large.reason;
  const GraspPlan small = plan_grasp(PlanObject(make_sphere(5.0, 64, 0.5), "small"), flat, flat, nullptr, options);
  EXPECT_FALSE(small.feasible);
  EXPECT_NE(small.reason.find("too small"), std::string::npos) << small.reason;
}

TEST(Planner, SwapPutsTheBetterTipOnTheBetterContact) {
  // A half-cylinder-like object: a cylinder on one side, so one contact is curved and one flat is
  // not available; with tips (flat, cap) vs (cap, flat) the cost must be the same (finger swap).
  const TriangleMesh mesh = make_cylinder(15, 50);
  const Grasp g{{-15, 0, 0}, {15, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, "curved", false};
  const PlanTip cap = plan_tip_from_patch("cap", fit_tip(mesh, {g}), 10.0, baxter_mount());
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const PlanObject object(mesh, "cylinder");
  const PlanOptions options = ranged(fast_options(6, 2), 10, 60);
  const GraspPlan ab = plan_grasp(object, cap, flat, nullptr, options);
  const GraspPlan ba = plan_grasp(object, flat, cap, nullptr, options);
  expect_valid(ab, options);
  expect_valid(ba, options);
  EXPECT_NEAR(ab.cost_mm2, ba.cost_mm2, 1e-9);
  EXPECT_EQ(ab.tips[0], "cap");
  EXPECT_EQ(ba.tips[0], "flat");
}

TEST(Planner, RejectsBadOptions) {
  const PlanObject sphere(make_sphere(10.0), "sphere");
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  PlanOptions options = ranged(fast_options(), 10, 60);
  options.levels = 0;
  EXPECT_THROW_NAMING((void)plan_grasp(sphere, flat, flat, nullptr, options), InvalidInput, "levels (L)", "got 0");
  options = ranged(fast_options(), 60, 10);
  EXPECT_THROW_NAMING((void)plan_grasp(sphere, flat, flat, nullptr, options), InvalidInput, "opening range",
                      "60 … 10 mm");
  EXPECT_THROW_NAMING((void)plan_grasp(sphere, flat, flat, nullptr, fast_options()), InvalidInput, "min_opening_mm",
                      "max_opening_mm");  // no range, no gripper
}

}  // namespace
}  // namespace tipforge
