#pragma once
/// \file
/// The fit stage (`tipforge fit DIR`): DIR/clusters.json and the contact areas it lists → one
/// bicubic Bézier fingertip surface per contact primitive (paper §IV, eq. 10), the flat-tip
/// baseline, residual maps, and DIR/design.json.

#include "tipforge/fit/surface_fit.hpp"
#include "tipforge/pipeline/design_file.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace tipforge {

/// Options of run_fit_stage(); a job's `fit` section fills `fit`.
struct FitStageOptions {
  FitOptions fit;                   ///< surface fit options (defaults of FitOptions)
  bool write_residual_maps = true;  ///< write DIR/residuals/ (JSON, PLY, PNG)
};

/// Result of the fit stage.
struct FitStageResult {
  Design design;                      ///< what design.json holds
  std::vector<FitResult> fits;        ///< one per tip, same order as design.tips
  std::vector<std::string> area_ids;  ///< every contact area of clusters.json, in its order
  std::vector<int> area_tip;          ///< index into design.tips of each area's own tip
  /// rms_by_tip[a][t]: RMS z residual of area a against tip t's surface, mm.
  std::vector<std::vector<double>> rms_by_tip;
};

/// Runs the stage on `dir` (which holds clusters.json) and writes design.json and the residual maps.
/// \throws IoError / InvalidInput when clusters.json or an area file is missing or malformed
///         (naming the file and field), InvalidInput from fitting (too few points, a primitive with no member)
[[nodiscard]] FitStageResult run_fit_stage(const std::filesystem::path& dir, const FitStageOptions& options = {});

/// The human summary printed by `tipforge fit`: one line per tip with its members' labels and the
/// RMS residual of the designed and the flat tip.
[[nodiscard]] std::string format_fit_summary(const FitStageResult& result);

}  // namespace tipforge
