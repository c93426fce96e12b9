// Exact clustering benchmarks (paper §III-B, Algorithm 1).
//   sweep12: 12 areas with 3 planted groups, exact clustering for every K = 1 … 6 (target ≤ 20 ms).
//   exact30: 30 areas with 4 planted groups + noise, K = 4 (target ≤ 5 s, proven optimal).
//   real30: the difference matrix of a real run (30 contact areas from automatic grasps on training
//           shapes and YCB objects), K = 4 (target ≤ 5 s, proven optimal; optimum 423.08601…);
//           K = 3, 5, 6 show the rest of the sweep; search 2 = branch-and-price, 3 = automatic.
//   real_large: 60 and 108 real contact areas (real60_job.yaml, real108_job.yaml), one K each
//               (search 2 = branch-and-price alone, 3 = automatic).
//   real_nodes: branch-and-price on them with a node limit (the same work whatever the load).
//   real_sweep: the whole sweep K = 1 … 6 on them as `tipforge cluster` runs it, on 2 threads.
// Counters: nodes = nodes expanded, optimal = 1 when proven, rel_gap = relative gap at the limit;
// real_large and real_sweep also: cpu_s = this process's CPU (all threads), csdp_cpu_s = the CPU
// of the csdp child processes (the semidefinite bound), peak_rss_mb = the larger peak RSS of the two.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "tipforge/cluster/clustering.hpp"

namespace {

// Areas around `groups` centres in R³ (σ = `spread`, centres ~ N(0, 8²) per axis); difference =
// squared distance + uniform noise in [0, noise). Seeded, so every run sees the same matrix.
Eigen::MatrixXd structured_matrix(int n, int groups, std::uint64_t seed, double spread, double noise) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(static_cast<std::size_t>(groups));
  for (int c = 0; c < groups; ++c) centres.emplace_back(8.0 * g(rng), 8.0 * g(rng), 8.0 * g(rng));
  std::vector<Eigen::Vector3d> x;
  x.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    x.push_back(centres[static_cast<std::size_t>(i % groups)] + spread * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  std::shuffle(x.begin(), x.end(), rng);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      d(i, j) = d(j, i) =
          (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).squaredNorm() + noise * u(rng);
  return d;
}

// A symmetric matrix from its strict upper triangle, row-major.
template <std::size_t size>
Eigen::MatrixXd from_upper(const double (&upper)[size], int n) {
  if (size != static_cast<std::size_t>(n) * static_cast<std::size_t>(n - 1) / 2) std::abort();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  std::size_t at = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) d(i, j) = d(j, i) = upper[at++];
  return d;
}

// The real instances (tests/bench/cluster/real*_upper.inc; real60 and real108 from the jobs
// real60_job.yaml and real108_job.yaml next to them).
Eigen::MatrixXd real_matrix() {
  static const double upper[] = {
#include "real30_upper.inc"
  };
  return from_upper(upper, 30);
}
Eigen::MatrixXd real60_matrix() {
  static const double upper[] = {
#include "real60_upper.inc"
  };
  return from_upper(upper, 60);
}
Eigen::MatrixXd real108_matrix() {
  static const double upper[] = {
#include "real108_upper.inc"
  };
  return from_upper(upper, 108);
}

// Search index of the benchmark arguments.
tipforge::ClusteringSearch search_of(int search) {
  switch (search) {
    case 0:
      return tipforge::ClusteringSearch::branch_and_bound;
    case 1:
      return tipforge::ClusteringSearch::uniform_cost;
    case 2:
      return tipforge::ClusteringSearch::branch_and_price;
    default:
      return tipforge::ClusteringSearch::automatic;
  }
}

tipforge::ClusteringOptions options_for(int search, std::int64_t node_limit) {
  tipforge::ClusteringOptions o;
  o.search = search_of(search);
  o.progress = false;
  o.node_limit = node_limit;
  o.time_limit_s = 0.0;
  return o;
}

// The search's figures as benchmark counters.
void record_search(benchmark::State& state, const tipforge::ClusteringResult& r) {
  state.counters["nodes"] = static_cast<double>(r.nodes_expanded);
  state.counters["optimal"] = r.optimal ? 1.0 : 0.0;
  state.counters["rel_gap"] = r.relative_gap;
  state.counters["objective"] = r.objective;
  state.counters["lower_bound"] = r.lower_bound;
  state.counters["bp_nodes"] = static_cast<double>(r.bp_nodes);
  state.counters["columns"] = static_cast<double>(r.columns);
}

// CPU seconds of this process (who = RUSAGE_SELF) or of its waited-for children (RUSAGE_CHILDREN).
double cpu_seconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Process and csdp CPU between construction and `record`, and the peak resident memory.
class CpuMeter {
 public:
  void record(benchmark::State& state) const {
    state.counters["cpu_s"] = cpu_seconds(RUSAGE_SELF) - self_;
    state.counters["csdp_cpu_s"] = cpu_seconds(RUSAGE_CHILDREN) - children_;
    rusage self{}, children{};
    getrusage(RUSAGE_SELF, &self);
    getrusage(RUSAGE_CHILDREN, &children);
    state.counters["peak_rss_mb"] = static_cast<double>(std::max(self.ru_maxrss, children.ru_maxrss)) / 1024.0;
  }

 private:
  double self_ = cpu_seconds(RUSAGE_SELF);
  double children_ = cpu_seconds(RUSAGE_CHILDREN);
};

// Arg 0: search (0 = branch_and_bound, 1 = uniform_cost).
void sweep12(benchmark::State& state) {
  const Eigen::MatrixXd d = structured_matrix(12, 3, 12, 1.0, 0.5);
  const auto o = options_for(static_cast<int>(state.range(0)), 0);
  std::int64_t nodes = 0;
  bool optimal = true;
  for (auto _ : state) {
    const tipforge::ClusteringSweep sweep = tipforge::cluster_all_k(d, 6, o);
    nodes = 0;
    for (const auto& r : sweep.results) nodes += r.nodes_expanded;
    optimal = sweep.all_optimal;
    benchmark::DoNotOptimize(sweep.w.data());
  }
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["optimal"] = optimal ? 1.0 : 0.0;
  state.SetLabel(o.search == tipforge::ClusteringSearch::branch_and_bound ? "branch_and_bound" : "uniform_cost");
}
BENCHMARK(sweep12)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Arg 0: search (0 = branch_and_bound, 1 = uniform_cost); arg 1: node limit (0 = unlimited); arg 2:
// spread σ of each group ×10 (centres ~ N(0, 8²) per axis, noise 0.5).
void exact30(benchmark::State& state) {
  const Eigen::MatrixXd d = structured_matrix(30, 4, 30, static_cast<double>(state.range(2)) / 10.0, 0.5);
  const auto o = options_for(static_cast<int>(state.range(0)), state.range(1));
  tipforge::ClusteringResult r;
  for (auto _ : state) {
    r = tipforge::cluster_areas(d, 4, o);
    benchmark::DoNotOptimize(r.assignment.data());
  }
  state.counters["nodes"] = static_cast<double>(r.nodes_expanded);
  state.counters["optimal"] = r.optimal ? 1.0 : 0.0;
  state.counters["rel_gap"] = r.relative_gap;
  state.counters["objective"] = r.objective;
  state.counters["initial_ub"] = r.initial_upper_bound;
  state.SetLabel(std::string(tipforge::to_string(r.search)) + " " + r.stop_reason);
}
// Spread 1: well separated groups; 3: touching; 5–6: overlapping (the hard end of "structured").
BENCHMARK(exact30)
    ->Args({0, 0, 10})
    ->Args({0, 0, 30})
    ->Args({0, 0, 50})
    ->Args({0, 0, 60})
    ->Args({1, 0, 10})
    ->Args({1, 0, 30})
    ->Args({1, 2'000'000, 50})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Arg 0: search (0 = branch_and_bound, 1 = uniform_cost); arg 1: node limit (0 = unlimited); arg 2: K.
void real30(benchmark::State& state) {
  const Eigen::MatrixXd d = real_matrix();
  const auto o = options_for(static_cast<int>(state.range(0)), state.range(1));
  tipforge::ClusteringResult r;
  for (auto _ : state) {
    r = tipforge::cluster_areas(d, static_cast<int>(state.range(2)), o);
    benchmark::DoNotOptimize(r.assignment.data());
  }
  record_search(state, r);
  state.SetLabel(std::string(tipforge::to_string(r.search)) + " " + r.stop_reason);
}
BENCHMARK(real30)
    ->ArgsProduct({{2, 3}, {0}, {1, 2, 3, 4, 5, 6}})
    ->Args({0, 50'000'000, 4})
    ->Args({1, 20'000'000, 4})
    ->Args({0, 50'000'000, 3})
    ->Args({0, 50'000'000, 5})
    ->Args({0, 50'000'000, 6})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

namespace {

// Arg 0: instance (60 or 108); arg 1: search (as real30); arg 2: K; arg 3: time limit per K, s.
void real_large(benchmark::State& state) {
  const Eigen::MatrixXd d = state.range(0) == 60 ? real60_matrix() : real108_matrix();
  auto o = options_for(static_cast<int>(state.range(1)), 0);
  o.time_limit_s = static_cast<double>(state.range(3));
  tipforge::ClusteringResult r;
  const CpuMeter cpu;
  for (auto _ : state) {
    r = tipforge::cluster_areas(d, static_cast<int>(state.range(2)), o);
    benchmark::DoNotOptimize(r.assignment.data());
  }
  cpu.record(state);
  record_search(state, r);
  state.SetLabel(r.method + " " + r.stop_reason);
}
BENCHMARK(real_large)
    ->ArgsProduct({{60, 108}, {2, 3}, {1, 2, 3, 4, 5, 6}, {60}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Branch-and-price alone with a node limit instead of a time limit, so that the work done is the
// same on a loaded machine: CPU time per pricing node and the bound reached. Arg 0: instance (60 or
// 108); arg 1: K; arg 2: node limit; arg 3: ClusteringOptions::stabilise_after_nodes.
void real_nodes(benchmark::State& state) {
  const Eigen::MatrixXd d = state.range(0) == 60 ? real60_matrix() : real108_matrix();
  auto o = options_for(2, state.range(2));
  o.stabilise_after_nodes = state.range(3);
  tipforge::ClusteringResult r;
  for (auto _ : state) {
    r = tipforge::cluster_areas(d, static_cast<int>(state.range(1)), o);
    benchmark::DoNotOptimize(r.assignment.data());
  }
  record_search(state, r);
  state.counters["columns"] = static_cast<double>(r.columns);
  state.SetLabel(r.method + " " + r.stop_reason);
}
BENCHMARK(real_nodes)
    ->ArgsProduct({{60}, {2, 3}, {2'000'000}, {-1, 20'000}})
    ->Args({60, 3, 20'000'000, 20'000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The whole sweep K = 1 … 6 as `tipforge cluster` runs it (automatic, 60 s per K). Arg 0: instance
// (60 or 108); arg 1: threads; arg 2: ClusteringOptions::relative_gap_goal in units of 0.1 %
// (0 = prove every K; 10 = the job's `gap: 0.01`).
void real_sweep(benchmark::State& state) {
  const Eigen::MatrixXd d = state.range(0) == 60 ? real60_matrix() : real108_matrix();
  auto o = options_for(3, 0);
  o.time_limit_s = 60.0;
  o.threads = static_cast<int>(state.range(1));
  o.relative_gap_goal = 1e-3 * static_cast<double>(state.range(2));
  tipforge::ClusteringSweep sweep;
  const CpuMeter cpu;
  for (auto _ : state) {
    sweep = tipforge::cluster_all_k(d, 6, o);
    benchmark::DoNotOptimize(sweep.w.data());
  }
  cpu.record(state);
  int proven = 0;
  double worst_gap = 0.0;
  std::string methods;
  for (const auto& r : sweep.results) {
    proven += r.optimal ? 1 : 0;
    worst_gap = std::max(worst_gap, r.relative_gap);
    const std::string k = std::to_string(r.k);
    state.counters["K" + k + "_s"] = r.time_s;
    state.counters["K" + k + "_gap"] = r.relative_gap;
    methods += (methods.empty() ? "" : " ") + k + ":" + r.method;
  }
  state.SetLabel(methods);
  state.counters["proven_K"] = proven;
  state.counters["worst_rel_gap"] = worst_gap;
}
BENCHMARK(real_sweep)->ArgsProduct({{60, 108}, {2}, {0, 10}})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
