#include "tipforge/pipeline/design_file.hpp"

#include "json_util.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

BezierPatch read_patch(const nlohmann::json& rows, const PadSize& pad, const std::string& file,
                       const std::string& where) {
  if (!rows.is_array() || rows.size() != 4) {
    throw InvalidInput(file + ": " + where + ": expected 4 rows of 4 control points [x, y, z] (mm)");
  }
  BezierPatch::ControlPoints points;
  for (int i = 0; i < 4; ++i) {
    const auto& row = rows[static_cast<std::size_t>(i)];
    if (!row.is_array() || row.size() != 4) {
      throw InvalidInput(file + ": " + where + "[" + std::to_string(i) + "]: expected 4 control points");
    }
    for (int j = 0; j < 4; ++j) {
      const auto& p = row[static_cast<std::size_t>(j)];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) {
        throw InvalidInput(file + ": " + where + "[" + std::to_string(i) + "][" + std::to_string(j) +
                           "]: expected [x, y, z] numbers (mm)");
      }
      points[static_cast<std::size_t>(i) * 4 + static_cast<std::size_t>(j)] =
          Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
  }
  return BezierPatch(pad, points);
}

}  // namespace

std::string roman_numeral(int index) {
  static const std::pair<int, const char*> table[] = {{1000, "M"}, {900, "CM"}, {500, "D"}, {400, "CD"}, {100, "C"},
                                                      {90, "XC"},  {50, "L"},   {40, "XL"}, {10, "X"},   {9, "IX"},
                                                      {5, "V"},    {4, "IV"},   {1, "I"}};
  std::string out;
  for (const auto& [value, text] : table) {
    while (index >= value) {
      out += text;
      index -= value;
    }
  }
  return out;
}

Design load_design(const std::filesystem::path& path) {
  const std::string file = path.string();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(file + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || doc.value("schema", "") != "tipforge.design/1") {
    throw InvalidInput(file + ": schema: expected \"tipforge.design/1\"");
  }
  Design design;
  design.path = path;
  try {
    design.tipforge_version = doc.value("tipforge_version", "");
    const auto& job = doc.value("job", nlohmann::json::object());
    design.job_path = job.value("path", "");
    design.job_hash = doc.value("job_hash", job.value("hash", ""));
    design.seed = doc.value("seed", std::uint64_t{1});
    const auto& pad = json_field(doc, "pad", file, "");
    design.pad.width_mm = json_field(pad, "w", file, "pad").get<double>();
    design.pad.length_mm = json_field(pad, "l", file, "pad").get<double>();
    design.depth_mm = json_field(pad, "h", file, "pad").get<double>();
    design.residual_scale_mm = doc.value("residual_scale_mm", 1.0);
    const auto& tips = json_field(doc, "tips", file, "");
    if (!tips.is_array()) throw InvalidInput(file + ": tips: expected a list");
    for (std::size_t t = 0; t < tips.size(); ++t) {
      const std::string where = "tips[" + std::to_string(t) + "]";
      DesignedTip tip;
      tip.name = json_field(tips[t], "name", file, where).get<std::string>();
      tip.primitive = tips[t].value("primitive", static_cast<int>(t));
      tip.surface =
          read_patch(json_field(tips[t], "control_points", file, where), design.pad, file, where + ".control_points");
      tip.members = tips[t].value("members", std::vector<std::string>{});
      tip.labels = tips[t].value("labels", std::vector<std::string>{});
      const auto& objective = tips[t].value("objective", nlohmann::json::object());
      tip.objective = objective.value("final", 0.0);
      tip.objective_start = objective.value("start", 0.0);
      tip.flat_objective = objective.value("flat", 0.0);
      for (const auto& r : tips[t].value("residual", nlohmann::json::array())) {
        MemberResidual m;
        m.area = r.value("area", "");
        m.rms_mm = r.value("rms_mm", 0.0);
        m.mean_abs_mm = r.value("mean_abs_mm", 0.0);
        m.max_mm = r.value("max_mm", 0.0);
        const auto& flat = r.value("flat", nlohmann::json::object());
        m.flat_rms_mm = flat.value("rms_mm", 0.0);
        m.flat_mean_abs_mm = flat.value("mean_abs_mm", 0.0);
        m.flat_max_mm = flat.value("max_mm", 0.0);
        tip.residual.push_back(m);
      }
      design.tips.push_back(std::move(tip));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(file + ": unexpected value type (" + e.what() + ")");
  }
  if (design.tips.empty()) throw InvalidInput(file + ": tips: expected at least one designed tip");
  return design;
}

DesignedTip find_tip(const Design& design, const std::string& name) {
  if (name == "flat") {
    DesignedTip flat;
    flat.name = "flat";
    flat.primitive = -1;
    flat.surface = BezierPatch(design.pad);
    return flat;
  }
  std::string names;
  for (const auto& tip : design.tips) {
    if (tip.name == name) return tip;
    names += (names.empty() ? "" : ", ") + tip.name;
  }
  throw InvalidInput(design.path.string() + ": no tip named '" + name + "' (the design has " + names + ", and flat)");
}

}  // namespace tipforge
