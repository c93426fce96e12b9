// read_plan_json / read_plan_summary_json: the readers of the files plan_file.cpp writes, with typed
// errors naming the file and the field's JSON pointer.

#include "tipforge/core/errors.hpp"
#include "tipforge/plan/plan_file.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <limits>
#include <sstream>

namespace tipforge {
namespace {

using json = nlohmann::json;

/// A JSON node with where it sits (file and pointer), for the messages of typed reads.
class Node {
 public:
  Node(const json& value, std::string file, std::string pointer)
      : value_(&value), file_(std::move(file)), pointer_(std::move(pointer)) {}

  [[noreturn]] void fail(const std::string& expected) const {
    throw InvalidInput(file_ + ": " + (pointer_.empty() ? "/" : pointer_) + ": expected " + expected);
  }
  [[nodiscard]] Node operator[](const std::string& key) const {
    if (!value_->is_object()) fail("an object");
    const auto found = value_->find(key);
    if (found == value_->end()) Node(*value_, file_, pointer_ + "/" + key).fail("a value (the field is missing)");
    return {*found, file_, pointer_ + "/" + key};
  }
  [[nodiscard]] Node operator[](std::size_t index) const {
    return {value_->at(index), file_, pointer_ + "/" + std::to_string(index)};
  }
  /// "file: pointer", for messages of other readers.
  [[nodiscard]] std::string where() const { return file_ + ": " + pointer_; }
  [[nodiscard]] bool has(const std::string& key) const { return value_->is_object() && value_->contains(key); }
  [[nodiscard]] bool is_null() const { return value_->is_null(); }
  [[nodiscard]] std::size_t size(const std::string& expected = "an array") const {
    if (!value_->is_array()) fail(expected);
    return value_->size();
  }
  [[nodiscard]] double number() const {
    if (!value_->is_number()) fail("a number");
    return value_->get<double>();
  }
  /// A number, or null for a value that was not finite (written as +∞ by default).
  [[nodiscard]] double number_or_infinity(double infinity = std::numeric_limits<double>::infinity()) const {
    return value_->is_null() ? infinity : number();
  }
  template <class Int>
  [[nodiscard]] Int integer() const {
    if (!value_->is_number_integer()) fail("a whole number");
    return value_->get<Int>();
  }
  [[nodiscard]] bool boolean() const {
    if (!value_->is_boolean()) fail("true or false");
    return value_->get<bool>();
  }
  [[nodiscard]] std::string text() const {
    if (!value_->is_string()) fail("a string");
    return value_->get<std::string>();
  }
  [[nodiscard]] Eigen::Vector3d vector3() const {
    if (size("an array of 3 numbers") != 3) fail("an array of 3 numbers");
    return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
  }
  [[nodiscard]] Eigen::AlignedBox3d box() const {
    if (size("[min, max] corners") != 2) fail("[min, max] corners");
    return {(*this)[0].vector3(), (*this)[1].vector3()};
  }
  [[nodiscard]] RigidTransform pose() const {
    const Node matrix = (*this)["matrix"];
    if (matrix.size("a 4 × 4 matrix") != 4) matrix.fail("a 4 × 4 matrix");
    RigidTransform t;
    for (std::size_t r = 0; r < 3; ++r) {
      const Node row = matrix[r];
      if (row.size("a row of 4 numbers") != 4) row.fail("a row of 4 numbers");
      for (std::size_t c = 0; c < 3; ++c)
        t.rotation(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c].number();
      t.translation[static_cast<Eigen::Index>(r)] = row[3].number();
    }
    return t;
  }

 private:
  const json* value_;
  std::string file_;
  std::string pointer_;
};

json parse_file(const std::filesystem::path& path, const char* schema) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open (expected a file written by tipforge plan)");
  std::stringstream text;
  text << in.rdbuf();
  json doc;
  try {
    doc = json::parse(text.str());
  } catch (const json::exception& e) {
    throw InvalidInput(path.string() + ": not JSON (" + e.what() + ")");
  }
  const Node root(doc, path.string(), "");
  if (root["schema"].text() != schema) root["schema"].fail(std::string("\"") + schema + "\"");
  return doc;
}

SearchLevel read_level(const Node& n) {
  SearchLevel level;
  level.level = n["level"].integer<int>();
  level.attempt = n["attempt"].integer<int>();
  level.alpha_half_range_rad = n["alpha_half_range_rad"].number();
  level.theta_half_range_rad = n["theta_half_range_rad"].number();
  level.candidates = n["candidates"].integer<std::size_t>();
  level.pruned = n["pruned"].integer<std::size_t>();
  level.collision_checks = n["collision_checks"].integer<std::size_t>();
  level.collisions = n["collisions"].integer<std::size_t>();
  level.outside_range = n["outside_range"].integer<std::size_t>();
  level.best_cost_mm2 = n["best_cost_mm2"].number_or_infinity();
  const Node points = n["points"];
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Node p = points[k];
    SearchedLine line;
    line.centre_index = p["centre"].integer<int>();
    line.alpha_rad = p["alpha_rad"].number();
    line.beta_rad = p["beta_rad"].number();
    line.hit = true;
    line.reachable = p["reachable"].boolean();
    line.width_mm = p["width_mm"].number();
    line.antipodal = p["antipodal"].number();
    line.c1 = p["c1"].vector3();
    line.c2 = p["c2"].vector3();
    level.lines.push_back(line);
  }
  // The lines that missed the mesh are counted, not stored.
  const auto lines = n["lines"].integer<std::size_t>();
  if (lines < level.lines.size()) n["lines"].fail("at least as many lines as points");
  level.lines.resize(lines);
  return level;
}

PlanDiagnostics read_diagnostics(const Node& block) {
  PlanDiagnostics d;
  const Node search = block["search"];
  const Node centres = search["centres"];
  for (std::size_t k = 0; k < centres.size(); ++k) d.grasp_centres.push_back(centres[k].vector3());
  d.evaluations = search["evaluations"].integer<std::size_t>();
  d.min_width_mm = search["min_width_mm"].number_or_infinity();
  d.max_width_mm = search["max_width_mm"].number_or_infinity();
  const Node levels = search["levels"];
  for (std::size_t k = 0; k < levels.size(); ++k) d.levels.push_back(read_level(levels[k]));
  d.collision_checks = block["collision"]["checks"].integer<std::size_t>();
  d.collision_rejections = block["collision"]["rejected"].integer<std::size_t>();
  const Node timings = block["timings"];
  d.timings.search_s = timings["search_s"].number();
  d.timings.collision_s = timings["collision_s"].number();
  d.timings.total_s = timings["total_s"].number();
  return d;
}

PlannedFinger read_finger(const Node& n) {
  PlannedFinger f;
  f.finger = n["finger"].integer<int>();
  if (f.finger != 1 && f.finger != 2) n["finger"].fail("1 or 2");
  f.tip = n["tip"].text();
  f.contact = n["contact"].vector3();
  f.normal = n["normal"].vector3();
  f.area_points = n["area_points"].integer<std::size_t>();
  // Written since issue 13; older files took the residuals over every point.
  f.supported_area_points =
      n.has("supported_area_points") ? n["supported_area_points"].integer<std::size_t>() : f.area_points;
  f.pad_offset_mm = n["pad_offset_mm"].number();
  f.gamma_mm2 = n["gamma_mm2"].number();
  f.residual_rms_mm = n["residual_rms_mm"].number();
  f.residual_max_mm = n["residual_max_mm"].number();
  f.shape_rms_mm = n["shape_rms_mm"].number();
  f.contact_fraction = n["contact_fraction"].number();
  // Written since issue 13; older files count every contact as designed.
  f.designed_contact_fraction = n.has("designed_contact_fraction") ? n["designed_contact_fraction"].number() : 1.0;
  f.penetration_mm = n["penetration_mm"].number();
  f.frame = n["fingertip_frame"].pose();
  return f;
}

void read_grasp(const Node& block, GraspPlan& plan) {
  const Node g = block["grasp"];
  plan.grasp.c1 = g["c1"].vector3();
  plan.grasp.c2 = g["c2"].vector3();
  plan.grasp.n1 = g["n1"].vector3();
  plan.grasp.n2 = g["n2"].vector3();
  plan.grasp.t = g["t"].vector3();
  plan.grasp.label = "planned";
  plan.grasp.automatic = true;
  plan.width_mm = g["width_mm"].number();
  plan.pad_opening_mm = g["pad_opening_mm"].number();
  plan.antipodal = g["antipodal"].number();
  plan.alpha_rad = g["alpha_rad"].number();
  plan.beta_rad = g["beta_rad"].number();
  plan.theta_rad = g["theta_rad"].number();
  plan.grasp_centre = g["grasp_centre"].vector3();
  plan.level = g["level"].integer<int>();
  plan.swapped = g["swapped"].boolean();
  plan.finger_travel_mm = g["finger_travel_mm"].number();
  plan.range.misalignment_mm = g["pad_misalignment_mm"].number();
  plan.gripper_pose = g["gripper_pose"].pose();
  plan.cost_mm2 = block["cost_mm2"].number();
  const Node fingers = block["fingers"];
  if (fingers.size() != 2) fingers.fail("two fingers");
  for (std::size_t k = 0; k < 2; ++k) plan.fingers[k] = read_finger(fingers[k]);
}

GraspPlan read_block(const Node& block) {
  GraspPlan plan;
  const Node tips = block["tips"];
  if (tips.size() != 2) tips.fail("two tip names");
  plan.tips = {tips[0].text(), tips[1].text()};
  plan.feasible = block["feasible"].boolean();
  plan.reason = block["reason"].text();
  const Node range = block["opening_range_mm"];
  if (range.size() != 2) range.fail("[Ω1, Ω2]");
  plan.range.min_mm = range[0].number();
  plan.range.max_mm = range[1].number();
  if (block.has("epsilon")) {  // written since issue 13
    plan.antipodal_tolerance = block["epsilon"]["value"].number();
    plan.antipodal_tolerance_source = block["epsilon"]["source"].text();
  }
  if (!block["grasp"].is_null()) read_grasp(block, plan);
  const Node collision = block["collision"];
  plan.collision.checked = collision["checked"].boolean();
  plan.collision.collides = collision["collides"].boolean();
  plan.collision.piece = collision["piece"].text();
  plan.collision.depth_mm = collision["depth_mm"].number();
  plan.diagnostics = read_diagnostics(block);
  // The index of the plan's centre is not stored: it is the centre equal to grasp_centre.
  for (std::size_t k = 0; k < plan.diagnostics.grasp_centres.size(); ++k) {
    if (plan.diagnostics.grasp_centres[k] == plan.grasp_centre) plan.centre_index = static_cast<int>(k);
  }
  return plan;
}

PlanOptions read_options(const Node& n, PlanFile& file) {
  PlanOptions o;
  o.levels = n["levels"].integer<int>();
  o.iterations = n["iterations"].integer<int>();
  o.kappa = n["kappa"].number();
  o.antipodal_tolerance = n["antipodal_tolerance"].number();
  o.centre_count = n["centres"].integer<int>();
  o.centre_spread = n["centre_spread"].number();
  o.normal_radius_mm = n["normal_radius_mm"].number();
  o.min_area_fraction = n["min_area_fraction"].number();
  o.ranked_candidates = n["ranked_candidates"].integer<int>();
  o.placement = from_string<PadPlacement>(n["placement"].text(), n["placement"].where());
  o.pad_press_mm = n["pad_press_mm"].number_or_infinity();
  o.contact_tolerance_mm = n["contact_tolerance_mm"].number();
  o.contact_grid_mm = n["contact_grid_mm"].number();
  o.check_collisions = n["check_collisions"].boolean();
  o.seed = n["seed"].integer<std::uint64_t>();
  o.threads = n["threads"].integer<unsigned>();
  file.sampling_mm = n["sampling_mm"].number();
  file.tau_resolution_mm = n["tau_resolution_mm"].number();
  file.objective = from_string<PlanObjective>(n["objective"].text(), n["objective"].where());
  file.objective_candidates = n["objective_candidates"].integer<int>();
  if (file.objective_candidates < 1) n["objective_candidates"].fail("a whole number >= 1");
  return o;
}

PlanFileTip read_tip(const Node& n) {
  PlanFileTip tip;
  tip.name = n["name"].text();
  tip.source = n["source"].text();
  const Eigen::Vector3d pad = n["pad_mm"].vector3();
  tip.pad = PadSize{pad.x(), pad.y()};
  tip.depth_mm = pad.z();
  tip.pad_shift_mm = n["pad_shift_mm"].number();
  const Node heights = n["height_range_mm"];
  if (heights.size() != 2) heights.fail("[min, max]");
  tip.min_height_mm = heights[0].number();
  tip.max_height_mm = heights[1].number();
  tip.contact_reference_mm = n["contact_reference_in_tip_frame_mm"].vector3();
  tip.body_box_tip_mm = n["body_box_tip_frame_mm"].box();
  return tip;
}

PlanFileObject read_object(const Node& n) {
  PlanFileObject o;
  o.path = n["path"].text();
  o.name = n["name"].text();
  o.unit = n["unit"].text();
  o.scale_to_mm = n["scale_to_mm"].number();
  o.triangles = n["triangles"].integer<std::size_t>();
  o.closed = n["closed"].boolean();
  o.bbox_mm = n["bbox_mm"].box();
  o.cloud_points = n["cloud_points"].integer<std::size_t>();
  return o;
}

StabilityResult read_stability(const Node& n) {
  StabilityResult r;
  const Node model = n["model"];
  r.model.friction = model["friction"].number();
  r.model.grip_force_n = model["grip_force_n"].number();
  r.model.compliance_mm = model["compliance_mm"].number();
  r.model.pull_cap_n = model["cap_n"].number();
  r.model.cone_edges = model["cone_edges"].integer<int>();
  const Node pull = n["pull_n"];
  const auto listed = [&](const char* key, const char* name) {
    const Node list = n[key];
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (list[k].text() == name) return true;
    }
    return false;
  };
  for (std::size_t k = 0; k < 6; ++k) {
    const char* name = pull_direction_name(static_cast<PullDirection>(k));
    r.pull_n[k] = pull[name].number();
    r.unbounded[k] = listed("unbounded", name);
    r.infeasible[k] = listed("infeasible", name);
  }
  r.min_n = n["min_n"].number();
  r.min_all_n = n["min_all_n"].number();
  const Node contacts = n["contacts"];
  if (contacts.size("[finger 1, finger 2]") != 2) contacts.fail("[finger 1, finger 2]");
  r.contacts = {contacts[0].integer<std::size_t>(), contacts[1].integer<std::size_t>()};
  return r;
}

RobustnessResult read_robustness(const Node& n) {
  RobustnessResult r;
  r.samples = n["samples"].integer<int>();
  r.sigma_mm = n["sigma_mm"].number();
  r.sigma_deg = n["sigma_deg"].number();
  r.threshold_n = n["threshold_n"].number();
  r.hold_fraction = n["hold_fraction"].number();
  r.mean_min_n = n["mean_min_n"].number();
  r.p10_min_n = n["p10_min_n"].number();
  const Node samples = n["min_n"];
  for (std::size_t k = 0; k < samples.size(); ++k) r.min_n.push_back(samples[k].number());
  return r;
}

/// The pull test's blocks of a plan block, when the file has them.
void read_stability_blocks(const Node& n, bool& run, std::optional<StabilityResult>& stability,
                           std::optional<RobustnessResult>& robustness) {
  run = n.has("stability");
  if (!run) return;
  if (!n["stability"].is_null()) stability = read_stability(n["stability"]);
  if (!n["robustness"].is_null()) robustness = read_robustness(n["robustness"]);
}

PlanFilePair read_pair(const Node& n) {
  PlanFilePair pair;
  pair.plan = read_block(n);
  pair.tips = pair.plan.tips;
  read_stability_blocks(n, pair.stability_run, pair.stability, pair.robustness);
  if (n.has("ply")) pair.ply = n["ply"].text();
  return pair;
}

}  // namespace

PlanFile read_plan_json(const std::filesystem::path& path) {
  const json doc = parse_file(path, "tipforge.plan/1");
  const Node root(doc, path.string(), "");
  PlanFile file;
  file.tipforge_version = root["tipforge_version"].text();
  file.command = from_string<VerifyCommand>(root["command"].text(), path.string() + ": /command");
  file.design = root["design"].text();
  file.job_hash = root["job_hash"].text();
  const Node inputs = root["inputs"];
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    file.inputs.push_back(InputRecord{inputs[k]["role"].text(), inputs[k]["path"].text(), inputs[k]["hash"].text()});
  }
  file.object = read_object(root["object"]);
  if (!root["gripper"].is_null()) {
    const Node g = root["gripper"];
    file.gripper = PlanFileGripper{g["name"].text(), g["file"].text(), g["slot"].integer<int>(), g["fingers"].text()};
  }
  file.options = read_options(root["options"], file);
  const Node tips = root["tip_details"];
  for (std::size_t k = 0; k < tips.size(); ++k) file.tips.push_back(read_tip(tips[k]));
  file.pairs.push_back(read_pair(root));
  if (root.has("other_pairs")) {
    const Node others = root["other_pairs"];
    for (std::size_t k = 0; k < others.size(); ++k) file.pairs.push_back(read_pair(others[k]));
  }
  file.flat = read_block(root["flat"]);
  if (root["flat"].has("ply")) file.flat_ply = root["flat"]["ply"].text();
  read_stability_blocks(root["flat"], file.stability_run, file.flat_stability, file.flat_robustness);
  file.prepare_seconds = root["timings"]["prepare_s"].number();
  file.object_total_seconds = root["timings"]["object_total_s"].number();
  return file;
}

std::vector<PlanSummaryRow> read_plan_summary_json(const std::filesystem::path& path) {
  return read_plan_summary(path).rows;
}

PlanSummary read_plan_summary(const std::filesystem::path& path) {
  const json doc = parse_file(path, "tipforge.plan-summary/1");
  const Node top(doc, path.string(), "");
  PlanSummary summary;
  if (top.has("shard")) {
    const Node s = top["shard"];
    const auto count_of = [](const Node& n, long long min) {
      const auto value = n.integer<long long>();
      if (value < min) n.fail("a whole number >= " + std::to_string(min));
      return static_cast<std::size_t>(value);
    };
    PlanShard shard;
    shard.index = count_of(s["index"], 0);
    shard.count = count_of(s["count"], 1);
    shard.objects = count_of(s["objects"], 0);
    if (shard.index >= shard.count) s["index"].fail("an index below the count " + std::to_string(shard.count));
    summary.shard = shard;
  }
  const Node results = top["results"];
  std::vector<PlanSummaryRow>& rows = summary.rows;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Node r = results[k];
    PlanSummaryRow row;
    row.object = r["object"].text();
    row.pair = r["pair"].text();
    row.feasible = r["feasible"].boolean();
    row.reason = r["reason"].text();
    if (!r["cost_mm2"].is_null()) row.cost_mm2 = r["cost_mm2"].number();
    row.flat_feasible = r["flat_feasible"].boolean();
    if (!r["flat_cost_mm2"].is_null()) row.flat_cost_mm2 = r["flat_cost_mm2"].number();
    if (r.has("stability_n") && !r["stability_n"].is_null()) row.stability_n = r["stability_n"].number();
    if (r.has("flat_stability_n") && !r["flat_stability_n"].is_null()) {
      row.flat_stability_n = r["flat_stability_n"].number();
    }
    row.plan = r["plan"].text();
    if (r.has("object_index") && !r["object_index"].is_null()) {
      const auto index = r["object_index"].integer<long long>();
      if (index < 0) r["object_index"].fail("a whole number >= 0");
      row.object_index = static_cast<std::size_t>(index);
    }
    rows.push_back(row);
  }
  return summary;
}

}  // namespace tipforge
