// Our own STL reader: binary (also with a "solid" header) and ASCII. Faster than assimp's STL
// importer + JoinIdenticalVertices and strict about truncation (the header's triangle count must fit
// the file).

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <system_error>

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the STL reader assumes a little-endian host");

namespace tipforge::io_detail {
namespace {

constexpr std::size_t header_bytes = 80;
constexpr std::size_t preamble_bytes = 84;  // header + uint32 triangle count
constexpr std::size_t record_bytes = 50;    // normal, 3 vertices (12 floats) + uint16 attribute

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i])) != 0) ++i;
  if (bytes.size() - i < 5) return false;
  for (std::size_t k = 0; k < 5; ++k) {
    if (std::tolower(static_cast<unsigned char>(bytes[i + k])) != "solid"[k]) return false;
  }
  return bytes.size() - i == 5 || std::isspace(static_cast<unsigned char>(bytes[i + 5])) != 0;
}

// ASCII STL never contains a NUL byte; a binary STL's triangle count or floats almost always do.
bool looks_like_text(std::string_view bytes) {
  const std::string_view head = bytes.substr(0, std::min<std::size_t>(bytes.size(), 4096));
  return std::none_of(head.begin(), head.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == 0 || (u < 32 && u != '\n' && u != '\r' && u != '\t' && u != '\f' && u != '\v');
  });
}

TriangleSoup parse_binary(const std::filesystem::path& path, std::string_view bytes) {
  if (bytes.size() < preamble_bytes) {
    throw InvalidInput(prefix(path) + "truncated binary STL: " + std::to_string(bytes.size()) +
                       " bytes, expected at least the 84-byte header and triangle count");
  }
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + header_bytes, sizeof count);
  const std::uint64_t expected = preamble_bytes + record_bytes * static_cast<std::uint64_t>(count);
  TriangleSoup soup;
  if (expected > bytes.size()) {
    throw InvalidInput(prefix(path) + "truncated binary STL: the header promises " + std::to_string(count) +
                       " triangles (" + std::to_string(expected) + " bytes) but the file holds " +
                       std::to_string(bytes.size()) + " bytes");
  }
  if (expected < bytes.size()) {
    soup.warnings.push_back(prefix(path) + "ignored " + std::to_string(bytes.size() - expected) + " bytes after the " +
                            std::to_string(count) + " triangles the binary STL header declares");
  }
  soup.view = bytes.data() + preamble_bytes + 12;  // skip the stored normal
  soup.view_triangles = count;
  soup.view_stride = record_bytes;
  return soup;
}

/// Whitespace tokenizer over the ASCII STL text that tracks line numbers for messages.
class AsciiTokens {
 public:
  AsciiTokens(const std::filesystem::path& path, std::string_view text) : path_(path), text_(text) {}

  /// Next token, empty at the end of the text.
  std::string_view next() {
    skip_space();
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  /// Skips to the end of the current line (the solid's name).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  /// Consumes `keyword` (case-insensitive) or throws.
  void expect(const char* keyword) {
    const std::string_view token = next();
    if (!equals(token, keyword)) fail(std::string("expected '") + keyword + "'", token);
  }

  /// Parses one number as float.
  float number() {
    std::string_view token = next();
    std::string_view digits = token;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    float value = 0.0F;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec == std::errc::result_out_of_range) fail("a number within the float range", token);
    if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) fail("a number", token);
    return value;
  }

  [[noreturn]] void fail(const std::string& expected, std::string_view found) const {
    throw InvalidInput(
        prefix(path_) + "malformed ASCII STL at line " + std::to_string(line_) + ": expected " + expected + ", found " +
        (found.empty() ? std::string("the end of the file") : "'" + std::string(found.substr(0, 40)) + "'"));
  }

  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  static bool equals(std::string_view token, const char* keyword) {
    const std::size_t n = std::strlen(keyword);
    if (token.size() != n) return false;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::tolower(static_cast<unsigned char>(token[i])) != keyword[i]) return false;
    }
    return true;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\f' || c == '\v'; }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  const std::filesystem::path& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

TriangleSoup parse_ascii(const std::filesystem::path& path, std::string_view text) {
  TriangleSoup soup;
  AsciiTokens tokens(path, text);
  std::vector<float> loop;
  tokens.expect("solid");
  tokens.skip_line();
  bool in_solid = true;
  while (true) {
    const std::string_view token = tokens.next();
    if (token.empty()) {
      if (in_solid) soup.warnings.push_back(prefix(path) + "ASCII STL ends without 'endsolid'");
      break;
    }
    if (!in_solid) {
      if (!AsciiTokens::equals(token, "solid")) tokens.fail("'solid' or the end of the file", token);
      tokens.skip_line();
      in_solid = true;
      continue;
    }
    if (AsciiTokens::equals(token, "endsolid")) {
      tokens.skip_line();
      in_solid = false;
      continue;
    }
    if (!AsciiTokens::equals(token, "facet")) tokens.fail("'facet' or 'endsolid'", token);
    tokens.expect("normal");
    for (int k = 0; k < 3; ++k) (void)tokens.number();
    tokens.expect("outer");
    tokens.expect("loop");
    loop.clear();
    std::string_view word = tokens.next();
    while (AsciiTokens::equals(word, "vertex")) {
      for (int k = 0; k < 3; ++k) loop.push_back(tokens.number());
      word = tokens.next();
    }
    if (!AsciiTokens::equals(word, "endloop")) tokens.fail("'vertex' or 'endloop'", word);
    if (loop.size() < 9) tokens.fail("at least 3 vertices in the facet's loop", word);
    tokens.expect("endfacet");
    // A polygon loop (rare, non-standard) is triangulated as a fan.
    for (std::size_t corner = 2; corner * 3 < loop.size(); ++corner) {
      soup.xyz.insert(soup.xyz.end(), loop.begin(), loop.begin() + 3);
      soup.xyz.insert(soup.xyz.end(), loop.begin() + static_cast<std::ptrdiff_t>(3 * (corner - 1)),
                      loop.begin() + static_cast<std::ptrdiff_t>(3 * (corner + 1)));
    }
  }
  return soup;
}

}  // namespace

TriangleSoup parse_stl(const std::filesystem::path& path, std::string_view bytes) {
  if (bytes.size() >= preamble_bytes) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + header_bytes, sizeof count);
    // The size test decides, whatever the header says: many exporters start binary headers with "solid".
    if (preamble_bytes + record_bytes * static_cast<std::uint64_t>(count) == bytes.size()) {
      return parse_binary(path, bytes);
    }
  }
  const bool text = looks_like_text(bytes);
  if (text && starts_with_solid(bytes)) return parse_ascii(path, bytes);
  if (text) {
    throw InvalidInput(prefix(path) +
                       "not an STL file: it is text that does not start with 'solid' (ASCII STL) and its size does "
                       "not match a binary STL");
  }
  return parse_binary(path, bytes);
}

}  // namespace tipforge::io_detail
