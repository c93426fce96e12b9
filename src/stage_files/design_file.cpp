#include "tipforge/stage_files/design_file.hpp"

#include "stage_json.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/stage_files/choices.hpp"

namespace tipforge {
namespace {

BezierPatch read_patch(const JsonNode& rows, const PadSize& pad) {
  if (!rows.json().is_array() || rows.size() != 4) rows.fail("expected 4 rows of 4 control points [x, y, z] (mm)");
  BezierPatch::ControlPoints points;
  for (std::size_t i = 0; i < 4; ++i) {
    const JsonNode row = rows[i];
    if (!row.json().is_array() || row.size() != 4) row.fail("expected 4 control points");
    for (std::size_t j = 0; j < 4; ++j) points[i * 4 + j] = read_vector3(row[j]);
  }
  return BezierPatch(pad, points);
}

nlohmann::json control_points_json(const BezierPatch& patch) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < 4; ++j) row.push_back(json_vector(patch.control_point(i, j)));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json pad_json(const Design& design) {
  return {{"w", design.pad.width_mm}, {"l", design.pad.length_mm}, {"h", design.depth_mm}};
}

SurfaceParameterisation read_parameterisation(const JsonNode& node) {
  return from_string<SurfaceParameterisation>(node.get<std::string>("a string"), node.file() + ": " + node.where());
}

FitOptions read_fit_options(const JsonNode& fit) {
  FitOptions options;
  if (fit.has("parameterisation")) options.parameterisation = read_parameterisation(fit["parameterisation"]);
  options.resolution_mm = fit.get_or("resolution_mm", options.resolution_mm, "a number (mm)");
  options.max_outer_rounds = fit.get_or("max_outer_rounds", options.max_outer_rounds, "an integer");
  options.max_inner_evaluations = fit.get_or("max_inner_evaluations", options.max_inner_evaluations, "an integer");
  options.smoothness_weight = fit.get_or("smoothness_weight", options.smoothness_weight, "a number");
  return options;
}

nlohmann::json stats_json(double rms, double mean_abs, double max) {
  return {{"rms_mm", rms}, {"mean_abs_mm", mean_abs}, {"max_mm", max}};
}

nlohmann::json residual_json(const MemberResidual& r, const std::string& label, const Design& design) {
  nlohmann::json by_tip = nlohmann::json::object();
  for (std::size_t u = 0; u < design.tips.size() && u < r.rms_mm_by_tip.size(); ++u) {
    by_tip[design.tips[u].name] = r.rms_mm_by_tip[u];
  }
  nlohmann::json out = stats_json(r.rms_mm, r.mean_abs_mm, r.max_mm);
  out["area"] = r.area;
  out["label"] = label;
  out["gamma_mm2"] = r.gamma_mm2;
  out["flat"] = stats_json(r.flat_rms_mm, r.flat_mean_abs_mm, r.flat_max_mm);
  out["rms_mm_by_tip"] = by_tip;
  return out;
}

nlohmann::json support_json(const DesignedTip& tip) {
  const PadSupport& s = *tip.support;
  return {{"resolution_mm", s.resolution_mm()},
          {"count", {s.count_x(), s.count_y()}},
          {"low_mm", s.low_mm()},
          {"high_mm", s.high_mm()},
          {"falloff_mm", tip.falloff_mm},
          {"falloff", std::string(enum_name(tip.falloff))},
          {"fraction", s.fraction()},
          {"rows", s.rows()}};
}

nlohmann::json printed_json(const PrintedPadFigures& f) {
  return {{"support_fraction", f.support_fraction},
          {"plateau_fraction", f.plateau_fraction},
          {"recess_fraction", f.recess_fraction},
          {"raised_unsupported_fraction", f.raised_unsupported_fraction},
          {"near_flat_unsupported_fraction", f.near_flat_unsupported_fraction},
          {"clamped_on_support_fraction", f.clamped_on_support_fraction},
          {"max_deviation_on_support_mm", f.max_deviation_on_support_mm},
          {"lowest_supported_fitted_mm", f.lowest_supported_fitted_mm},
          {"highest_supported_fitted_mm", f.highest_supported_fitted_mm},
          {"printed_low_mm", f.printed_low_mm},
          {"printed_high_mm", f.printed_high_mm},
          {"fitted_low_mm", f.fitted_low_mm},
          {"fitted_high_mm", f.fitted_high_mm}};
}

nlohmann::json tip_json(const DesignedTip& tip, const Design& design) {
  nlohmann::json residuals = nlohmann::json::array();
  for (std::size_t m = 0; m < tip.residual.size(); ++m) {
    residuals.push_back(residual_json(tip.residual[m], m < tip.labels.size() ? tip.labels[m] : "", design));
  }
  nlohmann::json out = {
      {"name", tip.name},
      {"primitive", tip.primitive},
      {"pad", pad_json(design)},
      {"control_points", control_points_json(tip.surface)},
      {"members", tip.members},
      {"labels", tip.labels},
      {"objective", {{"start", tip.objective_start}, {"final", tip.objective}, {"flat", tip.flat_objective}}},
      {"nlopt",
       {{"status", tip.solver.status},
        {"inner_evaluations", tip.solver.inner_evaluations},
        {"outer_rounds", tip.solver.outer_rounds},
        {"stop_reason", tip.solver.stop_reason}}},
      {"residual", residuals},
      {"training_antipodal", {{"max", tip.training_antipodal}, {"area", tip.training_antipodal_area}}}};
  if (tip.support) {
    out["support"] = support_json(tip);
    out["printed_pad"] = printed_json(tip.printed);
  }
  return out;
}

void read_support(const JsonNode& node, const Design& design, DesignedTip& tip) {
  const double resolution = node["resolution_mm"].get<double>("a number (mm)");
  const double low = node["low_mm"].get<double>("a number (mm)");
  const double high = node["high_mm"].get<double>("a number (mm)");
  tip.falloff_mm = node.get_or("falloff_mm", tip.falloff_mm, "a number (mm)");
  // A design.json written before the rim rule fell off from the surface's extrapolation.
  const std::string falloff = node.get_or<std::string>("falloff", "surface", "a string (rim or surface)");
  tip.falloff = from_string<PadFalloff>(falloff, node.file() + ": " + node.where() + ".falloff");
  const std::vector<std::string> rows = node["rows"].get<std::vector<std::string>>("a list of '0'/'1' strings");
  try {
    tip.support = PadSupport::from_rows(design.pad, resolution, rows, low, high, "rows");
  } catch (const InvalidInput& e) {
    node.fail(e.what());  // "file: tips[t].support: rows[j]: …"
  }
}

PrintedPadFigures read_printed(const JsonNode& node) {
  PrintedPadFigures f;
  f.support_fraction = node.get_or("support_fraction", 0.0, "a number");
  f.plateau_fraction = node.get_or("plateau_fraction", 0.0, "a number");
  f.raised_unsupported_fraction = node.get_or("raised_unsupported_fraction", 0.0, "a number");
  f.near_flat_unsupported_fraction = node.get_or("near_flat_unsupported_fraction", 0.0, "a number");
  f.recess_fraction = node.get_or("recess_fraction", 0.0, "a number");
  f.clamped_on_support_fraction = node.get_or("clamped_on_support_fraction", 0.0, "a number");
  f.max_deviation_on_support_mm = node.get_or("max_deviation_on_support_mm", 0.0, "a number (mm)");
  f.lowest_supported_fitted_mm = node.get_or("lowest_supported_fitted_mm", 0.0, "a number (mm)");
  f.highest_supported_fitted_mm = node.get_or("highest_supported_fitted_mm", 0.0, "a number (mm)");
  f.printed_low_mm = node.get_or("printed_low_mm", 0.0, "a number (mm)");
  f.printed_high_mm = node.get_or("printed_high_mm", 0.0, "a number (mm)");
  f.fitted_low_mm = node.get_or("fitted_low_mm", 0.0, "a number (mm)");
  f.fitted_high_mm = node.get_or("fitted_high_mm", 0.0, "a number (mm)");
  return f;
}

MemberResidual read_residual(const JsonNode& r) {
  MemberResidual m;
  m.area = r.get_or<std::string>("area", "", "a string");
  m.rms_mm = r.get_or("rms_mm", 0.0, "a number (mm)");
  m.mean_abs_mm = r.get_or("mean_abs_mm", 0.0, "a number (mm)");
  m.max_mm = r.get_or("max_mm", 0.0, "a number (mm)");
  m.gamma_mm2 = r.get_or("gamma_mm2", 0.0, "a number (mm²)");
  if (r.has("flat")) {
    const JsonNode flat = r["flat"];
    m.flat_rms_mm = flat.get_or("rms_mm", 0.0, "a number (mm)");
    m.flat_mean_abs_mm = flat.get_or("mean_abs_mm", 0.0, "a number (mm)");
    m.flat_max_mm = flat.get_or("max_mm", 0.0, "a number (mm)");
  }
  return m;
}

DesignedTip read_tip(const JsonNode& node, const Design& design, std::size_t index) {
  DesignedTip tip;
  tip.name = node["name"].get<std::string>("a string");
  tip.primitive = node.get_or("primitive", static_cast<int>(index), "a class index");
  tip.surface = read_patch(node["control_points"], design.pad);
  tip.members = node.get_or("members", std::vector<std::string>{}, "a list of area ids");
  tip.labels = node.get_or("labels", std::vector<std::string>{}, "a list of labels");
  if (node.has("objective")) {
    const JsonNode objective = node["objective"];
    tip.objective = objective.get_or("final", 0.0, "a number (mm²)");
    tip.objective_start = objective.get_or("start", 0.0, "a number (mm²)");
    tip.flat_objective = objective.get_or("flat", 0.0, "a number (mm²)");
  }
  if (node.has("nlopt")) {
    const JsonNode nlopt = node["nlopt"];
    tip.solver.status = nlopt.get_or<std::string>("status", "", "a string");
    tip.solver.inner_evaluations = nlopt.get_or("inner_evaluations", 0, "an integer");
    tip.solver.outer_rounds = nlopt.get_or("outer_rounds", 0, "an integer");
    tip.solver.stop_reason = nlopt.get_or<std::string>("stop_reason", "", "a string");
  }
  if (node.has("residual")) {
    const JsonNode residual = node["residual"];
    for (std::size_t r = 0; r < residual.size(); ++r) tip.residual.push_back(read_residual(residual[r]));
  }
  // Written since issue 13: the support, the printed pad's figures and the training antipodality.
  if (node.has("support")) read_support(node["support"], design, tip);
  if (node.has("printed_pad")) tip.printed = read_printed(node["printed_pad"]);
  if (node.has("training_antipodal")) {
    const JsonNode a = node["training_antipodal"];
    tip.training_antipodal = a.get_or("max", 0.0, "a number");
    tip.training_antipodal_area = a.get_or<std::string>("area", "", "a string");
  }
  return tip;
}

// rms_mm_by_tip is keyed by tip name: read once every tip's name is known.
void resolve_rms_by_tip(const JsonNode& tips, Design& design) {
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    if (!tips[t].has("residual")) continue;
    for (std::size_t r = 0; r < design.tips[t].residual.size(); ++r) {
      const JsonNode node = tips[t]["residual"][r];
      if (!node.has("rms_mm_by_tip")) continue;
      const JsonNode by_tip = node["rms_mm_by_tip"];
      std::vector<double>& out = design.tips[t].residual[r].rms_mm_by_tip;
      for (const DesignedTip& other : design.tips) {
        out.push_back(by_tip.get_or(other.name, 0.0, "a number (mm)"));
      }
    }
  }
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
  const nlohmann::json json = parse_stage_file(path, design_schema);
  const JsonNode doc(json, path.string());
  Design design;
  design.path = path;
  design.tipforge_version = doc.get_or<std::string>("tipforge_version", "", "a string");
  const nlohmann::json no_job = nlohmann::json::object();
  const JsonNode job = doc.has("job") ? doc["job"] : JsonNode(no_job, path.string(), "job");
  design.job_path = job.get_or<std::string>("path", "", "a string");
  design.job_hash = job.get_or("hash", doc.get_or<std::string>("job_hash", "", "a string"), "a string");
  design.seed = job.get_or("seed", doc.get_or<std::uint64_t>("seed", 1, "a whole number"), "a whole number");
  design.inputs = read_inputs(doc["inputs"]);
  const JsonNode pad = doc["pad"];
  design.pad.width_mm = pad["w"].get<double>("a number (mm)");
  design.pad.length_mm = pad["l"].get<double>("a number (mm)");
  design.depth_mm = pad["h"].get<double>("a number (mm)");
  design.residual_scale_mm = doc.get_or("residual_scale_mm", 1.0, "a number (mm)");
  if (doc.has("fit")) design.fit = read_fit_options(doc["fit"]);
  const JsonNode tips = doc["tips"];
  for (std::size_t t = 0; t < tips.size(); ++t) design.tips.push_back(read_tip(tips[t], design, t));
  if (design.tips.empty()) tips.fail("expected at least one designed tip");
  resolve_rms_by_tip(tips, design);
  return design;
}

void write_design(const std::filesystem::path& path, const Design& design) {
  nlohmann::json doc;
  doc["schema"] = design_schema;
  doc["tipforge_version"] = design.tipforge_version;
  doc["job"] = {{"path", design.job_path}, {"hash", design.job_hash}, {"seed", design.seed}};
  doc["inputs"] = inputs_json(design.inputs);
  doc["pad"] = pad_json(design);
  doc["fit"] = {{"parameterisation", to_string(design.fit.parameterisation)},
                {"resolution_mm", design.fit.resolution_mm},
                {"max_outer_rounds", design.fit.max_outer_rounds},
                {"max_inner_evaluations", design.fit.max_inner_evaluations},
                {"smoothness_weight", design.fit.smoothness_weight}};
  doc["residual_scale_mm"] = design.residual_scale_mm;
  doc["tips"] = nlohmann::json::array();
  for (const DesignedTip& tip : design.tips) doc["tips"].push_back(tip_json(tip, design));
  doc["flat"] = {{"name", "flat"}, {"control_points", control_points_json(BezierPatch(design.pad))}};
  write_stage_file(path, doc);
}

PrintedPad printed_pad(const DesignedTip& tip, const Design& design) {
  if (tip.support) return make_printed_pad(tip.surface, *tip.support, PrintedPadOptions{tip.falloff_mm, tip.falloff});
  const double half = design.depth_mm / 2;
  return make_printed_pad(tip.surface, PadSupport(design.pad, design.fit.resolution_mm, -half, half));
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
