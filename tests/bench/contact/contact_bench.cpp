// Difference matrix γ (eq. 3) of 100 synthetic contact areas of about 2,000 points each: flat,
// curved, edge-like and corner-like height fields over the 15 × 20 mm pad, with random sizes
// 1,800 … 2,200. Target: ≤ 1 s on 2 cores (threads = 2).

#include "tipforge/contact/difference.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using tipforge::ContactArea;

std::vector<ContactArea> make_areas(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-7.5, 7.5);
  std::uniform_real_distribution<double> uy(-10.0, 10.0);
  std::uniform_real_distribution<double> coefficient(0.0, 1.0);
  std::uniform_int_distribution<int> size(1800, 2200);
  std::vector<ContactArea> areas;
  for (int a = 0; a < count; ++a) {
    ContactArea area;
    area.object = "synthetic";
    area.grasp_index = static_cast<std::size_t>(a / 2);
    const int kind = a % 4;
    const double c = coefficient(rng);
    const int n = size(rng);
    while (static_cast<int>(area.points.size()) < n) {
      const double x = ux(rng);
      const double y = uy(rng);
      double z = 0.0;
      switch (kind) {
        case 0:
          z = 0.01 * c * (x + y);
          break;  // flat
        case 1:
          z = (0.02 + 0.03 * c) * (x * x + 0.5 * y * y);
          break;  // curved
        case 2:
          z = (0.5 + c) * std::abs(x);
          break;  // edge
        default:
          z = (0.4 + 0.4 * c) * (std::abs(x) + std::abs(y));
          break;  // corner
      }
      if (z > 5.0) continue;  // the cuboid's |z| ≤ h/2
      area.points.emplace_back(x, y, z);
      area.normals.emplace_back(0, 0, -1);
    }
    areas.push_back(std::move(area));
  }
  return areas;
}

void difference_matrix_100_areas(benchmark::State& state) {
  const std::vector<ContactArea> areas = make_areas(100, 42);
  std::size_t points = 0;
  for (const ContactArea& area : areas) points += area.size();
  tipforge::DifferenceOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    Eigen::MatrixXd d = tipforge::difference_matrix(areas, options);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["areas"] = static_cast<double>(areas.size());
  state.counters["mean_points"] = static_cast<double>(points) / static_cast<double>(areas.size());
}
BENCHMARK(difference_matrix_100_areas)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
