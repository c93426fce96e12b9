#include "tipforge/pipeline/fit_stage.hpp"

#include <nlohmann/json.hpp>
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/fit/residual.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/output_folder.hpp"
#include "tipforge/io/point_cloud_io.hpp"
#include "tipforge/report/plots.hpp"
#include "tipforge/solid/solid.hpp"
#include "tipforge/stage_files/provenance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <utility>

namespace tipforge {
namespace {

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

// A coordinate as the area PLY files store it: rounded to the nearest float (ties to even), for
// the values the writer accepts (finite, |v| ≤ FLT_MAX; checked against the cast on 2e7 random
// doubles and 1e6 ties). Rounded by arithmetic, not by a double → float → double
// cast: GCC 12.2 at -O2/-O3 vectorises two such casts of neighbouring values (x and y here, and in
// Eigen's cast<float>().cast<double>()) into a plain copy, so x and y stayed unrounded and the
// in-memory fit differed from the fit read back from the PLY files (reproduced with a 10-line
// program; correct with -fno-tree-slp-vectorize).
double as_stored(double v) {
  if (v == 0.0 || !std::isfinite(v)) return v;
  int exponent = 0;
  (void)std::frexp(v, &exponent);  // |v| = m·2^exponent, m in [0.5, 1)
  // A float keeps 24 significant bits; below FLT_MIN its step is the fixed 2^-149.
  const int step = std::max(exponent - std::numeric_limits<float>::digits, -149);
  return std::ldexp(std::nearbyint(std::ldexp(v, -step)), step);
}

/// One contact primitive: its class index and the indices of its member areas.
struct Primitive {
  int index = 0;
  std::vector<std::size_t> areas;
};

// Primitives ordered by size, largest first; ties keep the class order.
std::vector<Primitive> primitives_by_size(const ClustersFile& clusters) {
  std::vector<Primitive> primitives(static_cast<std::size_t>(clusters.k));
  for (std::size_t c = 0; c < primitives.size(); ++c) primitives[c].index = static_cast<int>(c);
  for (std::size_t i = 0; i < clusters.chosen.assignment.size(); ++i) {
    primitives[static_cast<std::size_t>(clusters.chosen.assignment[i])].areas.push_back(i);
  }
  std::stable_sort(primitives.begin(), primitives.end(),
                   [](const Primitive& a, const Primitive& b) { return a.areas.size() > b.areas.size(); });
  for (const Primitive& p : primitives) {
    if (p.areas.empty()) {
      throw InvalidInput(clusters.path.string() + ": contact primitive " + std::to_string(p.index) +
                         " has no member area");
    }
  }
  return primitives;
}

// design.json's provenance and pad, before any tip.
Design design_header(const ClustersFile& clusters, const std::filesystem::path& out_dir, const FitOptions& fit) {
  Design design;
  design.path = out_dir / "design.json";
  design.tipforge_version = version();
  design.pad = PadSize{clusters.fingertip.width_mm, clusters.fingertip.length_mm};
  design.depth_mm = clusters.fingertip.depth_mm;
  design.job_path = clusters.job_path;
  design.job_hash = clusters.job_hash;
  design.seed = clusters.seed;
  design.fit = fit;
  return design;
}

MemberResidual member_residual(const std::string& area, const FitResult& fit, std::size_t m) {
  MemberResidual r;
  r.area = area;
  r.rms_mm = fit.residuals[m].rms_mm;
  r.mean_abs_mm = fit.residuals[m].mean_abs_mm;
  r.max_mm = fit.residuals[m].max_abs_mm;
  r.flat_rms_mm = fit.flat.residuals[m].rms_mm;
  r.flat_mean_abs_mm = fit.flat.residuals[m].mean_abs_mm;
  r.flat_max_mm = fit.flat.residuals[m].max_abs_mm;
  r.gamma_mm2 = fit.member_objectives[m];
  return r;
}

/// The planner's contact normal of a training contact: the mean outward normal of the area's points
/// within this distance of the contact (PlanOptions::normal_radius_mm's default), mm.
constexpr double training_normal_radius_mm = 3.0;

/// The contact normal of area `a` in its object's frame (zero when it has no normal near the contact).
Eigen::Vector3d training_normal(const FitStageInput& input, std::size_t a) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto& points = input.area_points[a];
  const auto& normals = a < input.area_normals.size() ? input.area_normals[a] : std::vector<Eigen::Vector3d>{};
  for (std::size_t k = 0; k < points.size() && k < normals.size(); ++k) {
    if (points[k].norm() <= training_normal_radius_mm) sum += normals[k];
  }
  if (!(sum.norm() > 1e-12)) return Eigen::Vector3d::Zero();
  return input.clusters.areas[a].frame.rotation * sum.normalized();
}

/// The largest |n1 + n2| over the grasps of a primitive's members, and the member that sets it.
std::pair<double, std::string> training_antipodal(const FitStageInput& input, const Primitive& primitive) {
  const auto& areas = input.clusters.areas;
  double best = 0;
  std::string where;
  for (const std::size_t a : primitive.areas) {
    for (std::size_t b = 0; b < areas.size(); ++b) {
      if (b == a || areas[b].object != areas[a].object || areas[b].grasp != areas[a].grasp) continue;
      const Eigen::Vector3d na = training_normal(input, a);
      const Eigen::Vector3d nb = training_normal(input, b);
      if (na.isZero() || nb.isZero()) continue;
      const double value = (na + nb).norm();
      if (value > best) {
        best = value;
        where = areas[a].id + " (" + areas[a].object + " grasp " + std::to_string(areas[a].grasp) + ")";
      }
    }
  }
  return {best, where};
}

// Fits tip number `t` (0-based) to its primitive's members (eq. 10) and records it in `result`.
void fit_tip(std::size_t t, const Primitive& primitive, const FitStageInput& input, const FitStageOptions& stage,
             FitStageResult& result) {
  const FitOptions& options = stage.fit;
  const ClustersFile& clusters = input.clusters;
  std::vector<AreaPoints> member_points;
  DesignedTip tip;
  tip.name = roman_numeral(static_cast<int>(t) + 1);
  tip.primitive = primitive.index;
  for (std::size_t i : primitive.areas) {
    member_points.push_back(input.area_points[i]);
    tip.members.push_back(clusters.areas[i].id);
    tip.labels.push_back(clusters.areas[i].label);
    result.area_tip[i] = static_cast<int>(t);
  }
  log_info("fitting tip " + tip.name + " to " + std::to_string(member_points.size()) + " contact areas");
  FitResult fit = fit_primitive_surface(member_points, result.design.pad, options);
  tip.surface = fit.surface;
  tip.objective = fit.objective;
  tip.objective_start = fit.objective_start;
  tip.flat_objective = fit.flat.objective;
  tip.solver = {fit.nlopt_status, fit.inner_evaluations, fit.outer_rounds, fit.stop_reason};
  tip.support = fit.support;
  tip.falloff_mm = stage.printed_pad.falloff_mm;
  tip.falloff = stage.printed_pad.falloff;
  const PrintedPad printed = make_printed_pad(tip.surface, fit.support, stage.printed_pad);
  tip.printed = printed_pad_figures(printed.height_function(), tip.surface, fit.support, SolidOptions{}.resolution_mm);
  std::tie(tip.training_antipodal, tip.training_antipodal_area) = training_antipodal(input, primitive);
  for (std::size_t m = 0; m < primitive.areas.size(); ++m) {
    tip.residual.push_back(member_residual(clusters.areas[primitive.areas[m]].id, fit, m));
  }
  result.design.tips.push_back(std::move(tip));
  result.fits.push_back(std::move(fit));
}

// Every area against every tip: shows whether each area's own tip is its best match.
void rms_against_every_tip(const FitStageInput& input, const std::vector<Primitive>& primitives,
                           FitStageResult& result) {
  const std::size_t n_tips = result.design.tips.size();
  result.rms_by_tip.assign(input.area_points.size(), std::vector<double>(n_tips, 0.0));
  for (std::size_t a = 0; a < input.area_points.size(); ++a) {
    for (std::size_t t = 0; t < n_tips; ++t) {
      result.rms_by_tip[a][t] = surface_residuals(result.design.tips[t].surface, input.area_points[a]).rms_mm;
    }
  }
  for (std::size_t t = 0; t < n_tips; ++t) {
    for (std::size_t m = 0; m < primitives[t].areas.size(); ++m) {
      result.design.tips[t].residual[m].rms_mm_by_tip = result.rms_by_tip[primitives[t].areas[m]];
    }
  }
}

// The shared colour scale: the 98th percentile of |residual| over every designed tip's own
// members, so the designed maps show their structure; the few residuals beyond it saturate and
// the colour bar says so. The largest residual (≈ 10 mm on the bundled example, a pad corner of
// the edge tip) made the scale twice as wide and every map pale.
double residual_colour_scale(const std::vector<FitResult>& fits) {
  std::vector<double> own;
  for (const FitResult& fit : fits) {
    for (const ResidualStats& r : fit.residuals) {
      for (const double v : r.residuals_mm) own.push_back(std::abs(v));
    }
  }
  double max_abs = 0;
  if (!own.empty()) {
    const std::size_t at = std::min(own.size() - 1, static_cast<std::size_t>(0.98 * static_cast<double>(own.size())));
    std::nth_element(own.begin(), own.begin() + static_cast<std::ptrdiff_t>(at), own.end());
    max_abs = own[at];
  }
  return nice_scale(max_abs);
}

// The PNG and PLY maps of one member against its tip and the flat tip; returns its residuals.json entry.
nlohmann::json write_member_maps(const std::filesystem::path& residual_dir, const Design& design,
                                 const DesignedTip& tip, const FitResult& fit, std::size_t m,
                                 const AreaPoints& points) {
  const ResidualStats& designed = fit.residuals[m];
  const ResidualStats& flat = fit.flat.residuals[m];
  const std::string stem = "tip_" + tip.name + "_" + tip.members[m];
  const std::string flat_stem = "flat_" + tip.members[m];
  write_residual_map(residual_dir, stem, "tip " + tip.name + " vs " + tip.members[m] + " (" + tip.labels[m] + ")",
                     points, designed, design.pad, design.residual_scale_mm);
  write_residual_map(residual_dir, flat_stem, "flat tip vs " + tip.members[m] + " (" + tip.labels[m] + ")", points,
                     flat, design.pad, design.residual_scale_mm);
  nlohmann::json xyr = nlohmann::json::array();
  for (std::size_t p = 0; p < points.size(); ++p) {
    xyr.push_back({points[p].x(), points[p].y(), designed.residuals_mm[p], flat.residuals_mm[p]});
  }
  return {{"tip", tip.name},
          {"area", tip.members[m]},
          {"label", tip.labels[m]},
          {"designed", stats_json(designed)},
          {"flat", stats_json(flat)},
          {"png", "residuals/" + stem + ".png"},
          {"ply", "residuals/" + stem + ".ply"},
          {"flat_png", "residuals/" + flat_stem + ".png"},
          {"flat_ply", "residuals/" + flat_stem + ".ply"},
          {"points_x_y_designed_flat_mm", xyr}};
}

// DIR/residuals/: the maps of every member and residuals.json (schema tipforge.residuals/1), made
// from the design.json already written.
void write_residual_maps(const std::filesystem::path& out_dir, const FitStageInput& input,
                         const std::vector<Primitive>& primitives, const FitStageResult& result) {
  const std::filesystem::path residual_dir = out_dir / "residuals";
  const Design& design = result.design;
  nlohmann::json maps = nlohmann::json::array();
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    for (std::size_t m = 0; m < design.tips[t].members.size(); ++m) {
      maps.push_back(write_member_maps(residual_dir, design, design.tips[t], result.fits[t], m,
                                       input.area_points[primitives[t].areas[m]]));
    }
  }
  // Provenance: the maps belong to this design.json (written just before), so the report can
  // refuse maps of another fit left in the folder.
  const nlohmann::json inputs =
      nlohmann::json::array({{{"role", "design"}, {"path", "design.json"}, {"hash", file_content_hash(design.path)}}});
  const nlohmann::json doc = {{"schema", "tipforge.residuals/1"},
                              {"job", {{"hash", design.job_hash}}},
                              {"inputs", inputs},
                              {"scale_mm", design.residual_scale_mm},
                              {"scale",
                               "symmetric, blue -scale .. white 0 .. red +scale, saturated beyond (scale = the "
                               "98th percentile of |residual| over the designed tips' own members, 1-2-5 step); "
                               "residual = z - S(x, y)"},
                              {"maps", maps}};
  write_text_file_atomically(residual_dir / "residuals.json", doc.dump(1) + "\n");
}

}  // namespace

FitStageInput load_fit_stage_input(const std::filesystem::path& dir) {
  FitStageInput input;
  const std::filesystem::path path = dir / "clusters.json";
  input.clusters = load_clusters(path);
  input.clusters_hash = file_content_hash(path);
  for (std::size_t i = 0; i < input.clusters.areas.size(); ++i) {
    const ClustersArea& area = input.clusters.areas[i];
    const std::string where = path.string() + ": areas[" + std::to_string(i) + "]";
    check_file_name_part(area.id, where + ".id");  // it names residual files
    const std::filesystem::path file = path_inside(dir, area.file, where + ".file");
    // An area PLY of another run beside this clusters.json: refuse rather than fit a mixed set.
    check_file_hash(file, area.hash, where + ".hash");
    PointCloud cloud = load_point_cloud(file);
    input.area_points.push_back(std::move(cloud.points));
    input.area_normals.push_back(std::move(cloud.normals));
  }
  return input;
}

FitStageInput fit_stage_input(const ClusterStageResult& cluster) {
  FitStageInput input;
  input.clusters = cluster.file;
  if (!cluster.file.path.empty()) input.clusters_hash = file_content_hash(cluster.file.path);
  for (const ContactArea& area : cluster.contacts.areas) {
    AreaPoints points;
    points.reserve(area.points.size());
    for (const Eigen::Vector3d& p : area.points)
      points.emplace_back(as_stored(p.x()), as_stored(p.y()), as_stored(p.z()));
    input.area_points.push_back(std::move(points));
    std::vector<Eigen::Vector3d> normals;
    normals.reserve(area.normals.size());
    for (const Eigen::Vector3d& n : area.normals)
      normals.emplace_back(as_stored(n.x()), as_stored(n.y()), as_stored(n.z()));
    input.area_normals.push_back(std::move(normals));
  }
  return input;
}

FitStageResult run_fit_stage(const FitStageInput& input, const std::filesystem::path& out_dir,
                             const FitStageOptions& options) {
  const std::vector<Primitive> primitives = primitives_by_size(input.clusters);
  FitStageResult result;
  result.design = design_header(input.clusters, out_dir, options.fit);
  result.design.inputs.push_back({"clusters", "clusters.json", input.clusters_hash});
  for (const ClustersArea& area : input.clusters.areas) result.area_ids.push_back(area.id);
  result.area_tip.assign(input.clusters.areas.size(), -1);
  for (std::size_t t = 0; t < primitives.size(); ++t) fit_tip(t, primitives[t], input, options, result);
  rms_against_every_tip(input, primitives, result);
  result.design.residual_scale_mm = residual_colour_scale(result.fits);
  write_design(result.design.path, result.design);
  if (options.write_residual_maps) write_residual_maps(out_dir, input, primitives, result);
  return result;
}

FitStageResult run_fit_stage(const std::filesystem::path& dir, const FitStageOptions& options) {
  return run_fit_stage(load_fit_stage_input(dir), dir, options);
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
