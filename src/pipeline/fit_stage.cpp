#include "tipforge/pipeline/fit_stage.hpp"

#include "json_util.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/fit/residual.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/output_folder.hpp"
#include "tipforge/io/point_cloud_io.hpp"
#include "tipforge/report/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <sstream>

namespace tipforge {
namespace {

struct ClusterFile {
  std::string path;
  nlohmann::json doc;
  std::vector<std::string> ids;
  std::vector<std::string> labels;
  std::vector<AreaPoints> points;
  std::vector<int> assignment;
  int k = 0;
  double width = 0, length = 0, depth = 0;
};

ClusterFile read_clusters(const std::filesystem::path& dir) {
  ClusterFile file;
  const std::filesystem::path path = dir / "clusters.json";
  file.path = path.string();
  const std::string text = read_file(path);
  try {
    file.doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(file.path + ": not valid JSON (" + e.what() + ")");
  }
  const auto& doc = file.doc;
  const std::string schema =
      json_field(doc, "schema", file.path, "").is_string() ? doc["schema"].get<std::string>() : "";
  if (schema != "tipforge.clusters/1") {
    throw InvalidInput(file.path + ": schema: expected \"tipforge.clusters/1\", got \"" + schema + "\"");
  }
  try {
    const auto& fingertip = json_field(doc, "fingertip", file.path, "");
    file.width = json_field(fingertip, "width_mm", file.path, "fingertip").get<double>();
    file.length = json_field(fingertip, "length_mm", file.path, "fingertip").get<double>();
    file.depth = json_field(fingertip, "depth_mm", file.path, "fingertip").get<double>();
    file.k = json_field(doc, "K", file.path, "").get<int>();
    file.assignment = json_field(doc, "assignment", file.path, "").get<std::vector<int>>();
    const auto& areas = json_field(doc, "areas", file.path, "");
    if (!areas.is_array() || areas.size() != file.assignment.size()) {
      throw InvalidInput(file.path + ": areas: expected one entry per assignment value (" +
                         std::to_string(file.assignment.size()) + ")");
    }
    for (std::size_t i = 0; i < areas.size(); ++i) {
      const std::string where = "areas[" + std::to_string(i) + "]";
      file.ids.push_back(json_field(areas[i], "id", file.path, where).get<std::string>());
      check_file_name_part(file.ids.back(), file.path + ": " + where + ".id");  // it names residual files
      file.labels.push_back(json_field(areas[i], "label", file.path, where).get<std::string>());
      const std::string area_file = json_field(areas[i], "file", file.path, where).get<std::string>();
      file.points.push_back(load_point_cloud(path_inside(dir, area_file, file.path + ": " + where + ".file")).points);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(file.path + ": unexpected value type (" + e.what() + ")");
  }
  for (std::size_t i = 0; i < file.assignment.size(); ++i) {
    if (file.assignment[i] < 0 || file.assignment[i] >= file.k) {
      throw InvalidInput(file.path + ": assignment[" + std::to_string(i) + "]: expected a class index in 0.." +
                         std::to_string(file.k - 1));
    }
  }
  return file;
}

// 1-2-5 step at or above `value`, so the colour bar has round numbers.
double nice_scale(double value) {
  if (!(value > 0)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(value)));
  for (double step : {1.0, 2.0, 5.0, 10.0}) {
    if (step * decade >= value * (1 - 1e-12)) return step * decade;
  }
  return 10 * decade;
}

nlohmann::json stats_json(const ResidualStats& s) {
  return {{"rms_mm", s.rms_mm}, {"mean_abs_mm", s.mean_abs_mm}, {"max_mm", s.max_abs_mm}};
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

void write_residual_map(const std::filesystem::path& dir, const std::string& stem, const std::string& title,
                        const AreaPoints& points, const ResidualStats& stats, const PadSize& pad, double scale) {
  HeatMap map;
  map.pad_width_mm = pad.width_mm;
  map.pad_length_mm = pad.length_mm;
  map.title = title;
  map.residual_mm = stats.residuals_mm;
  map.xy.reserve(points.size());
  for (const auto& p : points) map.xy.emplace_back(p.x(), p.y());
  HeatMapOptions options;
  options.max_abs_mm = scale;
  write_heat_map_png(dir / (stem + ".png"), map, options);

  PointCloud cloud;
  cloud.points = points;
  std::vector<Rgb> colors;
  colors.reserve(points.size());
  for (double r : stats.residuals_mm) {
    const ResidualColor c = residual_color(r, scale);
    colors.push_back({c.r, c.g, c.b});
  }
  char comment[160];
  std::snprintf(comment, sizeof comment,
                "colour scale: residual z - S(x,y) in mm, blue <= -%g .. white 0 .. red >= +%g", scale, scale);
  write_point_cloud_ply(dir / (stem + ".ply"), cloud, colors, {title, comment});
}

}  // namespace

FitStageResult run_fit_stage(const std::filesystem::path& dir, const FitStageOptions& options) {
  const ClusterFile clusters = read_clusters(dir);
  const PadSize pad{clusters.width, clusters.length};

  // Primitives ordered by size, largest first; ties keep the class order.
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(clusters.k));
  for (std::size_t i = 0; i < clusters.assignment.size(); ++i) {
    members[static_cast<std::size_t>(clusters.assignment[i])].push_back(i);
  }
  std::vector<int> order(static_cast<std::size_t>(clusters.k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return members[static_cast<std::size_t>(a)].size() > members[static_cast<std::size_t>(b)].size();
  });

  FitStageResult result;
  Design& design = result.design;
  design.path = dir / "design.json";
  design.tipforge_version = version();
  design.pad = pad;
  design.depth_mm = clusters.depth;
  const auto& job = clusters.doc.value("job", nlohmann::json::object());
  design.job_path = job.value("path", "");
  design.job_hash = job.value("hash", "");
  design.seed = job.value("seed", std::uint64_t{1});
  result.area_ids = clusters.ids;
  result.area_tip.assign(clusters.ids.size(), -1);

  for (std::size_t t = 0; t < order.size(); ++t) {
    const int primitive = order[t];
    const auto& member_indices = members[static_cast<std::size_t>(primitive)];
    if (member_indices.empty()) {
      throw InvalidInput(clusters.path + ": contact primitive " + std::to_string(primitive) + " has no member area");
    }
    std::vector<AreaPoints> member_points;
    DesignedTip tip;
    tip.name = roman_numeral(static_cast<int>(t) + 1);
    tip.primitive = primitive;
    for (std::size_t i : member_indices) {
      member_points.push_back(clusters.points[i]);
      tip.members.push_back(clusters.ids[i]);
      tip.labels.push_back(clusters.labels[i]);
      result.area_tip[i] = static_cast<int>(t);
    }
    log_info("fitting tip " + tip.name + " to " + std::to_string(member_points.size()) + " contact areas");
    FitResult fit = fit_primitive_surface(member_points, pad, options.fit);
    tip.surface = fit.surface;
    tip.objective = fit.objective;
    tip.objective_start = fit.objective_start;
    tip.flat_objective = fit.flat.objective;
    for (std::size_t m = 0; m < member_indices.size(); ++m) {
      MemberResidual r;
      r.area = clusters.ids[member_indices[m]];
      r.rms_mm = fit.residuals[m].rms_mm;
      r.mean_abs_mm = fit.residuals[m].mean_abs_mm;
      r.max_mm = fit.residuals[m].max_abs_mm;
      r.flat_rms_mm = fit.flat.residuals[m].rms_mm;
      r.flat_mean_abs_mm = fit.flat.residuals[m].mean_abs_mm;
      r.flat_max_mm = fit.flat.residuals[m].max_abs_mm;
      tip.residual.push_back(r);
    }
    design.tips.push_back(std::move(tip));
    result.fits.push_back(std::move(fit));
  }

  // Every area against every tip: shows whether each area's own tip is its best match.
  double max_abs = 0;
  result.rms_by_tip.assign(clusters.ids.size(), std::vector<double>(design.tips.size(), 0.0));
  for (std::size_t a = 0; a < clusters.ids.size(); ++a) {
    for (std::size_t t = 0; t < design.tips.size(); ++t) {
      result.rms_by_tip[a][t] = surface_residuals(design.tips[t].surface, clusters.points[a]).rms_mm;
    }
  }
  // The shared colour scale: the 98th percentile of |residual| over every designed tip's own
  // members, so the designed maps show their structure; the few residuals beyond it saturate and
  // the colour bar says so. The largest residual (≈ 10 mm on the bundled example, a pad corner of
  // the edge tip) made the scale twice as wide and every map pale.
  std::vector<double> own;
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    for (const ResidualStats& r : result.fits[t].residuals) {
      for (const double v : r.residuals_mm) own.push_back(std::abs(v));
    }
  }
  if (!own.empty()) {
    const std::size_t at = std::min(own.size() - 1, static_cast<std::size_t>(0.98 * static_cast<double>(own.size())));
    std::nth_element(own.begin(), own.begin() + static_cast<std::ptrdiff_t>(at), own.end());
    max_abs = own[at];
  }
  design.residual_scale_mm = nice_scale(max_abs);

  nlohmann::json maps = nlohmann::json::array();
  if (options.write_residual_maps) {
    const std::filesystem::path residual_dir = dir / "residuals";
    for (std::size_t t = 0; t < design.tips.size(); ++t) {
      const DesignedTip& tip = design.tips[t];
      for (std::size_t m = 0; m < tip.members.size(); ++m) {
        const std::size_t a = static_cast<std::size_t>(
            std::find(clusters.ids.begin(), clusters.ids.end(), tip.members[m]) - clusters.ids.begin());
        const ResidualStats designed = result.fits[t].residuals[m];
        const ResidualStats flat = result.fits[t].flat.residuals[m];
        const std::string stem = "tip_" + tip.name + "_" + tip.members[m];
        const std::string flat_stem = "flat_" + tip.members[m];
        write_residual_map(residual_dir, stem, "tip " + tip.name + " vs " + tip.members[m] + " (" + tip.labels[m] + ")",
                           clusters.points[a], designed, design.pad, design.residual_scale_mm);
        write_residual_map(residual_dir, flat_stem, "flat tip vs " + tip.members[m] + " (" + tip.labels[m] + ")",
                           clusters.points[a], flat, design.pad, design.residual_scale_mm);
        nlohmann::json xyr = nlohmann::json::array();
        for (std::size_t p = 0; p < clusters.points[a].size(); ++p) {
          xyr.push_back(
              {clusters.points[a][p].x(), clusters.points[a][p].y(), designed.residuals_mm[p], flat.residuals_mm[p]});
        }
        maps.push_back({{"tip", tip.name},
                        {"area", tip.members[m]},
                        {"label", tip.labels[m]},
                        {"designed", stats_json(designed)},
                        {"flat", stats_json(flat)},
                        {"png", "residuals/" + stem + ".png"},
                        {"ply", "residuals/" + stem + ".ply"},
                        {"flat_png", "residuals/" + flat_stem + ".png"},
                        {"flat_ply", "residuals/" + flat_stem + ".ply"},
                        {"points_x_y_designed_flat_mm", xyr}});
      }
    }
    nlohmann::json residual_doc = {{"schema", "tipforge.residuals/1"},
                                   {"scale_mm", design.residual_scale_mm},
                                   {"scale",
                                    "symmetric, blue -scale .. white 0 .. red +scale, saturated beyond (scale = the "
                                    "98th percentile of |residual| over the designed tips' own members, 1-2-5 step); "
                                    "residual = z - S(x, y)"},
                                   {"maps", maps}};
    write_text_file_atomically(residual_dir / "residuals.json", residual_doc.dump(1) + "\n");
  }

  nlohmann::json doc;
  doc["schema"] = "tipforge.design/1";
  doc["tipforge_version"] = design.tipforge_version;
  doc["job"] = {{"path", design.job_path}, {"hash", design.job_hash}, {"seed", design.seed}};
  doc["job_hash"] = design.job_hash;
  doc["seed"] = design.seed;
  doc["pad"] = {{"w", pad.width_mm}, {"l", pad.length_mm}, {"h", design.depth_mm}};
  doc["fit"] = {{"parameterisation", to_string(options.fit.parameterisation)},
                {"resolution_mm", options.fit.resolution_mm},
                {"max_outer_rounds", options.fit.max_outer_rounds},
                {"max_inner_evaluations", options.fit.max_inner_evaluations},
                {"smoothness_weight", options.fit.smoothness_weight}};
  doc["residual_scale_mm"] = design.residual_scale_mm;
  nlohmann::json tips = nlohmann::json::array();
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    const DesignedTip& tip = design.tips[t];
    const FitResult& fit = result.fits[t];
    nlohmann::json residuals = nlohmann::json::array();
    for (std::size_t m = 0; m < tip.residual.size(); ++m) {
      const MemberResidual& r = tip.residual[m];
      const std::size_t a =
          static_cast<std::size_t>(std::find(clusters.ids.begin(), clusters.ids.end(), r.area) - clusters.ids.begin());
      nlohmann::json by_tip = nlohmann::json::object();
      for (std::size_t u = 0; u < design.tips.size(); ++u) by_tip[design.tips[u].name] = result.rms_by_tip[a][u];
      residuals.push_back(
          {{"area", r.area},
           {"label", tip.labels[m]},
           {"rms_mm", r.rms_mm},
           {"mean_abs_mm", r.mean_abs_mm},
           {"max_mm", r.max_mm},
           {"gamma_mm2", fit.member_objectives[m]},
           {"flat", {{"rms_mm", r.flat_rms_mm}, {"mean_abs_mm", r.flat_mean_abs_mm}, {"max_mm", r.flat_max_mm}}},
           {"rms_mm_by_tip", by_tip}});
    }
    tips.push_back(
        {{"name", tip.name},
         {"primitive", tip.primitive},
         {"pad", {{"w", pad.width_mm}, {"l", pad.length_mm}, {"h", design.depth_mm}}},
         {"control_points", control_points_json(tip.surface)},
         {"members", tip.members},
         {"labels", tip.labels},
         {"objective", {{"start", fit.objective_start}, {"final", fit.objective}, {"flat", fit.flat.objective}}},
         {"nlopt",
          {{"status", fit.nlopt_status},
           {"inner_evaluations", fit.inner_evaluations},
           {"outer_rounds", fit.outer_rounds},
           {"stop_reason", fit.stop_reason}}},
         {"residual", residuals}});
  }
  doc["tips"] = tips;
  doc["flat"] = {{"name", "flat"}, {"control_points", control_points_json(BezierPatch(pad))}};
  write_text_file_atomically(design.path, doc.dump(2) + "\n");
  return result;
}

std::string format_fit_summary(const FitStageResult& result) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-5s %-8s %-28s %12s %12s %12s\n", "tip", "members", "labels", "rms (mm)",
                "flat rms", "eq.10 (mm2)");
  out << line;
  for (std::size_t t = 0; t < result.design.tips.size(); ++t) {
    const DesignedTip& tip = result.design.tips[t];
    std::map<std::string, int> counts;
    for (const auto& l : tip.labels) ++counts[l.empty() ? "-" : l];
    std::string labels;
    for (const auto& [label, count] : counts)
      labels += (labels.empty() ? "" : ", ") + std::to_string(count) + "x " + label;
    double sum_sq = 0, flat_sq = 0;
    for (const auto& r : tip.residual) {
      sum_sq += r.rms_mm * r.rms_mm;
      flat_sq += r.flat_rms_mm * r.flat_rms_mm;
    }
    const double n = static_cast<double>(std::max<std::size_t>(tip.residual.size(), 1));
    std::snprintf(line, sizeof line, "%-5s %-8zu %-28s %12.4f %12.4f %12.5f\n", tip.name.c_str(), tip.members.size(),
                  labels.c_str(), std::sqrt(sum_sq / n), std::sqrt(flat_sq / n), tip.objective);
    out << line;
  }
  return out.str();
}

}  // namespace tipforge
