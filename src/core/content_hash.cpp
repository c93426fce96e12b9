#include "tipforge/core/content_hash.hpp"

#include "tipforge/core/errors.hpp"

#include <cstdio>
#include <fstream>
#include <system_error>
#include <vector>

namespace tipforge {
namespace {

constexpr std::uint64_t fnv_offset = 14695981039346656037ULL;
constexpr std::uint64_t fnv_prime = 1099511628211ULL;

std::uint64_t fnv1a(std::uint64_t hash, const char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= fnv_prime;
  }
  return hash;
}

std::string hex(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace

std::string content_hash(std::string_view bytes) {
  return hex(fnv1a(fnv_offset, bytes.data(), bytes.size()));
}

std::string file_content_hash(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // Streamed rather than read whole: object meshes may be up to a gigabyte.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw IoError(path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(status)) {
    throw IoError(path.string() + ": not a regular file (expected a file, not a folder, FIFO or device)");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError(path.string() + ": cannot read its size (" + ec.message() + ")");
  if (size > max_bytes) {
    throw IoError(path.string() + ": " + std::to_string(size) + " bytes, larger than the limit of " +
                  std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::vector<char> buffer(std::size_t{1} << 20);
  std::uint64_t hash = fnv_offset;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash = fnv1a(hash, buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw IoError(path.string() + ": read error");
  return hex(hash);
}

}  // namespace tipforge
