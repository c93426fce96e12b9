// tipforge: one executable, one subcommand per stage (docs/architecture.md). Exit codes: 0 ok, 1 usage,
// 2 input or I/O, 3 algorithm could not meet its contract, 4 a verification found the design
// wanting (returned by the verifying subcommands themselves).

#include "commands.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/text_match.hpp"
#include "tipforge/core/version.hpp"

#include <exception>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

namespace tipforge::cli {

std::filesystem::path Context::templates_dir() const {
  return find_templates_dir(templates_override, executable);
}

namespace {

std::filesystem::path running_executable(const char* argv0) {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return self;
  return argv0 != nullptr ? std::filesystem::path(argv0) : std::filesystem::path();
}

std::vector<std::string> command_list(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(command->get_name());
  }
  return names;
}

std::string command_names(const CLI::App& app) {
  return join_words(command_list(app));
}

/// Exit code 1 with a message when no subcommand was chosen or arguments were left over (an
/// unknown command, an unknown option); else 0.
int check_command(const CLI::App& app) {
  const std::vector<std::string> extras = app.remaining();
  const bool chose = !app.get_subcommands().empty();
  std::string message;
  if (!chose && !extras.empty() && !extras.front().empty() && extras.front().front() != '-') {
    message = "unknown command '" + extras.front() + "'" + suggestion(extras.front(), command_list(app)) +
              " (expected one of " + command_names(app) + ")";
  } else if (!extras.empty()) {
    message = "unexpected argument '" + extras.front() + "'";
  } else if (!chose) {
    message = "a command is required (one of " + command_names(app) + ")";
  } else {
    return 0;
  }
  std::cerr << "tipforge: error: " << message
            << "\nRun 'tipforge --help' or 'tipforge COMMAND --help' for more information.\n";
  return 1;
}

int run(int argc, char** argv) {
  Context context;
  context.executable = running_executable(argc > 0 ? argv[0] : nullptr);

  CLI::App app{"tipforge " + version() +
                   ": printable robot fingertips from contact primitives (Song, Wang, Hang, RA-L 2018).\n"
                   "Lengths are in millimetres. Exit codes: 0 ok, 1 usage, 2 input or I/O, 3 algorithm, "
                   "4 verification failed.",
               "tipforge"};
  app.set_version_flag("--version", "tipforge " + version(), "Print the version and exit");
  std::string templates;
  CLI::Option* templates_option =
      app.add_option("--templates", templates,
                     "Templates folder (gripper mounts, job and report templates); default: the installed "
                     "share/tipforge/templates, else the source tree's templates/")
          ->type_name("DIR");
  CLI::Option* verbose = app.add_flag("-v,--verbose", context.verbose, "Also log debug messages (stderr)");
  app.add_flag("-q,--quiet", context.quiet, "Log only warnings and errors (stderr)")->excludes(verbose);
  app.fallthrough();   // global flags may also follow the subcommand
  app.allow_extras();  // left-over arguments are reported below, naming the unknown command
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "tipforge: error: " + std::string(e.what()) +
           "\nRun 'tipforge --help' or 'tipforge COMMAND --help' for more information.\n";
  });

  add_inspect_command(app, context);
  add_shapes_command(app, context);
  add_cluster_command(app, context);
  add_fit_command(app, context);
  add_solid_command(app, context);
  add_design_command(app, context);
  add_plan_command(app, context);
  add_check_command(app, context);
  add_mount_check_command(app, context);
  add_merge_command(app, context);
  add_report_command(app, context);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; everything else is a usage error.
    return app.exit(e) == 0 ? 0 : 1;
  }
  if (const int code = check_command(app); code != 0) return code;

  if (templates_option->count() > 0) context.templates_override = std::filesystem::path(templates);
  set_log_level(context.verbose ? LogLevel::debug : context.quiet ? LogLevel::warning : LogLevel::info);
  if (context.templates_override) (void)context.templates_dir();  // a bad --templates is reported at once
  return context.action ? context.action() : 0;
}

}  // namespace
}  // namespace tipforge::cli

int main(int argc, char** argv) {
  try {
    return tipforge::cli::run(argc, argv);
  } catch (const tipforge::Error& e) {
    tipforge::log_error(e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    tipforge::log_error(std::string("internal error: ") + e.what());
    return 3;
  }
}
