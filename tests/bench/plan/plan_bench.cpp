// One verification plan as `tipforge plan` runs it: the object prepared (AABB tree, sampled cloud,
// grids), the designed pair and the flat baseline planned with the paper's L = 3, iter = 10, κ = 4,
// collisions checked, 2 threads. Objects: YCB meshes of ../shared/data (15,728 triangles, metres)
// and the mustard bottle subdivided three times (1,006,592 triangles). Tips: the bundled Baxter
// design (examples/baxter/job.yaml), generated once before timing.
// Targets (2 cores): 16k triangles ≤ 1 s wall; 1M triangles ≤ 10 s wall, peak memory ≤ 2 GB.
// gripper_search/*: the search alone with each gripper's example design (Baxter, Robotiq 2F-85) on
// the five YCB objects, for issue 15's comparison of the two grippers.

#include "tipforge/io/job.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/plan/gripper.hpp"
#include "tipforge/plan/planner.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace tipforge;

const fs::path source_dir = TIPFORGE_SOURCE_DIR;
const fs::path data_dir = TIPFORGE_SHARED_DATA_DIR;

struct Setup {
  MountTemplate mount;
  GripperModel gripper;
  Design design;
};

const Setup& setup() {
  static std::once_flag once;
  static std::unique_ptr<Setup> s;
  std::call_once(once, [] {
    s = std::make_unique<Setup>();
    const fs::path dir = fs::temp_directory_path() / "tipforge-plan-bench-design";
    fs::remove_all(dir);
    DesignStageOptions options;
    options.templates_dir = source_dir / "templates";
    (void)run_design(load_job(source_dir / "examples" / "baxter" / "job.yaml"), dir, options);
    s->design = load_design(dir / "design.json");
    s->mount = load_mount_template(source_dir / "templates" / "mounts" / "baxter_electric.yaml");
    s->gripper = load_gripper_model(source_dir / "templates" / "grippers" / "baxter_electric.yaml");
  });
  return *s;
}

PlanTip tip(const std::string& name) {
  const Setup& s = setup();
  if (name == "flat") return flat_plan_tip(s.design.pad, s.design.depth_mm, s.mount);
  const DesignedTip tip = find_tip(s.design, name);
  return plan_tip_from_printed_pad(name, printed_pad(tip, s.design), s.design.depth_mm, s.mount);
}

/// Each triangle split into four at its edge midpoints (shared midpoints, so the mesh stays closed).
TriangleMesh subdivide(const TriangleMesh& mesh) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  std::map<std::pair<int, int>, int> midpoint;
  const auto mid = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto found = midpoint.find(key);
    if (found != midpoint.end()) return found->second;
    out.vertices.push_back(0.5 *
                           (mesh.vertices[static_cast<std::size_t>(a)] + mesh.vertices[static_cast<std::size_t>(b)]));
    const int index = static_cast<int>(out.vertices.size() - 1);
    midpoint.emplace(key, index);
    return index;
  };
  for (const auto& f : mesh.faces) {
    const int ab = mid(f[0], f[1]);
    const int bc = mid(f[1], f[2]);
    const int ca = mid(f[2], f[0]);
    out.faces.push_back({f[0], ab, ca});
    out.faces.push_back({ab, f[1], bc});
    out.faces.push_back({ca, bc, f[2]});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
}

/// object name, subdivisions, slot, pair
void plan_one(benchmark::State& state, const std::string& object, int subdivisions, int slot,
              const std::array<std::string, 2>& pair) {
  const fs::path file = data_dir / "objects" / (object + ".obj");
  if (!fs::is_regular_file(file)) {
    state.SkipWithError("../shared/data is absent: YCB objects not available");
    return;
  }
  TriangleMesh mesh = load_mesh(file, 1000.0).mesh;
  for (int k = 0; k < subdivisions; ++k) mesh = subdivide(mesh);
  const PlanTip a = tip(pair[0]);
  const PlanTip b = tip(pair[1]);
  const PlanTip flat = tip("flat");
  const GripperSetup gripper{setup().gripper, GripperConfiguration{slot, "narrow"}};
  PlanOptions options;
  options.threads = 2;
  PlanObjectOptions object_options;
  object_options.threads = 2;
  GraspPlan designed;
  GraspPlan baseline;
  double prepare = 0;
  for (auto _ : state) {
    const PlanObject prepared(mesh, object, object_options);
    prepare = prepared.preparation_seconds();
    designed = plan_grasp(prepared, a, b, &gripper, options);
    baseline = plan_grasp(prepared, flat, flat, &gripper, options);
    benchmark::DoNotOptimize(designed.feasible);
  }
  if (!designed.feasible) state.SetLabel(designed.reason);
  state.counters["triangles"] = static_cast<double>(mesh.faces.size());
  state.counters["prepare_s"] = prepare;
  state.counters["pair_s"] = designed.diagnostics.timings.total_s;
  state.counters["flat_s"] = baseline.diagnostics.timings.total_s;
  state.counters["feasible"] = designed.feasible ? 1 : 0;
  state.counters["cost_mm2"] = designed.cost_mm2;
  state.counters["flat_cost_mm2"] = baseline.cost_mm2;
  state.counters["evaluations"] =
      static_cast<double>(designed.diagnostics.evaluations + baseline.diagnostics.evaluations);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void gelatin_box_16k(benchmark::State& state) {
  plan_one(state, "YcbGelatinBox", 0, 2, {"I", "II"});
}
void mustard_bottle_16k(benchmark::State& state) {
  plan_one(state, "YcbMustardBottle", 0, 3, {"II", "III"});
}
void power_drill_16k(benchmark::State& state) {
  plan_one(state, "YcbPowerDrill", 0, 3, {"I", "II"});
}
void mustard_bottle_1m(benchmark::State& state) {
  plan_one(state, "YcbMustardBottle", 3, 3, {"II", "III"});
}

/// The example design of one gripper (examples/<example>/job.yaml), its mount and model.
struct GripperDesign {
  MountTemplate mount;
  GripperModel gripper;
  Design design;
};

const GripperDesign& gripper_design(const std::string& example, const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<GripperDesign>> made;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<GripperDesign>& d = made[name];
  if (!d) {
    d = std::make_unique<GripperDesign>();
    const fs::path dir = fs::temp_directory_path() / ("tipforge-plan-bench-" + example);
    fs::remove_all(dir);
    DesignStageOptions options;
    options.templates_dir = source_dir / "templates";
    (void)run_design(load_job(source_dir / "examples" / example / "job.yaml"), dir, options);
    d->design = load_design(dir / "design.json");
    d->mount = load_mount_template(source_dir / "templates" / "mounts" / (name + ".yaml"));
    d->gripper = load_gripper_model(source_dir / "templates" / "grippers" / (name + ".yaml"));
  }
  return *d;
}

/// The search of `tipforge plan` with default flags on one YCB object (tip pair I,I and the flat
/// baseline, the gripper's default slot unless `slot` names one), without the pull test: the part of a plan that
/// differs between grippers with the pad size. Process CPU time (both threads); `evaluations` counts the candidates of
/// both searches, for the time per evaluated candidate (docs/benchmarks.md).
void gripper_search(benchmark::State& state, const std::string& example, const std::string& name,
                    const std::string& object, int slot = 0) {
  const fs::path file = data_dir / "objects" / (object + ".obj");
  if (!fs::is_regular_file(file)) {
    state.SkipWithError("../shared/data is absent: YCB objects not available");
    return;
  }
  const GripperDesign& d = gripper_design(example, name);
  const DesignedTip designed_tip = find_tip(d.design, "I");
  const PlanTip tip = plan_tip_from_printed_pad("I", printed_pad(designed_tip, d.design), d.design.depth_mm, d.mount);
  const PlanTip flat = flat_plan_tip(d.design.pad, d.design.depth_mm, d.mount);
  const GripperSetup gripper{d.gripper, GripperConfiguration{slot, ""}};
  PlanOptions flat_options;  // ε as `tipforge plan` sets it: at least the default, the tip's training grasps'
  flat_options.threads = 2;
  PlanOptions options = flat_options;
  options.antipodal_tolerance = std::max(flat_options.antipodal_tolerance, designed_tip.training_antipodal);
  PlanObjectOptions object_options;
  object_options.threads = 2;
  const PlanObject prepared(load_mesh(file, 1000.0).mesh, object, object_options);
  std::size_t evaluations = 0;
  GraspPlan designed;
  for (auto _ : state) {
    designed = plan_grasp(prepared, tip, tip, &gripper, options);
    const GraspPlan baseline = plan_grasp(prepared, flat, flat, &gripper, flat_options);
    evaluations = designed.diagnostics.evaluations + baseline.diagnostics.evaluations;
    benchmark::DoNotOptimize(baseline.feasible);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["feasible"] = designed.feasible ? 1 : 0;
  state.counters["per_evaluation_us"] =
      benchmark::Counter(static_cast<double>(evaluations) * 1e-6,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(gripper_search, baxter_Banana, "baxter", "baxter_electric", "YcbBanana")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, 2f85_Banana, "robotiq_2f85", "robotiq_2f85", "YcbBanana")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, baxter_GelatinBox, "baxter", "baxter_electric", "YcbGelatinBox")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, 2f85_GelatinBox, "robotiq_2f85", "robotiq_2f85", "YcbGelatinBox")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, baxter_MustardBottle, "baxter", "baxter_electric", "YcbMustardBottle")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, 2f85_MustardBottle, "robotiq_2f85", "robotiq_2f85", "YcbMustardBottle")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, baxter_PowerDrill, "baxter", "baxter_electric", "YcbPowerDrill")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, 2f85_PowerDrill, "robotiq_2f85", "robotiq_2f85", "YcbPowerDrill")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, baxter_TomatoSoupCan, "baxter", "baxter_electric", "YcbTomatoSoupCan")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gripper_search, 2f85_TomatoSoupCan, "robotiq_2f85", "robotiq_2f85", "YcbTomatoSoupCan")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
// Baxter's designed pair is ruled out on the soup can in its default slot (the opening range):
// slot 3 is where it searches, the like-for-like figure per evaluated candidate.
BENCHMARK_CAPTURE(gripper_search, baxter_slot3_TomatoSoupCan, "baxter", "baxter_electric", "YcbTomatoSoupCan", 3)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK(gelatin_box_16k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(mustard_bottle_16k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(power_drill_16k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(mustard_bottle_1m)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
