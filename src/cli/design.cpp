// tipforge design JOB --out DIR (the main job: cluster, fit and solid in one go) and
// tipforge solid DIR (the last stage alone, from DIR/design.json).

#include "commands.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/output_folder.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/stage_files/design_file.hpp"
#include "tipforge/stage_files/provenance.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace tipforge::cli {
namespace {

struct DesignCommandOptions {
  std::string job;       ///< job file
  std::string out;       ///< output folder
  unsigned threads = 0;  ///< 0 = all cores
  bool report = false;   ///< --report: also write DIR/report/index.html
};

struct SolidCommandOptions {
  std::string dir;                   ///< folder with design.json
  std::string job;                   ///< job whose `solid` section applies (default: the one design.json names)
  std::optional<double> resolution;  ///< --resolution
  std::string mount;                 ///< --mount
};

int run_design_command(const DesignCommandOptions& options, const Context& context) {
  const Job job = load_job(options.job);
  const OutputFolder out(options.out, OutputScope::whole_run);  // before any work; clears earlier outputs
  DesignStageOptions stage;
  stage.cluster.threads = options.threads;
  stage.templates_dir = context.templates_dir();
  const DesignStageResult result = run_design(job, options.out, stage);
  std::cout << format_design_summary(result);
  std::cout << "printable fingertips in " << options.out << '\n';
  if (options.report) return write_design_report(options.out, {}, context);
  return 0;
}

int run_solid_command(const SolidCommandOptions& options, const Context& context) {
  const std::filesystem::path design_path = std::filesystem::path(options.dir) / "design.json";
  std::filesystem::path job_path = options.job;
  const Design design = load_design(design_path);
  if (job_path.empty() && !design.job_path.empty() && std::filesystem::is_regular_file(design.job_path)) {
    job_path = design.job_path;
  }
  SolidStageOptions stage;
  stage.templates_dir = context.templates_dir();
  if (!job_path.empty()) {
    const Job job = load_job(job_path);
    // The job design.json names has changed since: its solid section may not be this design's.
    // An explicit --job is the user's choice.
    if (options.job.empty()) {
      check_same_job(job_path.string(), job.hash, design_path.string(), design.job_hash);
    } else if (job.hash != design.job_hash) {
      log_warning("--job " + job_path.string() + " is not the job " + design_path.string() + " was made from (hash " +
                  job.hash + " vs " + design.job_hash + "): using its solid section");
    }
    stage = solid_stage_options_from_job(job, stage.templates_dir);
  }
  if (options.resolution) stage.solid.resolution_mm = *options.resolution;
  if (!options.mount.empty()) stage.mount = options.mount;
  // Checked before the folder is claimed (and its solids cleared), so a refused folder keeps them.
  const std::filesystem::path clusters = std::filesystem::path(options.dir) / "clusters.json";
  if (std::filesystem::is_regular_file(clusters))
    check_input_hash(design_path.string(), design.inputs, "clusters", clusters);
  const OutputFolder out(options.dir, OutputScope::from_solid);
  const SolidStageResult result = run_solid_stage(design_path, options.dir, stage);
  std::cout << format_solid_summary(result);
  return 0;
}

}  // namespace

void add_design_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<DesignCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "design", "The main job: cluster, fit and build printable fingertip solids (STL, 3MF) from a job file");
  command->add_option("job", options->job, "Job file (YAML, see docs/job-file.md)")->required()->type_name("JOB");
  command->add_option("--out", options->out, "Output folder")->required()->type_name("DIR");
  command->add_option("--threads", options->threads, "Worker threads (default: all cores)")->type_name("N");
  command->add_flag("--report", options->report, "Also write the design review page DIR/report/index.html");
  command->callback(
      [&context, options] { context.action = [&context, options] { return run_design_command(*options, context); }; });
}

void add_solid_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<SolidCommandOptions>();
  CLI::App* command = app.add_subcommand("solid", "Build, validate and write the printable solids of DIR/design.json");
  command->add_option("dir", options->dir, "Folder written by 'tipforge fit' or 'tipforge design'")
      ->required()
      ->type_name("DIR");
  command->add_option("--job", options->job, "Job whose 'solid' section applies (default: the job design.json names)")
      ->type_name("JOB");
  command->add_option("--resolution", options->resolution, "Print resolution of the pad surface, mm (default 0.2)")
      ->check(CLI::PositiveNumber);
  command->add_option("--mount", options->mount, "Mount template name or .yaml file (default baxter_electric)");
  command->callback(
      [&context, options] { context.action = [&context, options] { return run_solid_command(*options, context); }; });
}

}  // namespace tipforge::cli
