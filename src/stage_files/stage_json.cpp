#include "stage_json.hpp"

#include "tipforge/core/atomic_file.hpp"

namespace tipforge {

nlohmann::json parse_stage_file(const std::filesystem::path& path, const std::string& schema) {
  const std::string file = path.string();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(file + ": not valid JSON (" + e.what() + ")");
  }
  const std::string found =
      doc.is_object() && doc.contains("schema") && doc["schema"].is_string() ? doc["schema"].get<std::string>() : "";
  if (found != schema) throw InvalidInput(file + ": schema: expected \"" + schema + "\", got \"" + found + "\"");
  return doc;
}

void write_stage_file(const std::filesystem::path& path, const nlohmann::json& doc, int indent) {
  write_text_file_atomically(path, doc.dump(indent) + "\n");
}

Eigen::Vector3d read_vector3(const JsonNode& node) {
  const nlohmann::json& v = node.json();
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
    node.fail("expected [x, y, z] numbers (mm)");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

}  // namespace tipforge
