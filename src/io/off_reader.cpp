// tipforge's own OFF reader (ASCII; the OFF, COFF, NOFF, CNOFF, STOFF and STCNOFF variants). It
// replaces assimp for OFF because assimp clamps a face index past the last vertex (inventing a
// triangle) and trusts the header's counts. Here the counts are checked against the lines present
// before anything is allocated, every index is range-checked, and lines left after the promised
// faces are an error.

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

namespace tipforge::io_detail {
namespace {

/// The file's non-empty lines with comments removed, each with its 1-based line number.
class Lines {
 public:
  explicit Lines(std::string_view bytes) : bytes_(bytes) {}

  /// Next line holding something other than spaces or a comment; false at the end.
  bool next(std::string_view& line, std::size_t& number) {
    while (pos_ < bytes_.size()) {
      std::size_t end = bytes_.find('\n', pos_);
      if (end == std::string_view::npos) end = bytes_.size();
      std::string_view text = bytes_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      if (const std::size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
      const std::size_t first = text.find_first_not_of(" \t\r\v\f");
      if (first == std::string_view::npos) continue;
      line = text.substr(first);
      number = line_;
      return true;
    }
    return false;
  }

  /// Lines not yet read (an upper bound on the data lines left).
  [[nodiscard]] std::size_t remaining_lines() const {
    if (pos_ >= bytes_.size()) return 0;
    std::size_t count = 1;
    for (std::size_t i = pos_; i < bytes_.size(); ++i) count += bytes_[i] == '\n' ? 1 : 0;
    return count;
  }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Splits a line into its whitespace-separated words.
std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

template <typename T>
bool parse_word(std::string_view word, T& value) {
  const char* first = word.data();
  const char* last = word.data() + word.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && first != last;
}

/// Reads an OFF file in its three parts: header with counts, vertex lines, face lines.
class OffReader {
 public:
  OffReader(const std::filesystem::path& path, std::string_view bytes) : path_(path), lines_(bytes) {}

  /// The header keyword and `<vertices> <faces> [<edges>]`, checked against the lines left.
  void read_counts() {
    if (!lines_.next(line_, number_)) throw InvalidInput(prefix(path_) + "holds no OFF header, expected 'OFF'");
    std::vector<std::string_view> words = words_of(line_);
    const std::string_view keyword = words.front();
    static const std::string_view variants[] = {"OFF", "COFF", "NOFF", "CNOFF", "STOFF", "STCOFF", "STNOFF", "STCNOFF"};
    bool known = false;
    for (const std::string_view v : variants) known = known || keyword == v;
    if (!known)
      fail("expected an OFF header ('OFF', 'COFF', 'NOFF', ...), got '" + std::string(keyword.substr(0, 40)) + "'");
    words.erase(words.begin());
    if (!words.empty() && words.front() == "BINARY") fail("binary OFF is not supported, expected ASCII OFF");
    if (words.empty()) {
      if (!lines_.next(line_, number_)) throw InvalidInput(prefix(path_) + "OFF header has no counts line");
      words = words_of(line_);
    }
    if (words.size() < 2 || words.size() > 3 || !parse_word(words[0], vertices_) || !parse_word(words[1], faces_)) {
      fail("expected the counts '<vertices> <faces> [<edges>]' as whole numbers >= 0");
    }
    const std::size_t left = lines_.remaining_lines();
    if (vertices_ > left || faces_ > left - vertices_) {
      fail("the header promises " + std::to_string(vertices_) + " vertices and " + std::to_string(faces_) +
           " faces, one line each, but only " + std::to_string(left) + " lines follow");
    }
  }

  /// One `x y z` line per promised vertex.
  void read_vertices(IndexedTriangles& out) {
    out.positions.resize(vertices_);
    for (std::size_t v = 0; v < vertices_; ++v) {
      next_data_line("vertex", v, vertices_);
      const std::vector<std::string_view> words = words_of(line_);
      Eigen::Vector3d& p = out.positions[v];
      if (words.size() < 3 || !parse_word(words[0], p.x()) || !parse_word(words[1], p.y()) ||
          !parse_word(words[2], p.z())) {
        fail("vertex " + std::to_string(v) + ": expected three numbers 'x y z'");
      }
    }
  }

  /// One `<n> <index 1> … <index n>` line per promised face, fanned into triangles.
  void read_faces(IndexedTriangles& out) {
    out.faces.reserve(faces_);
    for (std::size_t f = 0; f < faces_; ++f) {
      next_data_line("face", f, faces_);
      const std::vector<int> index = face_indices(f);
      for (std::size_t k = 1; k + 1 < index.size(); ++k) out.faces.push_back({index[0], index[k], index[k + 1]});
    }
  }

  /// Nothing may follow the promised faces.
  void expect_end() {
    if (lines_.next(line_, number_)) {
      fail("more data after the " + std::to_string(faces_) +
           " faces the header promises, expected the end of the file (or fix the header's counts)");
    }
  }

 private:
  /// Reads the line of `what` number `index` of the `count` the header promised.
  void next_data_line(const char* what, std::size_t index, std::size_t count) {
    if (!lines_.next(line_, number_)) {
      throw InvalidInput(prefix(path_) + "the file ends at " + what + " " + std::to_string(index) + " of " +
                         std::to_string(count) + " promised by the header");
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput(prefix(path_) + "line " + std::to_string(number_) + ": " + what);
  }

  /// The range-checked vertex indices of face `f`, the current line.
  std::vector<int> face_indices(std::size_t f) const {
    const std::vector<std::string_view> words = words_of(line_);
    std::size_t corners = 0;
    if (words.empty() || !parse_word(words[0], corners) || corners < 3 || corners > words.size() - 1) {
      fail("face " + std::to_string(f) + ": expected '<n> <index 1> … <index n>' with n >= 3");
    }
    std::vector<int> index(corners);
    for (std::size_t k = 0; k < corners; ++k) {
      long long i = -1;
      if (!parse_word(words[k + 1], i) || i < 0 || i >= static_cast<long long>(vertices_)) {
        fail("face " + std::to_string(f) + " refers to vertex '" + std::string(words[k + 1].substr(0, 40)) +
             "', expected an index in 0 … " + std::to_string(vertices_ == 0 ? 0 : vertices_ - 1) + " (the file has " +
             std::to_string(vertices_) + " vertices)");
      }
      index[k] = static_cast<int>(i);
    }
    return index;
  }

  const std::filesystem::path& path_;
  Lines lines_;
  std::string_view line_;
  std::size_t number_ = 0;
  std::size_t vertices_ = 0;
  std::size_t faces_ = 0;
};

}  // namespace

IndexedTriangles parse_off(const std::filesystem::path& path, std::string_view bytes) {
  OffReader reader(path, bytes);
  reader.read_counts();
  IndexedTriangles out;
  reader.read_vertices(out);
  reader.read_faces(out);
  reader.expect_end();
  return out;
}

}  // namespace tipforge::io_detail
