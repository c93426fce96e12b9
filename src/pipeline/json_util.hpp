#pragma once
// Private to the pipeline: Eigen ↔ JSON conversions with clear errors for the stage files.

#include "tipforge/core/errors.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>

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

}  // namespace tipforge
