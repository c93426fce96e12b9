// The planner's entry points: plan_grasp (paper §V, Algorithm 2: centres, levels, narrowing,
// evaluation of the chosen grasp or the explanation of an infeasible result) and evaluate_grasp.
// The search engine is GraspSearch (grasp_search.cpp); the geometry of one grasp is grasp_context.cpp.

#include "tipforge/plan/planner.hpp"

#include "grasp_context.hpp"
#include "grasp_search.hpp"
#include "plan_support.hpp"
#include "tipforge/core/errors.hpp"

#include <string>

namespace tipforge {
namespace {

using plan_detail::Candidate;
using plan_detail::GraspContext;
using plan_detail::GraspSearch;

/// The answer of a finished search: the best collision-free grasp evaluated in full, else the least
/// colliding one (infeasible), else no grasp and the reason none was found.
GraspPlan answer(const GraspContext& ctx, const GraspSearch& search) {
  const Candidate* chosen = search.best_free();
  const Candidate* shown = chosen != nullptr ? chosen : search.least_colliding();
  if (shown == nullptr) {
    GraspPlan plan;
    plan.tips = {ctx.tip1->name, ctx.tip2->name};
    plan.range = ctx.range;
    plan.antipodal_tolerance = ctx.options->antipodal_tolerance;
    plan.feasible = false;
    plan.reason = plan_detail::explain_no_candidate(ctx, search.totals());
    return plan;
  }
  GraspPlan plan = plan_detail::evaluate(ctx, shown->grasp);
  plan.swapped = shown->swapped;
  plan.alpha_rad = shown->alpha;
  plan.beta_rad = shown->beta;
  plan.theta_rad = shown->theta;
  plan.centre_index = shown->centre_index;
  plan.level = shown->level;
  plan.grasp_centre = search.centres()[static_cast<std::size_t>(shown->centre_index)];
  if (chosen == nullptr) {
    plan.feasible = false;
    plan.reason = plan_detail::explain_all_colliding(search.totals(), search.centres().size(), *shown);
  }
  return plan;
}

/// What the search did, for the plan's diagnostics (timings but the total).
void record_search(GraspSearch& search, double search_seconds, PlanDiagnostics& diagnostics) {
  const plan_detail::SearchTotals& totals = search.totals();
  for (const plan_detail::Candidate* c : search.best_free(search.kept())) {
    diagnostics.ranked.push_back(
        RankedGrasp{c->grasp, c->cost, c->level, c->centre_index, c->alpha, c->beta, c->theta, c->swapped});
  }
  diagnostics.grasp_centres = search.centres();
  diagnostics.levels = search.take_levels();
  diagnostics.min_width_mm = totals.min_width;
  diagnostics.max_width_mm = totals.max_width;
  diagnostics.evaluations = totals.evaluations;
  diagnostics.collision_checks = totals.checks;
  diagnostics.collision_rejections = totals.rejections;
  diagnostics.timings.search_s = search_seconds;
  diagnostics.timings.collision_s += totals.collision_seconds;
}

}  // namespace

GraspPlan evaluate_grasp(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2, const Grasp& grasp,
                         const GripperSetup* gripper, const PlanOptions& options) {
  (void)fingertip_frame(grasp, 1);  // validates the grasp
  const GraspContext ctx = plan_detail::make_context(object, tip1, tip2, gripper, options);
  return plan_detail::evaluate(ctx, grasp);
}

GraspPlan plan_grasp(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2, const GripperSetup* gripper,
                     const PlanOptions& options) {
  const Stopwatch watch;
  const GraspContext ctx = plan_detail::make_context(object, tip1, tip2, gripper, options);
  GraspSearch search(ctx);
  search.run();
  const double search_seconds = watch.seconds();
  GraspPlan plan = answer(ctx, search);
  record_search(search, search_seconds, plan.diagnostics);
  plan.diagnostics.timings.total_s = watch.seconds();
  return plan;
}

}  // namespace tipforge
