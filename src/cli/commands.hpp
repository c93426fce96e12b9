#pragma once
// Private to the CLI: the context shared by all subcommands and the registration function of each
// subcommand. To add a subcommand `foo`: write foo.cpp defining add_foo_command, declare it here
// and call it in main.cpp.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

namespace tipforge::cli {

/// State shared by the subcommands: global flags and the action the chosen subcommand sets.
struct Context {
  std::filesystem::path executable;                         ///< path of this program (for templates/)
  std::optional<std::filesystem::path> templates_override;  ///< --templates DIR
  bool verbose = false;                                     ///< -v/--verbose
  bool quiet = false;                                       ///< -q/--quiet
  /// Set by the subcommand's parse callback, run by main() once parsing succeeded; returns the
  /// exit code. Library errors thrown from it are turned into exit codes by main().
  std::function<int()> action;

  /// The templates/ folder (find_templates_dir of tipforge/core/version.hpp).
  /// \throws InvalidInput when --templates is not a folder or no templates folder is found
  [[nodiscard]] std::filesystem::path templates_dir() const;
};

/// `tipforge inspect MESH [--unit U] [--json]`: topology and size report of a mesh.
void add_inspect_command(CLI::App& app, Context& context);

/// `tipforge shapes --out DIR [--format stl|3mf|ply] | --list`: writes the built-in training shapes.
void add_shapes_command(CLI::App& app, Context& context);

/// `tipforge cluster JOB --out DIR`: contact areas, difference matrix, exact clustering, elbow.
void add_cluster_command(CLI::App& app, Context& context);

/// `tipforge fit DIR`: Bézier surface per primitive, residual maps, design.json.
void add_fit_command(CLI::App& app, Context& context);

/// `tipforge design JOB --out DIR`: cluster, fit and solid in one go (the main job).
void add_design_command(CLI::App& app, Context& context);

/// `tipforge solid DIR`: the printable solids of DIR/design.json.
void add_solid_command(CLI::App& app, Context& context);

/// `tipforge plan --design DIR/design.json --object MESH --out OUT`: grasp planning with a design's tips.
void add_plan_command(CLI::App& app, Context& context);

/// `tipforge check --tip A.stl [--tip B.stl] --object MESH --out OUT`: the same for printed tips.
void add_check_command(CLI::App& app, Context& context);

/// `tipforge mount-check --gripper NAME --finger MESH [--mount NAME] [--tip TIP.stl]`: a tip on the
/// maker's finger mesh (intersection, clearance, opening range; exit 4 when they collide).
void add_mount_check_command(CLI::App& app, Context& context);

/// `tipforge merge SHARD_DIR... --out DIR`: the shards of a `plan --shard I/N` batch in one summary.
void add_merge_command(CLI::App& app, Context& context);

/// `tipforge report DIR [--plan FILE]...`: the design review page DIR/report/index.html.
void add_report_command(CLI::App& app, Context& context);

/// Writes the review page of `dir` (the `--report` flag of design and plan); prints its path.
/// \throws as write_report (tipforge/report/report_page.hpp)
int write_design_report(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& plan_files,
                        const Context& context);

}  // namespace tipforge::cli
