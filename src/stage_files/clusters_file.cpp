#include "tipforge/stage_files/clusters_file.hpp"

#include "stage_json.hpp"

namespace tipforge {
namespace {

nlohmann::json clustering_result_json(const ClusteringResult& r) {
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

ClusteringResult read_clustering_result(const JsonNode& node) {
  ClusteringResult r;
  r.k = node["K"].get<int>("an integer");
  r.assignment = node["assignment"].get<std::vector<int>>("a list of class indices");
  r.class_sizes = node["class_sizes"].get<std::vector<int>>("a list of class sizes");
  r.objective = node["objective"].get<double>("a number (mm²)");
  r.w = node["W"].get<double>("a number (mm²)");
  r.lower_bound = node["lower_bound"].get<double>("a number (mm²)");
  r.gap = node["gap"].get<double>("a number (mm²)");
  r.optimal = node["optimal"].get<bool>("true or false");
  r.method = node.get_or<std::string>("method", "", "a string");
  r.bp_nodes = node.get_or<std::int64_t>("bp_nodes", 0, "an integer");
  r.columns = node.get_or<std::int64_t>("columns", 0, "an integer");
  r.stop_reason = node["stop_reason"].get<std::string>("a string");
  r.initial_upper_bound = node["initial_upper_bound"].get<double>("a number (mm²)");
  r.nodes_expanded = node["nodes_expanded"].get<std::int64_t>("an integer");
  r.time_s = node["time_s"].get<double>("a number (s)");
  return r;
}

template <typename E>
E read_choice(const JsonNode& node) {
  return from_string<E>(node.get<std::string>("a string"), node.file() + ": " + node.where());
}

nlohmann::json area_json(const ClustersArea& a) {
  return {{"id", a.id},         {"index", a.index},
          {"object", a.object}, {"grasp", a.grasp},
          {"finger", a.finger}, {"label", a.label},
          {"points", a.points}, {"file", a.file},
          {"hash", a.hash},     {"frame", json_matrix(a.frame.matrix())}};
}

RigidTransform read_frame(const JsonNode& node) {
  const auto rows = node.get<std::vector<std::vector<double>>>("a 4×4 matrix of numbers");
  if (rows.size() != 4 || rows[0].size() != 4 || rows[1].size() != 4 || rows[2].size() != 4) {
    node.fail("expected a 4×4 matrix (F → object frame, mm)");
  }
  RigidTransform frame;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) frame.rotation(r, c) = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    frame.translation(r) = rows[static_cast<std::size_t>(r)][3];
  }
  return frame;
}

ClustersArea read_area(const JsonNode& node) {
  ClustersArea a;
  a.id = node["id"].get<std::string>("a string");
  a.index = node["index"].get<std::size_t>("an index");
  a.object = node["object"].get<std::string>("a string");
  a.grasp = node["grasp"].get<std::size_t>("an index");
  a.finger = node["finger"].get<int>("1 or 2");
  a.label = node["label"].get<std::string>("a string");
  a.points = node["points"].get<std::size_t>("a point count");
  a.file = node["file"].get<std::string>("a file name");
  a.hash = read_hash(node["hash"]);
  a.frame = read_frame(node["frame"]);
  return a;
}

nlohmann::json grasp_json(const ClustersGrasp& g) {
  return {{"object", g.object},
          {"grasp", g.index},
          {"label", g.grasp.label},
          {"automatic", g.grasp.automatic},
          {"c1", json_vector(g.grasp.c1)},
          {"c2", json_vector(g.grasp.c2)},
          {"n1", json_vector(g.grasp.n1)},
          {"n2", json_vector(g.grasp.n2)},
          {"t", json_vector(g.grasp.t)},
          {"width_mm", (g.grasp.c2 - g.grasp.c1).norm()}};
}

ClustersGrasp read_grasp(const JsonNode& node) {
  ClustersGrasp g;
  g.object = node["object"].get<std::string>("a string");
  g.index = node["grasp"].get<std::size_t>("an index");
  g.grasp.label = node["label"].get<std::string>("a string");
  g.grasp.automatic = node["automatic"].get<bool>("true or false");
  g.grasp.c1 = read_vector3(node["c1"]);
  g.grasp.c2 = read_vector3(node["c2"]);
  g.grasp.n1 = read_vector3(node["n1"]);
  g.grasp.n2 = read_vector3(node["n2"]);
  g.grasp.t = read_vector3(node["t"]);
  return g;
}

Eigen::MatrixXd read_difference(const JsonNode& node, std::size_t n) {
  const auto rows = node.get<std::vector<std::vector<double>>>("an N×N matrix of numbers (mm²)");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  if (rows.size() != n) node.fail("expected " + std::to_string(n) + " rows, one per area");
  for (std::size_t r = 0; r < n; ++r) {
    if (rows[r].size() != n) node.fail("expected " + std::to_string(n) + " columns in row " + std::to_string(r));
    for (std::size_t c = 0; c < n; ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  }
  return m;
}

void read_chosen(const JsonNode& doc, ClustersFile& clusters) {
  ClusteringResult& chosen = clusters.chosen;
  chosen.k = clusters.k;
  chosen.assignment = doc["assignment"].get<std::vector<int>>("a list of class indices");
  chosen.objective = doc["objective"].get<double>("a number (mm²)");
  chosen.optimal = doc["optimal"].get<bool>("true or false");
  chosen.lower_bound = doc["lower_bound"].get<double>("a number (mm²)");
  chosen.gap = doc["gap"].get<double>("a number (mm²)");
  const JsonNode search = doc["search"];
  chosen.search = read_choice<ClusteringSearch>(search["method"]);
  chosen.nodes_expanded = search["nodes_expanded"].get<std::int64_t>("an integer");
  chosen.time_s = search["time_s"].get<double>("a number (s)");
  clusters.sweep_time_s = search["sweep_time_s"].get<double>("a number (s)");
  if (chosen.assignment.size() != clusters.areas.size()) {
    doc["assignment"].fail("expected one class index per area (" + std::to_string(clusters.areas.size()) + ")");
  }
  for (std::size_t i = 0; i < chosen.assignment.size(); ++i) {
    if (chosen.assignment[i] < 0 || chosen.assignment[i] >= clusters.k) {
      doc["assignment"][i].fail("expected a class index in 0.." + std::to_string(clusters.k - 1));
    }
  }
}

}  // namespace

const char* to_string(KSource source) {
  return enum_name(source).data();
}

ClustersFile load_clusters(const std::filesystem::path& path) {
  const nlohmann::json json = parse_stage_file(path, clusters_schema);
  const JsonNode doc(json, path.string());
  ClustersFile clusters;
  clusters.path = path;
  clusters.tipforge_version = doc.get_or<std::string>("tipforge_version", "", "a string");
  if (doc.has("job")) {
    const JsonNode job = doc["job"];
    clusters.job_path = job.get_or<std::string>("path", "", "a string");
    clusters.job_hash = job.get_or<std::string>("hash", "", "a string");
    clusters.seed = job.get_or<std::uint64_t>("seed", 1, "a whole number");
  }
  clusters.inputs = read_inputs(doc["inputs"]);
  const JsonNode fingertip = doc["fingertip"];
  clusters.fingertip.width_mm = fingertip["width_mm"].get<double>("a number (mm)");
  clusters.fingertip.length_mm = fingertip["length_mm"].get<double>("a number (mm)");
  clusters.fingertip.depth_mm = fingertip["depth_mm"].get<double>("a number (mm)");
  clusters.fingertip.sampling_mm = fingertip["sampling_mm"].get<double>("a number (mm)");
  const JsonNode areas = doc["areas"];
  for (std::size_t i = 0; i < areas.size(); ++i) clusters.areas.push_back(read_area(areas[i]));
  const JsonNode grasps = doc["grasps"];
  for (std::size_t i = 0; i < grasps.size(); ++i) clusters.grasps.push_back(read_grasp(grasps[i]));
  clusters.difference = read_difference(doc["difference"], clusters.areas.size());
  clusters.w = doc["W"].get<std::vector<double>>("a list of numbers (mm²)");
  const JsonNode elbow = doc["elbow"];
  clusters.elbow.k = elbow["k"].get<int>("an integer");
  clusters.elbow.distance = elbow["distance"].get<std::vector<double>>("a list of numbers");
  clusters.elbow.reason = elbow["reason"].get<std::string>("a string");
  clusters.k = doc["K"].get<int>("an integer");
  if (clusters.k < 1) doc["K"].fail("expected K ≥ 1, got " + std::to_string(clusters.k));
  clusters.k_source = read_choice<KSource>(doc["K_source"]);
  read_chosen(doc, clusters);
  const JsonNode per_k = doc["per_k"];
  for (std::size_t i = 0; i < per_k.size(); ++i) clusters.per_k.push_back(read_clustering_result(per_k[i]));
  clusters.elbow_plot = doc.get_or<std::string>("elbow_plot", "", "a file name");
  clusters.time_s = doc.get_or("time_s", 0.0, "a number (s)");
  return clusters;
}

void write_clusters(const std::filesystem::path& path, const ClustersFile& clusters) {
  nlohmann::json doc;
  doc["schema"] = clusters_schema;
  doc["tipforge_version"] = clusters.tipforge_version;
  doc["job"] = {{"path", clusters.job_path}, {"hash", clusters.job_hash}, {"seed", clusters.seed}};
  doc["inputs"] = inputs_json(clusters.inputs);
  doc["fingertip"] = {{"width_mm", clusters.fingertip.width_mm},
                      {"length_mm", clusters.fingertip.length_mm},
                      {"depth_mm", clusters.fingertip.depth_mm},
                      {"sampling_mm", clusters.fingertip.sampling_mm}};
  doc["areas"] = nlohmann::json::array();
  for (const ClustersArea& a : clusters.areas) doc["areas"].push_back(area_json(a));
  doc["grasps"] = nlohmann::json::array();
  for (const ClustersGrasp& g : clusters.grasps) doc["grasps"].push_back(grasp_json(g));
  doc["difference"] = json_matrix(clusters.difference);
  doc["W"] = clusters.w;
  doc["elbow"] = {{"k", clusters.elbow.k}, {"distance", clusters.elbow.distance}, {"reason", clusters.elbow.reason}};
  doc["K"] = clusters.k;
  doc["K_source"] = to_string(clusters.k_source);
  const ClusteringResult& chosen = clusters.chosen;
  doc["assignment"] = chosen.assignment;
  doc["objective"] = chosen.objective;
  doc["optimal"] = chosen.optimal;
  doc["lower_bound"] = chosen.lower_bound;
  doc["gap"] = chosen.gap;
  doc["search"] = {{"method", to_string(chosen.search)},
                   {"nodes_expanded", chosen.nodes_expanded},
                   {"time_s", chosen.time_s},
                   {"sweep_time_s", clusters.sweep_time_s}};
  doc["per_k"] = nlohmann::json::array();
  for (const ClusteringResult& r : clusters.per_k) doc["per_k"].push_back(clustering_result_json(r));
  doc["elbow_plot"] = clusters.elbow_plot;
  doc["time_s"] = clusters.time_s;
  write_stage_file(path, doc);
}

}  // namespace tipforge
