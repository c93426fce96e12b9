#pragma once
/// \file
/// Reading point clouds back (contact areas written by `tipforge cluster` as PLY in frame F).

#include "tipforge/core/point_cloud.hpp"

#include <filesystem>

namespace tipforge {

/// Reads the vertices (and normals when present) of a PLY (tipforge's own reader, header checked
/// against the data exactly, see docs/mesh-formats.md), OBJ or other assimp-readable file as a
/// point cloud, multiplying coordinates by `scale_to_mm`. Faces, if any, are ignored.
/// \pre scale_to_mm > 0
/// \throws IoError when the file is missing, not a regular file (FIFO, device) or unreadable
/// \throws InvalidInput when it is larger than max_mesh_file_bytes, malformed, holds no vertex or a
///         NaN / infinite coordinate
[[nodiscard]] PointCloud load_point_cloud(const std::filesystem::path& path, double scale_to_mm = 1.0);

}  // namespace tipforge
