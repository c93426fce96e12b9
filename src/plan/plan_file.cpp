// plan.json and summary.json: the writers and readers of the verification's output files.

#include "tipforge/plan/plan_file.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/plan/plan_stability.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace tipforge {
namespace {

using json = nlohmann::ordered_json;

constexpr const char* plan_schema = "tipforge.plan/1";
constexpr const char* summary_schema = "tipforge.plan-summary/1";

// ---------------------------------------------------------------------------------------------
// Writing

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

/// A finite number, or null (JSON has no infinity).
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json pose_json(const RigidTransform& pose) {
  json matrix = json::array();
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r) matrix.push_back(json::array({m(r, 0), m(r, 1), m(r, 2), m(r, 3)}));
  const Eigen::Quaterniond q(pose.rotation);
  return json{{"matrix", matrix},
              {"position_mm", vec(pose.translation)},
              {"quaternion_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

/// The pose as ROS's geometry_msgs/Pose names it: position {x, y, z} in metres, orientation
/// {x, y, z, w} (the same quaternion as quaternion_wxyz).
json ros_pose_json(const RigidTransform& pose) {
  const Eigen::Quaterniond q(pose.rotation);
  const Eigen::Vector3d p = pose.translation / 1000.0;
  return json{{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
              {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json gripper_pose_json(const RigidTransform& pose) {
  json j = pose_json(pose);
  j["ros"] = ros_pose_json(pose);
  return j;
}

/// v rounded to `digits` decimals (the search trace is large; 0.1 µm is plenty).
double rounded(double v, int digits) {
  const double f = std::pow(10.0, digits);
  return std::round(v * f) / f;
}

json rounded_vec(const Eigen::Vector3d& v) {
  return json::array({rounded(v.x(), 4), rounded(v.y(), 4), rounded(v.z(), 4)});
}

json level_json(const SearchLevel& level) {
  json points = json::array();
  for (const SearchedLine& line : level.lines) {
    if (!line.hit) continue;
    points.push_back(json{{"centre", line.centre_index},
                          {"alpha_rad", rounded(line.alpha_rad, 6)},
                          {"beta_rad", rounded(line.beta_rad, 6)},
                          {"reachable", line.reachable},
                          {"width_mm", rounded(line.width_mm, 4)},
                          {"antipodal", rounded(line.antipodal, 5)},
                          {"c1", rounded_vec(line.c1)},
                          {"c2", rounded_vec(line.c2)}});
  }
  return json{{"level", level.level},
              {"attempt", level.attempt},
              {"alpha_half_range_rad", level.alpha_half_range_rad},
              {"theta_half_range_rad", level.theta_half_range_rad},
              {"lines", level.lines.size()},
              {"candidates", level.candidates},
              {"pruned", level.pruned},
              {"collision_checks", level.collision_checks},
              {"collisions", level.collisions},
              {"outside_range", level.outside_range},
              {"best_cost_mm2", number(level.best_cost_mm2)},
              {"points", points}};
}

json search_json(const PlanDiagnostics& diagnostics) {
  json levels = json::array();
  for (const SearchLevel& level : diagnostics.levels) levels.push_back(level_json(level));
  json centres = json::array();
  for (const Eigen::Vector3d& c : diagnostics.grasp_centres) centres.push_back(vec(c));
  return json{{"centres", centres},
              {"evaluations", diagnostics.evaluations},
              {"min_width_mm", number(diagnostics.min_width_mm)},
              {"max_width_mm", number(diagnostics.max_width_mm)},
              {"levels", levels}};
}

json grasp_json(const GraspPlan& plan) {
  return json{{"c1", vec(plan.grasp.c1)},
              {"c2", vec(plan.grasp.c2)},
              {"n1", vec(plan.grasp.n1)},
              {"n2", vec(plan.grasp.n2)},
              {"t", vec(plan.grasp.t)},
              {"width_mm", plan.width_mm},
              {"pad_opening_mm", plan.pad_opening_mm},
              {"antipodal", plan.antipodal},
              {"alpha_rad", plan.alpha_rad},
              {"beta_rad", plan.beta_rad},
              {"theta_rad", plan.theta_rad},
              {"grasp_centre", vec(plan.grasp_centre)},
              {"level", plan.level},
              {"swapped", plan.swapped},
              {"finger_travel_mm", plan.finger_travel_mm},
              {"pad_misalignment_mm", plan.range.misalignment_mm},
              {"gripper_pose", gripper_pose_json(plan.gripper_pose)}};
}

json finger_json(const PlannedFinger& f) {
  return json{{"finger", f.finger},
              {"tip", f.tip},
              {"contact", vec(f.contact)},
              {"normal", vec(f.normal)},
              {"area_points", f.area_points},
              {"supported_area_points", f.supported_area_points},
              {"pad_offset_mm", f.pad_offset_mm},
              {"gamma_mm2", f.gamma_mm2},
              {"residual_rms_mm", f.residual_rms_mm},
              {"residual_max_mm", f.residual_max_mm},
              {"shape_rms_mm", f.shape_rms_mm},
              {"contact_fraction", f.contact_fraction},
              {"designed_contact_fraction", f.designed_contact_fraction},
              {"penetration_mm", f.penetration_mm},
              {"fingertip_frame", pose_json(f.frame)}};
}

/// The per-finger figures again, keyed finger1 / finger2 (with a mean or max), for readers that
/// want one figure without walking `fingers`.
void finger_summaries(const GraspPlan& plan, json& block) {
  json residual;
  json gamma;
  json fraction;
  json designed;
  json penetration;
  json points;
  json fingers = json::array();
  for (const PlannedFinger& f : plan.fingers) {
    fingers.push_back(finger_json(f));
    const std::string key = "finger" + std::to_string(f.finger);
    residual[key] = json{{"tip", f.tip},
                         {"rms_mm", f.residual_rms_mm},
                         {"max_mm", f.residual_max_mm},
                         {"shape_rms_mm", f.shape_rms_mm},
                         {"pad_offset_mm", f.pad_offset_mm}};
    gamma[key] = f.gamma_mm2;
    fraction[key] = f.contact_fraction;
    designed[key] = f.designed_contact_fraction;
    penetration[key] = f.penetration_mm;
    points[key] = f.area_points;
  }
  fraction["mean"] = 0.5 * (plan.fingers[0].contact_fraction + plan.fingers[1].contact_fraction);
  designed["mean"] = 0.5 * (plan.fingers[0].designed_contact_fraction + plan.fingers[1].designed_contact_fraction);
  penetration["max"] = std::max(plan.fingers[0].penetration_mm, plan.fingers[1].penetration_mm);
  block["residual"] = residual;
  block["gamma_mm2"] = gamma;
  block["contact_fraction"] = fraction;
  block["designed_contact_fraction"] = designed;
  block["penetration_mm"] = penetration;
  block["area_points"] = points;
  block["fingers"] = fingers;
}

bool has_grasp(const GraspPlan& plan) {
  return plan.fingers[0].area_points > 0 || plan.fingers[1].area_points > 0;
}

/// The block of one plan: the answer, its collision check, the search trace and the timings.
json block_json(const GraspPlan& plan) {
  json block;
  block["tips"] = json::array({plan.tips[0], plan.tips[1]});
  block["feasible"] = plan.feasible;
  block["reason"] = plan.reason;
  block["opening_range_mm"] = json::array({plan.range.min_mm, plan.range.max_mm});
  block["epsilon"] = json{{"value", plan.antipodal_tolerance}, {"source", plan.antipodal_tolerance_source}};
  if (has_grasp(plan)) {
    block["grasp"] = grasp_json(plan);
    block["cost_mm2"] = plan.cost_mm2;
    finger_summaries(plan, block);
  } else {
    block["grasp"] = nullptr;
    block["cost_mm2"] = nullptr;
  }
  const PlanDiagnostics& d = plan.diagnostics;
  block["collision"] = json{{"checked", plan.collision.checked}, {"collides", plan.collision.collides},
                            {"piece", plan.collision.piece},     {"depth_mm", plan.collision.depth_mm},
                            {"checks", d.collision_checks},      {"rejected", d.collision_rejections}};
  block["search"] = search_json(d);
  block["timings"] =
      json{{"search_s", d.timings.search_s}, {"collision_s", d.timings.collision_s}, {"total_s", d.timings.total_s}};
  return block;
}

json options_json(const PlanFile& file) {
  const PlanOptions& o = file.options;
  return json{{"levels", o.levels},
              {"iterations", o.iterations},
              {"kappa", o.kappa},
              {"antipodal_tolerance", o.antipodal_tolerance},
              {"centres", o.centre_count},
              {"centre_spread", o.centre_spread},
              {"normal_radius_mm", o.normal_radius_mm},
              {"min_area_fraction", o.min_area_fraction},
              {"ranked_candidates", o.ranked_candidates},
              {"placement", enum_name(o.placement)},
              {"pad_press_mm", number(o.pad_press_mm)},
              {"contact_tolerance_mm", o.contact_tolerance_mm},
              {"contact_grid_mm", o.contact_grid_mm},
              {"check_collisions", o.check_collisions},
              {"seed", o.seed},
              {"threads", o.threads},
              {"objective", enum_name(file.objective)},
              {"objective_candidates", file.objective_candidates},
              {"sampling_mm", file.sampling_mm},
              {"tau_resolution_mm", file.tau_resolution_mm}};
}

json tip_json(const PlanFileTip& tip) {
  return json{{"name", tip.name},
              {"source", tip.source},
              {"pad_mm", json::array({tip.pad.width_mm, tip.pad.length_mm, tip.depth_mm})},
              {"pad_shift_mm", tip.pad_shift_mm},
              {"height_range_mm", json::array({tip.min_height_mm, tip.max_height_mm})},
              {"contact_reference_in_tip_frame_mm", vec(tip.contact_reference_mm)},
              {"body_box_tip_frame_mm", json::array({vec(tip.body_box_tip_mm.min()), vec(tip.body_box_tip_mm.max())})}};
}

json object_json(const PlanFileObject& o) {
  return json{{"path", o.path},
              {"name", o.name},
              {"unit", o.unit},
              {"scale_to_mm", o.scale_to_mm},
              {"triangles", o.triangles},
              {"closed", o.closed},
              {"bbox_mm", json::array({vec(o.bbox_mm.min()), vec(o.bbox_mm.max())})},
              {"cloud_points", o.cloud_points}};
}

json gripper_json(const std::optional<PlanFileGripper>& g) {
  if (!g) return nullptr;
  return json{{"name", g->name}, {"file", g->file}, {"slot", g->slot}, {"fingers", g->fingers}};
}

/// The pull test's blocks (docs/stability.md) when it was asked for: null for a plan it could not
/// run on (infeasible), robustness null when off.
void add_stability(json& block, bool run, const std::optional<StabilityResult>& stability,
                   const std::optional<RobustnessResult>& robustness) {
  if (!run) return;
  block["stability"] = stability ? json::parse(stability_json(*stability)) : json(nullptr);
  block["robustness"] = robustness ? json::parse(robustness_json(*robustness)) : json(nullptr);
}

/// `block` with "pair" first and the plan's keys after it, then "ply" when there is one.
json pair_json(const PlanFilePair& pair) {
  json out;
  out["pair"] = pair.tips[0] + "," + pair.tips[1];
  const json body = block_json(pair.plan);
  for (auto it = body.begin(); it != body.end(); ++it) out[it.key()] = it.value();
  add_stability(out, pair.stability_run, pair.stability, pair.robustness);
  if (!pair.ply.empty()) out["ply"] = pair.ply;
  return out;
}

}  // namespace

PlanFileTip plan_file_tip(const PlanTip& tip) {
  PlanFileTip out;
  out.name = tip.name;
  out.source = tip.source;
  out.pad = tip.pad;
  out.depth_mm = tip.depth_mm;
  out.pad_shift_mm = tip.pad_shift_mm;
  out.min_height_mm = tip.min_height();
  out.max_height_mm = tip.max_height();
  out.contact_reference_mm = tip.fingertip_to_tip.translation;
  out.body_box_tip_mm = tip.body_box_tip;
  return out;
}

std::string plan_json_text(const PlanFile& file) {
  if (file.pairs.empty()) throw InvalidInput("plan.json: expected at least one pair to write");
  json doc;
  doc["schema"] = plan_schema;
  doc["tipforge_version"] = file.tipforge_version;
  doc["command"] = enum_name(file.command);
  doc["design"] = file.design;
  doc["job_hash"] = file.job_hash;
  json inputs = json::array();
  for (const InputRecord& input : file.inputs) {
    inputs.push_back(json{{"role", input.role}, {"path", input.path}, {"hash", input.hash}});
  }
  doc["inputs"] = inputs;
  doc["object"] = object_json(file.object);
  doc["gripper"] = gripper_json(file.gripper);
  doc["options"] = options_json(file);
  json tips = json::array();
  for (const PlanFileTip& tip : file.tips) tips.push_back(tip_json(tip));
  doc["tip_details"] = tips;
  // The first pair's block at the top level, its flat baseline under "flat", further pairs (with
  // the same baseline) under "other_pairs".
  const json first = pair_json(file.pairs.front());
  for (auto it = first.begin(); it != first.end(); ++it) doc[it.key()] = it.value();
  doc["flat"] = block_json(file.flat);
  add_stability(doc["flat"], file.stability_run, file.flat_stability, file.flat_robustness);
  if (!file.flat_ply.empty()) doc["flat"]["ply"] = file.flat_ply;
  json others = json::array();
  for (std::size_t k = 1; k < file.pairs.size(); ++k) others.push_back(pair_json(file.pairs[k]));
  if (!others.empty()) doc["other_pairs"] = others;
  doc["timings"]["prepare_s"] = file.prepare_seconds;
  doc["timings"]["object_total_s"] = file.object_total_seconds;
  return doc.dump(1) + "\n";
}

void write_plan_json(const std::filesystem::path& path, const PlanFile& file) {
  write_text_file_atomically(path, plan_json_text(file));
}

void write_plan_summary_json(const std::filesystem::path& path, const std::vector<PlanSummaryRow>& rows,
                             const std::optional<PlanShard>& shard) {
  json results = json::array();
  for (const PlanSummaryRow& r : rows) {
    results.push_back(json{{"object", r.object},
                           {"object_index", r.object_index ? json(*r.object_index) : json(nullptr)},
                           {"pair", r.pair},
                           {"feasible", r.feasible},
                           {"reason", r.reason},
                           {"cost_mm2", r.cost_mm2 ? json(*r.cost_mm2) : json(nullptr)},
                           {"flat_feasible", r.flat_feasible},
                           {"flat_cost_mm2", r.flat_cost_mm2 ? json(*r.flat_cost_mm2) : json(nullptr)},
                           {"stability_n", r.stability_n ? json(*r.stability_n) : json(nullptr)},
                           {"flat_stability_n", r.flat_stability_n ? json(*r.flat_stability_n) : json(nullptr)},
                           {"plan", r.plan}});
  }
  json doc{{"schema", summary_schema}};
  if (shard) doc["shard"] = json{{"index", shard->index}, {"count", shard->count}, {"objects", shard->objects}};
  doc["results"] = results;
  write_text_file_atomically(path, doc.dump(2) + "\n");
}

}  // namespace tipforge
