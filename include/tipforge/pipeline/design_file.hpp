#pragma once
/// \file
/// design.json (schema `tipforge.design/1`): the fitted fingertips, read by the solid, plan and
/// report stages. Documented in docs/file-formats.md.

#include "tipforge/fit/bezier_patch.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// Residual summary of one member contact area against one surface, mm.
struct MemberResidual {
  std::string area;             ///< area id ("area_03")
  double rms_mm = 0;            ///< RMS of the z residuals
  double mean_abs_mm = 0;       ///< mean |residual|
  double max_mm = 0;            ///< max |residual|
  double flat_rms_mm = 0;       ///< the same area against the flat tip
  double flat_mean_abs_mm = 0;  ///< mean |residual| against the flat tip
  double flat_max_mm = 0;       ///< max |residual| against the flat tip
};

/// One designed fingertip (one contact primitive).
struct DesignedTip {
  std::string name;                      ///< I, II, III, … in order of primitive size (largest first)
  int primitive = 0;                     ///< class index in clusters.json's assignment
  BezierPatch surface{PadSize{}};        ///< pad surface S in the fingertip frame F, mm
  std::vector<std::string> members;      ///< area ids
  std::vector<std::string> labels;       ///< the members' labels, same order
  std::vector<MemberResidual> residual;  ///< per member
  double objective = 0;                  ///< eq. 10 at the fitted surface, mm²
  double objective_start = 0;            ///< eq. 10 at the least-squares start, mm²
  double flat_objective = 0;             ///< eq. 10 for the flat tip, mm²
};

/// A whole design.json.
struct Design {
  std::filesystem::path path;     ///< the file read, or empty
  std::string tipforge_version;   ///< version that wrote it
  std::string job_path;           ///< the job it came from
  std::string job_hash;           ///< hash of that job file
  std::uint64_t seed = 1;         ///< job seed
  PadSize pad;                    ///< pad w × l, mm
  double depth_mm = 10;           ///< contact cuboid depth h, mm
  double residual_scale_mm = 1;   ///< shared symmetric colour scale of the residual maps
  std::vector<DesignedTip> tips;  ///< the designed tips, I first
};

/// Reads design.json.
/// \throws IoError when the file cannot be read; InvalidInput naming the file and field when it is
///         not valid JSON or not a tipforge.design/1 document
[[nodiscard]] Design load_design(const std::filesystem::path& path);

/// The tip named `name` ("I", "II", …, or "flat" for the flat baseline S ≡ 0 on the design's pad).
/// \throws InvalidInput naming the design file and listing the tip names when there is none
[[nodiscard]] DesignedTip find_tip(const Design& design, const std::string& name);

/// Roman numeral of a 1-based index (1 → "I", 4 → "IV"). \pre index ≥ 1
[[nodiscard]] std::string roman_numeral(int index);

}  // namespace tipforge
