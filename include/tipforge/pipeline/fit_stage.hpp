#pragma once
/// \file
/// The fit stage (`tipforge fit DIR`): DIR/clusters.json and the contact areas it lists → one
/// bicubic Bézier fingertip surface per contact primitive (paper §IV, eq. 10), the flat-tip
/// baseline, residual maps, and DIR/design.json.

#include "tipforge/fit/surface_fit.hpp"
#include "tipforge/pipeline/cluster_stage.hpp"
#include "tipforge/stage_files/clusters_file.hpp"
#include "tipforge/stage_files/design_file.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace tipforge {

/// Options of run_fit_stage(); a job's `fit` section fills `fit`.
struct FitStageOptions {
  FitOptions fit;                   ///< surface fit options (defaults of FitOptions)
  PrintedPadOptions printed_pad;    ///< the printed pad's fall-off off the support, stored in design.json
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

/// What the fit stage fits: clusters.json and the points of every contact area it lists.
struct FitStageInput {
  ClustersFile clusters;                ///< the clustering
  std::vector<AreaPoints> area_points;  ///< points of clusters.areas[i] in its frame F, mm
  std::string clusters_hash;            ///< content hash of clusters.json (design.json's "clusters" input)
  /// Their unit outward object normals in F (the training antipodality of each tip); may be empty
  /// for an area, which then gives no antipodality.
  std::vector<std::vector<Eigen::Vector3d>> area_normals;
};

/// Reads DIR/clusters.json and the area PLY files it names.
/// \throws IoError / InvalidInput when clusters.json or an area file is missing or malformed
///         (naming the file and field)
[[nodiscard]] FitStageInput load_fit_stage_input(const std::filesystem::path& dir);

/// The fit stage's input straight from the cluster stage, without reading its files back. The
/// points are rounded to float as the area PLY files store them, so the fit sees exactly what
/// `tipforge fit` reads from disk and `tipforge design` equals `tipforge cluster` + `tipforge fit`.
[[nodiscard]] FitStageInput fit_stage_input(const ClusterStageResult& cluster);

/// Fits one surface per primitive of `input` and writes out_dir/design.json and the residual maps.
/// \throws InvalidInput from fitting (too few points, a primitive with no member); IoError when an
///         output cannot be written
[[nodiscard]] FitStageResult run_fit_stage(const FitStageInput& input, const std::filesystem::path& out_dir,
                                           const FitStageOptions& options = {});

/// run_fit_stage(load_fit_stage_input(dir), dir, options): the stage on a folder holding clusters.json.
/// \throws as load_fit_stage_input and the overload above
[[nodiscard]] FitStageResult run_fit_stage(const std::filesystem::path& dir, const FitStageOptions& options = {});

/// The human summary printed by `tipforge fit`: one line per tip with its members' labels and the
/// RMS residual of the designed and the flat tip.
[[nodiscard]] std::string format_fit_summary(const FitStageResult& result);

}  // namespace tipforge
