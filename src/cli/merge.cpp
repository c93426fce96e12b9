// tipforge merge SHARD_DIR... --out DIR: the summary.json files of the shards of one batch
// (`tipforge plan --shard I/N`, docs/scale-out.md) merged into DIR/summary.json.

#include "tipforge/plan/merge.hpp"
#include "commands.hpp"
#include "tipforge/io/output_folder.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace tipforge::cli {
namespace {

struct MergeCommandOptions {
  std::vector<std::string> shards;  ///< the shards' --out folders
  std::string out;                  ///< --out
};

int run_merge(const MergeCommandOptions& options) {
  std::vector<std::filesystem::path> dirs(options.shards.begin(), options.shards.end());
  const OutputFolder out(options.out, OutputScope::whole_run);
  const MergedPlans merged = merge_plan_shards(dirs, options.out);
  std::cout << format_plan_summary_rows(merged.rows);
  std::cout << "merged " << merged.shards << " shards, " << merged.objects << " objects: wrote "
            << merged.summary.string() << '\n';
  return merged_exit_code(merged.rows);
}

}  // namespace

void add_merge_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<MergeCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "merge", "Merge the shards of a 'tipforge plan --shard I/N' batch into one summary (docs/scale-out.md)");
  command->add_option("shards", options->shards, "The --out folder of every shard")
      ->required()
      ->expected(1, -1)
      ->type_name("SHARD_DIR...");
  command->add_option("--out", options->out, "Folder of the merged summary.json")->required()->type_name("DIR");
  command->callback([&context, options] {
    (void)context;
    context.action = [options] { return run_merge(*options); };
  });
}

}  // namespace tipforge::cli
