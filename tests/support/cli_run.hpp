#pragma once
// Running the built `tipforge` executable from a test (the CLI, plan and print tests): its exit
// code and what it printed.

#include "tipforge/core/atomic_file.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace tipforge::testing {

/// What one run of a program printed and how it ended.
struct CliRun {
  int exit_code = -1;  ///< the exit status, or -1 when the program did not exit normally
  std::string out;     ///< stdout
  std::string err;     ///< stderr
};

/// `text` quoted for the POSIX shell.
inline std::string shell_quoted(const std::string& text) {
  std::string q = "'";
  for (const char ch : text) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

/// Runs `executable arguments` in `dir` through the shell (`arguments` as written, so they may
/// hold quotes and redirections), after `environment` ("NAME=value …", may be empty); stdout and
/// stderr go to dir/stdout.txt and dir/stderr.txt.
inline CliRun run_in(const std::filesystem::path& dir, const std::string& executable, const std::string& arguments,
                     const std::string& environment = "") {
  const std::string command = "cd " + shell_quoted(dir.string()) + " && " + environment +
                              (environment.empty() ? "" : " ") + shell_quoted(executable) + " " + arguments +
                              " > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  CliRun result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_file(dir / "stdout.txt");
  result.err = read_file(dir / "stderr.txt");
  return result;
}

}  // namespace tipforge::testing
