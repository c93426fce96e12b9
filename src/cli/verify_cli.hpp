#pragma once
// Private to the CLI: the options `tipforge plan` and `tipforge check` share (objects, gripper,
// planner) and the code that runs the verification stage once the tips are built (plan.cpp).

#include "commands.hpp"
#include "tipforge/plan/verify.hpp"
#include "tipforge/solid/mount.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tipforge::cli {

/// Flags common to plan and check.
struct VerifyCliOptions {
  std::vector<std::string> objects;         ///< --object / --objects
  std::string unit = "mm";                  ///< --unit of every object
  std::string out;                          ///< --out
  std::string gripper = "baxter_electric";  ///< --gripper name or .yaml
  int slot = 0;                             ///< --slot (0 = the model's default)
  std::string fingers;                      ///< --fingers (empty = the model's default)
  std::string mount;                        ///< --mount name or .yaml (default: the job's, else the gripper's)
  int levels = 3;                           ///< --levels
  int iterations = 10;                      ///< --iterations
  double kappa = 4;                         ///< --kappa
  double epsilon = 0.35;                    ///< --epsilon
  int centres = 3;                          ///< --centres
  std::uint64_t seed = 1;                   ///< --seed
  unsigned threads = 0;                     ///< --threads
  double sampling = 1.5;                    ///< --sampling (cloud spacing, mm)
  double resolution = 0.5;                  ///< --resolution (τ spacing, mm)
  std::optional<double> min_opening;        ///< --min-opening (Ω1 override)
  std::optional<double> max_opening;        ///< --max-opening (Ω2 override)
  double pad_press = 0.5;                   ///< --pad-press (mm a pad may press in past touching)
  bool contact_point = false;               ///< --contact-point (the paper's placement, δ = 0)
  bool no_collisions = false;               ///< --no-collisions
  bool no_ply = false;                      ///< --no-ply
};

/// Registers the shared flags on a subcommand.
void add_verify_options(CLI::App* command, VerifyCliOptions& options);

/// Resolves a template name under <templates>/<kind>/ or a .yaml path.
/// \throws InvalidInput naming the flag when there is no such template (listing the available ones)
[[nodiscard]] std::filesystem::path resolve_template(const std::string& name, const std::string& kind,
                                                     const std::string& flag, const Context& context);

/// The gripper setup of the flags.
[[nodiscard]] GripperSetup gripper_setup(const VerifyCliOptions& options, const Context& context);

/// Plans every pair and the flat baseline on every object, prints the summary (stdout) and the
/// files written, and returns the exit code (0, or 4 when a pair has no feasible grasp).
[[nodiscard]] int run_verify(const VerifyCliOptions& options, const std::vector<PlanTip>& tips,
                             const std::vector<VerifyPair>& pairs, const PlanTip& flat, const GripperSetup& gripper,
                             const std::string& command, const std::string& design);

}  // namespace tipforge::cli
