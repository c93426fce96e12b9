// run_verification: the plans of `tipforge plan` / `tipforge check` (every pair and the flat
// baseline on every object), then their files: plan.json and summary.json (plan_file.cpp), the PLY
// point clouds and the summary table.

#include "tipforge/plan/verify.hpp"

#include "tipforge/contact/contact_area.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/stopwatch.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>
#include <utility>

namespace tipforge {
namespace {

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
  for (std::size_t l = 0; l < plan.diagnostics.levels.size(); ++l) {
    const Rgb c = level_colours[std::min<std::size_t>(l, level_colours.size() - 1)];
    for (const SearchedLine& line : plan.diagnostics.levels[l].lines) {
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

void check_inputs(const std::vector<VerifyObject>& objects, const std::vector<PlanTip>& tips,
                  const std::vector<VerifyPair>& pairs) {
  if (objects.empty()) throw InvalidInput("verify: no object given (expected at least one mesh)");
  if (pairs.empty()) throw InvalidInput("verify: no tip pair given (expected at least one pair)");
  for (const VerifyPair& p : pairs) {
    if (p.first >= tips.size() || p.second >= tips.size()) {
      throw InvalidInput("verify: a tip pair refers to tip " + std::to_string(std::max(p.first, p.second)) + " of " +
                         std::to_string(tips.size()));
    }
  }
}

/// Counts the plans done for the progress callback: per object, the flat baseline and each pair.
class Progress {
 public:
  Progress(const VerifyOptions& options, std::size_t total) : callback_(options.progress), total_(total) {}
  void report(const std::string& what) const {
    if (callback_) callback_(done_, total_, what);
  }
  void advance() { ++done_; }
  void finish() const {
    if (callback_) callback_(total_, total_, "done");
  }

 private:
  const std::function<void(std::size_t, std::size_t, const std::string&)>& callback_;
  std::size_t total_;
  std::size_t done_ = 0;
};

/// The plan of a pair under the options' objective, and its pull test (none without `solid`).
std::pair<GraspPlan, PlanStability> plan_pair(const PlanObject& object, const StabilityObject* solid, const PlanTip& a,
                                              const PlanTip& b, const GripperSetup* gripper,
                                              const VerifyOptions& options) {
  if (solid == nullptr) return {plan_grasp(object, a, b, gripper, options.plan), PlanStability{}};
  if (options.objective == PlanObjective::residual) {
    GraspPlan plan = plan_grasp(object, a, b, gripper, options.plan);
    PlanStability s = plan_stability(*solid, plan, a, b, *options.stability, options.robustness);
    return {std::move(plan), s};
  }
  PlanOptions ranked = options.plan;
  ranked.ranked_candidates = std::max(ranked.ranked_candidates, options.objective_candidates);
  const GraspPlan first = plan_grasp(object, a, b, gripper, ranked);
  if (!first.feasible) return {first, PlanStability{}};
  RobustnessOptions without = options.robustness;
  without.samples = 0;
  const std::vector<RankedGrasp>& candidates = first.diagnostics.ranked;
  const std::size_t count = std::min(candidates.size(), static_cast<std::size_t>(options.objective_candidates));
  GraspPlan chosen = first;
  double best = -1;
  for (std::size_t k = 0; k < count; ++k) {
    const RankedGrasp& r = candidates[k];
    GraspPlan p = k == 0 ? first : evaluate_grasp(object, a, b, r.grasp, gripper, ranked);
    if (!p.feasible) continue;
    const PlanStability s = plan_stability(*solid, p, a, b, *options.stability, without);
    if (s.stability.min_n <= best + 1e-9) continue;
    best = s.stability.min_n;
    if (k > 0) {  // the search's record of the candidate, and the search itself
      p.level = r.level;
      p.centre_index = r.centre_index;
      p.alpha_rad = r.alpha_rad;
      p.beta_rad = r.beta_rad;
      p.theta_rad = r.theta_rad;
      p.swapped = r.swapped;
      p.grasp_centre = first.diagnostics.grasp_centres[static_cast<std::size_t>(r.centre_index)];
      p.diagnostics = first.diagnostics;
    }
    chosen = std::move(p);
  }
  PlanStability s = plan_stability(*solid, chosen, a, b, *options.stability, options.robustness);
  return {std::move(chosen), s};
}

/// ε of eq. 11 for the pair (a, b) and why (docs/verification.md, "Antipodal tolerance"): the given
/// one, or at least the paper's default and the largest |n1 + n2| of the tips' training grasps.
std::pair<double, std::string> pair_epsilon(const PlanTip& a, const PlanTip& b, const VerifyOptions& options) {
  const double given = options.plan.antipodal_tolerance;
  if (!options.epsilon_from_training) return {given, "given (--epsilon)"};
  const PlanTip& wider = b.training_antipodal > a.training_antipodal ? b : a;
  if (wider.training_antipodal <= given) {
    std::string why = "the default " + format_number(given, 3);
    if (wider.training_antipodal > 0) {
      why += " (the training grasps of tips " + a.name + ", " + b.name +
             " reach |n1 + n2| = " + format_number(wider.training_antipodal, 3) + ")";
    } else {
      why += " (no training grasps known for tips " + a.name + ", " + b.name + ")";
    }
    return {given, why};
  }
  return {wider.training_antipodal,
          "the training grasps of tip " + wider.name + ": |n1 + n2| = " + format_number(wider.training_antipodal, 3) +
              " at " + wider.training_antipodal_source + " (above the default " + format_number(given, 3) + ")"};
}

/// plan_pair with the pair's ε, recorded in the plan.
std::pair<GraspPlan, PlanStability> plan_pair_at_epsilon(const PlanObject& object, const StabilityObject* solid,
                                                         const PlanTip& a, const PlanTip& b,
                                                         const GripperSetup* gripper, const VerifyOptions& options) {
  const auto [epsilon, why] = pair_epsilon(a, b, options);
  VerifyOptions at = options;
  at.plan.antipodal_tolerance = epsilon;
  auto result = plan_pair(object, solid, a, b, gripper, at);
  result.first.antipodal_tolerance_source = why;
  return result;
}

/// Plans the flat baseline and every pair on one object (read from `input`), writing the PLY files
/// into `dir` when asked.
ObjectVerification verify_object(const VerifyObject& input, const std::filesystem::path& dir,
                                 const std::vector<PlanTip>& tips, const std::vector<VerifyPair>& pairs,
                                 const PlanTip& flat, const VerifyOptions& options, Progress& progress) {
  const Stopwatch watch;
  const GripperSetup* gripper = options.gripper ? &*options.gripper : nullptr;
  ObjectVerification ov;
  ov.object = input;
  ov.name = input.path.stem().string();
  progress.report(ov.name + ": loading");
  MeshLoadResult loaded = load_mesh(input.path, input.scale_to_mm);
  if (const std::string warning = unit_size_warning(loaded.mesh, input.scale_to_mm, "--unit"); !warning.empty()) {
    log_warning(input.path.string() + ": " + warning);
  }
  ov.object_hash = file_content_hash(input.path, max_mesh_file_bytes);
  ov.triangles = loaded.mesh.faces.size();
  const PlanObject object(std::move(loaded.mesh), ov.name, options.object);
  ov.closed = object.closed();
  ov.cloud_points = object.cloud().size();
  ov.bbox_mm = bounding_box(object.mesh());
  ov.prepare_seconds = watch.seconds();

  progress.report(ov.name + ": flat baseline");
  // The pull test (docs/stability.md) on the same mesh: its centre of mass and signed distances.
  std::optional<StabilityObject> solid;
  if (options.stability) {
    solid.emplace(object.mesh());
    if (!solid->warning().empty()) log_warning(input.path.string() + ": " + solid->warning());
  }
  const StabilityObject* tested = solid ? &*solid : nullptr;
  const auto [flat_plan, flat_stability] = plan_pair_at_epsilon(object, tested, flat, flat, gripper, options);
  progress.advance();
  for (const VerifyPair& p : pairs) {
    const PlanTip& a = tips[p.first];
    const PlanTip& b = tips[p.second];
    progress.report(ov.name + ": pair " + a.name + "," + b.name);
    PairVerification pv;
    pv.tips = {a.name, b.name};
    std::tie(pv.designed, pv.stability) = plan_pair_at_epsilon(object, tested, a, b, gripper, options);
    pv.flat = flat_plan;
    pv.flat_stability = flat_stability;
    if (options.write_ply) {
      pv.ply = dir / ("plan_" + safe_name(a.name) + "_" + safe_name(b.name) + ".ply");
      write_plan_ply(pv.ply, object, pv.designed, a, b);
    }
    ov.pairs.push_back(std::move(pv));
    progress.advance();
  }
  if (options.write_ply) {
    ov.flat_ply = dir / "plan_flat.ply";
    write_plan_ply(ov.flat_ply, object, flat_plan, flat, flat);
  }
  ov.total_seconds = watch.seconds();
  return ov;
}

/// The content of an object's plan.json.
PlanFile plan_file(const ObjectVerification& ov, const std::vector<PlanTip>& tips, const std::vector<VerifyPair>& pairs,
                   const PlanTip& flat, const VerifyOptions& options) {
  PlanFile file;
  file.tipforge_version = version();
  file.command = options.command;
  file.design = options.design;
  file.job_hash = options.job_hash;
  file.objective = options.objective;
  file.objective_candidates = options.objective_candidates;
  const VerifyObject& input = ov.object;
  file.inputs = options.inputs;
  file.inputs.push_back(InputRecord{"object", input.path.string(), ov.object_hash});
  file.object = PlanFileObject{input.path.string(), ov.name,   input.unit, input.scale_to_mm,
                               ov.triangles,        ov.closed, ov.bbox_mm, ov.cloud_points};
  if (options.gripper) {
    const GripperSetup& g = *options.gripper;
    file.gripper = PlanFileGripper{g.model.name, g.model.path.string(), resolved_slot(g.model, g.configuration),
                                   finger_type(g.model, g.configuration).name};
    if (!g.model.path.empty()) {
      file.inputs.push_back(InputRecord{"gripper", g.model.path.string(), file_content_hash(g.model.path)});
    }
  }
  file.options = options.plan;
  file.sampling_mm = options.object.sampling_mm;
  file.tau_resolution_mm = flat.resolution_mm;
  std::set<std::size_t> used;
  for (const VerifyPair& p : pairs) used.insert({p.first, p.second});
  for (const std::size_t k : used) file.tips.push_back(plan_file_tip(tips[k]));
  file.tips.push_back(plan_file_tip(flat));
  const bool stability = options.stability.has_value();
  const auto stability_of = [](const PlanStability& s) {
    return s.computed ? std::optional<StabilityResult>(s.stability) : std::nullopt;
  };
  const auto robustness_of = [](const PlanStability& s) {
    return s.computed && s.with_robustness ? std::optional<RobustnessResult>(s.robustness) : std::nullopt;
  };
  for (const PairVerification& pv : ov.pairs) {
    file.pairs.push_back(PlanFilePair{pv.tips, pv.designed, pv.ply.empty() ? "" : pv.ply.filename().string(),
                                      stability_of(pv.stability), robustness_of(pv.stability), stability});
  }
  file.flat = ov.pairs.front().flat;
  file.flat_stability = stability_of(ov.pairs.front().flat_stability);
  file.flat_robustness = robustness_of(ov.pairs.front().flat_stability);
  file.stability_run = stability;
  file.flat_ply = ov.flat_ply.empty() ? "" : ov.flat_ply.filename().string();
  file.prepare_seconds = ov.prepare_seconds;
  file.object_total_seconds = ov.total_seconds;
  return file;
}

/// The folder of each object of a batch: its stem, numbered when stems repeat, over the whole batch
/// (so a shard names an object's folder as the unsharded run does).
std::vector<std::string> object_folders(const std::vector<VerifyObject>& objects) {
  std::map<std::string, int> stems;
  std::vector<std::string> folders;
  for (const VerifyObject& input : objects) {
    const std::string stem = input.path.stem().string();
    const int seen = stems[stem]++;
    folders.push_back(safe_name(stem) + (seen > 0 ? "_" + std::to_string(seen + 1) : std::string()));
  }
  return folders;
}

/// The summary rows of an object (at `index` in the batch), its plan.json named `plan` relative to
/// summary.json.
void add_summary_rows(const ObjectVerification& ov, std::size_t index, const std::string& plan,
                      std::vector<PlanSummaryRow>& rows) {
  for (const PairVerification& pv : ov.pairs) {
    PlanSummaryRow row;
    row.object = ov.name;
    row.object_index = index;
    row.pair = pv.tips[0] + "," + pv.tips[1];
    row.feasible = pv.designed.feasible;
    row.reason = pv.designed.reason;
    if (pv.designed.feasible) row.cost_mm2 = pv.designed.cost_mm2;
    row.flat_feasible = pv.flat.feasible;
    if (pv.flat.feasible) row.flat_cost_mm2 = pv.flat.cost_mm2;
    if (pv.stability.computed) row.stability_n = pv.stability.stability.min_n;
    if (pv.flat_stability.computed) row.flat_stability_n = pv.flat_stability.stability.min_n;
    row.plan = plan;
    rows.push_back(row);
  }
}

}  // namespace

VerificationResult run_verification(const std::vector<VerifyObject>& objects, const std::vector<PlanTip>& tips,
                                    const std::vector<VerifyPair>& pairs, const PlanTip& flat,
                                    const VerifyOptions& options, const std::filesystem::path& out_dir) {
  check_inputs(objects, tips, pairs);
  if (options.shard_count < 1 || options.shard_index >= options.shard_count) {
    throw InvalidInput("verify: shard " + std::to_string(options.shard_index) + "/" +
                       std::to_string(options.shard_count) + ": expected an index 0 ... count - 1 and a count >= 1");
  }
  const bool sharded = options.shard_count > 1;
  const bool batch = objects.size() > 1 || sharded;
  const std::vector<std::string> folders = object_folders(objects);
  std::vector<std::size_t> mine;
  for (std::size_t k = options.shard_index; k < objects.size(); k += options.shard_count) mine.push_back(k);
  Progress progress(options, mine.size() * (pairs.size() + 1));
  VerificationResult result;
  std::vector<PlanSummaryRow> rows;
  for (const std::size_t k : mine) {
    const std::filesystem::path dir = batch ? out_dir / folders[k] : out_dir;
    ObjectVerification ov = verify_object(objects[k], dir, tips, pairs, flat, options, progress);
    ov.json = dir / "plan.json";
    write_plan_json(ov.json, plan_file(ov, tips, pairs, flat, options));
    add_summary_rows(ov, k, (batch ? std::filesystem::path(folders[k]) / "plan.json" : "plan.json").string(), rows);
    result.objects.push_back(std::move(ov));
  }
  progress.finish();
  if (batch) {
    result.summary = out_dir / "summary.json";
    std::optional<PlanShard> shard;
    if (sharded) shard = PlanShard{options.shard_index, options.shard_count, objects.size()};
    write_plan_summary_json(result.summary, rows, shard);
  }
  return result;
}

namespace {

bool any_stability(const VerificationResult& result) {
  for (const ObjectVerification& ov : result.objects) {
    for (const PairVerification& pv : ov.pairs) {
      if (pv.stability.computed || pv.flat_stability.computed) return true;
    }
  }
  return false;
}

/// The stability cells of a plan: min_n (N) and the hold fraction, "-" when not computed.
std::string stability_cells(const PlanStability& s) {
  char buf[64];
  if (!s.computed) {
    std::snprintf(buf, sizeof buf, " %7s %5s", "-", "-");
  } else if (s.with_robustness) {
    std::snprintf(buf, sizeof buf, " %7.2f %5.2f", s.stability.min_n, s.robustness.hold_fraction);
  } else {
    std::snprintf(buf, sizeof buf, " %7.2f %5s", s.stability.min_n, "-");
  }
  return buf;
}

/// "designed holds more than flat on X of Y objects": objects where both were tested, and of those
/// where the best designed pair's min_n exceeds the flat baseline's.
std::string stability_verdict(const VerificationResult& result) {
  int tested = 0;
  int more = 0;
  for (const ObjectVerification& ov : result.objects) {
    if (ov.pairs.empty() || !ov.pairs.front().flat_stability.computed) continue;
    double best = -1;
    for (const PairVerification& pv : ov.pairs) {
      if (pv.stability.computed) best = std::max(best, pv.stability.stability.min_n);
    }
    if (best < 0) continue;
    ++tested;
    if (best > ov.pairs.front().flat_stability.stability.min_n) ++more;
  }
  return "designed holds more than flat on " + std::to_string(more) + " of " + std::to_string(tested) + " objects\n";
}

}  // namespace

std::string format_verification_summary(const VerificationResult& result) {
  std::string out;
  char line[640];
  int pair_width = 9;
  for (const ObjectVerification& ov : result.objects) {
    for (const PairVerification& pv : ov.pairs) {
      pair_width = std::max(pair_width, static_cast<int>(pv.tips[0].size() + pv.tips[1].size() + 1));
    }
  }
  pair_width = std::min(pair_width, 40);
  const bool stability = any_stability(result);
  const std::string stab_head = stability ? " stab N  hold" : "";
  std::snprintf(line, sizeof line, "%-22s %-*s %-8s %9s %13s %8s %8s%s | %-8s %9s %13s %8s%s\n", "object", pair_width,
                "pair", "feasible", "cost mm2", "rms mm 1/2", "contact", "pen mm", stab_head.c_str(), "flat",
                "cost mm2", "rms mm 1/2", "contact", stab_head.c_str());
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
      if (stability) {
        designed += stability_cells(pv.stability);
        flat += stability_cells(pv.flat_stability);
      }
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
  if (stability) out += stability_verdict(result);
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
