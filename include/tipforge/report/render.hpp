#pragma once
/// \file
/// Pictures of the design review report (docs/report.md), drawn in-process with cairo: contact
/// areas and fitted pad surfaces as height maps over the pad (paper Fig. 6 and 7), and triangle
/// meshes (fingertip solids, Fig. 8; objects with planned contacts, Fig. 10) from orthographic
/// views with flat Lambert shading and the painter's algorithm.

#include "tipforge/core/mesh.hpp"
#include "tipforge/io/mesh_io.hpp"  // Rgb

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace tipforge {

/// Colour of a height z on the sequential scale [z_min, z_max] (mm): dark blue-violet at z_min
/// through teal and green to yellow at z_max (viridis-like; luminance rises with z, so grey-scale
/// prints keep the order). Values beyond the scale saturate.
/// \pre z_max > z_min
[[nodiscard]] Rgb height_color(double z_mm, double z_min_mm, double z_max_mm);

/// Options of write_points_height_map_png() and write_surface_height_map_png().
struct HeightMapOptions {
  double pad_width_mm = 15;    ///< w: x ∈ [-w/2, w/2] of F
  double pad_length_mm = 20;   ///< l: y ∈ [-l/2, l/2] of F
  double z_min_mm = -5;        ///< bottom of the colour scale (shared by the maps of a report)
  double z_max_mm = 5;         ///< top of the colour scale
  double pixels_per_mm = 8;    ///< raster scale of the pad
  double dot_radius_mm = 0.4;  ///< radius of each point's disc (point maps)
  std::string title;           ///< caption drawn above the pad; empty for none
  bool color_bar = true;       ///< draw a colour bar labelled in mm to the right
};

/// Writes a PNG of a contact area seen from above the pad: each point (fingertip frame F, mm)
/// drawn at its (x, y) as a disc coloured by its z, higher points first so that where points
/// overlap the one nearest the pad (lowest z) shows; pad x to the right, pad y up. Points off the pad are clipped.
/// Atomic. \pre options.z_max_mm > options.z_min_mm, pad size and resolution positive \throws InvalidInput for bad
/// options or a non-finite point, IoError when the file cannot be written
void write_points_height_map_png(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& points_f,
                                 const HeightMapOptions& options);

/// Writes a PNG of a pad surface S(x, y) (F, mm) sampled at every pixel centre, coloured by height,
/// with iso-height lines every `contour_step_mm` (0: none). Pixels where `height` throws or is not
/// finite are drawn grey. Atomic.
/// \pre as write_points_height_map_png(); contour_step_mm ≥ 0
/// \throws InvalidInput for bad options or an empty function, IoError when the file cannot be written
void write_surface_height_map_png(const std::filesystem::path& path,
                                  const std::function<double(double, double)>& height, const HeightMapOptions& options,
                                  double contour_step_mm = 1.0);

/// An orthographic view: the screen's right and up directions in the mesh frame (unit, orthogonal);
/// the viewer sits along right × up looking back at the mesh.
struct MeshView {
  std::string name;                                  ///< caption, e.g. "front (pad)"
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();  ///< screen x direction, mesh frame
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();     ///< screen y direction (upward), mesh frame
};

/// A point marked on a rendered mesh, hidden where the mesh lies in front of it.
struct MeshMarker {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< mesh frame, mm
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    ///< outward normal (lifts the marker off the surface); may be 0
  Rgb color{220, 30, 30};                              ///< fill colour
  std::string label;                                   ///< short text beside the marker
};

/// A segment drawn over a rendered mesh (always visible), e.g. a grasp axis.
struct MeshSegment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< start, mesh frame, mm
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< end, mesh frame, mm
  Rgb color{20, 20, 20};                        ///< stroke colour
  bool dashed = true;                           ///< dashed or solid
};

/// Options of write_mesh_views_png().
struct MeshRenderOptions {
  std::vector<MeshView> views;  ///< views side by side, left to right; empty: tip_frame_views()
  int view_size_px = 320;       ///< width and height of each view's square panel, pixels
  Rgb color{150, 170, 200};     ///< base colour of the mesh
  /// Direction toward the light in screen coordinates (x right, y up, z toward the viewer).
  Eigen::Vector3d light = Eigen::Vector3d(-0.5, 0.6, 0.62);
  double ambient = 0.25;              ///< ambient share of the brightness, [0, 1]
  std::string title;                  ///< caption over all views; empty for none
  std::vector<MeshMarker> markers;    ///< points to mark (contacts)
  std::vector<MeshSegment> segments;  ///< segments to draw on top (grasp axes)
  bool show_scale = true;             ///< a scale bar in mm in each view
  /// Draw creases (adjacent faces' normals more than this apart, degrees) and boundary edges as
  /// dark lines, in depth order; 0: none.
  double feature_angle_deg = 30;
};

/// The three views of a fingertip solid in the tip frame T (x across, y toward the object, z
/// along the finger): front (looking at the pad, from +y), side (from +x) and top (from +z).
[[nodiscard]] std::vector<MeshView> tip_frame_views();

/// Writes a PNG with one panel per view of `mesh` (one shared scale in mm across the panels):
/// triangles sorted back to front by their centroid's depth (painter's algorithm), each filled in
/// one colour shaded by |n · light| (flat Lambert, two-sided), feature edges and markers in the
/// same depth order, segments on top; drawn at twice the resolution and scaled down. Atomic.
/// \pre the mesh has at least one triangle; every view's right and up are unit and orthogonal
/// \throws InvalidInput for an empty mesh, a non-finite vertex, a bad index or view, IoError when the
///         file cannot be written
void write_mesh_views_png(const std::filesystem::path& path, const TriangleMesh& mesh,
                          const MeshRenderOptions& options = {});

/// A horizontal reference line across a bar chart (e.g. the pull test's cap).
struct BarChartLine {
  double value = 0;   ///< where, in the chart's unit, ≥ 0
  std::string label;  ///< text at the line's right end; empty for none
};

/// A grouped bar chart: one group per label, one bar per series in each group.
struct BarChart {
  std::string title;                        ///< caption over the chart; empty for none
  std::string y_label;                      ///< axis label, e.g. "RMS residual, mm"
  std::vector<std::string> groups;          ///< group labels along the x axis
  std::vector<std::string> series;          ///< series names (legend), e.g. designed, flat
  std::vector<std::vector<double>> values;  ///< values[series][group]; NaN: no bar
  std::vector<BarChartLine> lines;          ///< reference lines, drawn dashed over the bars
  double y_max = 0;  ///< top of the axis (e.g. 1 for fractions); 0: the largest value or line, rounded up
};

/// Writes `chart` as a PNG of width × height pixels, bars from 0 (values ≥ 0), atomically.
/// \pre values has one row per series and one entry per group
/// \throws InvalidInput for mismatched sizes, a negative or infinite value or line, a negative
///         y_max or a bad size; IoError when the file cannot be written
void write_bar_chart_png(const std::filesystem::path& path, const BarChart& chart, int width_px = 640,
                         int height_px = 300);

}  // namespace tipforge
