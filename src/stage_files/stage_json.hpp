#pragma once
// Private to the pipeline: Eigen ↔ JSON conversions and typed reading of the stage files with
// errors that name the file and the field.

#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/errors.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tipforge {

inline nlohmann::json json_vector(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

template <typename Derived>
nlohmann::json json_matrix(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

/// The member `key` of `object`, or InvalidInput naming the file and the key path.
inline const nlohmann::json& json_field(const nlohmann::json& object, const std::string& key, const std::string& file,
                                        const std::string& path) {
  if (!object.is_object() || !object.contains(key)) {
    throw InvalidInput(file + ": " + path + (path.empty() ? "" : ".") + key + ": missing (expected by tipforge)");
  }
  return object.at(key);
}

/// A value inside a stage file with its place ("tips[0].pad.w"), for typed reads whose errors name
/// the file and the field.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string file, std::string where = {})
      : value_(&value), file_(std::move(file)), where_(std::move(where)) {}

  /// The member `key`. \throws InvalidInput when this is not an object or `key` is missing
  [[nodiscard]] JsonNode operator[](const std::string& key) const {
    return {json_field(*value_, key, file_, where_), file_, where_.empty() ? key : where_ + "." + key};
  }
  /// Element `index` of an array. \throws InvalidInput when absent
  [[nodiscard]] JsonNode operator[](std::size_t index) const {
    const std::string at = where_ + "[" + std::to_string(index) + "]";
    if (!value_->is_array() || index >= value_->size()) fail(at, "missing (expected by tipforge)");
    return {(*value_)[index], file_, at};
  }
  /// Whether this is an object holding `key`.
  [[nodiscard]] bool has(const std::string& key) const { return value_->is_object() && value_->contains(key); }
  /// Number of elements. \throws InvalidInput when this is not an array
  [[nodiscard]] std::size_t size() const {
    if (!value_->is_array()) fail(where_, "expected a list");
    return value_->size();
  }
  /// The value as T. \throws InvalidInput naming the field and `expected` when it has another type
  template <typename T>
  [[nodiscard]] T get(const char* expected) const {
    try {
      return value_->get<T>();
    } catch (const nlohmann::json::exception&) {
      fail(where_, std::string("expected ") + expected + ", got " + value_->dump());
    }
  }
  /// The member `key` as T, or `fallback` when absent (fields later schema versions added).
  template <typename T>
  [[nodiscard]] T get_or(const std::string& key, T fallback, const char* expected) const {
    return has(key) ? (*this)[key].get<T>(expected) : fallback;
  }
  /// The raw JSON value.
  [[nodiscard]] const nlohmann::json& json() const { return *value_; }
  /// The file this value is from.
  [[nodiscard]] const std::string& file() const { return file_; }
  /// Where this value is ("tips[0].pad").
  [[nodiscard]] const std::string& where() const { return where_; }
  /// \throws InvalidInput "file: where: what"
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InvalidInput(file_ + ": " + (where.empty() ? std::string() : where + ": ") + what);
  }
  /// \throws InvalidInput "file: <this field>: what"
  [[noreturn]] void fail(const std::string& what) const { fail(where_, what); }

 private:
  const nlohmann::json* value_;
  std::string file_;
  std::string where_;
};

/// Parses the stage file `path` and checks its `schema` value.
/// \throws IoError when unreadable; InvalidInput when not JSON or another schema
nlohmann::json parse_stage_file(const std::filesystem::path& path, const std::string& schema);

/// `doc` written to `path` atomically, indented by `indent`, with a final newline.
void write_stage_file(const std::filesystem::path& path, const nlohmann::json& doc, int indent = 2);

/// A 3-vector [x, y, z] of numbers. \throws InvalidInput otherwise
Eigen::Vector3d read_vector3(const JsonNode& node);

/// `inputs` as [{role, path, hash}].
nlohmann::json inputs_json(const std::vector<InputRecord>& inputs);

/// The list written by inputs_json. \throws InvalidInput naming the field when it is not one
std::vector<InputRecord> read_inputs(const JsonNode& node);

/// A content hash: 16 lower-case hex digits (content_hash). \throws InvalidInput otherwise
std::string read_hash(const JsonNode& node);

}  // namespace tipforge
