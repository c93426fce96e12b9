// tipforge plan --design DIR/design.json --object MESH [--objects A B …] [--unit U] [--pair I,II]…
// --out OUT: the best grasp of each tip pair and of the flat-tip baseline on novel objects
// (paper §V, Algorithm 2), with the collision check; OUT/plan.json and PLY point clouds.
// Also the code shared with `tipforge check` (verify_cli.hpp).

#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/template_file.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/stage_files/design_file.hpp"
#include "tipforge/stage_files/provenance.hpp"
#include "verify_cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <system_error>
#include <tuple>
#include <utility>

namespace tipforge::cli {

namespace {

/// --pad-press accepts any depth ≥ 0, "inf" included.
std::string check_press(std::string& value) {
  try {
    return std::stod(value) >= 0 ? std::string() : "expected a depth >= 0 mm, got " + value;
  } catch (const std::exception&) {
    return "expected a depth >= 0 mm (or inf), got " + value;
  }
}

void add_gripper_options(CLI::App* command, VerifyCliOptions& o) {
  command->add_option("--gripper", o.gripper, "Gripper model: a name under templates/grippers/ or a .yaml file")
      ->type_name("NAME")
      ->capture_default_str();
  command->add_option("--slot", o.slot, "Finger slot on the gripper base (default: the model's, 2 for Baxter)")
      ->type_name("N");
  command->add_option("--fingers", o.fingers, "Finger type of the gripper model (Baxter: narrow or wide)")
      ->type_name("TYPE");
  command->add_option("--mount", o.mount, "Mount template the tips sit on (default: the job's, else the gripper's)")
      ->type_name("NAME");
}

/// The planner's flags, bound to PlanOptions: the help shows the struct's defaults.
void add_planner_options(CLI::App* command, PlanOptions& plan, std::optional<double>& epsilon) {
  command->add_option("--levels", plan.levels, "Hierarchy levels L")->check(CLI::Range(1, 10))->capture_default_str();
  command->add_option("--iterations", plan.iterations, "Samples per range and level, iter")
      ->check(CLI::Range(2, 200))
      ->capture_default_str();
  command->add_option("--kappa", plan.kappa, "Range reduction per level")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  command
      ->add_option("--epsilon", epsilon,
                   "Antipodal tolerance of eq. 11, |n1 + n2| <= epsilon, for every pair (default: each pair's "
                   "largest |n1 + n2| over its tips' training grasps, at least " +
                       format_number(plan.antipodal_tolerance, 3) + ")")
      ->check(CLI::Range(0.0, 2.0));
  command->add_option("--centres", plan.centre_count, "Grasp centres around the centroid")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--seed", plan.seed, "Seed of the grasp centres and the cloud")->capture_default_str();
  command->add_option("--threads", plan.threads, "Worker threads (0: all cores; results do not depend on it)")
      ->capture_default_str();
  command->add_option("--min-opening", plan.min_opening_mm, "Override the gripper's minimum opening Omega1, mm");
  command->add_option("--max-opening", plan.max_opening_mm, "Override the gripper's maximum opening Omega2, mm");
  command
      ->add_option("--pad-press", plan.pad_press_mm,
                   "How far a pad may press into the object past touching, mm (0: rigid; inf: least squares)")
      ->type_name("MM")
      ->check(CLI::Validator(check_press, "MM >= 0"))
      ->capture_default_str();
}

/// The pull test's flags (docs/stability.md), parsed into the stability and robustness options.
void add_stability_options(CLI::App* command, VerifyCliOptions& o) {
  command->add_option("--friction", o.stability.friction, "Pull test: Coulomb friction mu between pad and object")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  command
      ->add_option("--grip-force", o.grip_force_n,
                   "Pull test: grip force per finger, N (default: the gripper model's grip_force_n)")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--compliance", o.stability.compliance_mm,
                   "Pull test: pad points within this signed distance of the object touch, mm")
      ->check(CLI::Range(0.0, 20.0))
      ->capture_default_str();
  command->add_option("--pull-cap", o.stability.pull_cap_n, "Pull test: pulls are reported at most this, N")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command
      ->add_option("--perturb", o.robustness.samples,
                   "Pull test: perturbed executions per grasp (sigma 1 mm, 3 deg; 0: off)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  command->add_flag("--no-stability", o.no_stability, "Skip the pull test (stability and robustness)");
  command
      ->add_option("--objective", o.objective,
                   "Grasp choice: residual (eq. 12, the paper) or stability (of the 16 best by eq. 12, the one "
                   "holding best)")
      ->check(CLI::IsMember({"residual", "stability"}))
      ->capture_default_str();
  command
      ->add_option("--objective-candidates", o.objective_candidates,
                   "With --objective stability: how many of the best candidates by eq. 12 get the pull test")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
}

}  // namespace

void add_verify_options(CLI::App* command, VerifyCliOptions& o) {
  command->add_option("--object", o.objects, "Object mesh to plan on (repeatable)")->type_name("MESH");
  command->add_option("--objects", o.objects, "Several object meshes (batch: a progress bar and a summary table)")
      ->type_name("MESH...")
      ->expected(1, -1);
  command->add_option("--unit", o.unit, "Unit of the object meshes: m, cm, mm or a scale to mm (YCB: m)")
      ->capture_default_str();
  command->add_option("--out", o.out, "Output folder (plan.json, PLY point clouds)")->required()->type_name("DIR");
  add_gripper_options(command, o);
  add_planner_options(command, o.plan, o.epsilon);
  command->add_option("--sampling", o.object.sampling_mm, "Spacing of the sampled object cloud, mm")
      ->check(CLI::Range(0.05, 50.0))
      ->capture_default_str();
  command
      ->add_option("--resolution", o.tip.resolution_mm,
                   "Spacing of the discretised tip surface, mm (default: 0.5 on pads up to 15 x 20 mm, "
                   "0.5 * sqrt(area / 300 mm2) on larger ones, at most 0.75)")
      ->check(CLI::Range(0.01, 5.0));
  command->add_flag("--contact-point", o.contact_point,
                    "Place each tip with S = 0 at the contact point, as the paper (no pad offset)");
  command->add_flag("--no-collisions", o.no_collisions, "Skip the collision check");
  command->add_flag("--no-ply", o.no_ply, "Do not write the PLY point clouds");
  command
      ->add_option("--shard", o.shard,
                   "Plan only every N-th object starting at I (0 <= I < N); merge the shards with 'tipforge merge' "
                   "(docs/scale-out.md)")
      ->type_name("I/N");
  add_stability_options(command, o);
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto whole = [](const std::string& part, std::size_t& value) {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) return false;
    value = std::stoul(part);
    return true;
  };
  std::size_t index = 0;
  std::size_t count = 0;
  if (slash == std::string::npos || !whole(text.substr(0, slash), index) || !whole(text.substr(slash + 1), count) ||
      count < 1 || index >= count) {
    throw InvalidInput("--shard: expected I/N with whole numbers 0 <= I < N (e.g. 0/4 ... 3/4), got '" + text + "'");
  }
  return {index, count};
}

std::filesystem::path resolve_template(const std::string& name, TemplateKind kind, const std::string& flag,
                                       const Context& context) {
  return resolve_template_file(name, context.templates_dir(), kind, flag);
}

GripperSetup gripper_setup(const VerifyCliOptions& options, const Context& context) {
  GripperSetup setup;
  setup.model = load_gripper_model(resolve_template(options.gripper, TemplateKind::gripper, "--gripper", context));
  setup.configuration.slot = options.slot;
  setup.configuration.fingers = options.fingers;
  try {
    (void)resolved_slot(setup.model, setup.configuration);
    (void)finger_type(setup.model, setup.configuration);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("--slot / --fingers: ") + e.what());
  }
  return setup;
}

namespace {

/// A progress bar on stderr when it is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO) != 0) {}
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar() {
    if (enabled_ && drawn_) std::cerr << '\n';
  }
  void update(std::size_t done, std::size_t total, const std::string& what) {
    if (!enabled_) return;
    constexpr int width = 30;
    const int filled = total == 0 ? width : static_cast<int>(width * done / total);
    std::string text = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
                       std::string(static_cast<std::size_t>(width - filled), ' ') + "] " + std::to_string(done) + "/" +
                       std::to_string(total) + " " + what;
    if (text.size() < last_) text += std::string(last_ - text.size(), ' ');
    last_ = text.size();
    std::cerr << text << std::flush;
    drawn_ = true;
  }

 private:
  bool enabled_ = false;
  bool drawn_ = false;
  std::size_t last_ = 0;
};

}  // namespace

int run_verify(const VerifyCliOptions& options, const std::vector<PlanTip>& tips, const std::vector<VerifyPair>& pairs,
               const PlanTip& flat, const GripperSetup& gripper, VerifyCommand command, const std::string& design,
               const std::string& job_hash, const std::vector<InputRecord>& inputs) {
  if (options.objects.empty()) {
    throw InvalidInput("--object: expected at least one object mesh (--object or --objects)");
  }
  const double scale = parse_length_unit(options.unit, "--unit");
  std::vector<VerifyObject> objects;
  for (const std::string& path : options.objects) objects.push_back(VerifyObject{path, scale, options.unit});
  VerifyOptions verify;
  verify.plan = options.plan;
  if (options.epsilon) {
    verify.plan.antipodal_tolerance = *options.epsilon;
    verify.epsilon_from_training = false;
  }
  verify.plan.check_collisions = !options.no_collisions;
  if (options.contact_point) verify.plan.placement = PadPlacement::contact_point;
  verify.object = options.object;
  verify.object.seed = options.plan.seed;  // --seed and --threads serve both
  verify.object.threads = options.plan.threads;
  verify.gripper = gripper;
  if (options.no_stability) {
    verify.stability.reset();
  } else {
    verify.stability = options.stability;
    verify.stability->threads = options.plan.threads;
    if (options.grip_force_n) {
      verify.stability->grip_force_n = *options.grip_force_n;
    } else if (gripper.model.grip_force_n > 0) {
      verify.stability->grip_force_n = gripper.model.grip_force_n;
    } else {
      log_warning(gripper.model.path.string() + " gives no grip_force_n: the pull test uses " +
                  std::to_string(verify.stability->grip_force_n) + " N per finger (set it there or with --grip-force)");
    }
    verify.robustness = options.robustness;
    verify.robustness.seed = options.plan.seed;
  }
  verify.objective = from_string<PlanObjective>(options.objective, "--objective");
  verify.objective_candidates = options.objective_candidates;
  if (verify.objective == PlanObjective::stability && options.no_stability) {
    throw InvalidInput("--objective stability: needs the pull test (drop --no-stability)");
  }
  verify.write_ply = !options.no_ply;
  if (!options.shard.empty()) std::tie(verify.shard_index, verify.shard_count) = parse_shard(options.shard);
  verify.command = command;
  verify.design = design;
  verify.job_hash = job_hash;
  verify.inputs = inputs;
  ProgressBar bar(objects.size() > 1 || pairs.size() > 1);
  verify.progress = [&bar](std::size_t done, std::size_t total, const std::string& what) {
    bar.update(done, total, what);
  };
  const VerificationResult result = run_verification(objects, tips, pairs, flat, verify, options.out);
  bar.update(1, 1, "done");
  std::cout << format_verification_summary(result);
  for (const ObjectVerification& ov : result.objects) std::cout << "wrote " << ov.json.string() << '\n';
  if (!result.summary.empty()) std::cout << "wrote " << result.summary.string() << '\n';
  return verification_exit_code(result);
}

namespace {

struct PlanCommandOptions {
  VerifyCliOptions verify;
  std::string design;              ///< --design
  std::vector<std::string> pairs;  ///< --pair A,B (repeatable)
  bool report = false;             ///< --report: the design folder's review page with these results
};

/// Splits "I,II" into two names.
std::pair<std::string, std::string> split_pair(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos || comma == 0 ||
      comma + 1 == text.size()) {
    throw InvalidInput("--pair: expected two tip names separated by a comma, e.g. I,II; got '" + text + "'");
  }
  return {text.substr(0, comma), text.substr(comma + 1)};
}

int run_plan(const PlanCommandOptions& options, const Context& context) {
  const Design design = load_design(options.design);
  const GripperSetup gripper = gripper_setup(options.verify, context);
  // The mount and print resolution the tips were (or will be) printed with: the job's solid section
  // when design.json names a readable job, else the gripper's mount.
  std::string mount_name = gripper.model.mount;
  std::map<std::string, std::string> overrides;
  PlanTipOptions tip_options = options.verify.tip;
  std::error_code ec;
  if (!design.job_path.empty() && std::filesystem::is_regular_file(design.job_path, ec)) {
    const Job job = load_job(design.job_path);
    // The tips were printed with the solid section of the job the design was made from.
    check_same_job(design.job_path, job.hash, options.design, design.job_hash);
    const SolidStageOptions solid = solid_stage_options_from_job(job, context.templates_dir());
    mount_name = solid.mount;
    overrides = solid.mount_overrides;
    tip_options.print_resolution_mm = solid.solid.resolution_mm;
  }
  if (!options.verify.mount.empty()) mount_name = options.verify.mount;
  const MountTemplate mount =
      load_mount_template(resolve_template(mount_name, TemplateKind::mount, "--mount", context), overrides);

  std::vector<std::string> names;
  std::vector<std::pair<std::string, std::string>> wanted;
  for (const std::string& text : options.pairs) wanted.push_back(split_pair(text));
  if (wanted.empty()) {
    if (design.tips.empty()) throw InvalidInput(options.design + ": the design has no tip to plan with");
    wanted.emplace_back(design.tips.front().name, design.tips.front().name);
  }
  std::vector<PlanTip> tips;
  std::vector<VerifyPair> pairs;
  const auto tip_index = [&](const std::string& name) {
    const auto found = std::find(names.begin(), names.end(), name);
    if (found != names.end()) return static_cast<std::size_t>(found - names.begin());
    const DesignedTip tip = find_tip(design, name);
    tips.push_back(plan_tip_from_printed_pad(tip.name, printed_pad(tip, design), design.depth_mm, mount, tip_options));
    if (!tip.support) tips.back().support = nullptr;  // a design without a support: all contacts designed
    tips.back().source = options.design + " tip " + tip.name;
    tips.back().training_antipodal = tip.training_antipodal;
    tips.back().training_antipodal_source = tip.training_antipodal_area;
    names.push_back(name);
    return tips.size() - 1;
  };
  pairs.reserve(wanted.size());
  for (const auto& [a, b] : wanted) pairs.push_back(VerifyPair{tip_index(a), tip_index(b)});
  const PlanTip flat = flat_plan_tip(design.pad, design.depth_mm, mount, tip_options);
  const std::vector<InputRecord> inputs{{"design", options.design, file_content_hash(options.design)}};
  const int code = run_verify(options.verify, tips, pairs, flat, gripper, VerifyCommand::plan, options.design,
                              design.job_hash, inputs);
  if (options.report) {
    const std::filesystem::path design_dir = std::filesystem::path(options.design).parent_path();
    (void)write_design_report(design_dir.empty() ? "." : design_dir, {options.verify.out}, context);
  }
  return code;
}

}  // namespace

void add_plan_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<PlanCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "plan", "Plan the best grasp of tip pairs of a design on novel objects, against flat tips (paper §V)");
  command->add_option("--design", options->design, "design.json written by 'tipforge fit' or 'tipforge design'")
      ->required()
      ->type_name("FILE");
  command->add_option("--pair", options->pairs, "Tip pair, e.g. I,II (repeatable; default: the first tip twice)")
      ->type_name("A,B");
  add_verify_options(command, options->verify);
  command->add_flag("--report", options->report,
                    "Also write the design review page (design.json's folder/report/index.html) with these results");
  command->callback(
      [&context, options] { context.action = [&context, options] { return run_plan(*options, context); }; });
}

}  // namespace tipforge::cli
