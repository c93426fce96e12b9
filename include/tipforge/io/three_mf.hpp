#pragma once
/// \file
/// 3MF files of several named objects (a print plate); single meshes: write_3mf of mesh_io.hpp.

#include "tipforge/core/mesh.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tipforge {

/// Writes a 3MF package (unit millimetre) with one named object and one build item per entry
/// (name, mesh in mm, already placed where it is to be printed), in order, atomically; vertices and
/// faces in the canonical order of write_3mf, so identical input gives identical bytes.
/// \throws InvalidInput for no object, an empty name, or a mesh write_3mf refuses (naming the object)
/// \throws IoError when the file cannot be written
void write_3mf_objects(const std::filesystem::path& path,
                       const std::vector<std::pair<std::string, TriangleMesh>>& objects);

}  // namespace tipforge
