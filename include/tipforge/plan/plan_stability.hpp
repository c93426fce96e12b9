#pragma once
/// \file
/// The pull test (docs/stability.md) on planned grasps: each finger's pad as the planner placed it
/// (the tip's τ grid at S + δ_i in the finger's fingertip frame), its stability and robustness, and
/// their plan.json blocks.

#include "tipforge/plan/plan_tip.hpp"
#include "tipforge/plan/planner.hpp"
#include "tipforge/stability/stability.hpp"

#include <string>

namespace tipforge {

/// The pull test's view of a plan (tip1 on finger 1 at c1): pads from the tips' τ grids (heights
/// as printed) moved out by the plan's pad offsets δ_i, in the fingers' fingertip frames; opening
/// directions −Z^F; perturbations turn about the midpoint of the pads' references (the gripper
/// frame's origin, docs/verification.md) with G's axes (y along Z^F1, z along the fingers).
/// \pre the plan's grasp is not degenerate (c1 ≠ c2)
/// \throws InvalidInput for a tip without a grid
[[nodiscard]] StabilityGrasp stability_grasp(const GraspPlan& plan, const PlanTip& tip1, const PlanTip& tip2);

/// Stability and robustness of one plan.
struct PlanStability {
  bool computed = false;  ///< the plan was feasible and the test ran
  StabilityResult stability;
  bool with_robustness = false;  ///< robustness samples were asked for (samples > 0)
  RobustnessResult robustness;
  double seconds = 0;  ///< wall time of both
};

/// The pull test (and, with robustness.samples > 0, the perturbed executions) of a feasible plan;
/// an infeasible plan gives computed = false.
/// \throws InvalidInput / SolverError as grasp_stability and grasp_robustness
[[nodiscard]] PlanStability plan_stability(const StabilityObject& object, const GraspPlan& plan, const PlanTip& tip1,
                                           const PlanTip& tip2, const StabilityOptions& options,
                                           const RobustnessOptions& robustness);

/// plan.json's `stability` block as JSON text: model {friction, grip_force_n, compliance_mm,
/// cap_n}, pull_n {"+x" … "-z"} (capped, N), unbounded (the caged directions' names), infeasible
/// (those without equilibrium), min_n (± X^F, ± Z^F), min_all_n, contacts [finger 1, finger 2].
[[nodiscard]] std::string stability_json(const StabilityResult& result);

/// plan.json's `robustness` block as JSON text: samples, sigma_mm, sigma_deg, threshold_n,
/// hold_fraction, mean_min_n, p10_min_n, min_n (per sample).
[[nodiscard]] std::string robustness_json(const RobustnessResult& result);

}  // namespace tipforge
