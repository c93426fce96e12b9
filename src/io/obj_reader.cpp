// Our own Wavefront OBJ reader. It keeps the file's vertex identity: the mesh's vertices are the
// file's `v` lines and faces index them, so parts that merely touch (the teapot's patches) stay
// separate, and seams of normals or UVs never split a vertex (assimp's importer makes one vertex per
// face corner, which loses that identity). Only polygonal geometry is read: `v` and `f`; points and
// lines, free-form geometry, groups, materials, normals and texture coordinates are ignored.

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace tipforge::io_detail {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

/// Statements that carry nothing tipforge needs; skipped without a word.
bool is_ignored_statement(std::string_view keyword) {
  static const char* const names[] = {"vt",         "vn",        "vp",     "o",     "g",     "s",        "mg",
                                      "usemtl",     "usemap",    "maplib", "lod",   "bevel", "c_interp", "d_interp",
                                      "shadow_obj", "trace_obj", "ctech",  "stech", "call",  "csh"};
  for (const char* name : names) {
    if (keyword == name) return true;
  }
  return false;
}

/// Free-form curve and surface statements: not polygons, ignored with a warning.
bool is_free_form_statement(std::string_view keyword) {
  static const char* const names[] = {"cstype", "deg",  "bmat", "step", "curv", "curv2", "surf",
                                      "parm",   "trim", "hole", "scrv", "sp",   "end",   "con"};
  for (const char* name : names) {
    if (keyword == name) return true;
  }
  return false;
}

class ObjParser {
 public:
  ObjParser(const std::filesystem::path& path, std::string_view text) : path_(path), text_(text) {}

  IndexedTriangles run() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);  // UTF-8 byte order mark
    std::string joined;  // a logical line continued with '\' over several physical lines
    std::size_t pos = 0;
    std::size_t physical = 0;  // number of physical lines read so far
    while (pos < text_.size()) {
      const std::size_t newline = text_.find('\n', pos);
      const std::size_t end = newline == std::string_view::npos ? text_.size() : newline;
      std::string_view line = text_.substr(pos, end - pos);
      pos = end + 1;
      ++physical;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (!line.empty() && line.back() == '\\') {  // continues on the next line
        if (joined.empty()) line_ = physical;
        joined.append(line.substr(0, line.size() - 1)).push_back(' ');
        continue;
      }
      if (!joined.empty()) {
        joined.append(line);
        statement(joined);
        joined.clear();
      } else {
        line_ = physical;
        statement(line);
      }
    }
    if (!joined.empty()) statement(joined);
    finish();
    return std::move(result_);
  }

 private:
  void statement(std::string_view line) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line_rest_ = line;
    const std::string_view keyword = token();
    if (keyword.empty()) return;
    if (keyword == "v") {
      vertex();
    } else if (keyword == "f") {
      face();
    } else if (keyword == "l" || keyword == "p") {
      ++points_and_lines_;
    } else if (keyword == "mtllib") {
      material_libraries(trim(line_rest_));
    } else if (is_free_form_statement(keyword)) {
      ++free_form_;
    } else if (!is_ignored_statement(keyword)) {
      if (unknown_ == 0) {
        first_unknown_line_ = line_;
        first_unknown_ = std::string(keyword.substr(0, 40));
      }
      ++unknown_;
    }
  }

  /// Next whitespace-separated token of the current line, empty at its end.
  std::string_view token() {
    std::size_t i = 0;
    while (i < line_rest_.size() && is_space(line_rest_[i])) ++i;
    std::size_t j = i;
    while (j < line_rest_.size() && !is_space(line_rest_[j])) ++j;
    const std::string_view found = line_rest_.substr(i, j - i);
    line_rest_.remove_prefix(j);
    return found;
  }

  void vertex() {
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      const std::string_view text = token();
      if (text.empty()) {
        fail("expected 3 coordinates x y z after 'v', found " + std::to_string(k));
      }
      std::string_view digits = text;
      if (digits.front() == '+') digits.remove_prefix(1);
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), xyz[k]);
      if (ec == std::errc::result_out_of_range) fail("coordinate '" + shorten(text) + "' is out of range");
      if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
        fail("expected a number as vertex coordinate, found '" + shorten(text) + "'");
      }
      if (!std::isfinite(xyz[k])) fail("vertex coordinate '" + shorten(text) + "' is NaN or infinite, expected finite");
    }
    // Further columns (w, or r g b colours) are ignored.
    result_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
  }

  void face() {
    corners_.clear();
    for (std::string_view text = token(); !text.empty(); text = token()) corners_.push_back(corner(text));
    if (corners_.size() < 3) {
      fail("a face needs at least 3 vertices, found " + std::to_string(corners_.size()));
    }
    for (std::size_t k = 2; k < corners_.size(); ++k) {  // fan triangulation
      result_.faces.push_back({corners_[0], corners_[k - 1], corners_[k]});
    }
  }

  /// Vertex index (0-based) of one face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`.
  int corner(std::string_view text) {
    const std::size_t slash = text.find('/');
    const std::string_view v = text.substr(0, slash);
    const std::int64_t index = integer(v, text);
    if (index == 0) fail("vertex index 0 in '" + shorten(text) + "', OBJ indices start at 1 (or are negative)");
    if (slash != std::string_view::npos) {  // texture and normal indices: checked for form, not used
      const std::string_view rest = text.substr(slash + 1);
      const std::size_t second = rest.find('/');
      const std::string_view vt = rest.substr(0, second);
      if (!vt.empty()) (void)integer(vt, text);
      if (second != std::string_view::npos) {
        const std::string_view vn = rest.substr(second + 1);
        if (vn.empty() && vt.empty()) fail("expected v, v/vt, v//vn or v/vt/vn, found '" + shorten(text) + "'");
        if (!vn.empty()) (void)integer(vn, text);
      } else if (vt.empty()) {
        fail("expected v, v/vt, v//vn or v/vt/vn, found '" + shorten(text) + "'");
      }
    }
    const auto defined = static_cast<std::int64_t>(result_.positions.size());
    if (index < 0) {  // relative to the vertices defined so far
      if (-index > defined) {
        fail("relative vertex index " + std::to_string(index) + " reaches before the first vertex (" +
             std::to_string(defined) + " vertices defined so far)");
      }
      return static_cast<int>(defined + index);
    }
    // Positive indices may refer to vertices defined later; checked at the end of the file.
    if (index > max_index_) {
      max_index_ = index;
      max_index_line_ = line_;
    }
    return static_cast<int>(index - 1);
  }

  /// Parses a (possibly negative) index within the int range.
  std::int64_t integer(std::string_view digits, std::string_view corner_text) {
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
      fail("expected v, v/vt, v//vn or v/vt/vn with integer indices, found '" + shorten(corner_text) + "'");
    }
    if (value > std::numeric_limits<int>::max() || value < -std::numeric_limits<int>::max()) {
      fail("index " + std::to_string(value) + " is out of range");
    }
    return value;
  }

  // A missing material library is a warning, never an error: materials are not needed (the YCB
  // meshes name a .mtl that is not shipped). A name with spaces is tried whole, then word by word.
  void material_libraries(std::string_view names) {
    const std::filesystem::path folder = path_.parent_path();
    std::error_code ec;
    if (names.empty() || std::filesystem::exists(folder / std::string(names), ec)) return;
    std::istringstream list{std::string(names)};
    std::string name;
    while (list >> name) {
      if (!std::filesystem::exists(folder / name, ec) && warned_materials_.insert(name).second) {
        result_.warnings.push_back(prefix(path_) + "missing material file " + name + " (materials ignored)");
      }
    }
  }

  void finish() {
    const auto defined = static_cast<std::int64_t>(result_.positions.size());
    if (max_index_ > defined) {
      line_ = max_index_line_;
      fail("a face refers to vertex " + std::to_string(max_index_) + " but the file defines " +
           std::to_string(defined) + " vertices");
    }
    if (points_and_lines_ > 0) {
      result_.warnings.push_back(prefix(path_) + "ignored " + std::to_string(points_and_lines_) +
                                 " point or line primitives");
    }
    if (free_form_ > 0) {
      result_.warnings.push_back(prefix(path_) + "ignored " + std::to_string(free_form_) +
                                 " free-form curve or surface statements (only polygons are read)");
    }
    if (unknown_ > 0) {
      result_.warnings.push_back(prefix(path_) + "ignored " + std::to_string(unknown_) +
                                 " lines with an unknown OBJ statement, the first at line " +
                                 std::to_string(first_unknown_line_) + " ('" + first_unknown_ + "')");
    }
  }

  static std::string shorten(std::string_view text) { return std::string(text.substr(0, 40)); }

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput(prefix(path_) + "malformed OBJ at line " + std::to_string(line_) + ": " + what);
  }

  const std::filesystem::path& path_;
  std::string_view text_;
  std::string_view line_rest_;  // the current statement after what token() consumed
  std::size_t line_ = 0;        // first physical line of the current statement, 1-based
  IndexedTriangles result_;
  std::vector<int> corners_;
  std::int64_t max_index_ = 0;
  std::size_t max_index_line_ = 0;
  std::size_t points_and_lines_ = 0;
  std::size_t free_form_ = 0;
  std::size_t unknown_ = 0;
  std::size_t first_unknown_line_ = 0;
  std::string first_unknown_;
  std::set<std::string> warned_materials_;
};

}  // namespace

IndexedTriangles parse_obj(const std::filesystem::path& path, std::string_view bytes) {
  return ObjParser(path, bytes).run();
}

}  // namespace tipforge::io_detail
