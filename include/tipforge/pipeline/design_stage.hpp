#pragma once
/// \file
/// The main job, `tipforge design JOB --out DIR`: the cluster, fit and solid stages in one go,
/// with the job's `fit` and `solid` sections.

#include "tipforge/io/job.hpp"
#include "tipforge/pipeline/cluster_stage.hpp"
#include "tipforge/pipeline/fit_stage.hpp"
#include "tipforge/pipeline/solid_stage.hpp"

#include <filesystem>
#include <string>

namespace tipforge {

/// FitStageOptions from a job's `fit` section.
[[nodiscard]] FitStageOptions fit_stage_options_from_job(const Job& job);

/// SolidStageOptions from a job's `solid` section; `templates_dir` resolves mount names.
[[nodiscard]] SolidStageOptions solid_stage_options_from_job(const Job& job,
                                                             const std::filesystem::path& templates_dir);

/// Options of run_design().
struct DesignStageOptions {
  ClusterStageOptions cluster;          ///< threads of the difference matrix
  std::filesystem::path templates_dir;  ///< templates/ folder (find_templates_dir)
  PlateStageOptions print;              ///< `--plate`, `--gcode` (docs/printing.md)
};

/// Everything the main job computed.
struct DesignStageResult {
  ClusterStageResult cluster;  ///< contact areas, clustering, K
  FitStageResult fit;          ///< surfaces, residuals, design.json
  SolidStageResult solid;      ///< solids and the files written
  double time_s = 0;           ///< wall time of the whole job, seconds
};

/// Runs cluster → fit → solid on `job`, writing every stage's outputs into `out_dir`.
/// \throws as the three stages
[[nodiscard]] DesignStageResult run_design(const Job& job, const std::filesystem::path& out_dir,
                                           const DesignStageOptions& options);

/// The summary table printed by `tipforge design`: tip, members, labels, RMS residual (designed
/// and flat), volume, triangles and file.
[[nodiscard]] std::string format_design_summary(const DesignStageResult& result);

/// The table printed by `tipforge solid`: tip, volume, triangles, validation, file.
[[nodiscard]] std::string format_solid_summary(const SolidStageResult& result);

}  // namespace tipforge
