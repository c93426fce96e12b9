#include "tipforge/stage_files/solids_file.hpp"

#include "stage_json.hpp"

namespace tipforge {
namespace {

nlohmann::json tip_json(const SolidsFileTip& tip) {
  nlohmann::json checks = nlohmann::json::array();
  for (const ValidationCheck& check : tip.validation) {
    checks.push_back({{"name", check.name}, {"passed", check.passed}, {"detail", check.detail}});
  }
  return {{"name", tip.name},
          {"stl", tip.stl},
          {"three_mf", tip.three_mf},
          {"stl_hash", tip.stl_hash},
          {"three_mf_hash", tip.three_mf_hash},
          {"volume_mm3", tip.volume_mm3},
          {"expected_volume_mm3", tip.expected_volume_mm3},
          {"triangles", tip.triangles},
          {"valid", tip.valid},
          {"validation", checks},
          {"pad_shift_mm", tip.pad_shift_mm},
          {"min_wall_over_slot_mm", tip.min_wall_over_slot_mm},
          {"max_pad_height_mm", tip.max_pad_height_mm},
          {"floor_y_mm", tip.floor_y_mm},
          {"thickness_mm", tip.thickness_mm},
          {"relief_mm", tip.relief_mm},
          {"sunk", tip.sunk},
          {"lifted_fraction", tip.lifted_fraction},
          {"grid", {tip.grid_x, tip.grid_y}}};
}

SolidsFileTip read_tip(const JsonNode& node) {
  SolidsFileTip tip;
  tip.name = node["name"].get<std::string>("a string");
  tip.stl = node["stl"].get<std::string>("a file name");
  tip.three_mf = node.get_or<std::string>("three_mf", "", "a file name");
  tip.stl_hash = read_hash(node["stl_hash"]);
  if (!tip.three_mf.empty()) tip.three_mf_hash = read_hash(node["three_mf_hash"]);
  tip.volume_mm3 = node["volume_mm3"].get<double>("a number (mm³)");
  tip.expected_volume_mm3 = node["expected_volume_mm3"].get<double>("a number (mm³)");
  tip.triangles = node["triangles"].get<std::size_t>("a triangle count");
  tip.valid = node["valid"].get<bool>("true or false");
  const JsonNode checks = node["validation"];
  for (std::size_t c = 0; c < checks.size(); ++c) {
    const JsonNode check = checks[c];
    tip.validation.push_back({check["name"].get<std::string>("a string"), check["passed"].get<bool>("true or false"),
                              check["detail"].get<std::string>("a string")});
  }
  tip.pad_shift_mm = node["pad_shift_mm"].get<double>("a number (mm)");
  tip.min_wall_over_slot_mm = node["min_wall_over_slot_mm"].get<double>("a number (mm)");
  tip.max_pad_height_mm = node["max_pad_height_mm"].get<double>("a number (mm)");
  tip.floor_y_mm = node["floor_y_mm"].get<double>("a number (mm)");
  tip.thickness_mm = node.get_or("thickness_mm", 0.0, "a number (mm)");  // since issue 13
  tip.relief_mm = node.get_or("relief_mm", 0.0, "a number (mm)");
  tip.sunk = node.get_or("sunk", false, "true or false");  // since the sunken pad (issue 13)
  tip.lifted_fraction = node.get_or("lifted_fraction", 0.0, "a fraction in [0, 1]");
  const auto grid = node["grid"].get<std::vector<std::size_t>>("[cells along x, cells along y]");
  if (grid.size() != 2) node["grid"].fail("expected [cells along x, cells along y]");
  tip.grid_x = grid[0];
  tip.grid_y = grid[1];
  return tip;
}

}  // namespace

SolidsFileTip solids_file_tip(const std::string& name, const SolidResult& solid, const std::string& stl,
                              const std::string& three_mf, double relief_mm) {
  SolidsFileTip tip;
  tip.name = name;
  tip.stl = stl;
  tip.three_mf = three_mf;
  tip.volume_mm3 = solid.volume_mm3;
  tip.expected_volume_mm3 = solid.expected_volume_mm3;
  tip.triangles = solid.triangles;
  tip.valid = solid.valid;
  tip.validation = solid.validation;
  tip.pad_shift_mm = solid.pad_shift_mm;
  tip.min_wall_over_slot_mm = solid.min_wall_over_slot_mm;
  tip.max_pad_height_mm = solid.max_pad_height_mm;
  tip.floor_y_mm = solid.floor_y_mm;
  tip.thickness_mm = solid.thickness_mm;
  tip.relief_mm = relief_mm;
  tip.sunk = solid.sunk;
  tip.lifted_fraction = solid.lifted_fraction;
  tip.grid_x = solid.grid_x;
  tip.grid_y = solid.grid_y;
  return tip;
}

SolidsFile load_solids(const std::filesystem::path& path) {
  const nlohmann::json json = parse_stage_file(path, solids_schema);
  const JsonNode doc(json, path.string());
  SolidsFile solids;
  solids.path = path;
  solids.tipforge_version = doc.get_or<std::string>("tipforge_version", "", "a string");
  solids.mount = doc.get_or<std::string>("mount", "", "a file name");
  solids.job_hash = doc["job_hash"].get<std::string>("a string (the job's hash)");
  solids.inputs = read_inputs(doc["inputs"]);
  solids.frame = doc.get_or<std::string>("frame", solids.frame, "a string");
  const JsonNode tips = doc["tips"];
  for (std::size_t t = 0; t < tips.size(); ++t) solids.tips.push_back(read_tip(tips[t]));
  return solids;
}

void write_solids(const std::filesystem::path& path, const SolidsFile& solids) {
  nlohmann::json tips = nlohmann::json::array();
  for (const SolidsFileTip& tip : solids.tips) tips.push_back(tip_json(tip));
  const nlohmann::json doc = {{"schema", solids_schema},
                              {"tipforge_version", solids.tipforge_version},
                              {"mount", solids.mount},
                              {"job_hash", solids.job_hash},
                              {"inputs", inputs_json(solids.inputs)},
                              {"frame", solids.frame},
                              {"tips", tips}};
  write_stage_file(path, doc);
}

const SolidsFileTip* find_solid_by_stl(const SolidsFile& solids, const std::string& stl_name) {
  for (const SolidsFileTip& tip : solids.tips) {
    if (tip.stl == stl_name) return &tip;
  }
  return nullptr;
}

}  // namespace tipforge
