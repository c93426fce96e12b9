#pragma once
// Private to the CLI: the options `tipforge plan` and `tipforge check` share (objects, gripper,
// planner) and the code that runs the verification stage once the tips are built (plan.cpp).

#include "commands.hpp"
#include "tipforge/io/template_file.hpp"
#include "tipforge/plan/plan_tip.hpp"
#include "tipforge/plan/verify.hpp"
#include "tipforge/solid/mount.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tipforge::cli {

/// Flags common to plan and check. The planner's, the cloud's and the tips' flags are parsed
/// straight into their options structs, so their defaults are the structs' own.
struct VerifyCliOptions {
  std::vector<std::string> objects;         ///< --object / --objects
  std::string unit = "mm";                  ///< --unit of every object
  std::string out;                          ///< --out
  std::string gripper = "baxter_electric";  ///< --gripper name or .yaml
  int slot = 0;                             ///< --slot (0 = the model's default)
  std::string fingers;                      ///< --fingers (empty = the model's default)
  std::string mount;                        ///< --mount name or .yaml (default: the job's, else the gripper's)
  /// --levels, --iterations, --kappa, --centres, --seed, --threads, --min-opening, --max-opening,
  /// --pad-press (--contact-point and --no-collisions are applied by run_verify)
  PlanOptions plan;
  /// --epsilon: ε of eq. 11 for every pair; unset: each pair's from its tips' training grasps, at
  /// least plan.antipodal_tolerance (VerifyOptions::epsilon_from_training).
  std::optional<double> epsilon;
  PlanObjectOptions object;    ///< --sampling (seed and threads: those of `plan`)
  PlanTipOptions tip;          ///< --resolution
  bool contact_point = false;  ///< --contact-point (the paper's placement, δ = 0)
  bool no_collisions = false;  ///< --no-collisions
  bool no_ply = false;         ///< --no-ply
  /// --friction, --compliance, --pull-cap (the pull test, docs/stability.md; threads: --threads)
  StabilityOptions stability;
  std::optional<double> grip_force_n;  ///< --grip-force (default: the gripper model's grip_force_n)
  RobustnessOptions robustness;        ///< --perturb N (samples; 0 turns robustness off)
  bool no_stability = false;           ///< --no-stability
  std::string objective = "residual";  ///< --objective residual | stability
  int objective_candidates = 16;       ///< --objective-candidates N (VerifyOptions::objective_candidates)
  std::string shard;                   ///< --shard I/N (empty: every object)
};

/// Registers the shared flags on a subcommand.
void add_verify_options(CLI::App* command, VerifyCliOptions& options);

/// The template file of `name` (resolve_template_file under the context's templates folder).
/// \throws InvalidInput naming the flag when there is no such template (listing the available ones)
[[nodiscard]] std::filesystem::path resolve_template(const std::string& name, TemplateKind kind,
                                                     const std::string& flag, const Context& context);

/// The gripper setup of the flags.
[[nodiscard]] GripperSetup gripper_setup(const VerifyCliOptions& options, const Context& context);

/// "I/N" of --shard as (I, N).
/// \throws InvalidInput naming --shard unless I and N are whole numbers with 0 ≤ I < N
[[nodiscard]] std::pair<std::size_t, std::size_t> parse_shard(const std::string& text);

/// Plans every pair and the flat baseline on every object, prints the summary (stdout) and the
/// files written, and returns the exit code (0, or 4 when a pair has no feasible grasp). `design`,
/// `job_hash` and `inputs` (the files the tips came from, hashed) are recorded in plan.json.
[[nodiscard]] int run_verify(const VerifyCliOptions& options, const std::vector<PlanTip>& tips,
                             const std::vector<VerifyPair>& pairs, const PlanTip& flat, const GripperSetup& gripper,
                             VerifyCommand command, const std::string& design, const std::string& job_hash = {},
                             const std::vector<InputRecord>& inputs = {});

}  // namespace tipforge::cli
