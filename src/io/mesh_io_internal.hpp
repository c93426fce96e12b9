#pragma once
// Private helpers shared by the mesh readers and writers of src/io (not installed).

#include "tipforge/core/mesh.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <array>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tipforge::io_detail {

/// Triangle soup as read from a file, in file units: either owned floats (`xyz`, 9 per triangle)
/// or a view into the file's bytes (`view`, records of `view_stride` bytes whose first 36 bytes are
/// the three corners as little-endian floats), which spares a copy of large binary STLs.
struct TriangleSoup {
  std::vector<float> xyz;             ///< owned corners, 9 per triangle (used when view is null)
  const char* view = nullptr;         ///< first triangle's corners inside the file bytes
  std::size_t view_triangles = 0;     ///< triangles in the view
  std::size_t view_stride = 0;        ///< bytes from one triangle to the next in the view
  std::vector<std::string> warnings;  ///< reader remarks, e.g. ignored trailing bytes

  [[nodiscard]] std::size_t triangles() const { return view != nullptr ? view_triangles : xyz.size() / 9; }
  /// Copies the 9 floats of triangle `t` into `out`.
  void triangle(std::size_t t, float* out) const {
    if (view != nullptr) {
      std::memcpy(out, view + t * view_stride, 9 * sizeof(float));
    } else {
      std::memcpy(out, xyz.data() + 9 * t, 9 * sizeof(float));
    }
  }
};

/// Indexed triangles as read from a file that has its own vertex list (OBJ), in file units.
struct IndexedTriangles {
  std::vector<Eigen::Vector3d> positions;  ///< the file's vertices, in file order
  std::vector<std::array<int, 3>> faces;   ///< triangles indexing `positions` (fanned polygons)
  std::vector<std::string> warnings;       ///< reader remarks, e.g. a missing material file
};

/// Parses a Wavefront OBJ already read into memory, keeping the file's vertex identity (`v` lines);
/// polygons are fanned into triangles.
/// \throws InvalidInput naming `path` and the line for a malformed number or index, a NaN/infinite
///         coordinate or a face with fewer than 3 vertices
[[nodiscard]] IndexedTriangles parse_obj(const std::filesystem::path& path, std::string_view bytes);

/// Parses an STL file already read into memory (binary, also with a "solid" header, or ASCII). A
/// binary result may view `bytes`, which must then outlive the soup.
/// \throws InvalidInput naming `path` for a truncated or malformed file
[[nodiscard]] TriangleSoup parse_stl(const std::filesystem::path& path, std::string_view bytes);

/// Vertices (and normals when the file has nx ny nz) and fanned faces of a PLY, in file units.
struct PlyData {
  std::vector<Eigen::Vector3d> positions;  ///< the `vertex` element's x y z, in file order
  std::vector<Eigen::Vector3d> normals;    ///< nx ny nz per vertex, or empty
  std::vector<std::array<int, 3>> faces;   ///< the `face` element's polygons, fanned; indices in range
};

/// Parses a PLY (ASCII, binary little- or big-endian) already read into memory. The body starts
/// right after the line break ending `end_header`; the header's counts must match the data
/// exactly (neither fewer bytes nor more bytes or values than promised).
/// \throws InvalidInput naming `path` and the element for a malformed header, counts the data
///         cannot hold, truncated or trailing data, a malformed ASCII value (with its line), a face
///         with fewer than 3 vertices or an index out of range
[[nodiscard]] PlyData parse_ply(const std::filesystem::path& path, std::string_view bytes);

/// Parses an ASCII OFF (also COFF, NOFF, CNOFF, STOFF, ...: extra columns are ignored); polygons
/// are fanned.
/// \throws InvalidInput naming `path` and the line for a bad header, counts larger than the lines
///         present, a malformed vertex or face, an index out of range, or lines after the faces
[[nodiscard]] IndexedTriangles parse_off(const std::filesystem::path& path, std::string_view bytes);

/// Refuses files that would make assimp assert, allocate without bound or recurse deeply, before
/// assimp opens them: a zip archive (3MF) whose entries unpack to more than
/// max_archive_unpacked_bytes in all or than max_archive_ratio times their packed size, and a glTF
/// (.gltf, or the JSON chunk of a .glb) nested deeper than max_json_depth or whose buffers need
/// more than max_mesh_file_bytes or name a file that is not a regular file of the promised size.
/// \throws InvalidInput naming `path`, the entry or field, and the limit
void check_before_assimp(const std::filesystem::path& path, std::string_view head, std::uintmax_t size);

/// Reads any assimp-supported format (OBJ, PLY, OFF, glTF/GLB, 3MF, ...) into a soup, with
/// scene-graph transforms applied and all meshes merged.
/// \throws InvalidInput naming `path` when assimp cannot read it
[[nodiscard]] TriangleSoup read_with_assimp(const std::filesystem::path& path);

/// Checks coordinates, joins corners with bit-identical positions (exact float coordinates), then
/// finishes as finish_indexed_mesh.
/// \throws InvalidInput naming `path` for NaN/infinite coordinates or no triangle left
[[nodiscard]] MeshLoadResult finish_mesh(const std::filesystem::path& path, const TriangleSoup& soup,
                                         double scale_to_mm);

/// Scales to mm, drops faces with a repeated vertex or zero area (counted, with a warning) and
/// vertices no face uses (the others keep their order), never joins vertices.
/// \throws InvalidInput naming `path` for no triangle, NaN/infinite coordinates, an overflow after
///         scaling, a face index out of range or only degenerate triangles
[[nodiscard]] MeshLoadResult finish_indexed_mesh(const std::filesystem::path& path, IndexedTriangles indexed,
                                                 double scale_to_mm);

/// Serialises a 3MF package (zip) holding `mesh`, in memory.
/// \throws IoError when libzip fails
[[nodiscard]] std::string build_3mf_package(const std::filesystem::path& path, const TriangleMesh& mesh);

/// The same with one named object (and build item) per entry, in order.
[[nodiscard]] std::string build_3mf_package(const std::filesystem::path& path,
                                            const std::vector<std::pair<std::string, TriangleMesh>>& objects);

/// Checks that the mesh has a face, every face indexes an existing vertex (three distinct ones when
/// `distinct_corners`), and every coordinate is finite and fits a float; `what` names the format.
/// \throws InvalidInput naming `path` otherwise
void check_mesh_for_writing(const std::filesystem::path& path, const TriangleMesh& mesh, const char* what,
                            bool distinct_corners);

/// The `unit` attribute of a 3MF package's model ("millimeter" when absent), empty when the package
/// cannot be read (assimp then reports the error).
[[nodiscard]] std::string read_3mf_unit(const std::filesystem::path& path);

/// "<file>: " prefix of every message.
[[nodiscard]] inline std::string prefix(const std::filesystem::path& path) {
  return path.string() + ": ";
}

}  // namespace tipforge::io_detail
