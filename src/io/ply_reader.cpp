// tipforge's own PLY reader (ASCII, binary little- and big-endian), used for meshes and for the
// contact-area point clouds tipforge writes itself. It replaces assimp for PLY because assimp
// skips whitespace after `end_header` (a binary body starting with byte 0x0a was misread) and
// asserts or silently truncates when the header's counts disagree with the data. Here the header
// is checked against the data exactly, in both directions: a promised count needing more bytes
// than the file holds is refused before anything is allocated, and bytes or values left after the
// last promised element are an error too.

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tipforge::io_detail {
namespace {

enum class Format { ascii, binary_le, binary_be };

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  bool is_list = false;
  Scalar count_type = Scalar::u8;  ///< for lists
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  ///< first byte after the `end_header` line
};

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8:
      return 1;
    case Scalar::i16:
    case Scalar::u16:
      return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32:
      return 4;
    case Scalar::f64:
      return 8;
  }
  return 0;
}

bool is_integer(Scalar s) {
  return s != Scalar::f32 && s != Scalar::f64;
}

std::optional<Scalar> parse_scalar_type(std::string_view name) {
  static const std::pair<std::string_view, Scalar> names[] = {
      {"char", Scalar::i8},   {"int8", Scalar::i8},     {"uchar", Scalar::u8},   {"uint8", Scalar::u8},
      {"short", Scalar::i16}, {"int16", Scalar::i16},   {"ushort", Scalar::u16}, {"uint16", Scalar::u16},
      {"int", Scalar::i32},   {"int32", Scalar::i32},   {"uint", Scalar::u32},   {"uint32", Scalar::u32},
      {"float", Scalar::f32}, {"float32", Scalar::f32}, {"double", Scalar::f64}, {"float64", Scalar::f64}};
  for (const auto& [text, type] : names) {
    if (name == text) return type;
  }
  return std::nullopt;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

/// Throws the error for the header line being read, naming the file and the line.
struct HeaderFailure {
  const std::filesystem::path& path;
  int line_number = 0;

  [[noreturn]] void operator()(const std::string& what) const {
    throw InvalidInput(prefix(path) + "PLY header line " + std::to_string(line_number) + ": " + what);
  }
};

/// `format <ascii|binary_little_endian|binary_big_endian> 1.0`.
Format parse_format(const std::vector<std::string_view>& words, const HeaderFailure& fail) {
  if (words.size() != 3 || words[2] != "1.0")
    fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
  if (words[1] == "ascii") return Format::ascii;
  if (words[1] == "binary_little_endian") return Format::binary_le;
  if (words[1] == "binary_big_endian") return Format::binary_be;
  fail("unknown format '" + std::string(words[1]) + "'");
}

/// `element <name> <count>`.
Element parse_element(const std::vector<std::string_view>& words, const HeaderFailure& fail) {
  if (words.size() != 3) fail("expected 'element <name> <count>'");
  Element element;
  element.name = std::string(words[1]);
  const auto [p, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), element.count);
  if (ec != std::errc() || p != words[2].data() + words[2].size()) {
    fail("element '" + element.name + "': count '" + std::string(words[2]) + "' is not a whole number >= 0");
  }
  return element;
}

/// `property <type> <name>` or `property list <count type> <type> <name>`.
Property parse_property(const std::vector<std::string_view>& words, const HeaderFailure& fail) {
  Property property;
  if (words.size() == 5 && words[1] == "list") {
    const auto count_type = parse_scalar_type(words[2]);
    const auto item_type = parse_scalar_type(words[3]);
    if (!count_type || !item_type || !is_integer(*count_type)) {
      fail("expected 'property list <integer type> <type> <name>'");
    }
    property.is_list = true;
    property.count_type = *count_type;
    property.type = *item_type;
    property.name = std::string(words[4]);
  } else if (words.size() == 3) {
    const auto type = parse_scalar_type(words[1]);
    if (!type) fail("unknown property type '" + std::string(words[1]) + "'");
    property.type = *type;
    property.name = std::string(words[2]);
  } else {
    fail("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
  }
  return property;
}

/// Reads the header; `data_offset` is right after the single line break ending `end_header`, so a
/// binary body may start with any byte (0x0a included).
Header parse_header(const std::filesystem::path& path, std::string_view bytes) {
  Header header;
  std::size_t pos = 0;
  HeaderFailure fail{path, 0};
  bool have_format = false;
  while (true) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) {
      throw InvalidInput(prefix(path) +
                         "PLY header has no 'end_header' line (a header with no body or a "
                         "truncated file)");
    }
    std::string_view line = bytes.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++fail.line_number;
    const std::vector<std::string_view> words = split_words(line);
    if (fail.line_number == 1) {
      if (words.size() != 1 || words[0] != "ply") fail("expected 'ply', got '" + std::string(line.substr(0, 40)) + "'");
      continue;
    }
    if (words.empty()) continue;
    const std::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (!have_format) fail("'end_header' before any 'format' line");
      header.data_offset = pos;
      return header;
    }
    if (keyword == "format") {
      header.format = parse_format(words, fail);
      have_format = true;
    } else if (keyword == "element") {
      header.elements.push_back(parse_element(words, fail));
    } else if (keyword == "property") {
      if (header.elements.empty()) fail("'property' before any 'element'");
      header.elements.back().properties.push_back(parse_property(words, fail));
    } else {
      fail("unknown keyword '" + std::string(keyword.substr(0, 40)) + "'");
    }
  }
}

/// Which value is being read, for messages: "'vertex' element 15 of 40 (property 'x')".
struct ItemContext {
  const Element* element = nullptr;
  std::size_t index = 0;
  const Property* property = nullptr;

  [[nodiscard]] std::string text() const {
    return "'" + element->name + "' element " + std::to_string(index) + " of " + std::to_string(element->count) +
           " (property '" + property->name + "')";
  }
};

/// Reads values one at a time from the body, in the header's format, with bounds checks.
class BodyReader {
 public:
  BodyReader(const std::filesystem::path& path, std::string_view bytes, std::size_t offset, Format format)
      : path_(path), bytes_(bytes), pos_(offset), format_(format) {}

  [[nodiscard]] Format format() const { return format_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }

  /// One value of type `type`; `what` names the element, item and property for errors.
  double value(Scalar type, const ItemContext& context) {
    return format_ == Format::ascii ? text_value(type, context) : binary_value(type, context);
  }

  /// After the last element: nothing but (for ASCII) whitespace may follow.
  void expect_end(const std::string& last) {
    if (format_ == Format::ascii) skip_space();
    if (pos_ == bytes_.size()) return;
    std::string where = format_ == Format::ascii ? " (line " + std::to_string(line_at(pos_)) + ")" : "";
    throw InvalidInput(prefix(path_) + std::to_string(bytes_.size() - pos_) + " bytes of data follow the last " + last +
                       where +
                       ", expected the end of the file: the header promises fewer elements than "
                       "the file holds");
  }

 private:
  double binary_value(Scalar type, const ItemContext& context) {
    const std::size_t size = scalar_size(type);
    if (remaining() < size) {
      throw InvalidInput(prefix(path_) + "the file ends inside " + context.text() +
                         ": the header promises more data than the file holds");
    }
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, size);
    pos_ += size;
    if (format_ == Format::binary_be) std::reverse(raw, raw + size);
    switch (type) {
      case Scalar::i8:
        return static_cast<double>(static_cast<std::int8_t>(raw[0]));
      case Scalar::u8:
        return raw[0];
      case Scalar::i16:
        return load<std::int16_t>(raw);
      case Scalar::u16:
        return load<std::uint16_t>(raw);
      case Scalar::i32:
        return load<std::int32_t>(raw);
      case Scalar::u32:
        return load<std::uint32_t>(raw);
      case Scalar::f32:
        return load<float>(raw);
      case Scalar::f64:
        return load<double>(raw);
    }
    return 0.0;
  }

  template <typename T>
  static double load(const unsigned char* raw) {
    T value;
    std::memcpy(&value, raw, sizeof value);
    return static_cast<double>(value);
  }

  double text_value(Scalar type, const ItemContext& context) {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    if (pos_ == start) {
      throw InvalidInput(prefix(path_) + "the file ends before " + context.text() +
                         ": the header promises more elements than the file holds");
    }
    const char* first = bytes_.data() + start;
    const char* last = bytes_.data() + pos_;
    if (*first == '+') ++first;
    double value = 0.0;
    std::from_chars_result result{};
    if (is_integer(type)) {
      long long integer = 0;
      result = std::from_chars(first, last, integer);
      value = static_cast<double>(integer);
    } else {
      result = std::from_chars(first, last, value);
    }
    const auto [ptr, ec] = result;
    if (ec != std::errc() || ptr != last || first == last) {
      throw InvalidInput(prefix(path_) + "line " + std::to_string(line_at(start)) + ": " + context.text() + ": '" +
                         std::string(bytes_.substr(start, std::min<std::size_t>(pos_ - start, 40))) + "' is not " +
                         (is_integer(type) ? "a whole number" : "a number"));
    }
    return value;
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
  void skip_space() {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
  }
  [[nodiscard]] std::size_t line_at(std::size_t offset) const {
    return 1 + static_cast<std::size_t>(std::count(bytes_.begin(), bytes_.begin() + static_cast<long>(offset), '\n'));
  }

  const std::filesystem::path& path_;
  std::string_view bytes_;
  std::size_t pos_;
  Format format_;
};

/// Fewest bytes one item of `element` can take in the body (ASCII: one digit and one separator
/// per value, lists counted empty).
std::size_t min_item_bytes(const Element& element, Format format) {
  std::size_t bytes = 0;
  for (const Property& p : element.properties) {
    bytes += format == Format::ascii ? 2 : scalar_size(p.is_list ? p.count_type : p.type);
  }
  return bytes;
}

/// Refuses promised counts the body cannot hold, before anything is allocated for them.
void check_counts_fit(const std::filesystem::path& path, const Header& header, std::size_t body_bytes) {
  std::size_t needed = 0;
  for (const Element& element : header.elements) {
    const std::size_t item = min_item_bytes(element, header.format);
    if (item == 0) {
      if (element.count > 0) {
        throw InvalidInput(prefix(path) + "PLY element '" + element.name + "' has no properties but a count of " +
                           std::to_string(element.count) + ", expected properties or a count of 0");
      }
      continue;
    }
    // +1: the last ASCII value needs no separator.
    if (element.count > (body_bytes + 1) / item || needed > body_bytes + 1 - element.count * item) {
      throw InvalidInput(prefix(path) + "the header promises " + std::to_string(element.count) + " '" + element.name +
                         "' elements, at least " + std::to_string(element.count) + " × " + std::to_string(item) +
                         " bytes, but only " + std::to_string(body_bytes) + " bytes of data follow the header");
    }
    needed += element.count * item;
  }
}

int find_property(const Element& element, std::string_view name) {
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    if (element.properties[i].name == name && !element.properties[i].is_list) return static_cast<int>(i);
  }
  return -1;
}

void read_vertices(const std::filesystem::path& path, const Element& element, BodyReader& body, PlyData& out) {
  const int ix = find_property(element, "x");
  const int iy = find_property(element, "y");
  const int iz = find_property(element, "z");
  if (ix < 0 || iy < 0 || iz < 0) {
    throw InvalidInput(prefix(path) + "PLY element 'vertex' lacks scalar properties x, y and z");
  }
  const int inx = find_property(element, "nx");
  const int iny = find_property(element, "ny");
  const int inz = find_property(element, "nz");
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
  out.positions.resize(element.count);
  if (normals) out.normals.resize(element.count);
  std::vector<double> values(element.properties.size(), 0.0);
  ItemContext context{&element, 0, nullptr};
  for (std::size_t v = 0; v < element.count; ++v) {
    context.index = v;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      context.property = &p;
      if (p.is_list) {
        const double n = body.value(p.count_type, context);
        if (n < 0 || n > static_cast<double>(body.remaining())) {
          throw InvalidInput(prefix(path) + context.text() + ": list length " + std::to_string(n) +
                             " is negative or exceeds the data left");
        }
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) (void)body.value(p.type, context);
      } else {
        values[k] = body.value(p.type, context);
      }
    }
    out.positions[v] = Eigen::Vector3d(values[static_cast<std::size_t>(ix)], values[static_cast<std::size_t>(iy)],
                                       values[static_cast<std::size_t>(iz)]);
    if (normals) {
      out.normals[v] = Eigen::Vector3d(values[static_cast<std::size_t>(inx)], values[static_cast<std::size_t>(iny)],
                                       values[static_cast<std::size_t>(inz)]);
    }
  }
}

void read_faces(const std::filesystem::path& path, const Element& element, BodyReader& body, PlyData& out) {
  int list = -1;
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    const Property& p = element.properties[i];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) list = static_cast<int>(i);
  }
  if (list < 0) throw InvalidInput(prefix(path) + "PLY element 'face' lacks a list property vertex_indices");
  out.faces.reserve(element.count);
  std::vector<long long> corners;
  ItemContext context{&element, 0, nullptr};
  for (std::size_t f = 0; f < element.count; ++f) {
    context.index = f;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      context.property = &p;
      if (!p.is_list) {
        (void)body.value(p.type, context);
        continue;
      }
      const double n = body.value(p.count_type, context);
      if (n < 0 || n > static_cast<double>(body.remaining())) {
        throw InvalidInput(prefix(path) + context.text() + ": list length " + std::to_string(n) +
                           " is negative or exceeds the data left");
      }
      corners.clear();
      for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        const double index = body.value(p.type, context);
        if (static_cast<int>(k) == list) corners.push_back(static_cast<long long>(index));
      }
      if (static_cast<int>(k) != list) continue;
      if (corners.size() < 3) {
        throw InvalidInput(prefix(path) + "PLY face " + std::to_string(f) + " has " + std::to_string(corners.size()) +
                           " vertices, expected at least 3");
      }
      for (const long long c : corners) {
        if (!is_integer(p.type) || c < 0 || c > std::numeric_limits<int>::max()) {
          throw InvalidInput(prefix(path) + "PLY face " + std::to_string(f) + " refers to vertex " + std::to_string(c) +
                             ", expected an index >= 0");
        }
      }
      for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
        out.faces.push_back(
            {static_cast<int>(corners[0]), static_cast<int>(corners[i]), static_cast<int>(corners[i + 1])});
      }
    }
  }
}

void skip_element(const std::filesystem::path& path, const Element& element, BodyReader& body) {
  ItemContext context{&element, 0, nullptr};
  for (std::size_t e = 0; e < element.count; ++e) {
    context.index = e;
    for (const Property& p : element.properties) {
      context.property = &p;
      std::size_t n = 1;
      if (p.is_list) {
        const double count = body.value(p.count_type, context);
        if (count < 0 || count > static_cast<double>(body.remaining())) {
          throw InvalidInput(prefix(path) + context.text() + ": list length " + std::to_string(count) +
                             " is negative or exceeds the data left");
        }
        n = static_cast<std::size_t>(count);
      }
      for (std::size_t i = 0; i < n; ++i) (void)body.value(p.type, context);
    }
  }
}

}  // namespace

PlyData parse_ply(const std::filesystem::path& path, std::string_view bytes) {
  const Header header = parse_header(path, bytes);
  check_counts_fit(path, header, bytes.size() - header.data_offset);
  BodyReader body(path, bytes, header.data_offset, header.format);
  PlyData out;
  bool have_vertices = false;
  bool have_faces = false;
  for (const Element& element : header.elements) {
    if (element.name == "vertex" && !have_vertices) {
      read_vertices(path, element, body, out);
      have_vertices = true;
    } else if (element.name == "face" && !have_faces) {
      read_faces(path, element, body, out);
      have_faces = true;
    } else {
      skip_element(path, element, body);
    }
  }
  if (!have_vertices) throw InvalidInput(prefix(path) + "PLY header declares no 'vertex' element");
  body.expect_end(header.elements.empty() ? std::string("header") : "'" + header.elements.back().name + "' element");
  const auto count = static_cast<long long>(out.positions.size());
  for (std::size_t f = 0; f < out.faces.size(); ++f) {
    for (const int v : out.faces[f]) {
      if (v >= count) {
        throw InvalidInput(prefix(path) + "PLY face triangle " + std::to_string(f) + " refers to vertex " +
                           std::to_string(v) + " but the file has " + std::to_string(count) + " vertices");
      }
    }
  }
  return out;
}

}  // namespace tipforge::io_detail
