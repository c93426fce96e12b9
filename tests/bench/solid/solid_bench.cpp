// One Baxter fingertip at 0.2 mm (15 × 20 mm pad, 75 × 100 cells): pad block, body − slot,
// union and every validation check. Target ≤ 3 s.
#include "tipforge/solid/solid.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

const tipforge::MountTemplate& mount() {
  static const tipforge::MountTemplate m = tipforge::load_mount_template(std::filesystem::path(TIPFORGE_SOURCE_DIR) /
                                                                         "templates/mounts/baxter_electric.yaml");
  return m;
}

void run(benchmark::State& state, const tipforge::PadSurface& surface, double resolution) {
  tipforge::SolidOptions options;
  options.resolution_mm = resolution;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const tipforge::SolidResult r = tipforge::build_fingertip_solid(surface, mount(), options);
    if (!r.valid) state.SkipWithError("invalid solid");
    triangles = r.triangles;
    benchmark::DoNotOptimize(r.volume_mm3);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

void BM_FlatTip(benchmark::State& state) {
  run(state, {[](double, double) { return 0.0; }, 15, 20}, 0.2);
}
void BM_VGrooveTip(benchmark::State& state) {
  run(state, {[](double x, double) { return std::abs(x); }, 15, 20}, 0.2);
}
void BM_SphericalCradle(benchmark::State& state) {
  run(state, {[](double x, double y) { return 15 - std::sqrt(225 - x * x - y * y); }, 15, 20}, 0.2);
}
void BM_VGrooveTipFine(benchmark::State& state) {
  run(state, {[](double x, double) { return std::abs(x); }, 15, 20}, 0.1);
}

BENCHMARK(BM_FlatTip)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_VGrooveTip)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SphericalCradle)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_VGrooveTipFine)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
