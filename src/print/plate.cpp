// The print plate (docs/printing.md): orientation, layout, the 3MF, and slicing with PrusaSlicer.

#include "tipforge/print/plate.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/executable.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/stopwatch.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/three_mf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <utility>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

void check_options(const PlateOptions& options) {
  if (options.copies < 1 || options.copies > 100) {
    throw InvalidInput("plate: copies must be 1 ... 100, got " + std::to_string(options.copies));
  }
  if (!(options.gap_mm > 0) || !std::isfinite(options.gap_mm)) {
    throw InvalidInput("plate: gap_mm must be a positive number of mm, got " + format_number(options.gap_mm));
  }
  if (!(options.bed_size_mm.minCoeff() > 0) || !options.bed_size_mm.allFinite()) {
    throw InvalidInput("plate: the bed size must be positive");
  }
}

/// The tip turned into print orientation with its lowest point at z = 0, its x-y box at the origin.
TriangleMesh oriented(const PlateTip& tip, PrintOrientation orientation) {
  if (tip.mesh.faces.empty()) throw InvalidInput("plate: tip " + tip.name + " has no triangles");
  TriangleMesh mesh = tip.mesh;
  transform_mesh(mesh, print_rotation(orientation), Eigen::Vector3d::Zero());
  const Eigen::AlignedBox3d box = bounding_box(mesh);
  transform_mesh(mesh, Eigen::Matrix3d::Identity(), -box.min());
  return mesh;
}

}  // namespace

Eigen::Matrix3d print_rotation(PrintOrientation orientation) {
  Eigen::Matrix3d r;
  if (orientation == PrintOrientation::pad_up) {
    r << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // x → x, y (pad normal) → z, z → −y
  } else {
    r << 0, 0, -1, 0, 1, 0, 1, 0, 0;  // x → z (up), y → y, z → −x
  }
  return r;
}

double overhang_area_mm2(const TriangleMesh& printed, double max_overhang_deg) {
  if (printed.faces.empty()) return 0;
  const double bed = bounding_box(printed).min().z();
  const double limit = -std::sin(max_overhang_deg * pi / 180.0);
  double area = 0;
  for (std::size_t f = 0; f < printed.faces.size(); ++f) {
    const Eigen::Vector3d n = face_area_normal(printed, f);
    const double length = n.norm();
    if (!(length > 0) || n.z() / length >= limit) continue;
    bool on_bed = true;
    for (int c = 0; c < 3; ++c) on_bed = on_bed && printed.corner(f, c).z() - bed < 0.05;
    if (!on_bed) area += 0.5 * length;
  }
  return area;
}

PlateResult write_plate(const std::vector<PlateTip>& tips, const fs::path& file, const PlateOptions& options) {
  if (tips.empty()) throw InvalidInput("plate: no tip to print");
  check_options(options);
  std::vector<std::pair<std::string, TriangleMesh>> parts;
  for (const PlateTip& tip : tips) {
    const TriangleMesh mesh = oriented(tip, options.orientation);
    for (int k = 1; k <= options.copies; ++k) parts.emplace_back("tip_" + tip.name + " #" + std::to_string(k), mesh);
  }
  // A grid of equal cells, the largest part's footprint plus the gap, row by row.
  Eigen::Vector2d cell = Eigen::Vector2d::Zero();
  for (const auto& part : parts) cell = cell.cwiseMax(bounding_box(part.second).sizes().head<2>());
  cell += Eigen::Vector2d::Constant(options.gap_mm);
  const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(parts.size()))));
  const std::size_t rows = (parts.size() + columns - 1) / columns;
  const Eigen::Vector2d footprint(columns * cell.x() - options.gap_mm, rows * cell.y() - options.gap_mm);
  if (footprint.x() > options.bed_size_mm.x() || footprint.y() > options.bed_size_mm.y()) {
    throw InvalidInput("plate: " + std::to_string(parts.size()) + " parts need " + format_number(footprint.x(), 4) +
                       " x " + format_number(footprint.y(), 4) + " mm, more than the bed's " +
                       format_number(options.bed_size_mm.x(), 4) + " x " + format_number(options.bed_size_mm.y(), 4) +
                       " mm (print fewer copies or split the plate)");
  }
  const Eigen::Vector2d origin = 0.5 * (options.bed_size_mm - footprint);
  PlateResult result;
  result.file = file;
  result.orientation = options.orientation;
  result.footprint_mm = footprint;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::size_t row = k / columns;
    const std::size_t column = k % columns;
    const Eigen::Vector2d at =
        origin + Eigen::Vector2d(static_cast<double>(column) * cell.x(), static_cast<double>(row) * cell.y());
    transform_mesh(parts[k].second, Eigen::Matrix3d::Identity(), Eigen::Vector3d(at.x(), at.y(), 0));
    result.parts.push_back(
        PlatePart{parts[k].first, bounding_box(parts[k].second), overhang_area_mm2(parts[k].second)});
  }
  write_3mf_objects(file, parts);
  return result;
}

double parse_slicer_duration(const std::string& text) {
  static const std::regex part(R"(\s*(\d+)([dhms]))");
  double seconds = 0;
  std::smatch m;
  std::string rest = text;
  bool any = false;
  while (std::regex_search(rest, m, part, std::regex_constants::match_continuous)) {
    const double value = std::stod(m[1].str());
    const char unit = m[2].str()[0];
    seconds += value * (unit == 'd' ? 86400 : unit == 'h' ? 3600 : unit == 'm' ? 60 : 1);
    rest = m.suffix().str();
    any = true;
  }
  if (!any || rest.find_first_not_of(" \t\r") != std::string::npos) {
    throw InvalidInput("'" + text + "' is not a duration like 1h 2m 3s");
  }
  return seconds;
}

GcodeStats read_gcode_stats(const fs::path& gcode) {
  // The stats are PrusaSlicer's comments at the end of the file: read its last 64 kB only.
  const std::string text = read_file(gcode, std::uintmax_t{4} << 30);
  const std::string tail = text.size() > 65536 ? text.substr(text.size() - 65536) : text;
  GcodeStats stats;
  stats.file = gcode;
  std::smatch m;
  static const std::regex time(R"(; estimated printing time \(normal mode\) = ([^\n]+))");
  static const std::regex filament(R"(; filament used \[mm\] = ([0-9.]+))");
  static const std::regex grams(R"(; filament used \[g\] = ([0-9.]+))");
  if (!std::regex_search(tail, m, time)) {
    throw InvalidInput(gcode.string() +
                       ": no '; estimated printing time (normal mode)' line (not PrusaSlicer G-code?)");
  }
  try {
    stats.print_time_s = parse_slicer_duration(m[1].str());
  } catch (const InvalidInput& e) {
    throw InvalidInput(gcode.string() + ": estimated printing time: " + e.what());
  }
  if (!std::regex_search(tail, m, filament)) throw InvalidInput(gcode.string() + ": no '; filament used [mm]' line");
  stats.filament_mm = std::stod(m[1].str());
  if (std::regex_search(tail, m, grams)) stats.filament_g = std::stod(m[1].str());
  return stats;
}

fs::path find_prusa_slicer() {
  return find_executable("prusa-slicer");
}

namespace {

std::string quoted(const std::string& text) {
  std::string q = "'";
  for (const char ch : text) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

GcodeStats slice_plate(const fs::path& slicer, const fs::path& plate, const fs::path& ini, const fs::path& gcode) {
  const fs::path log = gcode.parent_path() / (gcode.stem().string() + ".slicer.log");
  const fs::path partial = gcode.parent_path() / ("." + gcode.filename().string() + ".partial");
  // --dont-arrange keeps the plate's layout; the G-code goes to a temporary name first so that a
  // failed run never leaves a truncated plate.gcode.
  const std::string command = quoted(slicer.string()) + " --load " + quoted(ini.string()) +
                              " --dont-arrange --export-gcode --output " + quoted(partial.string()) + " " +
                              quoted(plate.string()) + " > " + quoted(log.string()) + " 2>&1";
  const Stopwatch watch;
  const int status = std::system(command.c_str());
  const double seconds = watch.seconds();
  std::error_code ec;
  if (status != 0 || !fs::is_regular_file(partial, ec)) {
    fs::remove(partial, ec);
    throw IoError(slicer.string() + " failed to slice " + plate.string() + " (exit status " + std::to_string(status) +
                  "); its output is in " + log.string());
  }
  fs::rename(partial, gcode, ec);
  if (ec) throw IoError(gcode.string() + ": cannot move the G-code into place: " + ec.message());
  GcodeStats stats = read_gcode_stats(gcode);
  stats.slice_seconds = seconds;
  return stats;
}

}  // namespace tipforge
