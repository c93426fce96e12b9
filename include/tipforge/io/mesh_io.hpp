#pragma once
/// \file
/// Mesh import (our own STL and OBJ readers, assimp for the rest) and export (binary STL, 3MF, PLY).

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/point_cloud.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// Scale factor to millimetres for a unit name: "m" → 1000, "cm" → 10, "mm" → 1, "in"/"inch" →
/// 25.4, or a positive finite number of millimetres per file unit given as text (e.g. "25.4").
/// Surrounding spaces are ignored; names are case-sensitive. See docs/mesh-formats.md.
/// \throws InvalidInput naming `field` when the text is neither a unit nor a positive number
[[nodiscard]] double parse_length_unit(const std::string& unit, const std::string& field = "unit");

/// Largest mesh or point-cloud file load_mesh and load_point_cloud read (1 GiB); a larger file is
/// refused before it is read. See docs/mesh-formats.md, "Limits".
inline constexpr std::uintmax_t max_mesh_file_bytes = std::uintmax_t{1} << 30;

/// Largest total unpacked size of a 3MF package's zip entries (256 MiB).
inline constexpr std::uintmax_t max_archive_unpacked_bytes = std::uintmax_t{256} << 20;

/// Largest unpacked-to-packed size ratio of a 3MF zip entry larger than 1 MiB unpacked (a zip bomb
/// has ratios of 1000 and more; deflated XML stays well below 100).
inline constexpr double max_archive_ratio = 100.0;

/// Deepest nesting of JSON arrays and objects accepted in a glTF file (glTF itself needs < 10).
inline constexpr int max_json_depth = 64;

/// A mesh read from a file, with what the reader had to fix.
struct MeshLoadResult {
  TriangleMesh mesh;                         ///< triangulated, mm; vertices as described at load_mesh
  std::size_t degenerate_faces_dropped = 0;  ///< zero-area or repeated-vertex faces removed
  std::vector<std::string> warnings;         ///< e.g. "missing material file foo.mtl"
};

/// Reads STL (ASCII or binary, also binary files whose header starts with "solid"), OBJ, PLY,
/// OFF, glTF/GLB and 3MF, triangulates (polygons as fans), multiplies coordinates by `scale_to_mm`
/// and drops degenerate faces (a repeated vertex, or zero area) and unreferenced vertices.
/// Vertex identity: an OBJ keeps the file's own vertices (its `v` lines, in file order; faces index
/// them, so normals and UVs never split a vertex and parts that only touch stay separate). STL, a
/// triangle soup, has no vertex identity: corners with identical positions (exact float
/// coordinates) are joined. PLY and OFF (tipforge's own readers, header counts checked against
/// the data exactly), glTF/GLB and 3MF (assimp, which may split vertices, behind the checks of
/// docs/mesh-formats.md "Limits") are joined by position likewise; glTF node transforms are applied.
/// Warnings (missing .mtl, ignored trailing bytes or statements, dropped faces) are returned and
/// also logged with log_warning. The format is chosen by the extension (any case): ".stl", ".obj",
/// ".ply" and ".off" use tipforge's own readers, everything else assimp.
/// Formats, units and errors: docs/mesh-formats.md.
/// \pre scale_to_mm > 0 and finite (else InvalidInput)
/// \throws IoError for a missing file, a folder, a FIFO or device, or an unreadable file
/// \throws InvalidInput for an empty file, a truncated binary STL (also when the header promises
///         more triangles than the file holds), a malformed OBJ line (bad number, bad or
///         out-of-range index, face with fewer than 3 vertices; the message names the line), a PLY
///         or OFF whose header disagrees with its data, a file over max_mesh_file_bytes, a 3MF over
///         the archive limits, a glTF nested deeper than max_json_depth, a file that is not a mesh,
///         no triangles, or NaN / infinite coordinates; the message names the file
[[nodiscard]] MeshLoadResult load_mesh(const std::filesystem::path& path, double scale_to_mm = 1.0);

/// Smallest and largest extent (mm) an object a parallel gripper holds plausibly has: below 2 mm
/// no pad of a few mm can touch it, above 3 m no gripper spans it. A YCB object (≈ 0.1–0.3 m) read
/// as mm is 0.1–0.3 mm, read as metres with a file in mm 10⁵ mm: both far outside.
inline constexpr double plausible_object_min_mm = 2.0;
/// See plausible_object_min_mm.
inline constexpr double plausible_object_max_mm = 3000.0;

/// A warning when `mesh_mm` (read with `scale_to_mm`) has a largest bounding-box extent outside
/// [plausible_object_min_mm, plausible_object_max_mm], naming the unit among m, cm, mm and in that
/// gives the size nearest 100 mm within that range, e.g. "the mesh is 0.19 mm long ... its unit is
/// likely m (it would be 190 mm): set --unit to m". `unit_field` names where the user sets the
/// unit (`--unit`, `objects[2].unit`); callers prefix the file. Empty when the size is plausible
/// or the mesh has no vertex.
[[nodiscard]] std::string unit_size_warning(const TriangleMesh& mesh_mm, double scale_to_mm,
                                            const std::string& unit_field);

/// 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0;  ///< red
  std::uint8_t g = 0;  ///< green
  std::uint8_t b = 0;  ///< blue
};

/// Writes a binary STL in mm (float coordinates, unit face normals, header not starting with
/// "solid"), atomically: on failure `path` is left as it was.
/// \throws InvalidInput when the mesh has no face, a face index out of range or a non-finite coordinate
/// \throws IoError when the file cannot be written
void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh);

/// Writes a 3MF package (unit millimetre) with one object, atomically: [Content_Types].xml,
/// _rels/.rels and 3D/3dmodel.model, coordinates with 6 decimals (1 nm).
/// \throws InvalidInput when the mesh has no face, a face index out of range, a face repeating a
///         vertex (3MF forbids it) or a non-finite coordinate
/// \throws IoError when the file cannot be written
void write_3mf(const std::filesystem::path& path, const TriangleMesh& mesh);

/// Writes a binary little-endian PLY mesh, with per-vertex colours when `vertex_colors` is not
/// empty, and optional `comments` (e.g. the colour scale), atomically.
/// Coordinates are float, faces `list uchar int`; line breaks in comments become spaces.
/// \pre vertex_colors is empty or has one entry per vertex
/// \throws IoError when the file cannot be written; InvalidInput when the colour count is wrong, or
///         the mesh has no face, a face index out of range or a non-finite coordinate
void write_ply(const std::filesystem::path& path, const TriangleMesh& mesh, const std::vector<Rgb>& vertex_colors = {},
               const std::vector<std::string>& comments = {});

/// Writes a point cloud (with normals when present, and colours when given) as binary PLY, atomically.
/// Vertex properties: float x y z, then float nx ny nz when normals are present, then uchar red
/// green blue when colours are given; no face element.
/// \pre colors is empty or has one entry per point; cloud.normals is empty or as long as cloud.points
/// \throws IoError when the file cannot be written; InvalidInput when a colour or normal count is
///         wrong or a coordinate is not finite
void write_point_cloud_ply(const std::filesystem::path& path, const PointCloud& cloud,
                           const std::vector<Rgb>& colors = {}, const std::vector<std::string>& comments = {});

}  // namespace tipforge
