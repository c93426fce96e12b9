// Surface fit (eq. 10) of one contact primitive: 5 synthetic box-edge areas of 2,000 points each
// (z = |x − offset|·tan(angle) + tilt·y + N(0, 0.03 mm), angles 20° … 24°) over the 15 × 20 mm pad,
// at the default resolution 0.25 mm and the default smoothness weight (objective_mm2 is eq. 10,
// total_mm2 adds the smoothness term). Targets: height field ≤ 0.5 s, paper mode ≤ 2 s.

#include "tipforge/fit/surface_fit.hpp"

#include "surface_fit_steps.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using tipforge::AreaPoints;

const tipforge::PadSize bench_pad{15.0, 20.0};

std::vector<AreaPoints> make_primitive(int areas, int points) {
  std::vector<AreaPoints> members;
  for (int a = 0; a < areas; ++a) {
    std::mt19937_64 rng(100 + static_cast<std::uint64_t>(a));
    std::uniform_real_distribution<double> x(-bench_pad.width_mm / 2, bench_pad.width_mm / 2);
    std::uniform_real_distribution<double> y(-bench_pad.length_mm / 2, bench_pad.length_mm / 2);
    std::normal_distribution<double> noise(0.0, 0.03);
    const double slope = std::tan((20.0 + a) * 3.14159265358979323846 / 180.0);
    const double offset = 0.2 * a - 0.4;
    const double tilt = 0.005 * a;
    AreaPoints area;
    for (int k = 0; k < points; ++k) {
      Eigen::Vector3d p(x(rng), y(rng), 0.0);
      p.z() = std::abs(p.x() - offset) * slope + tilt * p.y() + noise(rng);
      area.push_back(p);
    }
    members.push_back(std::move(area));
  }
  return members;
}

void run_fit(benchmark::State& state, tipforge::SurfaceParameterisation parameterisation) {
  const std::vector<AreaPoints> members = make_primitive(5, 2000);
  tipforge::FitOptions options;
  options.parameterisation = parameterisation;
  tipforge::FitResult result;
  for (auto _ : state) {
    result = tipforge::fit_primitive_surface(members, bench_pad, options);
    double objective = result.objective;
    benchmark::DoNotOptimize(objective);
  }
  state.counters["objective_start_mm2"] = result.objective_start;
  state.counters["objective_mm2"] = result.objective;
  state.counters["flat_mm2"] = result.flat.objective;
  state.counters["smoothness_energy"] = result.smoothness_energy;
  state.counters["total_mm2"] = result.total_objective;
  state.counters["outer_rounds"] = result.outer_rounds;
  state.counters["inner_evaluations"] = result.inner_evaluations;
}

void fit_height_field(benchmark::State& state) {
  run_fit(state, tipforge::SurfaceParameterisation::height_field);
}
void fit_paper(benchmark::State& state) {
  run_fit(state, tipforge::SurfaceParameterisation::paper);
}

void primitive_objective_5x2000(benchmark::State& state) {
  const std::vector<AreaPoints> members = make_primitive(5, 2000);
  const tipforge::BezierPatch start = tipforge::least_squares_height_field(members, bench_pad);
  for (auto _ : state) benchmark::DoNotOptimize(tipforge::primitive_objective(start, members, 0.25));
}

BENCHMARK(fit_height_field)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(fit_paper)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(primitive_objective_5x2000)->Unit(benchmark::kMillisecond);

}  // namespace
