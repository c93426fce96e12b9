#pragma once
// Shared by the mesh-reader fuzz targets: parse the bytes with one of tipforge's own readers, then
// finish the mesh as load_mesh does. tipforge's typed errors (a clear message for bad input) are
// the expected outcome; anything else escaping (std::bad_alloc, std::out_of_range, a crash) is a
// finding.

#include "fuzz_errors.hpp"
#include "mesh_io_internal.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tipforge::fuzz {

inline const std::filesystem::path& fuzz_path() {
  static const std::filesystem::path path("fuzz-input");
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace tipforge::fuzz
