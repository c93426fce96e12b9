// load_mesh (dispatch, validation, joining soups by position, degenerate faces), parse_length_unit,
// and the STL and PLY writers. The STL parser is in stl_reader.cpp, the OBJ parser in obj_reader.cpp,
// the other formats in assimp_reader.cpp, 3MF in three_mf.cpp.

#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/three_mf.hpp"

#include "mesh_io_internal.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the binary writers assume a little-endian host");

namespace tipforge {
namespace fs = std::filesystem;
using io_detail::prefix;

// ---------------------------------------------------------------------------------------------
// Units

double parse_length_unit(const std::string& unit, const std::string& field) {
  std::string text = unit;
  const auto begin = text.find_first_not_of(" \t");
  const auto end = text.find_last_not_of(" \t");
  text = begin == std::string::npos ? std::string() : text.substr(begin, end - begin + 1);
  if (text == "m") return 1000.0;
  if (text == "cm") return 10.0;
  if (text == "mm") return 1.0;
  if (text == "in" || text == "inch") return 25.4;
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (first != last && ec == std::errc() && ptr == last && std::isfinite(value) && value > 0.0) return value;
  throw InvalidInput(
      field + ": '" + unit +
      "' is not a length unit; expected m, cm, mm, in, or a positive number of millimetres per file unit");
}

// ---------------------------------------------------------------------------------------------
// Reading

namespace io_detail {
namespace {

std::uint32_t float_bits(float value) {
  value += 0.0F;  // -0 becomes +0 so that both join
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

/// Open-addressing hash set of exact float positions; returns a dense index per distinct position.
class PositionTable {
 public:
  explicit PositionTable(std::size_t expected) {
    std::size_t capacity = 1024;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, -1);
    keys_.reserve(expected);
  }

  int insert(const float* xyz) {
    const Key key{float_bits(xyz[0]), float_bits(xyz[1]), float_bits(xyz[2])};
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = hash(key) & mask;; slot = (slot + 1) & mask) {
      const int index = slots_[slot];
      if (index < 0) {
        slots_[slot] = static_cast<int>(keys_.size());
        keys_.push_back(key);
        return slots_[slot];
      }
      const Key& other = keys_[static_cast<std::size_t>(index)];
      if (other[0] == key[0] && other[1] == key[1] && other[2] == key[2]) return index;
    }
  }

  [[nodiscard]] std::size_t size() const { return keys_.size(); }

  /// Position of index `i` as floats.
  [[nodiscard]] std::array<float, 3> position(std::size_t i) const {
    std::array<float, 3> p{};
    std::memcpy(p.data(), keys_[i].data(), sizeof p);
    return p;
  }

 private:
  using Key = std::array<std::uint32_t, 3>;

  static std::size_t hash(const Key& k) {
    std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ULL;
    h ^= (k[1] + 0x632BE59BD9B4E019ULL) * 0xC2B2AE3D27D4EB4FULL;
    h ^= (k[2] + 0x165667B19E3779F9ULL) * 0xD6E8FEB86659FD93ULL;
    h ^= h >> 32;
    return static_cast<std::size_t>(h);
  }

  void grow() {
    std::vector<int> slots(slots_.size() * 2, -1);
    const std::size_t mask = slots.size() - 1;
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      std::size_t slot = hash(keys_[i]) & mask;
      while (slots[slot] >= 0) slot = (slot + 1) & mask;
      slots[slot] = static_cast<int>(i);
    }
    slots_.swap(slots);
  }

  std::vector<int> slots_;
  std::vector<Key> keys_;
};

}  // namespace

MeshLoadResult finish_mesh(const fs::path& path, const TriangleSoup& soup, double scale_to_mm) {
  const std::size_t triangles = soup.triangles();
  if (triangles == 0) throw InvalidInput(prefix(path) + "contains no triangles, expected a triangle mesh");
  if (triangles > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3)) {
    throw InvalidInput(prefix(path) + "has " + std::to_string(triangles) + " triangles, more than tipforge supports");
  }
  // Join corners by exact position (never by normal or UV): a soup has no vertex identity of its own.
  PositionTable table(triangles / 2 + 16);
  IndexedTriangles indexed;
  indexed.faces.resize(triangles);
  float xyz[9];
  for (std::size_t t = 0; t < triangles; ++t) {
    soup.triangle(t, xyz);
    for (const float value : xyz) {
      if (!std::isfinite(value)) {
        throw InvalidInput(prefix(path) + "triangle " + std::to_string(t) +
                           " has a NaN or infinite coordinate, expected finite numbers");
      }
    }
    for (std::size_t k = 0; k < 3; ++k) indexed.faces[t][k] = table.insert(xyz + 3 * k);
  }
  indexed.positions.resize(table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto p = table.position(i);
    indexed.positions[i] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  indexed.warnings = soup.warnings;
  return finish_indexed_mesh(path, std::move(indexed), scale_to_mm);
}

namespace {

/// Refuses empty meshes and sizes past int indexing.
void check_mesh_size(const fs::path& path, const IndexedTriangles& indexed) {
  const std::size_t triangles = indexed.faces.size();
  if (triangles == 0) throw InvalidInput(prefix(path) + "contains no triangles, expected a triangle mesh");
  if (triangles > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3) ||
      indexed.positions.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw InvalidInput(prefix(path) + "has " + std::to_string(triangles) + " triangles and " +
                       std::to_string(indexed.positions.size()) + " vertices, more than tipforge supports");
  }
}

/// Scales every position to mm; a non-finite coordinate before or after is an error.
void scale_positions(const fs::path& path, std::vector<Eigen::Vector3d>& positions, double scale_to_mm) {
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite()) {
      throw InvalidInput(prefix(path) + "vertex " + std::to_string(i + 1) +
                         " has a NaN or infinite coordinate, expected finite numbers");
    }
    positions[i] *= scale_to_mm;
    if (!positions[i].allFinite()) {
      throw InvalidInput(prefix(path) + "a coordinate overflows after scaling by " + std::to_string(scale_to_mm) +
                         ", expected a smaller scale");
    }
  }
}

/// The faces with three distinct vertices and non-zero area (indices range-checked); counts the
/// others in `dropped`.
std::vector<std::array<int, 3>> non_degenerate_faces(const fs::path& path, const IndexedTriangles& indexed,
                                                     std::size_t& dropped) {
  const std::vector<Eigen::Vector3d>& positions = indexed.positions;
  const auto count = static_cast<int>(positions.size());
  std::vector<std::array<int, 3>> faces;
  faces.reserve(indexed.faces.size());
  for (std::size_t t = 0; t < indexed.faces.size(); ++t) {
    const auto& face = indexed.faces[t];
    for (const int v : face) {
      if (v < 0 || v >= count) {
        throw InvalidInput(prefix(path) + "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) +
                           " but there are " + std::to_string(count) + " vertices");
      }
    }
    const Eigen::Vector3d& pa = positions[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3d& pb = positions[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3d& pc = positions[static_cast<std::size_t>(face[2])];
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2] ||
        (pb - pa).cross(pc - pa).squaredNorm() == 0.0) {
      ++dropped;
      continue;
    }
    faces.push_back(face);
  }
  return faces;
}

/// Drops the vertices no face uses (the others keep their relative order) and renumbers faces.
void compact_vertices(const std::vector<Eigen::Vector3d>& positions, TriangleMesh& mesh) {
  std::vector<int> remap(positions.size(), -1);  // -1: unused; else the new index once numbered
  for (const auto& face : mesh.faces) {
    for (const int v : face) remap[static_cast<std::size_t>(v)] = 0;
  }
  std::size_t used = 0;
  for (int& slot : remap) {
    if (slot == 0) slot = static_cast<int>(used++);
  }
  mesh.vertices.resize(used);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (remap[i] >= 0) mesh.vertices[static_cast<std::size_t>(remap[i])] = positions[i];
  }
  for (auto& face : mesh.faces) {
    for (int& v : face) v = remap[static_cast<std::size_t>(v)];
  }
}

}  // namespace

MeshLoadResult finish_indexed_mesh(const fs::path& path, IndexedTriangles indexed, double scale_to_mm) {
  check_mesh_size(path, indexed);
  scale_positions(path, indexed.positions, scale_to_mm);
  MeshLoadResult result;
  result.warnings = std::move(indexed.warnings);
  result.mesh.faces = non_degenerate_faces(path, indexed, result.degenerate_faces_dropped);
  if (result.mesh.faces.empty()) {
    throw InvalidInput(prefix(path) + "all " + std::to_string(indexed.faces.size()) +
                       " triangles are degenerate (repeated vertex or zero area), expected a mesh with area");
  }
  compact_vertices(indexed.positions, result.mesh);
  if (result.degenerate_faces_dropped > 0) {
    result.warnings.push_back(prefix(path) + "dropped " + std::to_string(result.degenerate_faces_dropped) +
                              " degenerate faces (repeated vertex or zero area)");
  }
  return result;
}

}  // namespace io_detail

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// A whole file mapped read-only into memory (no copy; pages are populated up front).
class MappedFile {
 public:
  MappedFile(const fs::path& path, std::uintmax_t size) : size_(static_cast<std::size_t>(size)) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(prefix(path) + "cannot open for reading: " + std::strerror(errno));
    void* data = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    const int error = errno;
    ::close(fd);
    if (data == MAP_FAILED) throw IoError(prefix(path) + "cannot read: " + std::strerror(error));
    data_ = static_cast<const char*>(data);
  }
  ~MappedFile() { ::munmap(const_cast<char*>(data_), size_); }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  [[nodiscard]] std::string_view bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Names a well-known non-mesh format from the file's first bytes, or returns nullptr.
const char* non_mesh_signature(const std::string& head) {
  struct Signature {
    const char* magic;
    std::size_t length;
    const char* name;
  };
  static const Signature signatures[] = {
      {"\x89PNG\r\n\x1a\n", 8, "a PNG image"},
      {"\xff\xd8\xff", 3, "a JPEG image"},
      {"GIF8", 4, "a GIF image"},
      {"%PDF", 4, "a PDF document"},
      {"\x7f"
       "ELF",
       4, "an executable"},
      {"\x1f\x8b", 2, "a gzip archive"},
  };
  for (const Signature& s : signatures) {
    if (head.size() >= s.length && head.compare(0, s.length, s.magic, s.length) == 0) return s.name;
  }
  return nullptr;
}

/// The triangles of an indexed mesh as a soup (file units, float), to be joined by position like
/// the formats assimp reads were before tipforge had its own PLY and OFF readers. Indices are in
/// range (both readers check them).
io_detail::TriangleSoup soup_of(const io_detail::IndexedTriangles& indexed) {
  io_detail::TriangleSoup soup;
  soup.xyz.reserve(9 * indexed.faces.size());
  for (const auto& face : indexed.faces) {
    for (const int v : face) {
      const Eigen::Vector3d& p = indexed.positions[static_cast<std::size_t>(v)];
      for (int k = 0; k < 3; ++k) soup.xyz.push_back(static_cast<float>(p[k]));
    }
  }
  soup.warnings = indexed.warnings;
  return soup;
}

/// Millimetres per unit of a 3MF model's `unit` attribute (3MF core specification, 3.4: micron,
/// millimeter, centimeter, inch, foot, meter); 0 for anything else.
double three_mf_unit_factor(const std::string& unit) {
  static const std::pair<const char*, double> units[] = {{"micron", 0.001}, {"millimeter", 1.0}, {"centimeter", 10.0},
                                                         {"inch", 25.4},    {"foot", 304.8},     {"meter", 1000.0}};
  for (const auto& [name, factor] : units) {
    if (unit == name) return factor;
  }
  return 0.0;
}

/// The scale a 3MF is read with: its declared unit (a 3MF states it, so it wins over the caller's
/// scale, which is then reported as ignored unless it is the default 1 or the same factor).
double three_mf_scale(const fs::path& path, double scale_to_mm, std::vector<std::string>& warnings) {
  const std::string unit = io_detail::read_3mf_unit(path);
  if (unit.empty()) return scale_to_mm;
  const double factor = three_mf_unit_factor(unit);
  if (factor == 0.0) {
    warnings.push_back(prefix(path) + "3MF declares the unknown unit '" + unit +
                       "'; coordinates are read as stored and multiplied by the given scale");
    return scale_to_mm;
  }
  if (scale_to_mm != 1.0 && std::abs(scale_to_mm - factor) > 1e-9 * factor) {
    std::ostringstream s;
    s << prefix(path) << "3MF declares unit '" << unit << "' (" << factor << " mm); the given scale " << scale_to_mm
      << " mm per unit is ignored";
    warnings.push_back(s.str());
  }
  return factor;
}

}  // namespace

MeshLoadResult load_mesh(const fs::path& path, double scale_to_mm) {
  if (!(std::isfinite(scale_to_mm) && scale_to_mm > 0.0)) {
    throw InvalidInput(prefix(path) + "scale to mm must be a positive finite number, got " +
                       std::to_string(scale_to_mm));
  }
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw IoError(prefix(path) + "mesh file not found");
  if (fs::is_directory(status)) throw IoError(prefix(path) + "is a folder, expected a mesh file");
  if (!fs::is_regular_file(status)) throw IoError(prefix(path) + "is not a regular file, expected a mesh file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw IoError(prefix(path) + "cannot read the file size: " + ec.message());
  if (size == 0) throw InvalidInput(prefix(path) + "file is empty, expected a mesh");
  if (size > max_mesh_file_bytes) {
    throw InvalidInput(prefix(path) + "is " + std::to_string(size >> 20) + " MiB, more than the limit of " +
                       std::to_string(max_mesh_file_bytes >> 20) + " MiB for a mesh file");
  }

  const std::string extension = lower_extension(path);
  if (extension == ".stl" || extension == ".obj" || extension == ".ply" || extension == ".off") {
    const MappedFile file(path, size);  // outlives the soup, which may view it
    if (const char* what = non_mesh_signature(std::string(file.bytes().substr(0, 16)))) {
      throw InvalidInput(prefix(path) + "is " + what + ", not a mesh");
    }
    // OBJ keeps the file's own vertices (its `v` list); the others are joined by position.
    MeshLoadResult result;
    if (extension == ".obj") {
      result = io_detail::finish_indexed_mesh(path, io_detail::parse_obj(path, file.bytes()), scale_to_mm);
    } else if (extension == ".stl") {
      result = io_detail::finish_mesh(path, io_detail::parse_stl(path, file.bytes()), scale_to_mm);
    } else if (extension == ".off") {
      result = io_detail::finish_mesh(path, soup_of(io_detail::parse_off(path, file.bytes())), scale_to_mm);
    } else {
      io_detail::PlyData ply = io_detail::parse_ply(path, file.bytes());
      result = io_detail::finish_mesh(
          path, soup_of(io_detail::IndexedTriangles{std::move(ply.positions), std::move(ply.faces), {}}), scale_to_mm);
    }
    for (const std::string& warning : result.warnings) log_warning(warning);
    return result;
  }

  std::string head;
  {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) throw IoError(prefix(path) + "cannot open for reading: " + std::strerror(errno));
    head.resize(16);
    head.resize(std::fread(head.data(), 1, head.size(), file));
    std::fclose(file);
  }
  if (const char* what = non_mesh_signature(head)) throw InvalidInput(prefix(path) + "is " + what + ", not a mesh");
  io_detail::check_before_assimp(path, head, size);
  // assimp may split or duplicate a file's vertices (by normal, UV, or one per face corner), so the
  // file's vertex identity is lost: these formats are read as a soup and joined by position.
  io_detail::TriangleSoup soup = io_detail::read_with_assimp(path);
  const double scale = extension == ".3mf" ? three_mf_scale(path, scale_to_mm, soup.warnings) : scale_to_mm;
  MeshLoadResult result = io_detail::finish_mesh(path, soup, scale);
  for (const std::string& warning : result.warnings) log_warning(warning);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace io_detail {

void check_mesh_for_writing(const fs::path& path, const TriangleMesh& mesh, const char* what, bool distinct_corners) {
  if (mesh.faces.empty()) throw InvalidInput(prefix(path) + "the mesh has no triangles, nothing to write as " + what);
  const double limit = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > limit) {
      throw InvalidInput(prefix(path) + "vertex " + std::to_string(i) +
                         " has a NaN, infinite or out-of-range coordinate; " + what + " needs finite coordinates");
    }
  }
  const auto count = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    for (const int v : face) {
      if (v < 0 || v >= count) {
        throw InvalidInput(prefix(path) + "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                           " but the mesh has " + std::to_string(count) + " vertices");
      }
    }
    if (distinct_corners && (face[0] == face[1] || face[1] == face[2] || face[0] == face[2])) {
      throw InvalidInput(prefix(path) + "face " + std::to_string(f) + " repeats a vertex; " + what +
                         " needs three distinct vertices per triangle");
    }
  }
}

}  // namespace io_detail

namespace {

template <typename T>
void put(std::string& buffer, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  buffer.append(bytes, sizeof(T));
}

void put_vector_as_floats(std::string& buffer, const Eigen::Vector3d& v) {
  put(buffer, static_cast<float>(v.x()));
  put(buffer, static_cast<float>(v.y()));
  put(buffer, static_cast<float>(v.z()));
}

void write_buffer(const fs::path& path, const std::string& buffer) {
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(buffer.data(), static_cast<std::streamsize>(buffer.size())); });
}

std::string one_line(const std::string& text) {
  std::string line = text;
  std::replace_if(
      line.begin(), line.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return line;
}

}  // namespace

void write_stl(const fs::path& path, const TriangleMesh& mesh) {
  io_detail::check_mesh_for_writing(path, mesh, "STL", false);
  if (mesh.faces.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw InvalidInput(prefix(path) + "too many triangles for a binary STL");
  }
  std::string buffer(84 + 50 * mesh.faces.size(), '\0');
  const std::string header = "tipforge binary STL, units: mm";  // must not start with "solid"
  std::memcpy(buffer.data(), header.data(), header.size());
  const auto count = static_cast<std::uint32_t>(mesh.faces.size());
  std::memcpy(buffer.data() + 80, &count, sizeof count);
  char* record = buffer.data() + 84;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f, record += 50) {
    float values[12];
    const Eigen::Vector3d normal = face_normal(mesh, f);
    for (int k = 0; k < 3; ++k) values[k] = static_cast<float>(normal[k]);
    for (int corner = 0; corner < 3; ++corner) {
      const Eigen::Vector3d& p = mesh.corner(f, corner);
      for (int k = 0; k < 3; ++k) values[3 + 3 * corner + k] = static_cast<float>(p[k]);
    }
    std::memcpy(record, values, sizeof values);  // the 2-byte attribute stays zero
  }
  write_buffer(path, buffer);
}

void write_3mf(const fs::path& path, const TriangleMesh& mesh) {
  io_detail::check_mesh_for_writing(path, mesh, "3MF", true);
  const std::string package = io_detail::build_3mf_package(path, mesh);
  write_buffer(path, package);
}

void write_3mf_objects(const fs::path& path, const std::vector<std::pair<std::string, TriangleMesh>>& objects) {
  if (objects.empty()) throw InvalidInput(prefix(path) + "no object to write as 3MF");
  for (const auto& [name, mesh] : objects) {
    if (name.empty()) throw InvalidInput(prefix(path) + "a 3MF object needs a name");
    io_detail::check_mesh_for_writing(path, mesh, ("3MF object '" + name + "'").c_str(), true);
  }
  write_buffer(path, io_detail::build_3mf_package(path, objects));
}

void write_ply(const fs::path& path, const TriangleMesh& mesh, const std::vector<Rgb>& vertex_colors,
               const std::vector<std::string>& comments) {
  io_detail::check_mesh_for_writing(path, mesh, "PLY", false);
  if (!vertex_colors.empty() && vertex_colors.size() != mesh.vertices.size()) {
    throw InvalidInput(prefix(path) + "got " + std::to_string(vertex_colors.size()) + " vertex colours for " +
                       std::to_string(mesh.vertices.size()) + " vertices, expected one per vertex or none");
  }
  const bool colored = !vertex_colors.empty();
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment tipforge mesh, units: mm\n";
  for (const std::string& comment : comments) header << "comment " << one_line(comment) << '\n';
  header << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (colored) header << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header << "element face " << mesh.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string buffer = header.str();
  buffer.reserve(buffer.size() + mesh.vertices.size() * 15 + mesh.faces.size() * 13);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    put_vector_as_floats(buffer, mesh.vertices[i]);
    if (colored) {
      put(buffer, vertex_colors[i].r);
      put(buffer, vertex_colors[i].g);
      put(buffer, vertex_colors[i].b);
    }
  }
  for (const auto& face : mesh.faces) {
    put(buffer, std::uint8_t{3});
    for (const int v : face) put(buffer, static_cast<std::int32_t>(v));
  }
  write_buffer(path, buffer);
}

void write_point_cloud_ply(const fs::path& path, const PointCloud& cloud, const std::vector<Rgb>& colors,
                           const std::vector<std::string>& comments) {
  if (!cloud.normals.empty() && cloud.normals.size() != cloud.points.size()) {
    throw InvalidInput(prefix(path) + "the cloud has " + std::to_string(cloud.normals.size()) + " normals for " +
                       std::to_string(cloud.points.size()) + " points, expected one per point or none");
  }
  if (!colors.empty() && colors.size() != cloud.points.size()) {
    throw InvalidInput(prefix(path) + "got " + std::to_string(colors.size()) + " colours for " +
                       std::to_string(cloud.points.size()) + " points, expected one per point or none");
  }
  const double limit = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!cloud.points[i].allFinite() || cloud.points[i].cwiseAbs().maxCoeff() > limit ||
        (!cloud.normals.empty() && !cloud.normals[i].allFinite())) {
      throw InvalidInput(prefix(path) + "point " + std::to_string(i) +
                         " has a NaN, infinite or out-of-range coordinate or normal, expected finite numbers");
    }
  }
  const bool with_normals = !cloud.normals.empty();
  const bool colored = !colors.empty();
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment tipforge point cloud, units: mm\n";
  for (const std::string& comment : comments) header << "comment " << one_line(comment) << '\n';
  header << "element vertex " << cloud.points.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_normals) header << "property float nx\nproperty float ny\nproperty float nz\n";
  if (colored) header << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header << "end_header\n";
  std::string buffer = header.str();
  buffer.reserve(buffer.size() + cloud.points.size() * 27);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    put_vector_as_floats(buffer, cloud.points[i]);
    if (with_normals) put_vector_as_floats(buffer, cloud.normals[i]);
    if (colored) {
      put(buffer, colors[i].r);
      put(buffer, colors[i].g);
      put(buffer, colors[i].b);
    }
  }
  write_buffer(path, buffer);
}

}  // namespace tipforge
