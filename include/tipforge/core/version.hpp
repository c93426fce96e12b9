#pragma once
/// \file
/// tipforge version and install locations.

#include <filesystem>
#include <optional>
#include <string>

namespace tipforge {

/// Semantic version of this build, e.g. "0.1.0".
[[nodiscard]] std::string version();

/// The templates/ folder the program uses: `override_dir` when given (it must exist), else
/// `<prefix>/share/tipforge/templates` next to the installed executable, else the source tree's
/// templates/ when run from a build folder.
/// \param executable path of the running program (argv[0] or /proc/self/exe), may be empty
/// \throws InvalidInput when `override_dir` is given but is not a folder, or none is found
[[nodiscard]] std::filesystem::path find_templates_dir(const std::optional<std::filesystem::path>& override_dir,
                                                       const std::filesystem::path& executable);

}  // namespace tipforge
