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

/// --plate, --gcode, --print-profile, --plate-orientation (docs/printing.md).
struct PrintFlags {
  bool plate = false;
  bool gcode = false;
  std::string profile;
  std::string orientation = "pad_up";

  [[nodiscard]] PlateStageOptions options() const {
    PlateStageOptions o;
    o.plate = plate || gcode;
    o.gcode = gcode;
    o.profile = profile;
    o.layout.orientation = orientation == "on_side" ? PrintOrientation::on_side : PrintOrientation::pad_up;
    return o;
  }
};

void add_print_flags(CLI::App* command, PrintFlags& flags) {
  command->add_flag("--plate", flags.plate,
                    "Also write plate.3mf: every tip twice (one per finger) laid out pad up, named, in mm");
  command->add_flag("--gcode", flags.gcode,
                    "Also slice the plate with prusa-slicer into plate.gcode and report print time and filament "
                    "(implies --plate)");
  command
      ->add_option("--print-profile", flags.profile,
                   "PrusaSlicer profile for --gcode (default: templates/print/tpu95a_prusaslicer.ini)")
      ->type_name("INI");
  command->add_option("--plate-orientation", flags.orientation, "How the tips lie on the bed: pad_up or on_side")
      ->check(CLI::IsMember({"pad_up", "on_side"}))
      ->capture_default_str();
}

struct DesignCommandOptions {
  std::string job;       ///< job file
  std::string out;       ///< output folder
  unsigned threads = 0;  ///< 0 = all cores
  bool report = false;   ///< --report: also write DIR/report/index.html
  PrintFlags print;      ///< --plate, --gcode
};

struct SolidCommandOptions {
  std::string dir;                   ///< folder with design.json
  std::string job;                   ///< job whose `solid` section applies (default: the one design.json names)
  std::optional<double> resolution;  ///< --resolution
  std::string mount;                 ///< --mount
  PrintFlags print;                  ///< --plate, --gcode
};

int run_design_command(const DesignCommandOptions& options, const Context& context) {
  const Job job = load_job(options.job);
  DesignStageOptions stage;
  stage.cluster.threads = options.threads;
  stage.templates_dir = context.templates_dir();
  stage.print = options.print.options();
  if (stage.print.gcode) (void)resolve_print_profile(stage.print, stage.templates_dir);  // a refused run keeps DIR
  const OutputFolder out(options.out, OutputScope::whole_run);  // before any work; clears earlier outputs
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
  stage.print = options.print.options();
  // Checked before the folder is claimed (and its solids cleared), so a refused folder keeps them.
  const std::filesystem::path clusters = std::filesystem::path(options.dir) / "clusters.json";
  if (std::filesystem::is_regular_file(clusters))
    check_input_hash(design_path.string(), design.inputs, "clusters", clusters);
  if (stage.print.gcode) (void)resolve_print_profile(stage.print, stage.templates_dir);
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
  add_print_flags(command, options->print);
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
  add_print_flags(command, options->print);
  command->callback(
      [&context, options] { context.action = [&context, options] { return run_solid_command(*options, context); }; });
}

}  // namespace tipforge::cli
