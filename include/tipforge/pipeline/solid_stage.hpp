#pragma once
/// \file
/// The solid stage (`tipforge solid DIR`): DIR/design.json → one printable solid per designed tip
/// plus the flat baseline, each unioned with the gripper mount, validated, and written as
/// DIR/tip_<name>.stl (binary) and DIR/tip_<name>.3mf in the mount's tip frame (Rethink's tip
/// frame for the Baxter template), mm, plus DIR/solids.json (volumes, triangles, validation checks).

#include "tipforge/print/plate.hpp"
#include "tipforge/ros/urdf.hpp"
#include "tipforge/solid/solid.hpp"
#include "tipforge/stage_files/design_file.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// The print plate of the solid stage (docs/printing.md): `--plate`, `--gcode`.
struct PlateStageOptions {
  bool plate = false;   ///< write DIR/plate.3mf and DIR/plate.json: every tip (designed and flat) twice
  bool gcode = false;   ///< also slice the plate into DIR/plate.gcode with prusa-slicer (implies plate)
  PlateOptions layout;  ///< orientation (default pad up), copies, gap, bed
  /// PrusaSlicer profile; empty = <templates_dir>/print/tpu95a_prusaslicer.ini (TPU 95A).
  std::filesystem::path profile;
};

/// What the print plate step wrote.
struct PlateStageResult {
  PlateResult plate;                ///< the plate (file, parts, footprint)
  std::filesystem::path json;       ///< DIR/plate.json
  std::optional<GcodeStats> gcode;  ///< the sliced plate, when prusa-slicer ran
  std::string gcode_message;        ///< why there is no G-code (e.g. prusa-slicer not installed); empty otherwise
};

/// Options of run_solid_stage(); a job's `solid` section fills them.
struct SolidStageOptions {
  /// Mount template: a name under <templates>/mounts/ (without .yaml) or a path to a .yaml file.
  std::string mount = "baxter_electric";
  /// The templates/ folder (find_templates_dir); used to resolve a mount name.
  std::filesystem::path templates_dir;
  /// Template parameters to override: dotted key → YAML value text (see docs/mounts.md).
  std::map<std::string, std::string> mount_overrides;
  SolidOptions solid;     ///< resolution (default 0.2 mm), thin-wall policy, validation
  bool write_3mf = true;  ///< also write tip_<name>.3mf
  /// Also write urdf/tip_<name>.urdf and .xacro (docs/ros.md).
  bool write_urdf = true;
  UrdfOptions urdf;         ///< density (default TPU 95A, 1210 kg/m³) and mesh folder of the URDF files
  PlateStageOptions print;  ///< the print plate (off by default)
};

/// One written tip.
struct SolidStageTip {
  std::string name;   ///< I, II, … or flat
  SolidResult solid;  ///< mesh in the tip frame, validation, volume
  /// The height range its members measured (support high − low), mm: the relief its pad needs;
  /// 0 for the flat tip and for tips without a stored support.
  double relief_mm = 0;
  std::filesystem::path stl;       ///< written STL
  std::filesystem::path three_mf;  ///< written 3MF (empty when not written)
  std::filesystem::path urdf;      ///< written urdf/tip_<name>.urdf (empty when not written)
  std::filesystem::path xacro;     ///< written urdf/tip_<name>.xacro (empty when not written)
  MassProperties mass;             ///< what the URDF's inertial block says (when written)
};

/// Result of the solid stage.
struct SolidStageResult {
  std::vector<SolidStageTip> tips;        ///< designed tips in design order, then flat
  std::filesystem::path mount_file;       ///< the template used
  std::optional<PlateStageResult> plate;  ///< the print plate, when asked for
};

/// Builds, validates and writes every tip of `design` and the flat baseline into `out_dir`
/// (tip_<name>.stl, .3mf, solids.json, and urdf/tip_<name>.urdf and .xacro, docs/ros.md). All solids are built and
/// validated before the first file is written, so a failure leaves earlier outputs as they were. \throws InvalidInput /
/// IoError for a bad mount template; InvalidInput or SolverError from
///         build_fingertip_solid (the message names the tip); IoError when a file cannot be written
[[nodiscard]] SolidStageResult run_solid_stage(const Design& design, const std::filesystem::path& out_dir,
                                               const SolidStageOptions& options);

/// run_solid_stage(load_design(design_path), out_dir, options).
/// \throws InvalidInput / IoError for a bad design.json, and as the overload above
[[nodiscard]] SolidStageResult run_solid_stage(const std::filesystem::path& design_path,
                                               const std::filesystem::path& out_dir, const SolidStageOptions& options);

/// The PrusaSlicer profile `--gcode` slices with: options.profile, or
/// <templates_dir>/print/tpu95a_prusaslicer.ini when that is empty (docs/printing.md).
/// \throws InvalidInput naming the file when it does not exist
[[nodiscard]] std::filesystem::path resolve_print_profile(const PlateStageOptions& options,
                                                          const std::filesystem::path& templates_dir);

/// Resolves a mount name or path to the template file.
/// \throws InvalidInput when no such template exists (listing the available names)
[[nodiscard]] std::filesystem::path resolve_mount_template(const std::string& mount,
                                                           const std::filesystem::path& templates_dir);

}  // namespace tipforge
