#pragma once
/// \file
/// Mesh import (assimp, plus our own STL reader) and export (binary STL, 3MF, PLY).

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/point_cloud.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// Scale factor to millimetres for a unit name: "m" → 1000, "cm" → 10, "mm" → 1, or a positive
/// finite number given as text (e.g. "25.4").
/// \throws InvalidInput naming `field` when the text is neither a unit nor a positive number
[[nodiscard]] double parse_length_unit(const std::string& unit, const std::string& field = "unit");

/// A mesh read from a file, with what the reader had to fix.
struct MeshLoadResult {
  TriangleMesh mesh;                       ///< triangulated, identical vertices joined, mm
  std::size_t degenerate_faces_dropped = 0;  ///< zero-area or repeated-vertex faces removed
  std::vector<std::string> warnings;       ///< e.g. "missing material file foo.mtl"
};

/// Reads STL (ASCII or binary, also binary files whose header starts with "solid"), OBJ, PLY,
/// OFF, glTF/GLB and 3MF; triangulates, joins identical vertices, multiplies coordinates by
/// `scale_to_mm`, drops degenerate faces. Warnings are also logged.
/// \pre scale_to_mm > 0
/// \throws IoError for a missing file, a folder or an unreadable file
/// \throws InvalidInput for an empty file, a truncated binary STL (also when the header promises
///         more triangles than the file holds), a file that is not a mesh, no triangles, or NaN /
///         infinite coordinates; the message names the file
[[nodiscard]] MeshLoadResult load_mesh(const std::filesystem::path& path, double scale_to_mm = 1.0);

/// 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0;  ///< red
  std::uint8_t g = 0;  ///< green
  std::uint8_t b = 0;  ///< blue
};

/// Writes a binary STL in mm, atomically.
/// \throws IoError when the file cannot be written
void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh);

/// Writes a 3MF package (unit millimetre) with one object, atomically.
/// \throws IoError when the file cannot be written
void write_3mf(const std::filesystem::path& path, const TriangleMesh& mesh);

/// Writes a binary little-endian PLY mesh, with per-vertex colours when `vertex_colors` is not
/// empty, and optional `comments` (e.g. the colour scale), atomically.
/// \pre vertex_colors is empty or has one entry per vertex
/// \throws IoError when the file cannot be written; InvalidInput when the colour count is wrong
void write_ply(const std::filesystem::path& path, const TriangleMesh& mesh,
               const std::vector<Rgb>& vertex_colors = {}, const std::vector<std::string>& comments = {});

/// Writes a point cloud (with normals when present, and colours when given) as binary PLY, atomically.
/// \pre colors is empty or has one entry per point
/// \throws IoError when the file cannot be written; InvalidInput when the colour count is wrong
void write_point_cloud_ply(const std::filesystem::path& path, const PointCloud& cloud,
                           const std::vector<Rgb>& colors = {}, const std::vector<std::string>& comments = {});

}  // namespace tipforge
