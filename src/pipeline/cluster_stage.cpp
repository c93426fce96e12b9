#include "tipforge/pipeline/cluster_stage.hpp"

#include "json_util.hpp"
#include "tipforge/contact/difference.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/report/plots.hpp"

#include <chrono>
#include <cstdio>
#include <map>
#include <sstream>

namespace tipforge {
namespace {

ClusteringOptions clustering_options(const Job& job) {
  ClusteringOptions options;
  for (ClusteringSearch search : {ClusteringSearch::automatic, ClusteringSearch::branch_and_bound,
                                  ClusteringSearch::branch_and_price, ClusteringSearch::uniform_cost})
    if (job.cluster.search == to_string(search)) options.search = search;
  if (job.cluster.node_limit) options.node_limit = *job.cluster.node_limit;
  if (job.cluster.time_limit_s) options.time_limit_s = *job.cluster.time_limit_s;
  options.seed = job.seed;
  return options;
}

nlohmann::json result_json(const ClusteringResult& r) {
  return {{"K", r.k},
          {"assignment", r.assignment},
          {"class_sizes", r.class_sizes},
          {"objective", r.objective},
          {"W", r.w},
          {"lower_bound", r.lower_bound},
          {"gap", r.gap},
          {"optimal", r.optimal},
          {"method", r.method},
          {"bp_nodes", r.bp_nodes},
          {"columns", r.columns},
          {"stop_reason", r.stop_reason},
          {"initial_upper_bound", r.initial_upper_bound},
          {"nodes_expanded", r.nodes_expanded},
          {"time_s", r.time_s}};
}

}  // namespace

std::string area_id(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "area_%02zu", index);
  return buffer;
}

ClusterStageResult run_cluster_stage(const Job& job, const std::filesystem::path& out_dir,
                                     const ClusterStageOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ClusterStageResult result;
  log_info("loading and sampling " + std::to_string(job.objects.size()) + " objects");
  const std::vector<LoadedObject> objects = load_objects(job);
  result.contacts = extract_contact_areas(objects, contact_options_from_job(job));
  const auto& areas = result.contacts.areas;
  const int n = static_cast<int>(areas.size());
  if (n == 0) throw InvalidInput(job.path.string() + ": objects: the job gives no contact area to cluster");
  if (job.cluster.k && *job.cluster.k > n) {
    throw InvalidInput(job.path.string() + ": cluster.k: K = " + std::to_string(*job.cluster.k) +
                       " exceeds the number of contact areas (" + std::to_string(n) + ")");
  }
  log_info("difference matrix of " + std::to_string(n) + " contact areas");
  DifferenceOptions difference_options;
  difference_options.threads = options.threads;
  result.difference = difference_matrix(areas, difference_options);

  const int k_max = std::min(job.cluster.k_max, n);
  log_info("exact clustering for K = 1 .. " + std::to_string(k_max));
  result.sweep = cluster_all_k(result.difference, k_max, clustering_options(job));
  result.elbow = select_elbow_k(result.sweep);
  if (!result.elbow.unproven_used.empty()) log_warning("elbow: " + result.elbow.reason);
  if (job.cluster.k) {
    result.k = *job.cluster.k;
    result.k_source = "job";
    if (result.k > k_max) {
      // The job fixed a K beyond Kmax: cluster it too so the chosen result exists.
      result.sweep.results.push_back(cluster_areas(result.difference, result.k, clustering_options(job)));
    }
  } else {
    result.k = result.elbow.k;
    result.k_source = "elbow";
  }
  const ClusteringResult& chosen =
      result.k <= k_max ? result.sweep.results[static_cast<std::size_t>(result.k - 1)] : result.sweep.results.back();
  if (!chosen.optimal) {
    log_warning("clustering for K = " + std::to_string(result.k) + " stopped at the " + chosen.stop_reason +
                " and is not proven optimal (gap " + std::to_string(chosen.gap) + ")");
  }

  // Outputs: the areas first, clusters.json last (it is what later stages look for).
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
  write_elbow_plot(out_dir / "elbow.svg", result.sweep.w, std::min(result.k, k_max));

  nlohmann::json doc;
  doc["schema"] = "tipforge.clusters/1";
  doc["tipforge_version"] = version();
  doc["job"] = {{"path", job.path.string()}, {"hash", job.hash}, {"seed", job.seed}};
  doc["fingertip"] = {{"width_mm", job.fingertip.width_mm},
                      {"length_mm", job.fingertip.length_mm},
                      {"depth_mm", job.fingertip.depth_mm},
                      {"sampling_mm", job.fingertip.sampling_mm}};
  nlohmann::json area_list = nlohmann::json::array();
  for (std::size_t i = 0; i < areas.size(); ++i) {
    const ContactArea& a = areas[i];
    area_list.push_back({{"id", area_id(i)},
                         {"index", i},
                         {"object", a.object},
                         {"grasp", a.grasp_index},
                         {"finger", a.finger},
                         {"label", a.label},
                         {"points", a.size()},
                         {"file", result.area_files[i]},
                         {"frame", json_matrix(a.frame.matrix())}});
  }
  doc["areas"] = area_list;
  nlohmann::json grasps = nlohmann::json::array();
  for (const ObjectGrasps& og : result.contacts.objects) {
    for (std::size_t g = 0; g < og.grasps.size(); ++g) {
      const Grasp& grasp = og.grasps[g];
      grasps.push_back({{"object", og.object},
                        {"grasp", g},
                        {"label", grasp.label},
                        {"automatic", grasp.automatic},
                        {"c1", json_vector(grasp.c1)},
                        {"c2", json_vector(grasp.c2)},
                        {"n1", json_vector(grasp.n1)},
                        {"n2", json_vector(grasp.n2)},
                        {"t", json_vector(grasp.t)},
                        {"width_mm", (grasp.c2 - grasp.c1).norm()}});
    }
  }
  doc["grasps"] = grasps;
  doc["difference"] = json_matrix(result.difference);
  doc["W"] = result.sweep.w;
  doc["elbow"] = {{"k", result.elbow.k}, {"distance", result.elbow.distance}, {"reason", result.elbow.reason}};
  doc["K"] = result.k;
  doc["K_source"] = result.k_source;
  doc["assignment"] = chosen.assignment;
  doc["objective"] = chosen.objective;
  doc["optimal"] = chosen.optimal;
  doc["lower_bound"] = chosen.lower_bound;
  doc["gap"] = chosen.gap;
  doc["search"] = {{"method", to_string(chosen.search)},
                   {"nodes_expanded", chosen.nodes_expanded},
                   {"time_s", chosen.time_s},
                   {"sweep_time_s", result.sweep.time_s}};
  nlohmann::json per_k = nlohmann::json::array();
  for (const ClusteringResult& r : result.sweep.results) per_k.push_back(result_json(r));
  doc["per_k"] = per_k;
  doc["elbow_plot"] = "elbow.svg";
  doc["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_text_file_atomically(out_dir / "clusters.json", doc.dump(2) + "\n");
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
  const ClusteringResult& chosen = result.k <= static_cast<int>(result.sweep.w.size())
                                       ? result.sweep.results[static_cast<std::size_t>(result.k - 1)]
                                       : result.sweep.results.back();
  out << "chosen K = " << result.k << " (" << (result.k_source == "job" ? "fixed by the job" : "elbow") << "), "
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
