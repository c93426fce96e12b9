#pragma once
// Shared by the fuzz targets of readers that take a path (the job, clusters.json, design.json,
// solids.json, plan.json): the bytes go to a file of this process's own first. tipforge's typed
// errors are the expected outcome for bad input; anything else escaping is a finding.

#include "fuzz_errors.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace tipforge::fuzz {

/// Writes the input to <tmp>/tipforge-fuzz-<pid>/<name> and returns its path.
inline std::filesystem::path stage_file_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("tipforge-fuzz-stage-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace tipforge::fuzz
