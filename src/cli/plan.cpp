// tipforge plan --design DIR/design.json --object MESH [--objects A B …] [--unit U] [--pair I,II]…
// --out OUT: the best grasp of each tip pair and of the flat-tip baseline on novel objects
// (paper §V, Algorithm 2), with the collision check; OUT/plan.json and PLY point clouds.
// Also the code shared with `tipforge check` (verify_cli.hpp).

#include "tipforge/core/errors.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/pipeline/design_file.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "verify_cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <system_error>

namespace tipforge::cli {

void add_verify_options(CLI::App* command, VerifyCliOptions& o) {
  command->add_option("--object", o.objects, "Object mesh to plan on (repeatable)")->type_name("MESH");
  command->add_option("--objects", o.objects, "Several object meshes (batch: a progress bar and a summary table)")
      ->type_name("MESH...")
      ->expected(1, -1);
  command->add_option("--unit", o.unit, "Unit of the object meshes: m, cm, mm or a scale to mm (default mm; YCB: m)");
  command->add_option("--out", o.out, "Output folder (plan.json, PLY point clouds)")->required()->type_name("DIR");
  command->add_option("--gripper", o.gripper, "Gripper model: a name under templates/grippers/ or a .yaml file")
      ->type_name("NAME");
  command->add_option("--slot", o.slot, "Finger slot on the gripper base (default: the model's, 2 for Baxter)")
      ->type_name("N");
  command->add_option("--fingers", o.fingers, "Finger type of the gripper model (Baxter: narrow or wide)")
      ->type_name("TYPE");
  command->add_option("--mount", o.mount, "Mount template the tips sit on (default: the job's, else the gripper's)")
      ->type_name("NAME");
  command->add_option("--levels", o.levels, "Hierarchy levels L (default 3)")->check(CLI::Range(1, 10));
  command->add_option("--iterations", o.iterations, "Samples per range and level, iter (default 10)")
      ->check(CLI::Range(2, 200));
  command->add_option("--kappa", o.kappa, "Range reduction per level (default 4)")->check(CLI::Range(1.0, 100.0));
  command->add_option("--epsilon", o.epsilon, "Antipodal tolerance of eq. 11, |n1 + n2| <= epsilon (default 0.35)")
      ->check(CLI::Range(0.0, 2.0));
  command->add_option("--centres", o.centres, "Grasp centres around the centroid (default 3)")
      ->check(CLI::Range(1, 1000));
  command->add_option("--seed", o.seed, "Seed of the grasp centres and the cloud (default 1)");
  command->add_option("--threads", o.threads, "Worker threads (default: all cores; results do not depend on it)");
  command->add_option("--sampling", o.sampling, "Spacing of the sampled object cloud, mm (default 1.5)")
      ->check(CLI::Range(0.05, 50.0));
  command->add_option("--resolution", o.resolution, "Spacing of the discretised tip surface, mm (default 0.5)")
      ->check(CLI::Range(0.01, 5.0));
  command->add_option("--min-opening", o.min_opening, "Override the gripper's minimum opening Omega1, mm");
  command->add_option("--max-opening", o.max_opening, "Override the gripper's maximum opening Omega2, mm");
  command
      ->add_option("--pad-press", o.pad_press,
                   "How far a pad may press into the object past touching, mm (default 0.5; 0: rigid; inf: "
                   "least squares)")
      ->type_name("MM")
      ->check(CLI::Validator(
          [](std::string& value) {
            try {
              return std::stod(value) >= 0 ? std::string() : "expected a depth >= 0 mm, got " + value;
            } catch (const std::exception&) {
              return "expected a depth >= 0 mm (or inf), got " + value;
            }
          },
          "MM >= 0"));
  command->add_flag("--contact-point", o.contact_point,
                    "Place each tip with S = 0 at the contact point, as the paper (no pad offset)");
  command->add_flag("--no-collisions", o.no_collisions, "Skip the collision check");
  command->add_flag("--no-ply", o.no_ply, "Do not write the PLY point clouds");
}

std::filesystem::path resolve_template(const std::string& name, const std::string& kind, const std::string& flag,
                                       const Context& context) {
  std::error_code ec;
  std::filesystem::path as_path(name);
  if (as_path.extension() == ".yaml" || as_path.extension() == ".yml") {
    if (!std::filesystem::is_regular_file(as_path, ec)) {
      throw InvalidInput(flag + ": template file " + name + " not found");
    }
    return as_path;
  }
  const std::filesystem::path dir = context.templates_dir() / kind;
  std::filesystem::path file = dir / (name + ".yaml");
  if (std::filesystem::is_regular_file(file, ec)) return file;
  std::string names;
  if (std::filesystem::is_directory(dir, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".yaml") names += (names.empty() ? "" : ", ") + entry.path().stem().string();
    }
  }
  throw InvalidInput(flag + ": no " + kind + " template '" + name + "' in " + dir.string() +
                     (names.empty() ? "" : " (available: " + names + ")"));
}

GripperSetup gripper_setup(const VerifyCliOptions& options, const Context& context) {
  GripperSetup setup;
  setup.model = load_gripper_model(resolve_template(options.gripper, "grippers", "--gripper", context));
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
               const PlanTip& flat, const GripperSetup& gripper, const std::string& command,
               const std::string& design) {
  if (options.objects.empty())
    throw InvalidInput("--object: expected at least one object mesh (--object or --objects)");
  const double scale = parse_length_unit(options.unit, "--unit");
  std::vector<VerifyObject> objects;
  for (const std::string& path : options.objects) objects.push_back(VerifyObject{path, scale, options.unit});
  VerifyOptions verify;
  verify.plan.levels = options.levels;
  verify.plan.iterations = options.iterations;
  verify.plan.kappa = options.kappa;
  verify.plan.antipodal_tolerance = options.epsilon;
  verify.plan.centres = options.centres;
  verify.plan.seed = options.seed;
  verify.plan.threads = options.threads;
  verify.plan.min_opening_mm = options.min_opening;
  verify.plan.max_opening_mm = options.max_opening;
  verify.plan.check_collisions = !options.no_collisions;
  verify.plan.pad_press_mm = options.pad_press;
  verify.plan.placement = options.contact_point ? PadPlacement::contact_point : PadPlacement::pressed;
  verify.object.sampling_mm = options.sampling;
  verify.object.seed = options.seed;
  verify.object.threads = options.threads;
  verify.gripper = gripper;
  verify.write_ply = !options.no_ply;
  verify.command = command;
  verify.design = design;
  ProgressBar bar(objects.size() > 1 || pairs.size() > 1);
  verify.progress = [&bar](std::size_t done, std::size_t total, const std::string& what) {
    bar.update(done, total, what);
  };
  VerificationResult result;
  { result = run_verification(objects, tips, pairs, flat, verify, options.out); }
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
  PlanTipOptions tip_options;
  tip_options.resolution_mm = options.verify.resolution;
  std::error_code ec;
  if (!design.job_path.empty() && std::filesystem::is_regular_file(design.job_path, ec)) {
    const Job job = load_job(design.job_path);
    const SolidStageOptions solid = solid_stage_options_from_job(job, context.templates_dir());
    mount_name = solid.mount;
    overrides = solid.mount_overrides;
    tip_options.print_resolution_mm = solid.solid.resolution_mm;
  }
  if (!options.verify.mount.empty()) mount_name = options.verify.mount;
  const MountTemplate mount =
      load_mount_template(resolve_template(mount_name, "mounts", "--mount", context), overrides);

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
    tips.push_back(plan_tip_from_patch(tip.name, tip.surface, design.depth_mm, mount, tip_options));
    tips.back().source = options.design + " tip " + tip.name;
    names.push_back(name);
    return tips.size() - 1;
  };
  pairs.reserve(wanted.size());
  for (const auto& [a, b] : wanted) pairs.push_back(VerifyPair{tip_index(a), tip_index(b)});
  const PlanTip flat = flat_plan_tip(design.pad, design.depth_mm, mount, tip_options);
  const int code = run_verify(options.verify, tips, pairs, flat, gripper, "plan", options.design);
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
