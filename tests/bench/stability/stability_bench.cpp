// Stability benchmarks. Run: build/tests/bench/stability/stability_bench
// Inputs built in code: a cylinder of radius 20 mm (128 segments, 1.0 mm edges, about 19,000
// triangles) held across its axis by two 15 × 20 mm pads on the planner's 0.5 mm grid (31 × 41 =
// 1,271 points each): flat pads (a line contact, about 250 contacts) and cradles of radius 20 mm
// that wrap it (every point in contact: 2,542 contacts, 20,336 cone columns).
#include "stability_internal.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/stability/stability.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace tipforge {
namespace {

constexpr double kRadius = 20.0;

const StabilityObject& cylinder() {
  static const StabilityObject object(make_cylinder(kRadius, 80, 128, 1.0));
  return object;
}

/// Pads on x = ∓R facing the axis, the finger along the cylinder's axis (world Z); `cradle`: the
/// pad surface is the cylinder itself (S(x) = R − sqrt(R² − x²)), else flat.
StabilityGrasp grasp(bool cradle) {
  StabilityGrasp g;
  const int nx = 31;
  const int ny = 41;
  std::vector<double> heights;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = -7.5 + 15.0 * i / (nx - 1);
      heights.push_back(cradle ? kRadius - std::sqrt(kRadius * kRadius - x * x) : 0.0);
    }
  }
  for (int f = 0; f < 2; ++f) {
    const double side = f == 0 ? -1.0 : 1.0;
    const RigidTransform frame = frame_from_z_and_y(Eigen::Vector3d(side * kRadius, 0, 0), Eigen::Vector3d(-side, 0, 0),
                                                    Eigen::Vector3d::UnitZ());
    g.pads[static_cast<std::size_t>(f)] = placed_pad_from_grid(frame, nx, ny, 15, 20, heights, 0.0);
  }
  g.gripper_pose = frame_from_z_and_y(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  return g;
}

void report(benchmark::State& state, const StabilityResult& r) {
  state.counters["contacts"] = static_cast<double>(r.contacts[0] + r.contacts[1]);
  state.counters["columns"] = static_cast<double>(r.lp_columns);
  state.counters["generated"] = static_cast<double>(r.lp_generated);
  state.counters["min_n"] = r.min_n;
}

void stability_cradle(benchmark::State& state) {
  const StabilityGrasp g = grasp(true);
  StabilityResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = grasp_stability(cylinder(), g));
  report(state, r);
}

void stability_flat(benchmark::State& state) {
  const StabilityGrasp g = grasp(false);
  StabilityResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = grasp_stability(cylinder(), g));
  report(state, r);
}

/// The six LPs alone on the cradle's 2,542 contacts (contacts found once, outside the loop).
void lps_cradle(benchmark::State& state) {
  const StabilityOptions options;
  const stability_detail::PullProblem problem = stability_detail::pull_problem(cylinder(), grasp(true), options);
  stability_detail::PullSolution s;
  for (auto _ : state) benchmark::DoNotOptimize(s = stability_detail::solve_pulls(problem, options));
  state.counters["contacts"] = static_cast<double>(problem.contacts.size());
  state.counters["generated"] = static_cast<double>(s.generated);
}

void robustness_cradle_32(benchmark::State& state) {
  const StabilityGrasp g = grasp(true);
  StabilityOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  RobustnessResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = grasp_robustness(cylinder(), g, options));
  state.counters["hold_fraction"] = r.hold_fraction;
}

BENCHMARK(stability_cradle)->Unit(benchmark::kMillisecond);
BENCHMARK(stability_flat)->Unit(benchmark::kMillisecond);
BENCHMARK(lps_cradle)->Unit(benchmark::kMillisecond);
BENCHMARK(robustness_cradle_32)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace tipforge
