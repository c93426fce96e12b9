#include "tipforge/core/version.hpp"

#include "tipforge/core/errors.hpp"

#include <system_error>

namespace tipforge {
namespace fs = std::filesystem;

std::string version() {
  return TIPFORGE_VERSION;
}

fs::path find_templates_dir(const std::optional<fs::path>& override_dir, const fs::path& executable) {
  std::error_code ec;
  if (override_dir) {
    if (!fs::is_directory(*override_dir, ec)) {
      throw InvalidInput("--templates " + override_dir->string() + ": not a folder (expected a templates/ folder)");
    }
    return *override_dir;
  }
  if (!executable.empty()) {
    // <prefix>/bin/tipforge → <prefix>/share/tipforge/templates
    const fs::path exe = fs::weakly_canonical(executable, ec);
    fs::path installed = exe.parent_path().parent_path() / TIPFORGE_INSTALL_TEMPLATES_DIR;
    if (!ec && fs::is_directory(installed, ec)) return installed;
  }
  fs::path source = TIPFORGE_SOURCE_TEMPLATES_DIR;
  if (fs::is_directory(source, ec)) return source;
  throw InvalidInput("templates: no templates folder found (looked next to the executable and in " + source.string() +
                     "); pass --templates DIR");
}

}  // namespace tipforge
