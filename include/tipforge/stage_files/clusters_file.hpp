#pragma once
/// \file
/// clusters.json (schema `tipforge.clusters/1`): what the cluster stage found, read by the fit
/// stage and the report. The one reader and the one writer of the file; the fields are documented
/// in docs/file-formats.md.

#include "tipforge/cluster/clustering.hpp"
#include "tipforge/cluster/elbow.hpp"
#include "tipforge/contact/grasp.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/rigid_transform.hpp"
#include "tipforge/stage_files/choices.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// The `schema` value of clusters.json.
inline constexpr const char* clusters_schema = "tipforge.clusters/1";

/// Who chose the number of primitives K.
enum class KSource {
  job,    ///< the job's `cluster.k`
  elbow,  ///< the elbow of the W(K) curve
};

/// The spellings of KSource in clusters.json ("job", "elbow"), for from_string.
constexpr std::array<EnumName<KSource>, 2> enum_names(KSource) {
  return {{{KSource::job, "job"}, {KSource::elbow, "elbow"}}};
}

/// "job" or "elbow", as clusters.json stores it.
[[nodiscard]] const char* to_string(KSource source);

/// One contact area as clusters.json lists it (its points are in the PLY file `file`).
struct ClustersArea {
  std::string id;          ///< "area_00", … (area_id())
  std::size_t index = 0;   ///< position in the list
  std::string object;      ///< the object's name
  std::size_t grasp = 0;   ///< index of the grasp in the object's grasp list
  int finger = 1;          ///< 1 or 2
  std::string label;       ///< the grasp's label
  std::size_t points = 0;  ///< number of points in the PLY file
  std::string file;        ///< PLY of the points in F, relative to the folder ("areas/area_00.ply")
  std::string hash;        ///< content hash of that PLY as written (content_hash); the fit stage checks it
  RigidTransform frame;    ///< F → object frame, mm
};

/// One example grasp as clusters.json lists it.
struct ClustersGrasp {
  std::string object;     ///< the object's name
  std::size_t index = 0;  ///< index in the object's grasp list
  Grasp grasp;            ///< contacts, normals and finger direction after snapping, object frame, mm
};

/// The pad the contact areas were cut with, mm.
struct ClustersFingertip {
  double width_mm = 0;     ///< w, along X^F
  double length_mm = 0;    ///< l, along Y^F
  double depth_mm = 0;     ///< contact cuboid depth h
  double sampling_mm = 0;  ///< surface sampling spacing of the objects
};

/// A whole clusters.json.
struct ClustersFile {
  std::filesystem::path path;    ///< the file read, or empty
  std::string tipforge_version;  ///< version that wrote it
  std::string job_path;          ///< the job it came from
  std::string job_hash;          ///< hash of that job file
  /// The files the areas were made from: the job ("job") and each object's mesh ("object"), hashed.
  std::vector<InputRecord> inputs;
  std::uint64_t seed = 1;                ///< job seed
  ClustersFingertip fingertip;           ///< pad and sampling
  std::vector<ClustersArea> areas;       ///< the contact areas, in job order
  std::vector<ClustersGrasp> grasps;     ///< the example grasps, object by object
  Eigen::MatrixXd difference;            ///< N×N γ(C_i, C_j) (eq. 3), mm²
  std::vector<double> w;                 ///< W(K) for K = 1 … Kmax (eq. 4), mm²
  ElbowResult elbow;                     ///< the elbow rule's choice
  int k = 1;                             ///< chosen K
  KSource k_source = KSource::elbow;     ///< who chose it
  ClusteringResult chosen;               ///< the result for the chosen K (k, relative_gap, class_sizes, w,
                                         ///< initial_upper_bound and stop_reason are not stored at the top)
  double sweep_time_s = 0;               ///< wall time of the whole K sweep, s
  std::vector<ClusteringResult> per_k;   ///< the result of every K clustered (relative_gap is not stored)
  std::string elbow_plot = "elbow.svg";  ///< the W(K) plot, relative to the folder
  double time_s = 0;                     ///< wall time of the cluster stage, s
};

/// Reads clusters.json (not the area PLY files it names).
/// \throws IoError when the file cannot be read; InvalidInput naming the file and field when it is
///         not valid JSON, not a tipforge.clusters/1 document, lacks a field, or its assignment does
///         not give every area a class in 0 … K−1
[[nodiscard]] ClustersFile load_clusters(const std::filesystem::path& path);

/// Writes `clusters` to `path` atomically (pretty-printed, keys sorted).
/// \throws IoError when the file cannot be written
void write_clusters(const std::filesystem::path& path, const ClustersFile& clusters);

}  // namespace tipforge
