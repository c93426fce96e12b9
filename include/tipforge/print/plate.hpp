#pragma once
/// \file
/// A print plate of fingertips (docs/printing.md): every tip turned into its print orientation,
/// laid out on the bed and written as one 3MF with one named object per part (unit millimetre);
/// and slicing it with PrusaSlicer (when installed) for the print time and filament it needs.

#include "tipforge/core/mesh.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// How a tip lies on the bed (the tip frame T: x across, y toward the object, z along the finger).
enum class PrintOrientation {
  /// T's +y (the pad normal) up: the pad, a height field over the body, is the part's top and
  /// never overhangs; the slot runs along the bed with its chamber's ceiling as the only bridge.
  /// The default (docs/printing.md, "Orientation").
  pad_up,
  /// T's +x up, the pad facing sideways: the slot's chamber walls become ceilings and the pad's
  /// slopes overhang where they face down.
  on_side,
};

/// Options of write_plate().
struct PlateOptions {
  PrintOrientation orientation = PrintOrientation::pad_up;  ///< see PrintOrientation
  int copies = 2;                             ///< copies of each tip: one per finger (the same part fits either), ≥ 1
  double gap_mm = 6.0;                        ///< free space between parts (TPU strings across short gaps), mm, > 0
  Eigen::Vector2d bed_size_mm{250.0, 210.0};  ///< printable bed, mm (the profile's bed_shape)
};

/// One tip to print: its name and its solid in T, mm.
struct PlateTip {
  std::string name;   ///< e.g. "I", "flat"
  TriangleMesh mesh;  ///< closed solid in the tip frame T, mm
};

/// One part on the plate.
struct PlatePart {
  std::string name;              ///< object name in the 3MF, "tip_<name> #k"
  Eigen::AlignedBox3d box;       ///< bounding box on the bed (z from 0), mm
  double overhang_area_mm2 = 0;  ///< down-facing area steeper than 45°, off the bed (support_area_mm2)
};

/// What write_plate() wrote.
struct PlateResult {
  std::filesystem::path file;  ///< the 3MF
  PrintOrientation orientation = PrintOrientation::pad_up;
  std::vector<PlatePart> parts;  ///< in plate order (tips in the given order, copies together)
  Eigen::Vector2d footprint_mm = Eigen::Vector2d::Zero();  ///< extent of the layout on the bed
};

/// The rotation from T into the print frame (z up) of an orientation.
[[nodiscard]] Eigen::Matrix3d print_rotation(PrintOrientation orientation);

/// Area (mm²) of the faces of `printed` (z up, bed at its lowest z) whose outward normal points
/// down more steeply than `max_overhang_deg` from the vertical wall, i.e. n_z < −sin(max), without
/// the faces lying on the bed (all corners within 0.05 mm of the lowest z): what a slicer would
/// support or bridge.
[[nodiscard]] double overhang_area_mm2(const TriangleMesh& printed, double max_overhang_deg = 45.0);

/// Turns each tip into the print orientation, puts its lowest point on the bed, lays the parts out
/// in a grid (rows of ⌈√parts⌉, `gap_mm` apart, centred on the bed) and writes them as one 3MF with
/// named objects, unit millimetre, atomically.
/// \throws InvalidInput for no tip, a bad option, an empty mesh, or a layout larger than the bed
/// \throws IoError when the file cannot be written
PlateResult write_plate(const std::vector<PlateTip>& tips, const std::filesystem::path& file,
                        const PlateOptions& options = {});

/// What the slicer says a G-code file needs.
struct GcodeStats {
  std::filesystem::path file;        ///< the G-code
  double print_time_s = 0;           ///< "estimated printing time (normal mode)", s
  double filament_mm = 0;            ///< "filament used [mm]"
  std::optional<double> filament_g;  ///< "filament used [g]" (needs filament_density in the profile)
  double slice_seconds = 0;          ///< wall time of the slicer run
};

/// Reads the print time and filament from the comments PrusaSlicer writes at the end of a G-code
/// file ("; estimated printing time (normal mode) = 1h 2m 3s", "; filament used [mm] = 123.4").
/// \throws InvalidInput naming the file when it has no print time or no filament line
[[nodiscard]] GcodeStats read_gcode_stats(const std::filesystem::path& gcode);

/// "1h 2m 3s" (or "2m 3s", "3s", "1d 2h 3m 4s") in seconds.
/// \throws InvalidInput when the text is not such a duration
[[nodiscard]] double parse_slicer_duration(const std::string& text);

/// The PrusaSlicer executable: `prusa-slicer` on PATH, or empty when it is not installed.
[[nodiscard]] std::filesystem::path find_prusa_slicer();

/// Slices `plate` with `slicer` and the profile `ini` into `gcode` (parts kept where the plate put
/// them) and reads its stats.
/// \throws IoError when the slicer cannot run or fails (its output is in the message's log file)
/// \throws InvalidInput as read_gcode_stats
[[nodiscard]] GcodeStats slice_plate(const std::filesystem::path& slicer, const std::filesystem::path& plate,
                                     const std::filesystem::path& ini, const std::filesystem::path& gcode);

}  // namespace tipforge
