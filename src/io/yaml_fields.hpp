// Private to tipforge (never installed, never under include/): reading and validating the fields of
// tipforge's YAML files (jobs, mount templates, gripper models) with one set of messages,
// "file:line: key.path: expected ..., got ...", unknown keys with "did you mean", duplicate and
// missing keys. The io module compiles it; solid and plan reach it through the CMake target
// tipforge::io_yaml_fields (src/io/CMakeLists.txt). It shows yaml-cpp types, so it must stay out of
// the public headers.

#pragma once

#include "tipforge/core/text_match.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace tipforge::yaml_detail {

/// Where a value came from, for messages: "file:line: key.path".
struct Where {
  std::string file;  ///< the file as the caller named it (may be empty)
  int line = 0;      ///< 1-based line, 0 when unknown (then left out of messages)
  std::string key;   ///< key path, e.g. "rail.web_width_mm" or "objects[2].grasps[0]" (may be empty)

  /// "file:line: key", leaving out what is unknown.
  [[nodiscard]] std::string text() const;
  /// \throws InvalidInput "file:line: key: message".
  [[noreturn]] void fail(const std::string& message) const;
  /// The entry `sub` of this mapping (key path "key.sub"), on the line of `node` (this line when
  /// `node` has no position).
  [[nodiscard]] Where child(const std::string& sub, const YAML::Node& node) const;
  /// Item `index` of this list (key path "key[index]"), on the line of `node`.
  [[nodiscard]] Where item(std::size_t index, const YAML::Node& node) const;
};

/// The 1-based line of `node`, or `fallback` when it has no position.
[[nodiscard]] int line_of(const YAML::Node& node, int fallback);

/// What a node holds, for "expected X, got Y": "nothing", "a list", "a mapping" or "'text'".
[[nodiscard]] std::string describe(const YAML::Node& node);

/// "a, b, c".
[[nodiscard]] std::string join(const std::vector<std::string>& words);

/// A number for messages, 6 significant digits ("0.1", "1e+06").
[[nodiscard]] std::string num(double value);

/// Edit distance and "did you mean" live in core (tipforge/core/text_match.hpp), shared with
/// from_string of enums.
using tipforge::edit_distance;
using tipforge::suggestion;

/// Largest YAML file tipforge reads (jobs, mount templates, gripper models): 4 MiB.
inline constexpr std::uintmax_t max_yaml_file_bytes = std::uintmax_t{4} << 20;

/// Largest size of a YAML document with every alias expanded (text of all scalars plus one byte
/// per node): 16 MiB. An anchor aliased many times (`*label` 400 times over 1 MB) is refused here
/// rather than copied into every stage file.
inline constexpr std::uintmax_t max_yaml_expanded_bytes = std::uintmax_t{16} << 20;

/// Parses a whole YAML document and bounds its expanded size (max_yaml_expanded_bytes; yaml-cpp
/// itself bounds the nesting depth).
/// \throws InvalidInput "file:line: not valid YAML: ..." on a syntax error or too deep nesting,
///         "file: ... expands to more than ..." past the expanded-size limit.
[[nodiscard]] YAML::Node load_document(const std::string& bytes, const std::string& file);

/// Checks that `root` is a mapping whose `version_key` (e.g. "tipforge_job") is 1, before any other
/// key is looked at: a file of a newer schema says so rather than listing unknown keys.
/// `kind` names the file type in messages ("job", "mount", "gripper").
/// \throws InvalidInput naming the file and line otherwise.
void check_schema_version(const YAML::Node& root, const std::string& file, const std::string& version_key,
                          const std::string& kind);

/// Reads the YAML file `path` and checks its schema version: load_document then
/// check_schema_version, with the file named as `path.string()` in messages.
/// \throws IoError when the file cannot be read, InvalidInput as those two do.
[[nodiscard]] YAML::Node load_versioned_file(const std::filesystem::path& path, const std::string& version_key,
                                             const std::string& kind);

/// Called once per key of a mapping: the plain key, its value and where it stands.
using KeyVisitor = std::function<void(const std::string& key, const YAML::Node& value, const Where& where)>;

/// Visits every key of the mapping `node` in file order. Unknown keys (when `allowed` is not
/// empty), duplicate keys and keys that are not plain scalars are errors; `node` must be a mapping.
/// \throws InvalidInput "file:line: key: unknown key; did you mean 'x'? (allowed here: ...)" etc.
void read_mapping(const YAML::Node& node, const Where& where, const std::vector<std::string>& allowed,
                  const KeyVisitor& visit);

/// Called once per item of a list: its index, value and where it stands.
using ItemVisitor = std::function<void(std::size_t index, const YAML::Node& value, const Where& where)>;

/// Visits every item of the list `node`.
/// \throws InvalidInput "expected <expected>, got ..." when `node` is not a list.
void read_list(const YAML::Node& node, const Where& where, const std::string& expected, const ItemVisitor& visit);

/// \throws InvalidInput "where: missing required key 'key' (detail)" ("(detail)" left out when empty).
[[noreturn]] void fail_missing_key(const Where& where, const std::string& key, const std::string& detail = "");

/// \throws InvalidInput for the first of `required` that is not in `given`.
void require_keys(const std::set<std::string>& given, const std::vector<std::string>& required, const Where& where);

/// A scalar as text, possibly empty. \throws InvalidInput "expected <expected>, got ..." otherwise.
[[nodiscard]] std::string parse_scalar(const YAML::Node& node, const Where& where,
                                       const std::string& expected = "a text");

/// A non-empty scalar text. \throws InvalidInput otherwise ("got an empty text" when empty).
[[nodiscard]] std::string parse_text(const YAML::Node& node, const Where& where,
                                     const std::string& expected = "a text");

/// A finite number. \throws InvalidInput "expected <expected>, got ..." otherwise.
[[nodiscard]] double parse_number(const YAML::Node& node, const Where& where,
                                  const std::string& expected = "a finite number");

/// A finite number > 0; `expected` is the whole phrase, e.g. "a positive number (mm)".
[[nodiscard]] double parse_positive(const YAML::Node& node, const Where& where, const std::string& expected);

/// A finite number ≥ 0; `expected` is the whole phrase, e.g. "a number ≥ 0 (mm)".
[[nodiscard]] double parse_non_negative(const YAML::Node& node, const Where& where, const std::string& expected);

/// A whole number in [min, max] written as digits (an optional sign, no fraction or exponent).
/// \throws InvalidInput "expected <expected>, got ..." otherwise.
[[nodiscard]] long long parse_integer(const YAML::Node& node, const Where& where, long long min, long long max,
                                      const std::string& expected);

/// A whole number in 0 … 2^64 - 1 written as digits.
[[nodiscard]] std::uint64_t parse_unsigned(const YAML::Node& node, const Where& where, const std::string& expected);

/// true or false (YAML's spellings: true/false, yes/no, on/off).
[[nodiscard]] bool parse_bool(const YAML::Node& node, const Where& where);

/// One of `choices`, with a "did you mean" for a typo.
[[nodiscard]] std::string parse_choice(const YAML::Node& node, const Where& where,
                                       const std::vector<std::string>& choices);

/// A list of exactly `count` finite numbers. `expected` describes the list ("a list of 2 finite
/// numbers"), `expected_item` each number ("a finite number (mm)"); an item's errors name "key[i]"
/// and its line.
[[nodiscard]] std::vector<double> parse_numbers(const YAML::Node& node, const Where& where, std::size_t count,
                                                const std::string& expected, const std::string& expected_item);

/// [x, y, z] of three finite numbers; `unit` (e.g. "mm", may be empty) is added to the messages.
[[nodiscard]] Eigen::Vector3d parse_vector3(const YAML::Node& node, const Where& where, const std::string& unit);

}  // namespace tipforge::yaml_detail
