#pragma once

#include <filesystem>
#include <string>

namespace tipforge {

/// The first executable regular file called `name` in the folders of $PATH (/usr/local/bin,
/// /usr/bin and /bin when PATH is unset); empty when there is none. Used to find the optional
/// helper programs (prusa-slicer for G-code, csdp for the clustering bound).
[[nodiscard]] std::filesystem::path find_executable(const std::string& name);

}  // namespace tipforge
