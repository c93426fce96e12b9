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

nlohmann::json inputs_json(const std::vector<InputRecord>& inputs) {
  nlohmann::json out = nlohmann::json::array();
  for (const InputRecord& input : inputs)
    out.push_back({{"role", input.role}, {"path", input.path}, {"hash", input.hash}});
  return out;
}

std::string read_hash(const JsonNode& node) {
  const std::string hash = node.get<std::string>("a content hash (16 hex digits)");
  const bool hex = hash.size() == 16 && hash.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (!hex) node.fail("expected a content hash (16 lower-case hex digits), got \"" + hash + "\"");
  return hash;
}

std::vector<InputRecord> read_inputs(const JsonNode& node) {
  std::vector<InputRecord> inputs;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const JsonNode input = node[i];
    inputs.push_back({input["role"].get<std::string>("a string"), input["path"].get<std::string>("a string"),
                      read_hash(input["hash"])});
  }
  return inputs;
}

}  // namespace tipforge
