// The pull test on planned grasps: pads as placed, and the plan.json blocks.

#include "tipforge/plan/plan_stability.hpp"

#include "tipforge/core/errors.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>

namespace tipforge {
namespace {

using json = nlohmann::ordered_json;

double rounded(double v, int digits = 4) {
  const double scale = std::pow(10.0, digits);
  return std::round(v * scale) / scale;
}

PlacedPad placed(const PlanTip& tip, const PlannedFinger& finger) {
  if (tip.count_x < 2 || tip.count_y < 2) {
    throw InvalidInput("stability: tip '" + tip.name + "' has no τ grid (expected a tip built by plan_tip_*)");
  }
  return placed_pad_from_grid(finger.frame, tip.count_x, tip.count_y, tip.pad.width_mm, tip.pad.length_mm, tip.heights,
                              finger.pad_offset_mm);
}

}  // namespace

StabilityGrasp stability_grasp(const GraspPlan& plan, const PlanTip& tip1, const PlanTip& tip2) {
  StabilityGrasp g;
  g.pads[0] = placed(tip1, plan.fingers[0]);
  g.pads[1] = placed(tip2, plan.fingers[1]);
  const RigidTransform& f1 = plan.fingers[0].frame;
  const RigidTransform& f2 = plan.fingers[1].frame;
  const Eigen::Vector3d r1 = f1.apply(Eigen::Vector3d(0, 0, plan.fingers[0].pad_offset_mm));
  const Eigen::Vector3d r2 = f2.apply(Eigen::Vector3d(0, 0, plan.fingers[1].pad_offset_mm));
  g.gripper_pose.rotation.col(1) = f1.rotation.col(2);
  g.gripper_pose.rotation.col(2) = f1.rotation.col(1);
  g.gripper_pose.rotation.col(0) = f1.rotation.col(2).cross(f1.rotation.col(1));
  g.gripper_pose.translation = 0.5 * (r1 + r2);
  return g;
}

PlanStability plan_stability(const StabilityObject& object, const GraspPlan& plan, const PlanTip& tip1,
                             const PlanTip& tip2, const StabilityOptions& options,
                             const RobustnessOptions& robustness) {
  PlanStability out;
  if (!plan.feasible) return out;
  const auto start = std::chrono::steady_clock::now();
  const StabilityGrasp grasp = stability_grasp(plan, tip1, tip2);
  out.stability = grasp_stability(object, grasp, options);
  out.computed = true;
  if (robustness.samples > 0) {
    out.robustness = grasp_robustness(object, grasp, options, robustness);
    out.with_robustness = true;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::string stability_json(const StabilityResult& r) {
  json pull = json::object();
  json unbounded = json::array();
  json infeasible = json::array();
  for (std::size_t k = 0; k < 6; ++k) {
    const char* name = pull_direction_name(static_cast<PullDirection>(k));
    pull[name] = rounded(r.pull_n[k]);
    if (r.unbounded[k]) unbounded.push_back(name);
    if (r.infeasible[k]) infeasible.push_back(name);
  }
  const json block{{"model",
                    {{"friction", r.model.friction},
                     {"grip_force_n", r.model.grip_force_n},
                     {"compliance_mm", r.model.compliance_mm},
                     {"cap_n", r.model.pull_cap_n},
                     {"cone_edges", r.model.cone_edges}}},
                   {"pull_n", pull},
                   {"unbounded", unbounded},
                   {"infeasible", infeasible},
                   {"min_n", rounded(r.min_n)},
                   {"min_all_n", rounded(r.min_all_n)},
                   {"contacts", json::array({r.contacts[0], r.contacts[1]})}};
  return block.dump();
}

std::string robustness_json(const RobustnessResult& r) {
  json samples = json::array();
  for (const double v : r.min_n) samples.push_back(rounded(v, 3));
  const json block{{"samples", r.samples},
                   {"sigma_mm", r.sigma_mm},
                   {"sigma_deg", r.sigma_deg},
                   {"threshold_n", r.threshold_n},
                   {"hold_fraction", rounded(r.hold_fraction)},
                   {"mean_min_n", rounded(r.mean_min_n)},
                   {"p10_min_n", rounded(r.p10_min_n)},
                   {"min_n", samples}};
  return block.dump();
}

}  // namespace tipforge
