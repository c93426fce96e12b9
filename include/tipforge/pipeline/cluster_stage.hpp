#pragma once
/// \file
/// The cluster stage (`tipforge cluster JOB --out DIR`): job → contact areas → difference matrix
/// → exact clustering for K = 1 … Kmax → K by the elbow (paper §III). Writes DIR/clusters.json,
/// one PLY per contact area in its fingertip frame (DIR/areas/) and DIR/elbow.svg.

#include "tipforge/cluster/clustering.hpp"
#include "tipforge/cluster/elbow.hpp"
#include "tipforge/contact/contacts.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/stage_files/clusters_file.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// Options of run_cluster_stage().
struct ClusterStageOptions {
  /// Worker threads for the difference matrix; 0 = all cores. Results do not depend on it.
  unsigned threads = 0;
};

/// Everything the cluster stage computed.
struct ClusterStageResult {
  ContactSet contacts;                  ///< grasps and contact areas in F (areas in job order)
  Eigen::MatrixXd difference;           ///< N×N γ matrix (eq. 3), mm²
  ClusteringSweep sweep;                ///< exact clustering for K = 1 … Kmax
  ElbowResult elbow;                    ///< elbow of the W(K) curve
  int k = 1;                            ///< chosen K (the job's `cluster.k` or the elbow's)
  KSource k_source = KSource::elbow;    ///< who chose K
  std::vector<std::string> area_files;  ///< PLY of each area, relative to the output folder
  ClustersFile file;                    ///< what clusters.json holds

  /// The clustering of the chosen K (in `sweep`, whose last entry when the job's K exceeds Kmax).
  [[nodiscard]] const ClusteringResult& chosen() const;
};

/// Runs the stage on a loaded job and writes its outputs into `out_dir` (created when missing).
/// \throws InvalidInput for bad objects, grasps or areas (naming object and grasp), or when the
///         job's K exceeds the number of areas; IoError when an output cannot be written
[[nodiscard]] ClusterStageResult run_cluster_stage(const Job& job, const std::filesystem::path& out_dir,
                                                   const ClusterStageOptions& options = {});

/// The human summary printed by `tipforge cluster`: N areas, the W curve, the chosen K and the
/// classes with their members' labels.
[[nodiscard]] std::string format_cluster_summary(const ClusterStageResult& result);

/// Name of area `index` as used in files and JSON ("area_00", "area_01", …).
[[nodiscard]] std::string area_id(std::size_t index);

}  // namespace tipforge
