#include "tipforge/pipeline/design_stage.hpp"

#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/stopwatch.hpp"
#include "tipforge/stage_files/choices.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace tipforge {

FitStageOptions fit_stage_options_from_job(const Job& job) {
  FitStageOptions options;
  options.fit.parameterisation =
      from_string<SurfaceParameterisation>(job.fit.parameterisation, job.path.string() + ": fit.parameterisation");
  options.fit.resolution_mm = job.fit.resolution_mm;
  options.fit.max_outer_rounds = job.fit.max_outer_rounds;
  options.fit.max_inner_evaluations = job.fit.max_inner_evaluations;
  options.fit.outer_relative_tolerance = job.fit.outer_tolerance;
  if (job.fit.smoothness) options.fit.smoothness_weight = *job.fit.smoothness;
  if (job.fit.falloff) {
    options.printed_pad.falloff = from_string<PadFalloff>(*job.fit.falloff, job.path.string() + ": fit.falloff");
  }
  if (job.fit.falloff_mm) options.printed_pad.falloff_mm = *job.fit.falloff_mm;
  return options;
}

SolidStageOptions solid_stage_options_from_job(const Job& job, const std::filesystem::path& templates_dir) {
  SolidStageOptions options;
  options.mount = job.solid.mount;
  options.templates_dir = templates_dir;
  for (const auto& [key, value] : job.solid.mount_overrides) options.mount_overrides[key] = value;
  options.solid.resolution_mm = job.solid.resolution_mm;
  options.solid.thin_wall = from_string<ThinWallPolicy>(job.solid.thin_wall, job.path.string() + ": solid.thin_wall");
  options.urdf.density_kg_m3 = job.solid.density_kg_m3;
  return options;
}

DesignStageResult run_design(const Job& job, const std::filesystem::path& out_dir, const DesignStageOptions& options) {
  const Stopwatch clock;
  DesignStageResult result;
  // Mount problems are input errors: find them before minutes of work.
  SolidStageOptions solid_options = solid_stage_options_from_job(job, options.templates_dir);
  solid_options.print = options.print;
  (void)resolve_mount_template(solid_options.mount, solid_options.templates_dir);
  if (solid_options.print.gcode) (void)resolve_print_profile(solid_options.print, solid_options.templates_dir);
  result.cluster = run_cluster_stage(job, out_dir, options.cluster);
  log_info("fitting " + std::to_string(result.cluster.k) + " fingertip surfaces");
  result.fit = run_fit_stage(fit_stage_input(result.cluster), out_dir, fit_stage_options_from_job(job));
  result.solid = run_solid_stage(result.fit.design, out_dir, solid_options);
  result.time_s = clock.seconds();
  return result;
}

namespace {

std::string label_counts(const std::vector<std::string>& labels) {
  std::map<std::string, int> counts;
  for (const auto& l : labels) ++counts[l.empty() ? "-" : l];
  std::string text;
  for (const auto& [label, count] : counts) text += (text.empty() ? "" : ", ") + std::to_string(count) + "x " + label;
  return text;
}

const SolidStageTip* find_solid(const SolidStageResult& solid, const std::string& name) {
  for (const auto& tip : solid.tips)
    if (tip.name == name) return &tip;
  return nullptr;
}

/// The lines after the solids table: the print plate (and its G-code) and the URDF folder.
std::string solid_outputs_summary(const SolidStageResult& result) {
  std::ostringstream out;
  if (result.plate) {
    const PlateStageResult& p = *result.plate;
    out << "print plate " << p.plate.file.string() << ": " << p.plate.parts.size() << " parts, "
        << (p.plate.orientation == PrintOrientation::pad_up ? "pad up" : "on the side") << "\n";
    if (p.gcode) {
      out << "G-code " << p.gcode->file.string() << ": print time " << format_number(p.gcode->print_time_s / 60, 4)
          << " min, filament " << format_number(p.gcode->filament_mm / 1000, 4) << " m";
      if (p.gcode->filament_g) out << " (" << format_number(*p.gcode->filament_g, 4) << " g)";
      out << "\n";
    } else if (!p.gcode_message.empty()) {
      out << p.gcode_message << "\n";
    }
  }
  if (!result.tips.empty() && !result.tips.front().urdf.empty()) {
    out << "URDF and xacro of each tip in " << result.tips.front().urdf.parent_path().string() << " (docs/ros.md)\n";
  }
  return out.str();
}

}  // namespace

std::string format_design_summary(const DesignStageResult& result) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-5s %-7s %-26s %9s %9s %11s %9s  %s\n", "tip", "members", "labels", "rms mm",
                "flat rms", "volume mm3", "triangles", "file");
  out << line;
  for (const DesignedTip& tip : result.fit.design.tips) {
    double sum = 0, flat = 0;
    for (const auto& r : tip.residual) {
      sum += r.rms_mm * r.rms_mm;
      flat += r.flat_rms_mm * r.flat_rms_mm;
    }
    const double n = static_cast<double>(std::max<std::size_t>(tip.residual.size(), 1));
    const SolidStageTip* solid = find_solid(result.solid, tip.name);
    std::snprintf(line, sizeof line, "%-5s %-7zu %-26s %9.3f %9.3f %11.1f %9zu  %s\n", tip.name.c_str(),
                  tip.members.size(), label_counts(tip.labels).c_str(), std::sqrt(sum / n), std::sqrt(flat / n),
                  solid ? solid->solid.volume_mm3 : 0.0, solid ? solid->solid.triangles : 0,
                  solid ? solid->stl.filename().string().c_str() : "-");
    out << line;
  }
  if (const SolidStageTip* flat = find_solid(result.solid, "flat")) {
    std::snprintf(line, sizeof line, "%-5s %-7s %-26s %9s %9s %11.1f %9zu  %s\n", "flat", "-", "baseline", "-", "-",
                  flat->solid.volume_mm3, flat->solid.triangles, flat->stl.filename().string().c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, "K = %d (%s), %zu contact areas, %.1f s\n", result.cluster.k,
                to_string(result.cluster.k_source), result.cluster.contacts.areas.size(), result.time_s);
  out << line;
  out << solid_outputs_summary(result.solid);
  return out.str();
}

std::string format_solid_summary(const SolidStageResult& result) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-5s %11s %9s %9s %10s  %s\n", "tip", "volume mm3", "triangles", "valid",
                "shift mm", "file");
  out << line;
  for (const SolidStageTip& tip : result.tips) {
    std::snprintf(line, sizeof line, "%-5s %11.1f %9zu %9s %10.2f  %s\n", tip.name.c_str(), tip.solid.volume_mm3,
                  tip.solid.triangles, tip.solid.valid ? "yes" : "NO", tip.solid.pad_shift_mm,
                  tip.stl.string().c_str());
    out << line;
  }
  out << solid_outputs_summary(result);
  return out.str();
}

}  // namespace tipforge
