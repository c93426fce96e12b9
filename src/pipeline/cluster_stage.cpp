#include "tipforge/pipeline/cluster_stage.hpp"

#include "tipforge/contact/difference.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/stopwatch.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/report/plots.hpp"

#include <cstdio>
#include <map>
#include <sstream>

namespace tipforge {
namespace {

ClusteringOptions clustering_options(const Job& job) {
  ClusteringOptions options;
  options.search = from_string<ClusteringSearch>(job.cluster.search, job.path.string() + ": cluster.search");
  if (job.cluster.node_limit) options.node_limit = *job.cluster.node_limit;
  if (job.cluster.time_limit_s) options.time_limit_s = *job.cluster.time_limit_s;
  if (job.cluster.gap) options.relative_gap_goal = *job.cluster.gap;
  options.seed = job.seed;
  return options;
}

// The contact areas of the job, checked against its K.
ContactSet job_contact_areas(const Job& job) {
  log_info("loading and sampling " + std::to_string(job.objects.size()) + " objects");
  const std::vector<LoadedObject> objects = load_objects(job);
  ContactSet contacts = extract_contact_areas(objects, contact_options_from_job(job));
  const int n = static_cast<int>(contacts.areas.size());
  if (n == 0) throw InvalidInput(job.path.string() + ": objects: the job gives no contact area to cluster");
  if (job.cluster.k && *job.cluster.k > n) {
    throw InvalidInput(job.path.string() + ": cluster.k: K = " + std::to_string(*job.cluster.k) +
                       " exceeds the number of contact areas (" + std::to_string(n) + ")");
  }
  return contacts;
}

// Exact clustering for K = 1 … Kmax, then K from the job or the elbow.
void choose_primitives(const Job& job, ClusterStageResult& result) {
  const int k_max = std::min(job.cluster.k_max, static_cast<int>(result.contacts.areas.size()));
  log_info("exact clustering for K = 1 .. " + std::to_string(k_max));
  result.sweep = cluster_all_k(result.difference, k_max, clustering_options(job));
  result.elbow = select_elbow_k(result.sweep);
  if (!result.elbow.unproven_used.empty()) log_warning("elbow: " + result.elbow.reason);
  if (job.cluster.k) {
    result.k = *job.cluster.k;
    result.k_source = KSource::job;
    if (result.k > k_max) {
      // The job fixed a K beyond Kmax: cluster it too so the chosen result exists.
      result.sweep.results.push_back(cluster_areas(result.difference, result.k, clustering_options(job)));
    }
  } else {
    result.k = result.elbow.k;
    result.k_source = KSource::elbow;
  }
  const ClusteringResult& chosen = result.chosen();
  if (!chosen.optimal) {
    log_warning("clustering for K = " + std::to_string(result.k) + " stopped at the " + chosen.stop_reason +
                " and is not proven optimal (gap " + std::to_string(chosen.gap) + ")");
  }
}

// The clusters.json record of a finished stage.
ClustersFile clusters_record(const Job& job, const ClusterStageResult& result, const std::filesystem::path& out_dir,
                             double time_s) {
  ClustersFile file;
  file.tipforge_version = version();
  file.job_path = job.path.string();
  file.job_hash = job.hash;
  file.seed = job.seed;
  file.inputs.push_back({"job", job.path.string(), job.hash});
  for (const ObjectSpec& object : job.objects) {
    if (!object.mesh.empty()) file.inputs.push_back({"object", object.mesh.string(), file_content_hash(object.mesh)});
  }
  file.fingertip = {job.fingertip.width_mm, job.fingertip.length_mm, job.fingertip.depth_mm, job.fingertip.sampling_mm};
  const auto& areas = result.contacts.areas;
  for (std::size_t i = 0; i < areas.size(); ++i) {
    const ContactArea& a = areas[i];
    file.areas.push_back({area_id(i), i, a.object, a.grasp_index, a.finger, a.label, a.size(), result.area_files[i],
                          file_content_hash(out_dir / result.area_files[i]), a.frame});
  }
  for (const ObjectGrasps& og : result.contacts.objects) {
    for (std::size_t g = 0; g < og.grasps.size(); ++g) file.grasps.push_back({og.object, g, og.grasps[g]});
  }
  file.difference = result.difference;
  file.w = result.sweep.w;
  file.elbow = result.elbow;
  file.k = result.k;
  file.k_source = result.k_source;
  file.chosen = result.chosen();
  file.sweep_time_s = result.sweep.time_s;
  file.per_k = result.sweep.results;
  file.elbow_plot = "elbow.svg";
  file.time_s = time_s;
  return file;
}

// The areas first, clusters.json last (it is what later stages look for).
void write_cluster_outputs(const Job& job, const std::filesystem::path& out_dir, ClusterStageResult& result,
                           const Stopwatch& clock) {
  const auto& areas = result.contacts.areas;
  for (std::size_t i = 0; i < areas.size(); ++i) {
    const std::string file = "areas/" + area_id(i) + ".ply";
    PointCloud cloud;
    cloud.points = areas[i].points;
    cloud.normals = areas[i].normals;
    write_point_cloud_ply(out_dir / file, cloud, {},
                          {"tipforge contact area " + area_id(i) + " (" + areas[i].describe() + ")",
                           "points in the fingertip frame F, mm"});
    result.area_files.push_back(file);
  }
  const int k_max = std::min(job.cluster.k_max, static_cast<int>(areas.size()));
  write_elbow_plot(out_dir / "elbow.svg", result.sweep.w, std::min(result.k, k_max));
  result.file = clusters_record(job, result, out_dir, clock.seconds());
  result.file.path = out_dir / "clusters.json";
  write_clusters(result.file.path, result.file);
}

}  // namespace

const ClusteringResult& ClusterStageResult::chosen() const {
  return k <= static_cast<int>(sweep.w.size()) ? sweep.results[static_cast<std::size_t>(k - 1)] : sweep.results.back();
}

std::string area_id(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "area_%02zu", index);
  return buffer;
}

ClusterStageResult run_cluster_stage(const Job& job, const std::filesystem::path& out_dir,
                                     const ClusterStageOptions& options) {
  const Stopwatch clock;
  ClusterStageResult result;
  result.contacts = job_contact_areas(job);
  log_info("difference matrix of " + std::to_string(result.contacts.areas.size()) + " contact areas");
  DifferenceOptions difference_options;
  difference_options.threads = options.threads;
  result.difference = difference_matrix(result.contacts.areas, difference_options);
  choose_primitives(job, result);
  write_cluster_outputs(job, out_dir, result, clock);
  return result;
}

std::string format_cluster_summary(const ClusterStageResult& result) {
  std::ostringstream out;
  const auto& areas = result.contacts.areas;
  out << areas.size() << " contact areas from " << result.contacts.objects.size() << " objects\n";
  out << "W(K):";
  for (std::size_t k = 0; k < result.sweep.w.size(); ++k) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "  K=%zu %.4g", k + 1, result.sweep.w[k]);
    out << buffer;
  }
  out << " (mm^2)\n";
  const ClusteringResult& chosen = result.chosen();
  out << "chosen K = " << result.k << " (" << (result.k_source == KSource::job ? "fixed by the job" : "elbow") << "), "
      << (chosen.optimal ? "proven optimal" : "NOT proven optimal") << ", objective " << chosen.objective << " mm^2, "
      << chosen.nodes_expanded << " nodes, " << chosen.time_s * 1000.0 << " ms\n";
  for (int c = 0; c < result.k; ++c) {
    std::map<std::string, int> labels;
    std::string members;
    for (std::size_t i = 0; i < areas.size(); ++i) {
      if (chosen.assignment[i] != c) continue;
      ++labels[areas[i].label.empty() ? "-" : areas[i].label];
      members += (members.empty() ? "" : " ") + area_id(i);
    }
    out << "  class " << c << ": ";
    bool first = true;
    for (const auto& [label, count] : labels) {
      out << (first ? "" : ", ") << count << "x " << label;
      first = false;
    }
    out << "  [" << members << "]\n";
  }
  return out.str();
}

}  // namespace tipforge
