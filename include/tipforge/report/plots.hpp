#pragma once
/// \file
/// Plots and maps for design review, drawn with cairo: the W(K) elbow curve (paper §III-B) and
/// residual heat maps in the pad's x-y plane (paper Fig. 7).

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// 8-bit colour of a residual on the shared symmetric scale [-max_abs, +max_abs] (mm): blue for
/// negative (object below the pad surface), white at 0, red for positive (object above it).
/// Values beyond the scale saturate. \pre max_abs > 0
struct ResidualColor {
  std::uint8_t r = 255;  ///< red
  std::uint8_t g = 255;  ///< green
  std::uint8_t b = 255;  ///< blue
};
[[nodiscard]] ResidualColor residual_color(double residual_mm, double max_abs_mm);

/// Options of write_elbow_plot().
struct ElbowPlotOptions {
  std::string title = "Mean in-class difference W(K)";  ///< plot title
  double width_pt = 480;                                ///< image width, points
  double height_pt = 320;                               ///< image height, points
};

/// Writes the W(K) curve, K = 1 … W.size(), with the chosen K marked, as SVG (when `path` ends
/// in .svg) or PNG, atomically.
/// \pre !w.empty(), 1 ≤ chosen_k ≤ w.size()
/// \throws InvalidInput for bad arguments, IoError when the file cannot be written
void write_elbow_plot(const std::filesystem::path& path, const std::vector<double>& w, int chosen_k,
                      const ElbowPlotOptions& options = {});

/// One residual heat map: points in the pad's x-y plane (fingertip frame F, mm) with a residual each.
struct HeatMap {
  double pad_width_mm = 15;         ///< w: x ∈ [-w/2, w/2]
  double pad_length_mm = 20;        ///< l: y ∈ [-l/2, l/2]
  std::vector<Eigen::Vector2d> xy;  ///< point positions in F, mm
  std::vector<double> residual_mm;  ///< residual of each point, mm
  std::string title;                ///< caption, e.g. "tip I vs box/0/1"
};

/// Options of write_heat_map_png().
struct HeatMapOptions {
  double pixels_per_mm = 16;    ///< raster scale of the pad
  double max_abs_mm = 1.0;      ///< colour scale [-max_abs, +max_abs], shared by the maps of a design
  double dot_radius_mm = 0.35;  ///< radius of each point's disc
};

/// Writes a PNG heat map of the residuals over the pad, with a colour bar labelled in mm, atomically.
/// \pre map.xy.size() == map.residual_mm.size(), options.max_abs_mm > 0
/// \throws InvalidInput for bad arguments, IoError when the file cannot be written
void write_heat_map_png(const std::filesystem::path& path, const HeatMap& map, const HeatMapOptions& options = {});

}  // namespace tipforge
