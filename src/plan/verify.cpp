// run_verification: plan.json, PLY point clouds and the summary of `tipforge plan` / `tipforge check`.

#include "tipforge/plan/verify.hpp"

#include "tipforge/contact/contact_area.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace tipforge {
namespace {

using json = nlohmann::ordered_json;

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

/// v rounded to `digits` decimals (the search trace is large; 0.1 µm is plenty).
double rounded(double v, int digits) {
  const double f = std::pow(10.0, digits);
  return std::round(v * f) / f;
}

json rounded_vec(const Eigen::Vector3d& v) {
  return json::array({rounded(v.x(), 4), rounded(v.y(), 4), rounded(v.z(), 4)});
}

json search_json(const GraspPlan& plan) {
  json levels = json::array();
  for (const SearchLevel& level : plan.levels) {
    json points = json::array();
    for (const SearchedLine& line : level.lines) {
      if (!line.hit) continue;
      points.push_back(json{{"centre", line.centre},
                            {"alpha_rad", rounded(line.alpha_rad, 6)},
                            {"beta_rad", rounded(line.beta_rad, 6)},
                            {"reachable", line.reachable},
                            {"width_mm", rounded(line.width_mm, 4)},
                            {"antipodal", rounded(line.antipodal, 5)},
                            {"c1", rounded_vec(line.c1)},
                            {"c2", rounded_vec(line.c2)}});
    }
    levels.push_back(json{{"level", level.level},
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
                          {"points", points}});
  }
  json centres = json::array();
  for (const Eigen::Vector3d& c : plan.centres) centres.push_back(vec(c));
  return json{{"centres", centres},
              {"evaluations", plan.evaluations},
              {"min_width_mm", number(plan.min_width_mm)},
              {"max_width_mm", number(plan.max_width_mm)},
              {"levels", levels}};
}

json block_json(const GraspPlan& plan, bool with_search) {
  json block;
  block["tips"] = json::array({plan.tips[0], plan.tips[1]});
  block["feasible"] = plan.feasible;
  block["reason"] = plan.reason;
  block["opening_range_mm"] = json::array({plan.range.min_mm, plan.range.max_mm});
  const bool has_grasp = plan.fingers[0].area_points > 0 || plan.fingers[1].area_points > 0;
  if (has_grasp) {
    block["grasp"] = json{{"c1", vec(plan.grasp.c1)},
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
                          {"gripper_pose", pose_json(plan.gripper_pose)}};
    block["cost_mm2"] = plan.cost_mm2;
    json residual;
    json gamma;
    json fraction;
    json penetration;
    json points;
    json fingers = json::array();
    for (const PlannedFinger& f : plan.fingers) {
      fingers.push_back(json{{"finger", f.finger},
                             {"tip", f.tip},
                             {"contact", vec(f.contact)},
                             {"normal", vec(f.normal)},
                             {"area_points", f.area_points},
                             {"pad_offset_mm", f.pad_offset_mm},
                             {"gamma_mm2", f.gamma_mm2},
                             {"residual_rms_mm", f.residual_rms_mm},
                             {"residual_max_mm", f.residual_max_mm},
                             {"shape_rms_mm", f.shape_rms_mm},
                             {"contact_fraction", f.contact_fraction},
                             {"penetration_mm", f.penetration_mm},
                             {"fingertip_frame", pose_json(f.frame)}});
      const std::string key = "finger" + std::to_string(f.finger);
      residual[key] = json{{"tip", f.tip},
                           {"rms_mm", f.residual_rms_mm},
                           {"max_mm", f.residual_max_mm},
                           {"shape_rms_mm", f.shape_rms_mm},
                           {"pad_offset_mm", f.pad_offset_mm}};
      gamma[key] = f.gamma_mm2;
      fraction[key] = f.contact_fraction;
      penetration[key] = f.penetration_mm;
      points[key] = f.area_points;
    }
    fraction["mean"] = 0.5 * (plan.fingers[0].contact_fraction + plan.fingers[1].contact_fraction);
    penetration["max"] = std::max(plan.fingers[0].penetration_mm, plan.fingers[1].penetration_mm);
    block["residual"] = residual;
    block["gamma_mm2"] = gamma;
    block["contact_fraction"] = fraction;
    block["penetration_mm"] = penetration;
    block["area_points"] = points;
    block["fingers"] = fingers;
  } else {
    block["grasp"] = nullptr;
    block["cost_mm2"] = nullptr;
  }
  block["collision"] = json{{"checked", plan.collision.checked}, {"collides", plan.collision.collides},
                            {"piece", plan.collision.piece},     {"depth_mm", plan.collision.depth_mm},
                            {"checks", plan.collision_checks},   {"rejected", plan.collision_rejections}};
  if (with_search) block["search"] = search_json(plan);
  block["timings"] =
      json{{"search_s", plan.search_seconds}, {"collision_s", plan.collision_seconds}, {"total_s", plan.total_seconds}};
  return block;
}

json options_json(const VerifyOptions& options, const PlanTip& flat) {
  const PlanOptions& o = options.plan;
  return json{{"levels", o.levels},
              {"iterations", o.iterations},
              {"kappa", o.kappa},
              {"antipodal_tolerance", o.antipodal_tolerance},
              {"centres", o.centres},
              {"centre_spread", o.centre_spread},
              {"normal_radius_mm", o.normal_radius_mm},
              {"min_area_fraction", o.min_area_fraction},
              {"ranked_candidates", o.ranked_candidates},
              {"placement", o.placement == PadPlacement::pressed ? "pressed" : "contact_point"},
              {"pad_press_mm", number(o.pad_press_mm)},
              {"contact_tolerance_mm", o.contact_tolerance_mm},
              {"contact_grid_mm", o.contact_grid_mm},
              {"check_collisions", o.check_collisions},
              {"seed", o.seed},
              {"threads", o.threads},
              {"sampling_mm", options.object.sampling_mm},
              {"tau_resolution_mm", flat.resolution_mm}};
}

json tip_json(const PlanTip& tip) {
  return json{{"name", tip.name},
              {"source", tip.source},
              {"pad_mm", json::array({tip.pad.width_mm, tip.pad.length_mm, tip.depth_mm})},
              {"pad_shift_mm", tip.pad_shift_mm},
              {"height_range_mm", json::array({tip.min_height(), tip.max_height()})},
              {"contact_reference_in_tip_frame_mm", vec(tip.fingertip_to_tip.translation)},
              {"body_box_tip_frame_mm", json::array({vec(tip.body_box_tip.min()), vec(tip.body_box_tip.max())})}};
}

/// The object's cloud (grey), the searched points of every level (yellow, orange, red, then darker
/// reds), the final contact areas (green, blue) and the contacts (magenta).
void write_plan_ply(const std::filesystem::path& path, const PlanObject& object, const GraspPlan& plan,
                    const PlanTip& tip1, const PlanTip& tip2) {
  PointCloud cloud;
  std::vector<Rgb> colours;
  const auto add = [&](const Eigen::Vector3d& p, Rgb c) {
    cloud.points.push_back(p);
    colours.push_back(c);
  };
  for (const Eigen::Vector3d& p : object.cloud().points) add(p, Rgb{170, 170, 170});
  const std::array<Rgb, 4> level_colours = {Rgb{255, 220, 0}, Rgb{255, 140, 0}, Rgb{220, 20, 20}, Rgb{140, 0, 0}};
  for (std::size_t l = 0; l < plan.levels.size(); ++l) {
    const Rgb c = level_colours[std::min<std::size_t>(l, level_colours.size() - 1)];
    for (const SearchedLine& line : plan.levels[l].lines) {
      if (!line.hit) continue;
      add(line.c1, c);
      add(line.c2, c);
    }
  }
  const bool has_grasp = plan.fingers[0].area_points > 0 || plan.fingers[1].area_points > 0;
  if (has_grasp) {
    for (const PlannedFinger& f : plan.fingers) {
      const PlanTip& tip = f.finger == 1 ? tip1 : tip2;
      const Rgb c = f.finger == 1 ? Rgb{0, 190, 60} : Rgb{30, 90, 255};
      const ContactArea area =
          extract_contact_area(object.cloud(), f.frame, PadBox{tip.pad.width_mm, tip.pad.length_mm, tip.depth_mm});
      for (const Eigen::Vector3d& q : area.points) add(f.frame.apply(q), c);
    }
    for (const Eigen::Vector3d& c : {plan.grasp.c1, plan.grasp.c2}) add(c, Rgb{255, 0, 255});
  }
  write_point_cloud_ply(path, cloud, colours,
                        {"tipforge plan: grey object cloud, searched contacts by level (yellow, orange, red), "
                         "contact areas (green finger 1, blue finger 2), contacts (magenta)"});
}

std::string safe_name(const std::string& name) {
  std::string out;
  for (const char ch : name) out += (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '-') ? ch : '_';
  return out.empty() ? std::string("tip") : out;
}

}  // namespace

std::string plan_block_json(const GraspPlan& plan, bool with_search) {
  return block_json(plan, with_search).dump(2);
}

VerificationResult run_verification(const std::vector<VerifyObject>& objects, const std::vector<PlanTip>& tips,
                                    const std::vector<VerifyPair>& pairs, const PlanTip& flat,
                                    const VerifyOptions& options, const std::filesystem::path& out_dir) {
  if (objects.empty()) throw InvalidInput("verify: no object given (expected at least one mesh)");
  if (pairs.empty()) throw InvalidInput("verify: no tip pair given (expected at least one pair)");
  for (const VerifyPair& p : pairs) {
    if (p.first >= tips.size() || p.second >= tips.size()) {
      throw InvalidInput("verify: a tip pair refers to tip " + std::to_string(std::max(p.first, p.second)) + " of " +
                         std::to_string(tips.size()));
    }
  }
  const GripperSetup* gripper = options.gripper ? &*options.gripper : nullptr;
  const std::size_t total = objects.size() * (pairs.size() + 1);
  std::size_t done = 0;
  VerificationResult result;
  std::map<std::string, int> stems;
  json summary = json::array();
  for (const VerifyObject& input : objects) {
    const auto start = std::chrono::steady_clock::now();
    ObjectVerification ov;
    ov.object = input;
    ov.name = input.path.stem().string();
    std::filesystem::path dir = out_dir;
    if (objects.size() > 1) {
      const int seen = stems[ov.name]++;
      dir = out_dir / (safe_name(ov.name) + (seen > 0 ? "_" + std::to_string(seen + 1) : std::string()));
    }
    if (options.progress) options.progress(done, total, ov.name + ": loading");
    MeshLoadResult loaded = load_mesh(input.path, input.scale_to_mm);
    ov.triangles = loaded.mesh.faces.size();
    const PlanObject object(std::move(loaded.mesh), ov.name, options.object);
    ov.closed = object.closed();
    ov.cloud_points = object.cloud().size();
    ov.prepare_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (options.progress) options.progress(done, total, ov.name + ": flat baseline");
    const GraspPlan flat_plan = plan_grasp(object, flat, flat, gripper, options.plan);
    ++done;
    for (const VerifyPair& p : pairs) {
      const PlanTip& a = tips[p.first];
      const PlanTip& b = tips[p.second];
      if (options.progress) options.progress(done, total, ov.name + ": pair " + a.name + "," + b.name);
      PairVerification pv;
      pv.tips = {a.name, b.name};
      pv.designed = plan_grasp(object, a, b, gripper, options.plan);
      pv.flat = flat_plan;
      if (options.write_ply) {
        pv.ply = dir / ("plan_" + safe_name(a.name) + "_" + safe_name(b.name) + ".ply");
        write_plan_ply(pv.ply, object, pv.designed, a, b);
      }
      ov.pairs.push_back(std::move(pv));
      ++done;
    }
    if (options.write_ply) {
      ov.flat_ply = dir / "plan_flat.ply";
      write_plan_ply(ov.flat_ply, object, flat_plan, flat, flat);
    }

    json doc;
    doc["schema"] = "tipforge.plan/1";
    doc["tipforge_version"] = version();
    doc["command"] = options.command;
    doc["design"] = options.design;
    const Eigen::AlignedBox3d box = bounding_box(object.mesh());
    doc["object"] = json{{"path", input.path.string()},
                         {"name", ov.name},
                         {"unit", input.unit},
                         {"scale_to_mm", input.scale_to_mm},
                         {"triangles", ov.triangles},
                         {"closed", ov.closed},
                         {"bbox_mm", json::array({vec(box.min()), vec(box.max())})},
                         {"cloud_points", ov.cloud_points}};
    if (gripper != nullptr) {
      doc["gripper"] = json{{"name", gripper->model.name},
                            {"file", gripper->model.path.string()},
                            {"slot", resolved_slot(gripper->model, gripper->configuration)},
                            {"fingers", finger_type(gripper->model, gripper->configuration).name}};
    } else {
      doc["gripper"] = nullptr;
    }
    doc["options"] = options_json(options, flat);
    json tip_list = json::array();
    std::set<std::size_t> used;
    for (const VerifyPair& p : pairs) used.insert({p.first, p.second});
    for (const std::size_t k : used) tip_list.push_back(tip_json(tips[k]));
    tip_list.push_back(tip_json(flat));
    doc["tip_details"] = tip_list;
    // The first pair's block at the top level, its flat baseline under "flat", further pairs (with
    // the same baseline) under "other_pairs".
    json first = block_json(ov.pairs.front().designed, true);
    doc["pair"] = ov.pairs.front().tips[0] + "," + ov.pairs.front().tips[1];
    for (auto it = first.begin(); it != first.end(); ++it) doc[it.key()] = it.value();
    if (!ov.pairs.front().ply.empty()) doc["ply"] = ov.pairs.front().ply.filename().string();
    doc["flat"] = block_json(flat_plan, true);
    if (!ov.flat_ply.empty()) doc["flat"]["ply"] = ov.flat_ply.filename().string();
    json pair_blocks = json::array();
    for (std::size_t k = 0; k < ov.pairs.size(); ++k) {
      const PairVerification& pv = ov.pairs[k];
      if (k > 0) {
        json block;
        block["pair"] = pv.tips[0] + "," + pv.tips[1];
        const json body = block_json(pv.designed, true);
        for (auto it = body.begin(); it != body.end(); ++it) block[it.key()] = it.value();
        if (!pv.ply.empty()) block["ply"] = pv.ply.filename().string();
        pair_blocks.push_back(block);
      }
      summary.push_back(json{{"object", ov.name},
                             {"pair", pv.tips[0] + "," + pv.tips[1]},
                             {"feasible", pv.designed.feasible},
                             {"reason", pv.designed.reason},
                             {"cost_mm2", pv.designed.feasible ? json(pv.designed.cost_mm2) : json(nullptr)},
                             {"flat_feasible", pv.flat.feasible},
                             {"flat_cost_mm2", pv.flat.feasible ? json(pv.flat.cost_mm2) : json(nullptr)},
                             {"plan", (objects.size() > 1 ? dir.filename() / "plan.json" : "plan.json").string()}});
    }
    if (!pair_blocks.empty()) doc["other_pairs"] = pair_blocks;
    ov.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    doc["timings"]["prepare_s"] = ov.prepare_seconds;
    doc["timings"]["object_total_s"] = ov.total_seconds;
    ov.json = dir / "plan.json";
    write_text_file_atomically(ov.json, doc.dump(1) + "\n");
    result.objects.push_back(std::move(ov));
  }
  if (options.progress) options.progress(total, total, "done");
  if (objects.size() > 1) {
    result.summary = out_dir / "summary.json";
    write_text_file_atomically(result.summary,
                               json{{"schema", "tipforge.plan-summary/1"}, {"results", summary}}.dump(2) + "\n");
  }
  return result;
}

std::string format_verification_summary(const VerificationResult& result) {
  std::string out;
  char line[512];
  int pair_width = 9;
  for (const ObjectVerification& ov : result.objects) {
    for (const PairVerification& pv : ov.pairs) {
      pair_width = std::max(pair_width, static_cast<int>(pv.tips[0].size() + pv.tips[1].size() + 1));
    }
  }
  pair_width = std::min(pair_width, 40);
  std::snprintf(line, sizeof line, "%-22s %-*s %-8s %9s %13s %8s %8s | %-8s %9s %13s %8s\n", "object", pair_width,
                "pair", "feasible", "cost mm2", "rms mm 1/2", "contact", "pen mm", "flat", "cost mm2", "rms mm 1/2",
                "contact");
  out += line;
  const auto cells = [](const GraspPlan& p, bool with_pen, std::string& text) {
    char buf[160];
    if (p.feasible) {
      if (with_pen) {
        std::snprintf(buf, sizeof buf, "%-8s %9.3f %6.2f/%-6.2f %8.2f %8.2f", "yes", p.cost_mm2,
                      p.fingers[0].residual_rms_mm, p.fingers[1].residual_rms_mm,
                      0.5 * (p.fingers[0].contact_fraction + p.fingers[1].contact_fraction),
                      std::max(p.fingers[0].penetration_mm, p.fingers[1].penetration_mm));
      } else {
        std::snprintf(buf, sizeof buf, "%-8s %9.3f %6.2f/%-6.2f %8.2f", "yes", p.cost_mm2, p.fingers[0].residual_rms_mm,
                      p.fingers[1].residual_rms_mm,
                      0.5 * (p.fingers[0].contact_fraction + p.fingers[1].contact_fraction));
      }
    } else {
      std::snprintf(buf, sizeof buf, with_pen ? "%-8s %9s %13s %8s %8s" : "%-8s %9s %13s %8s", "NO", "-", "-", "-",
                    "-");
    }
    text = buf;
  };
  std::vector<std::string> reasons;
  for (const ObjectVerification& ov : result.objects) {
    for (const PairVerification& pv : ov.pairs) {
      std::string designed;
      std::string flat;
      cells(pv.designed, true, designed);
      cells(pv.flat, false, flat);
      const std::string pair = pv.tips[0] + "," + pv.tips[1];
      std::snprintf(line, sizeof line, "%-22s %-*s %s | %s\n", ov.name.substr(0, 22).c_str(), pair_width, pair.c_str(),
                    designed.c_str(), flat.c_str());
      out += line;
      if (!pv.designed.feasible) reasons.push_back(ov.name + " (" + pair + "): " + pv.designed.reason);
    }
    if (!ov.pairs.empty() && !ov.pairs.front().flat.feasible) {
      reasons.push_back(ov.name + " (flat): " + ov.pairs.front().flat.reason);
    }
  }
  for (const std::string& r : reasons) out += "  " + r + "\n";
  return out;
}

int verification_exit_code(const VerificationResult& result) {
  for (const ObjectVerification& ov : result.objects) {
    for (const PairVerification& pv : ov.pairs) {
      if (!pv.designed.feasible) return 4;
    }
  }
  return 0;
}

}  // namespace tipforge
