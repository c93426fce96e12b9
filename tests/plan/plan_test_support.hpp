#pragma once
// Shared helpers of the plan tests: templates, tips fitted to analytic shapes, the bundled Baxter
// design generated once per test program.

#include "test_support.hpp"
#include "tipforge/contact/contact_area.hpp"
#include "tipforge/contact/grasp.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/fit/surface_fit.hpp"
#include "tipforge/geometry/sampling.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/plan/gripper.hpp"
#include "tipforge/plan/plan_tip.hpp"
#include "tipforge/plan/planner.hpp"
#include "tipforge/solid/mount.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace tipforge::plan_testing {

inline const MountTemplate& baxter_mount() {
  static const MountTemplate mount =
      load_mount_template(testing::source_dir() / "templates" / "mounts" / "baxter_electric.yaml");
  return mount;
}

inline GripperSetup baxter_gripper(int slot = 2, const std::string& fingers = "narrow") {
  static const GripperModel model =
      load_gripper_model(testing::source_dir() / "templates" / "grippers" / "baxter_electric.yaml");
  return GripperSetup{model, GripperConfiguration{slot, fingers}};
}

/// Fits a height-field tip to the contact areas of the given grasps on `mesh` (both fingers).
inline BezierPatch fit_tip(const TriangleMesh& mesh, const std::vector<Grasp>& grasps, const PadSize& pad = {},
                           double depth = 10.0) {
  SamplingOptions sampling;
  sampling.spacing_mm = 0.5;
  sampling.seed = 3;
  const PointCloud cloud = sample_surface(mesh, sampling);
  std::vector<AreaPoints> members;
  for (const Grasp& g : grasps) {
    for (int finger = 1; finger <= 2; ++finger) {
      members.push_back(
          extract_contact_area(cloud, fingertip_frame(g, finger), PadBox{pad.width_mm, pad.length_mm, depth}).points);
    }
  }
  return fit_primitive_surface(members, pad).surface;
}

/// Options small enough for fast tests.
inline PlanOptions fast_options(int iterations = 6, int centres = 2) {
  PlanOptions o;
  o.iterations = iterations;
  o.centre_count = centres;
  o.threads = 2;
  return o;
}

/// The bundled Baxter design (examples/baxter/job.yaml: cluster, fit, solid), generated once per
/// build of the test program and shared by its test processes (ctest runs each test alone): the
/// folder is keyed by the program's modification time and published by an atomic rename.
struct BundledDesign {
  std::filesystem::path dir;
  Design design;
  SolidStageResult solids;  ///< name, stl, solid.pad_shift_mm and solid.fingertip_to_tip of every tip
};

inline const BundledDesign& bundled_design() {
  static std::once_flag once;
  static std::unique_ptr<BundledDesign> made;
  std::call_once(once, [] {
    namespace fs = std::filesystem;
    made = std::make_unique<BundledDesign>();
    const char* tmp = std::getenv("TIPFORGE_TEST_TMP");
    const fs::path base = tmp != nullptr ? fs::path(tmp) : fs::temp_directory_path() / "tipforge-tests";
    fs::create_directories(base);
    std::error_code ec;
    const auto stamp = fs::last_write_time("/proc/self/exe", ec).time_since_epoch().count();
    made->dir = base / ("plan-bundled-design-" + std::to_string(stamp));
    const fs::path index = made->dir / "solids.txt";
    if (!fs::is_regular_file(index, ec)) {
      const fs::path work = base / ("plan-bundled-design-tmp-" + std::to_string(::getpid()));
      fs::remove_all(work, ec);
      const Job job = load_job(testing::source_dir() / "examples" / "baxter" / "job.yaml");
      DesignStageOptions options;
      options.templates_dir = testing::source_dir() / "templates";
      const DesignStageResult result = run_design(job, work, options);
      std::ofstream out(work / "solids.txt");
      out.precision(17);
      for (const SolidStageTip& t : result.solid.tips) {
        const Eigen::Vector3d& o = t.solid.fingertip_to_tip.translation;
        out << t.name << ' ' << t.solid.pad_shift_mm << ' ' << o.x() << ' ' << o.y() << ' ' << o.z() << '\n';
      }
      out.close();
      fs::rename(work, made->dir, ec);  // fails when another process published first: use theirs
      if (ec) fs::remove_all(work, ec);
    }
    made->design = load_design(made->dir / "design.json");
    std::ifstream in(index);
    SolidStageTip t;
    Eigen::Vector3d o;
    while (in >> t.name >> t.solid.pad_shift_mm >> o.x() >> o.y() >> o.z()) {
      t.stl = made->dir / ("tip_" + t.name + ".stl");
      t.solid.fingertip_to_tip = baxter_mount().fingertip_to_tip;
      t.solid.fingertip_to_tip.translation = o;
      made->solids.tips.push_back(t);
    }
    if (made->solids.tips.empty()) throw IoError("bundled design: no solids listed in " + index.string());
  });
  return *made;
}

/// A PlanTip of the bundled design ("I", "II", … or "flat").
inline PlanTip bundled_tip(const std::string& name) {
  const BundledDesign& b = bundled_design();
  if (name == "flat") return flat_plan_tip(b.design.pad, b.design.depth_mm, baxter_mount());
  // As `tipforge plan` builds it: the printed pad with its support and training antipodality.
  const DesignedTip tip = find_tip(b.design, name);
  PlanTip out = plan_tip_from_printed_pad(name, printed_pad(tip, b.design), b.design.depth_mm, baxter_mount());
  out.training_antipodal = tip.training_antipodal;
  out.training_antipodal_source = tip.training_antipodal_area;
  return out;
}

}  // namespace tipforge::plan_testing
