// tipforge fit DIR: one Bézier fingertip surface per contact primitive of DIR/clusters.json, the
// flat-tip baseline, residual maps and DIR/design.json (paper §IV).

#include "commands.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/output_folder.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/pipeline/fit_stage.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace tipforge::cli {
namespace {

struct FitCommandOptions {
  std::string dir;                                ///< folder with clusters.json
  std::string parameterisation = "height_field";  ///< height_field | paper
  double resolution_mm = 0.25;                    ///< τ(ρ) spacing
};

int run_fit(const FitCommandOptions& options) {
  FitStageOptions stage;
  stage.fit.parameterisation =
      options.parameterisation == "paper" ? SurfaceParameterisation::paper : SurfaceParameterisation::height_field;
  stage.fit.resolution_mm = options.resolution_mm;
  // Inputs first: a refused folder (e.g. an area PLY of another run) keeps its earlier outputs.
  const FitStageInput input = load_fit_stage_input(options.dir);
  const OutputFolder out(options.dir, OutputScope::from_fit);
  const FitStageResult result = run_fit_stage(input, options.dir, stage);
  std::cout << format_fit_summary(result);
  std::cout << "wrote " << result.design.path.string() << '\n';
  return 0;
}

}  // namespace

void add_fit_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<FitCommandOptions>();
  CLI::App* command =
      app.add_subcommand("fit", "Fit a fingertip surface to each contact primitive of DIR/clusters.json");
  command->add_option("dir", options->dir, "Folder written by 'tipforge cluster'")->required()->type_name("DIR");
  command
      ->add_option("--parameterisation", options->parameterisation,
                   "height_field (16 heights, default) or paper (48 coordinates, eq. 8 constraints)")
      ->check(CLI::IsMember({"height_field", "paper"}));
  command->add_option("--resolution", options->resolution_mm, "Spacing of the discretised surface, mm (default 0.25)")
      ->check(CLI::PositiveNumber);
  command->callback([&context, options] { context.action = [options] { return run_fit(*options); }; });
}

}  // namespace tipforge::cli
