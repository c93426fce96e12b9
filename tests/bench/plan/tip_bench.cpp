// The τ nearest-node search of γ (eq. 3), the planner's innermost loop: one query per contact-area
// point per candidate. Tips built in code (no shared data): a curved pad of the Baxter size
// (15 × 20 mm) and of the Robotiq 2F-85 size (22 × 38 mm) on the planner's 0.5 mm τ grid; queries
// spread over the pad with heights off the surface drawn from N(0, 1.5 mm), as contact areas are.
// Reports nanoseconds per query (items per second). The kd_tree_* runs answer the same queries with
// nanoflann's k-d tree over the nodes (KdTree), the alternative the grid index was chosen over.
#include "plan_internal.hpp"
#include "tipforge/fit/surface_fit.hpp"
#include "tipforge/geometry/kd_tree.hpp"
#include "tipforge/solid/mount.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace tipforge {
namespace {

const MountTemplate& mount() {
  static const MountTemplate m =
      load_mount_template(std::string(TIPFORGE_SOURCE_DIR) + "/templates/mounts/baxter_electric.yaml");
  return m;
}

/// A saddle cradle of the given pad size at τ spacing `resolution`.
PlanTip curved_tip(const PadSize& pad, double resolution) {
  Eigen::Matrix4d h;
  h << 3.0, 0.5, 0.5, 3.0,   //
      0.4, -1.5, -1.5, 0.4,  //
      0.4, -1.5, -1.5, 0.4,  //
      3.0, 0.5, 0.5, 3.0;
  return plan_tip_from_patch("saddle", BezierPatch::from_heights(pad, h), 10.0, mount(),
                             PlanTipOptions{resolution, 0.2});
}

/// Queries spread over the pad, heights off the surface from N(0, 1.5 mm).
std::vector<Eigen::Vector3d> queries_over(const PlanTip& tip, const PadSize& pad) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-0.5 * pad.width_mm, 0.5 * pad.width_mm);
  std::uniform_real_distribution<double> uy(-0.5 * pad.length_mm, 0.5 * pad.length_mm);
  std::normal_distribution<double> gap(0.0, 1.5);
  std::vector<Eigen::Vector3d> queries(20000);
  for (Eigen::Vector3d& q : queries) {
    q.x() = ux(rng);
    q.y() = uy(rng);
    q.z() = tip.height_at(q.x(), q.y()) + gap(rng);
  }
  return queries;
}

void nearest_nodes(benchmark::State& state, const PadSize& pad, double resolution) {
  const PlanTip tip = curved_tip(pad, resolution);
  const std::vector<Eigen::Vector3d> queries = queries_over(tip, pad);
  std::size_t sum = 0;
  for (auto _ : state) {
    for (const Eigen::Vector3d& q : queries) sum += tip.index->nearest_index(q.x(), q.y(), q.z());
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size()));
  state.counters["nodes"] = static_cast<double>(tip.sample_count());
}

/// The same queries against nanoflann's k-d tree over the τ nodes (KdTree: the same nearest node,
/// ties to the lowest index), the alternative to the grid index.
void nearest_nodes_kd_tree(benchmark::State& state, const PadSize& pad, double resolution) {
  const PlanTip tip = curved_tip(pad, resolution);
  const std::vector<Eigen::Vector3d> queries = queries_over(tip, pad);
  const KdTree tree(tip.samples());
  std::size_t sum = 0;
  for (auto _ : state) {
    for (const Eigen::Vector3d& q : queries) sum += tree.nearest(q).index;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size()));
  state.counters["nodes"] = static_cast<double>(tip.sample_count());
}

void nearest_nodes_baxter_pad(benchmark::State& state) {
  nearest_nodes(state, PadSize{15.0, 20.0}, 0.5);
}
void nearest_nodes_2f85_pad(benchmark::State& state) {
  nearest_nodes(state, PadSize{22.0, 38.0}, 0.5);
}
void nearest_nodes_2f85_pad_default_tau(benchmark::State& state) {  // 0.75 mm, as planned
  nearest_nodes(state, PadSize{22.0, 38.0}, default_tau_resolution(PadSize{22.0, 38.0}));
}
void kd_tree_baxter_pad(benchmark::State& state) {
  nearest_nodes_kd_tree(state, PadSize{15.0, 20.0}, 0.5);
}
void kd_tree_2f85_pad_default_tau(benchmark::State& state) {
  nearest_nodes_kd_tree(state, PadSize{22.0, 38.0}, default_tau_resolution(PadSize{22.0, 38.0}));
}

BENCHMARK(nearest_nodes_baxter_pad)->Unit(benchmark::kMicrosecond);
BENCHMARK(nearest_nodes_2f85_pad)->Unit(benchmark::kMicrosecond);
BENCHMARK(nearest_nodes_2f85_pad_default_tau)->Unit(benchmark::kMicrosecond);
BENCHMARK(kd_tree_baxter_pad)->Unit(benchmark::kMicrosecond);
BENCHMARK(kd_tree_2f85_pad_default_tau)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tipforge
