#pragma once
/// \file
/// Where a template named in a job or on the command line lives: templates/<kind>s/<name>.yaml, or
/// the name itself when it is a .yaml / .yml path.

#include "tipforge/core/enum_names.hpp"

#include <array>
#include <filesystem>
#include <string>

namespace tipforge {

/// The kinds of template, each in its folder under templates/.
enum class TemplateKind {
  mount,    ///< templates/mounts/ (tip mounts: slot, body, pad frame)
  gripper,  ///< templates/grippers/ (gripper models)
};

/// The spellings of TemplateKind (the folder is the spelling plus "s").
constexpr std::array<EnumName<TemplateKind>, 2> enum_names(TemplateKind) {
  return {{{TemplateKind::mount, "mount"}, {TemplateKind::gripper, "gripper"}}};
}

/// The template file of `name`: `name` itself when it ends in .yaml or .yml, else
/// <templates_dir>/<kind>s/<name>.yaml.
/// \param field what named it, for messages (e.g. "solid.mount", "--gripper")
/// \throws InvalidInput naming `field` when the file does not exist (listing the available templates)
[[nodiscard]] std::filesystem::path resolve_template_file(const std::string& name,
                                                          const std::filesystem::path& templates_dir, TemplateKind kind,
                                                          const std::string& field);

}  // namespace tipforge
