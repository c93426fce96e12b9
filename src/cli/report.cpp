// tipforge report DIR [--plan FILE ...]: the design review page DIR/report/index.html (docs/report.md).

#include "commands.hpp"
#include "tipforge/report/report_page.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace tipforge::cli {
namespace {

struct ReportCommandOptions {
  std::string dir;                 ///< design folder
  std::vector<std::string> plans;  ///< --plan files
};

int run_report_command(const ReportCommandOptions& options, const Context& context) {
  ReportOptions report;
  report.templates_dir = context.templates_dir();
  for (const std::string& plan : options.plans) report.plan_files.emplace_back(plan);
  const ReportResult result = write_report(options.dir, report);
  for (const std::string& note : result.notes) std::cout << "note: " << note << '\n';
  std::cout << "design review page " << result.index_html.string() << " (" << result.images.size() << " pictures, "
            << result.numbers << " numbers from the JSON files)\n";
  return 0;
}

}  // namespace

int write_design_report(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& plan_files,
                        const Context& context) {
  ReportOptions report;
  report.templates_dir = context.templates_dir();
  report.plan_files = plan_files;
  const ReportResult result = write_report(dir, report);
  std::cout << "design review page " << result.index_html.string() << '\n';
  return 0;
}

void add_report_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<ReportCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "report", "Write the design review page DIR/report/index.html (offline HTML with its pictures)");
  command->add_option("dir", options->dir, "Folder written by 'tipforge design' (or cluster / fit / solid)")
      ->required()
      ->type_name("DIR");
  command
      ->add_option("--plan", options->plans,
                   "Verification result (plan.json of 'tipforge plan'); repeatable; default DIR/plan.json if present")
      ->type_name("FILE");
  command->callback(
      [&context, options] { context.action = [&context, options] { return run_report_command(*options, context); }; });
}

}  // namespace tipforge::cli
