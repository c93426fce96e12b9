// What `--plate` adds to `tipforge design`: write_plate of four Baxter tips at 0.2 mm (about 18k
// triangles each, like the bundled example's I, II, III and flat), two copies each: orientation,
// layout, overhang areas and the 8-object 3MF written to disk. Target: ≤ 2 s (issue 14).
#include "tipforge/print/plate.hpp"
#include "tipforge/solid/solid.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <vector>

namespace {

const std::vector<tipforge::PlateTip>& tips() {
  static const std::vector<tipforge::PlateTip> made = [] {
    const tipforge::MountTemplate mount = tipforge::load_mount_template(std::filesystem::path(TIPFORGE_SOURCE_DIR) /
                                                                        "templates/mounts/baxter_electric.yaml");
    const std::vector<std::pair<const char*, tipforge::PadSurface>> surfaces{
        {"I", {[](double x, double) { return std::abs(x); }, 15, 20}},
        {"II", {[](double x, double y) { return 15 - std::sqrt(225 - x * x - y * y); }, 15, 20}},
        {"III", {[](double x, double y) { return 0.05 * (x * x - y * y) + 3; }, 15, 20}},
        {"flat", {[](double, double) { return 0.0; }, 15, 20}}};
    std::vector<tipforge::PlateTip> out;
    for (const auto& [name, surface] : surfaces) {
      out.push_back({name, tipforge::build_fingertip_solid(surface, mount, tipforge::SolidOptions{}).mesh});
    }
    return out;
  }();
  return made;
}

void BM_WritePlateOfFourTips(benchmark::State& state) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "tipforge_plate_bench.3mf";
  std::size_t triangles = 0;
  for (const tipforge::PlateTip& tip : tips()) triangles += 2 * tip.mesh.faces.size();
  for (auto _ : state) {
    const tipforge::PlateResult plate = tipforge::write_plate(tips(), file);
    benchmark::DoNotOptimize(plate.footprint_mm);
  }
  state.counters["parts"] = 2.0 * static_cast<double>(tips().size());
  state.counters["triangles"] = static_cast<double>(triangles);
  std::filesystem::remove(file);
}

BENCHMARK(BM_WritePlateOfFourTips)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
