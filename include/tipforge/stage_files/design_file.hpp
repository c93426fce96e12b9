#pragma once
/// \file
/// design.json (schema `tipforge.design/1`): the fitted fingertips, read by the solid, plan and
/// report stages. The one reader and the one writer of the file; the fields are documented in
/// docs/file-formats.md.

#include "tipforge/core/content_hash.hpp"
#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/fit/pad_support.hpp"
#include "tipforge/fit/surface_fit.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// The `schema` value of design.json.
inline constexpr const char* design_schema = "tipforge.design/1";

/// Residual summary of one member contact area against one surface, mm.
struct MemberResidual {
  std::string area;             ///< area id ("area_03")
  double rms_mm = 0;            ///< RMS of the z residuals
  double mean_abs_mm = 0;       ///< mean |residual|
  double max_mm = 0;            ///< max |residual|
  double flat_rms_mm = 0;       ///< the same area against the flat tip
  double flat_mean_abs_mm = 0;  ///< mean |residual| against the flat tip
  double flat_max_mm = 0;       ///< max |residual| against the flat tip
  double gamma_mm2 = 0;         ///< γ(S, C_i) of the area against its tip (eq. 10's term), mm²
  /// RMS z residual of the area against every designed tip, in the order of Design::tips, mm.
  std::vector<double> rms_mm_by_tip;
};

/// What NLopt reported for one tip's fit.
struct FitSolverReport {
  std::string status;         ///< NLopt's result of the last inner solve ("MAXEVAL_REACHED", …)
  int inner_evaluations = 0;  ///< objective evaluations over all inner solves
  int outer_rounds = 0;       ///< inner solves run
  std::string stop_reason;    ///< why the outer loop stopped, one sentence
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
  FitSolverReport solver;                ///< how the fit ended
  /// Where the members touched the pad, and their height range (fit/pad_support.hpp); unset in a
  /// design.json written before issue 13, whose tips are printed with the slab clamp.
  std::optional<PadSupport> support;
  double falloff_mm = PrintedPadOptions{}.falloff_mm;  ///< the printed pad's fall-off off the support, mm
  PadFalloff falloff = PrintedPadOptions{}.falloff;    ///< what the printed pad falls off from
  /// The printed pad against the fitted surface on the print grid (docs/design-notes.md, "Support
  /// and printed pad"); zeros when read from a file without them.
  PrintedPadFigures printed;
  /// The largest |n1 + n2| over the training grasps of the members (each contact normal the mean
  /// object normal within 3 mm of the contact, as the planner takes it), 0 when unknown: the
  /// planner's default ε for a pair with this tip is at least this (docs/verification.md).
  double training_antipodal = 0;
  std::string training_antipodal_area;  ///< the member area whose grasp sets training_antipodal
};

/// A whole design.json.
struct Design {
  std::filesystem::path path;    ///< the file read, or empty
  std::string tipforge_version;  ///< version that wrote it
  std::string job_path;          ///< the job it came from
  std::string job_hash;          ///< hash of that job file
  /// What the design was made from: clusters.json ("clusters"), hashed; the fit stage writes it,
  /// the solid and plan stages and the report check it against the folder's clusters.json.
  std::vector<InputRecord> inputs;
  std::uint64_t seed = 1;        ///< job seed
  PadSize pad;                   ///< pad w × l, mm
  double depth_mm = 10;          ///< contact cuboid depth h, mm
  double residual_scale_mm = 1;  ///< shared symmetric colour scale of the residual maps
  /// The fit options used; design.json stores parameterisation, resolution_mm, max_outer_rounds,
  /// max_inner_evaluations and smoothness_weight (the others read back as their defaults).
  FitOptions fit;
  std::vector<DesignedTip> tips;  ///< the designed tips, I first
};

/// Reads design.json. Files written before the per-member `gamma_mm2`, `rms_mm_by_tip` and the
/// `nlopt` block were required read those as 0 / empty; the top-level `job_hash` and `seed` of
/// older files are read when `job` lacks them.
/// \throws IoError when the file cannot be read; InvalidInput naming the file and field when it is
///         not valid JSON, not a tipforge.design/1 document or a field has the wrong type
[[nodiscard]] Design load_design(const std::filesystem::path& path);

/// Writes `design` to `path` atomically (pretty-printed, keys sorted), with the flat baseline's
/// control points. \pre every tip's residual lists one entry per member
/// \throws IoError when the file cannot be written
void write_design(const std::filesystem::path& path, const Design& design);

/// The tip named `name` ("I", "II", …, or "flat" for the flat baseline S ≡ 0 on the design's pad).
/// \throws InvalidInput naming the design file and listing the tip names when there is none
[[nodiscard]] DesignedTip find_tip(const Design& design, const std::string& name);

/// The printed pad of `tip`: the support rule (fit/pad_support.hpp) with its stored support and
/// fall-off; without a stored support the slab clamp, S clamped to ±h/2 over the whole pad.
/// \throws InvalidInput as make_printed_pad (a support of another pad size)
[[nodiscard]] PrintedPad printed_pad(const DesignedTip& tip, const Design& design);

/// Roman numeral of a 1-based index (1 → "I", 4 → "IV"). \pre index ≥ 1
[[nodiscard]] std::string roman_numeral(int index);

}  // namespace tipforge
