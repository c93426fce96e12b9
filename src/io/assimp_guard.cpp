// Checks made before a file reaches assimp, which asserts, allocates what a header promises or
// recurses on nesting: zip archives (3MF) are inspected through their central directory with
// libzip (sizes as declared, nothing unpacked), glTF JSON is scanned for its nesting depth and its
// buffers are checked against what the files referenced actually hold.

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <zip.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

namespace tipforge::io_detail {
namespace {
namespace fs = std::filesystem;

constexpr std::uint64_t ratio_floor_bytes = std::uint64_t{1} << 20;  // small entries may compress well

void check_archive(const fs::path& path) {
  int code = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (archive == nullptr) {
    zip_error_t error;
    zip_error_init_with_code(&error, code);
    const std::string reason = zip_error_strerror(&error);
    zip_error_fini(&error);
    throw InvalidInput(prefix(path) + "not a readable zip archive (a 3MF package is one): " + reason);
  }
  std::uint64_t total = 0;
  std::string failure;
  const zip_int64_t entries = zip_get_num_entries(archive, 0);
  for (zip_int64_t i = 0; i < entries && failure.empty(); ++i) {
    zip_stat_t stat;
    zip_stat_init(&stat);
    if (zip_stat_index(archive, static_cast<zip_uint64_t>(i), 0, &stat) != 0) continue;
    const std::string name = (stat.valid & ZIP_STAT_NAME) != 0 && stat.name != nullptr ? stat.name : "?";
    const std::uint64_t size = (stat.valid & ZIP_STAT_SIZE) != 0 ? stat.size : 0;
    const std::uint64_t packed = (stat.valid & ZIP_STAT_COMP_SIZE) != 0 ? stat.comp_size : 0;
    total += size;
    if (size > ratio_floor_bytes && static_cast<double>(size) > max_archive_ratio * static_cast<double>(packed)) {
      failure = "entry '" + name + "' unpacks from " + std::to_string(packed) + " to " + std::to_string(size) +
                " bytes, a ratio above the limit of " + std::to_string(static_cast<int>(max_archive_ratio)) +
                " (a zip bomb?)";
    } else if (total > max_archive_unpacked_bytes) {
      failure = "entries unpack to more than the limit of " + std::to_string(max_archive_unpacked_bytes >> 20) +
                " MiB (at entry '" + name + "')";
    }
  }
  zip_close(archive);
  if (!failure.empty()) throw InvalidInput(prefix(path) + "refused: " + failure);
}

/// Deepest array/object nesting of JSON text (strings skipped), stopping past `limit`.
int json_depth(std::string_view text, int limit) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

std::string read_prefix(const fs::path& path, std::uintmax_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(bytes), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

/// The JSON of a .gltf, or the first (JSON) chunk of a .glb; empty when the GLB header is broken
/// (assimp reports that itself without harm).
std::string gltf_json(const fs::path& path, std::string_view head, std::uintmax_t size) {
  if (head.size() >= 4 && std::memcmp(head.data(), "glTF", 4) == 0) {
    const std::string glb = read_prefix(path, std::min<std::uintmax_t>(size, max_mesh_file_bytes));
    if (glb.size() < 20) return {};
    std::uint32_t length = 0;
    std::memcpy(&length, glb.data() + 12, 4);
    if (std::memcmp(glb.data() + 16, "JSON", 4) != 0 || length > glb.size() - 20) {
      throw InvalidInput(prefix(path) + "GLB: the first chunk is not JSON or is longer than the file");
    }
    return glb.substr(20, length);
  }
  return read_prefix(path, size);
}

bool is_data_uri(const std::string& uri) {
  return uri.rfind("data:", 0) == 0;
}

/// Each buffer's byteLength fits the limit and, for a file uri, the file it names.
void check_gltf_buffers(const fs::path& path, const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < doc["buffers"].size(); ++i) {
    const nlohmann::json& buffer = doc["buffers"][i];
    const std::string where = "buffers[" + std::to_string(i) + "]";
    if (!buffer.is_object() || !buffer.contains("byteLength") || !buffer["byteLength"].is_number_unsigned()) {
      throw InvalidInput(prefix(path) + where + ".byteLength: missing or not a whole number >= 0");
    }
    const auto length = buffer["byteLength"].get<std::uint64_t>();
    total += length;
    if (length > max_mesh_file_bytes || total > max_mesh_file_bytes) {
      throw InvalidInput(prefix(path) + where + ".byteLength: buffers total more than the limit of " +
                         std::to_string(max_mesh_file_bytes >> 20) + " MiB");
    }
    if (!buffer.contains("uri") || !buffer["uri"].is_string()) continue;  // the GLB's own chunk
    const std::string uri = buffer["uri"].get<std::string>();
    if (is_data_uri(uri)) continue;
    const fs::path file = path.parent_path() / uri;
    std::error_code ec;
    const fs::file_status status = fs::status(file, ec);
    if (!fs::is_regular_file(status)) {
      throw InvalidInput(prefix(path) + where + ".uri: '" + uri + "' is not a regular file next to the glTF");
    }
    const std::uintmax_t have = fs::file_size(file, ec);
    if (ec || have < length) {
      throw InvalidInput(prefix(path) + where + ".uri: '" + uri + "' holds " + std::to_string(have) +
                         " bytes, fewer than its byteLength " + std::to_string(length));
    }
  }
}

void check_gltf(const fs::path& path, std::string_view head, std::uintmax_t size) {
  const std::string json = gltf_json(path, head, size);
  if (json.empty()) return;
  const int depth = json_depth(json, max_json_depth);
  if (depth > max_json_depth) {
    throw InvalidInput(prefix(path) + "glTF JSON nests arrays/objects deeper than the limit of " +
                       std::to_string(max_json_depth) + " levels");
  }
  const nlohmann::json doc = nlohmann::json::parse(json, nullptr, false);
  if (doc.is_discarded()) throw InvalidInput(prefix(path) + "glTF: the JSON is malformed");
  check_gltf_buffers(path, doc);
}

}  // namespace

void check_before_assimp(const fs::path& path, std::string_view head, std::uintmax_t size) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (head.size() >= 4 && std::memcmp(head.data(), "PK\x03\x04", 4) == 0) {
    check_archive(path);
  } else if (extension == ".3mf") {
    throw InvalidInput(prefix(path) + "is not a zip archive, expected a 3MF package");
  }
  const bool glb = head.size() >= 4 && std::memcmp(head.data(), "glTF", 4) == 0;
  if (glb || extension == ".gltf" || extension == ".glb") check_gltf(path, head, size);
}

}  // namespace tipforge::io_detail
