#pragma once
// Running the external programs some tests check outputs with (admesh, prusa-slicer, check_urdf,
// xmllint, GNU parallel); those tests skip with a message when the program is not installed.

#include "tipforge/core/atomic_file.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

namespace tipforge::testing {

/// True when `tool` is on the PATH.
inline bool have(const std::string& tool) {
  return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0;
}

/// Runs `command` with stdout and stderr to `log`; returns the exit status and fills `output`.
inline int run(const std::string& command, const std::filesystem::path& log, std::string& output) {
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  output = std::filesystem::exists(log) ? read_file(log) : std::string();
  return status;
}

}  // namespace tipforge::testing
