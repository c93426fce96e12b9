// resolve_template_file: a template name or .yaml path → the file, with the available names on failure.

#include "tipforge/io/template_file.hpp"

#include "tipforge/core/errors.hpp"

#include <system_error>

namespace tipforge {

std::filesystem::path resolve_template_file(const std::string& name, const std::filesystem::path& templates_dir,
                                            TemplateKind kind, const std::string& field) {
  std::error_code ec;
  const std::filesystem::path as_path(name);
  if (as_path.extension() == ".yaml" || as_path.extension() == ".yml") {
    if (!std::filesystem::is_regular_file(as_path, ec))
      throw InvalidInput(field + ": template file " + name + " not found");
    return as_path;
  }
  const std::string what(enum_name(kind));
  const std::filesystem::path dir = templates_dir / (what + "s");
  const std::filesystem::path file = dir / (name + ".yaml");
  if (std::filesystem::is_regular_file(file, ec)) return file;
  std::string names;
  if (std::filesystem::is_directory(dir, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".yaml") names += (names.empty() ? "" : ", ") + entry.path().stem().string();
    }
  }
  throw InvalidInput(field + ": no " + what + " template '" + name + "' in " + dir.string() +
                     (names.empty() ? "" : " (available: " + names + ")"));
}

}  // namespace tipforge
