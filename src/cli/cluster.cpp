// tipforge cluster JOB --out DIR: contact areas of the job's example grasps, their difference
// matrix and the exact clustering into contact primitives, K by the elbow (paper §III).

#include "commands.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/output_folder.hpp"
#include "tipforge/pipeline/cluster_stage.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace tipforge::cli {
namespace {

struct ClusterCommandOptions {
  std::string job;       ///< the job file
  std::string out;       ///< output folder
  unsigned threads = 0;  ///< 0 = all cores
};

int run_cluster(const ClusterCommandOptions& options) {
  const Job job = load_job(options.job);
  const OutputFolder out(options.out, OutputScope::whole_run);  // before any work; clears earlier outputs
  ClusterStageOptions stage;
  stage.threads = options.threads;
  const ClusterStageResult result = run_cluster_stage(job, options.out, stage);
  std::cout << format_cluster_summary(result);
  std::cout << "wrote " << (std::filesystem::path(options.out) / "clusters.json").string() << '\n';
  return 0;
}

}  // namespace

void add_cluster_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<ClusterCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "cluster", "Extract contact areas from the job's grasps and cluster them into contact primitives");
  command->add_option("job", options->job, "Job file (YAML, see docs/job-file.md)")->required()->type_name("JOB");
  command->add_option("--out", options->out, "Output folder (clusters.json, areas/*.ply, elbow.svg)")
      ->required()
      ->type_name("DIR");
  command->add_option("--threads", options->threads, "Worker threads (default: all cores; results do not depend on it)")
      ->type_name("N");
  command->callback([&context, options] { context.action = [options] { return run_cluster(*options); }; });
}

}  // namespace tipforge::cli
