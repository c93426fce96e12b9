// The bundled example end to end (paper §VI-A): cluster → fit → solid, and the stage files.

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_report.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/stage_files/solids_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

namespace tipforge {
namespace {

std::filesystem::path example_job() {
  return testing::source_dir() / "examples" / "baxter" / "job.yaml";
}

// One run of the whole example shared by the tests of one process (it takes about a second); its
// folder belongs to the first test that asks, so parallel ctest processes never share it.
const DesignStageResult& example_run(std::filesystem::path* out_dir = nullptr) {
  static const std::filesystem::path dir = testing::fresh_temp_dir() / "example";
  static const DesignStageResult result = [] {
    DesignStageOptions options;
    options.templates_dir = testing::source_dir() / "templates";
    return run_design(load_job(example_job()), dir, options);
  }();
  if (out_dir != nullptr) *out_dir = dir;
  return result;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  return nlohmann::json::parse(read_file(path));
}

TEST(BaxterExample, ClustersJsonHasTheDocumentedFields) {
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  const nlohmann::json doc = read_json(dir / "clusters.json");
  EXPECT_EQ(doc["schema"], "tipforge.clusters/1");
  ASSERT_EQ(doc["areas"].size(), 12u);
  for (const auto& area : doc["areas"]) {
    for (const char* key : {"id", "object", "grasp", "finger", "label", "points", "file"}) {
      EXPECT_TRUE(area.contains(key)) << key;
    }
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / area["file"].get<std::string>()));
    EXPECT_GE(area["points"].get<int>(), 50);
  }
  EXPECT_EQ(doc["difference"].size(), 12u);
  EXPECT_EQ(doc["W"].size(), 6u);
  EXPECT_EQ(doc["K"], 3);
  EXPECT_EQ(doc["K_source"], "elbow");
  EXPECT_EQ(doc["assignment"].size(), 12u);
  EXPECT_TRUE(doc["optimal"].get<bool>());
  EXPECT_GT(doc["search"]["nodes_expanded"].get<long long>(), 0);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "elbow.svg"));
  EXPECT_EQ(run.cluster.k, 3);
}

TEST(BaxterExample, EachLabelFormsItsOwnPrimitive) {
  const DesignStageResult& run = example_run();
  const auto& areas = run.cluster.contacts.areas;
  const auto& assignment = run.cluster.sweep.results[static_cast<std::size_t>(run.cluster.k - 1)].assignment;
  std::map<std::string, std::set<int>> classes_of_label;
  std::map<int, std::set<std::string>> labels_of_class;
  for (std::size_t i = 0; i < areas.size(); ++i) {
    classes_of_label[areas[i].label].insert(assignment[i]);
    labels_of_class[assignment[i]].insert(areas[i].label);
  }
  EXPECT_EQ(classes_of_label.size(), 3u);
  for (const auto& [label, classes] : classes_of_label) EXPECT_EQ(classes.size(), 1u) << label;
  for (const auto& [c, labels] : labels_of_class) EXPECT_EQ(labels.size(), 1u) << "class " << c;
}

TEST(BaxterExample, EveryTipBeatsTheFlatTipAndFitsItsOwnMembersBest) {
  const DesignStageResult& run = example_run();
  const FitStageResult& fit = run.fit;
  ASSERT_EQ(fit.design.tips.size(), 3u);
  for (std::size_t t = 0; t < fit.design.tips.size(); ++t) {
    const DesignedTip& tip = fit.design.tips[t];
    EXPECT_LT(tip.objective, tip.flat_objective) << "tip " << tip.name;
    // The fit minimises eq. 10 plus the smoothness term; that total never ends above its start.
    EXPECT_LE(fit.fits[t].total_objective, fit.fits[t].total_objective_start * (1 + 1e-12)) << "tip " << tip.name;
    for (const MemberResidual& r : tip.residual) EXPECT_LT(r.rms_mm, r.flat_rms_mm) << tip.name << " " << r.area;
  }
  for (std::size_t a = 0; a < fit.area_ids.size(); ++a) {
    const int own = fit.area_tip[a];
    ASSERT_GE(own, 0);
    for (std::size_t t = 0; t < fit.design.tips.size(); ++t) {
      if (static_cast<int>(t) == own) continue;
      EXPECT_LT(fit.rms_by_tip[a][static_cast<std::size_t>(own)], fit.rms_by_tip[a][t])
          << fit.area_ids[a] << " fits tip " << fit.design.tips[t].name << " better than its own";
    }
  }
}

TEST(BaxterExample, DesignJsonRoundTrips) {
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  const Design design = load_design(dir / "design.json");
  ASSERT_EQ(design.tips.size(), run.fit.design.tips.size());
  EXPECT_EQ(design.tips[0].name, "I");
  EXPECT_EQ(design.tips[1].name, "II");
  EXPECT_FALSE(design.job_hash.empty());
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    const BezierPatch& a = design.tips[t].surface;
    const BezierPatch& b = run.fit.design.tips[t].surface;
    for (double x : {-5.0, 0.0, 6.0})
      for (double y : {-8.0, 1.0, 9.0}) EXPECT_NEAR(a.height_at(x, y), b.height_at(x, y), 1e-9);
    EXPECT_EQ(design.tips[t].members, run.fit.design.tips[t].members);
  }
  const nlohmann::json doc = read_json(dir / "design.json");
  EXPECT_EQ(doc["tips"][0]["control_points"].size(), 4u);
  EXPECT_EQ(doc["tips"][0]["control_points"][0].size(), 4u);
  EXPECT_EQ(doc["tips"][0]["control_points"][0][0].size(), 3u);
  EXPECT_TRUE(doc.contains("tipforge_version"));
  EXPECT_TRUE(doc["job"].contains("seed"));
  EXPECT_FALSE(doc.contains("seed")) << "provenance is written once, under job";
  EXPECT_FALSE(doc.contains("job_hash")) << "provenance is written once, under job";
  const nlohmann::json residuals = read_json(dir / "residuals" / "residuals.json");
  EXPECT_GT(residuals["scale_mm"].get<double>(), 0.0);
  for (const auto& map : residuals["maps"]) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / map["png"].get<std::string>()));
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / map["ply"].get<std::string>()));
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / map["flat_png"].get<std::string>()));
  }
  EXPECT_THROW_NAMING((void)find_tip(design, "IX"), InvalidInput, "design.json", "no tip named 'IX'");
  EXPECT_NEAR(find_tip(design, "flat").surface.height_at(1.0, 2.0), 0.0, 1e-12);
}

TEST(BaxterExample, ResidualScaleFitsNearlyAllDesignedResidualsNotTheirOutliers) {
  std::filesystem::path dir;
  (void)example_run(&dir);
  const nlohmann::json residuals = read_json(dir / "residuals" / "residuals.json");
  const double scale = residuals["scale_mm"].get<double>();
  EXPECT_EQ(scale, read_json(dir / "design.json")["residual_scale_mm"].get<double>());
  std::size_t designed = 0;
  std::size_t designed_inside = 0;
  double designed_max = 0;
  for (const auto& map : residuals["maps"]) {
    for (const auto& p : map["points_x_y_designed_flat_mm"]) {
      const double r = std::abs(p[2].get<double>());
      ++designed;
      designed_inside += r <= scale ? 1 : 0;
      designed_max = std::max(designed_max, r);
    }
  }
  ASSERT_GT(designed, 1000u);
  // At least 98 % of the designed tips' own residuals on the scale, but the scale is not set by
  // their few largest ones (measured: 5 mm against a largest |residual| near 10 mm, which the old
  // rule, the largest residual, made the scale and the maps pale).
  EXPECT_GE(static_cast<double>(designed_inside), 0.98 * static_cast<double>(designed));
  EXPECT_LT(scale, designed_max);
}

TEST(BaxterExample, EveryTipIsAWatertightPrintableSolid) {
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  ASSERT_EQ(run.solid.tips.size(), 4u);  // I, II, III and flat
  std::set<std::string> names;
  for (const SolidStageTip& tip : run.solid.tips) {
    names.insert(tip.name);
    EXPECT_TRUE(tip.solid.valid) << tip.name;
    const MeshLoadResult stl = load_mesh(tip.stl);
    const MeshReport report = report_mesh(stl.mesh);
    EXPECT_TRUE(report.closed) << tip.name;
    EXPECT_TRUE(report.manifold) << tip.name;
    EXPECT_EQ(report.components, 1u) << tip.name;
    ASSERT_TRUE(report.volume_mm3.has_value()) << tip.name;
    EXPECT_NEAR(*report.volume_mm3, tip.solid.volume_mm3, 1e-3 * tip.solid.volume_mm3) << tip.name;
    EXPECT_TRUE(std::filesystem::is_regular_file(tip.three_mf)) << tip.name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"I", "II", "III", "flat"}));
}

bool have_tool(const std::string& tool) {
  return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0;
}

// Runs `command` with its output in `log`; returns the exit status and the output.
int run_tool(const std::string& command, const std::filesystem::path& log, std::string& output) {
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  output = std::filesystem::exists(log) ? read_file(log) : std::string();
  return status;
}

// The integer after `label :` in admesh's report (first column: the file as written).
long admesh_field(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return -1;
  const std::size_t colon = text.find(':', at);
  return colon == std::string::npos ? -1 : std::strtol(text.c_str() + colon + 1, nullptr, 10);
}

TEST(BaxterExample, AdmeshAcceptsEveryGeneratedTip) {
  if (!have_tool("admesh")) GTEST_SKIP() << "admesh not installed: independent STL check skipped";
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  for (const SolidStageTip& tip : run.solid.tips) {
    std::string out;
    ASSERT_EQ(run_tool("admesh '" + tip.stl.string() + "'", dir / ("admesh_" + tip.name + ".txt"), out), 0) << out;
    EXPECT_EQ(admesh_field(out, "Total disconnected facets"), 0) << tip.name << "\n" << out;
    EXPECT_EQ(admesh_field(out, "Backwards edges"), 0) << tip.name << "\n" << out;
    EXPECT_EQ(admesh_field(out, "Number of parts"), 1) << tip.name << "\n" << out;
  }
}

TEST(BaxterExample, PrusaSlicerSeesOneManifoldPartPerTipAndSlicesOne) {
  if (!have_tool("prusa-slicer")) GTEST_SKIP() << "prusa-slicer not installed: slicer check skipped";
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  for (const SolidStageTip& tip : run.solid.tips) {
    std::string info;
    ASSERT_EQ(run_tool("prusa-slicer --info '" + tip.stl.string() + "'", dir / ("info_" + tip.name + ".txt"), info), 0)
        << info;
    EXPECT_NE(info.find("manifold = yes"), std::string::npos) << tip.name << "\n" << info;
    EXPECT_NE(info.find("number_of_parts =  1"), std::string::npos) << tip.name << "\n" << info;
  }
  std::string log;
  const std::filesystem::path gcode = dir / "tip_I.gcode";
  ASSERT_EQ(run_tool("prusa-slicer --export-gcode '" + run.solid.tips.front().stl.string() + "' --output '" +
                         gcode.string() + "'",
                     dir / "slice.txt", log),
            0)
      << log;
  EXPECT_GT(std::filesystem::file_size(gcode), 10000u);
}

TEST(BaxterExample, EveryTipHasAUrdfThatCheckUrdfAcceptsAndAXacroMacro) {
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  for (const SolidStageTip& tip : run.solid.tips) {
    ASSERT_EQ(tip.urdf, dir / "urdf" / ("tip_" + tip.name + ".urdf")) << tip.name;
    ASSERT_TRUE(std::filesystem::is_regular_file(tip.urdf)) << tip.name;
    ASSERT_TRUE(std::filesystem::is_regular_file(tip.xacro)) << tip.name;
    // Mass from the solid's own volume at TPU 95A's density.
    EXPECT_NEAR(tip.mass.mass_kg, tip.solid.volume_mm3 * 1e-9 * 1210.0, 1e-6 * tip.mass.mass_kg) << tip.name;
    const std::string urdf = read_file(tip.urdf);
    EXPECT_NE(urdf.find("electric_gripper/fingers/tip_" + tip.name + ".stl"), std::string::npos) << tip.name;
    EXPECT_NE(read_file(tip.xacro).find("finger_tip_xacro"), std::string::npos) << tip.name;
  }
  if (!have_tool("xmllint")) GTEST_SKIP() << "xmllint (libxml2-utils) not installed: XML check skipped";
  if (!have_tool("check_urdf")) GTEST_SKIP() << "check_urdf (liburdfdom-tools) not installed: URDF check skipped";
  for (const SolidStageTip& tip : run.solid.tips) {
    std::string out;
    EXPECT_EQ(run_tool("xmllint --noout '" + tip.xacro.string() + "'", dir / "xmllint.txt", out), 0) << out;
    ASSERT_EQ(run_tool("check_urdf '" + tip.urdf.string() + "'", dir / ("check_urdf_" + tip.name + ".txt"), out), 0)
        << out;
    EXPECT_NE(out.find("child(1):  right_gripper_r_finger_tip"), std::string::npos) << out;
  }
}

// An empty folder beside the shared example run (a fresh temporary folder would remove the run
// when this test is the one that owns it).
std::filesystem::path scratch_beside(const std::filesystem::path& example_dir, const std::string& name) {
  const std::filesystem::path dir = example_dir.parent_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Each stage file read by its one reader and written by its one writer comes back byte for byte:
// the reader keeps every field the writer writes.
TEST(StageFiles, EveryStageFileRoundTripsByteForByte) {
  std::filesystem::path dir;
  (void)example_run(&dir);
  const auto out = scratch_beside(dir, "round_trip");
  write_clusters(out / "clusters.json", load_clusters(dir / "clusters.json"));
  EXPECT_EQ(read_file(out / "clusters.json"), read_file(dir / "clusters.json"));
  write_design(out / "design.json", load_design(dir / "design.json"));
  EXPECT_EQ(read_file(out / "design.json"), read_file(dir / "design.json"));
  write_solids(out / "solids.json", load_solids(dir / "solids.json"));
  EXPECT_EQ(read_file(out / "solids.json"), read_file(dir / "solids.json"));
}

// `tipforge design` hands the clustering to the fit in memory; `tipforge fit` reads it from the
// folder. Both must fit the same surfaces.
TEST(StageFiles, FitInMemoryEqualsFitFromTheFolder) {
  std::filesystem::path dir;
  const DesignStageResult& run = example_run(&dir);
  const auto copy = scratch_beside(dir, "refit");
  std::filesystem::copy(dir / "clusters.json", copy / "clusters.json");
  std::filesystem::copy(dir / "areas", copy / "areas", std::filesystem::copy_options::recursive);
  FitStageOptions options = fit_stage_options_from_job(load_job(example_job()));
  options.write_residual_maps = false;
  const FitStageResult refit = run_fit_stage(copy, options);
  EXPECT_EQ(read_file(copy / "design.json"), read_file(dir / "design.json"));
  ASSERT_EQ(refit.design.tips.size(), run.fit.design.tips.size());
  EXPECT_EQ(refit.design.tips[0].objective, run.fit.design.tips[0].objective);
}

TEST(StageFiles, ReadersNameTheFileAndTheField) {
  std::filesystem::path dir;
  (void)example_run(&dir);
  const auto out = scratch_beside(dir, "broken");
  nlohmann::json clusters = read_json(dir / "clusters.json");
  clusters["K"] = "three";
  write_text_file_atomically(out / "clusters.json", clusters.dump());
  try {
    (void)load_clusters(out / "clusters.json");
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("clusters.json: K: expected an integer"), std::string::npos) << e.what();
  }
  clusters = read_json(dir / "clusters.json");
  clusters["assignment"][1] = 7;
  write_text_file_atomically(out / "clusters.json", clusters.dump());
  try {
    (void)load_clusters(out / "clusters.json");
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("assignment[1]: expected a class index"), std::string::npos) << e.what();
  }
  nlohmann::json design = read_json(dir / "design.json");
  design["tips"][1]["control_points"][2][3] = {1.0, 2.0};
  write_text_file_atomically(out / "design.json", design.dump());
  try {
    (void)load_design(out / "design.json");
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("design.json: tips[1].control_points[2][3]: expected [x, y, z]"),
              std::string::npos)
        << e.what();
  }
  nlohmann::json solids = read_json(dir / "solids.json");
  solids["tips"][0].erase("pad_shift_mm");
  write_text_file_atomically(out / "solids.json", solids.dump());
  try {
    (void)load_solids(out / "solids.json");
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("solids.json: tips[0].pad_shift_mm: missing"), std::string::npos) << e.what();
  }
  write_text_file_atomically(out / "solids.json", R"({"schema": "tipforge.design/1"})");
  try {
    (void)load_solids(out / "solids.json");
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("schema: expected \"tipforge.solids/1\""), std::string::npos) << e.what();
  }
}

// Files written before the duplicate top-level provenance was dropped still read.
TEST(StageFiles, DesignReaderAcceptsTheOlderTopLevelProvenance) {
  std::filesystem::path dir;
  (void)example_run(&dir);
  nlohmann::json design = read_json(dir / "design.json");
  const std::string hash = design["job"]["hash"];
  design["job"].erase("hash");
  design["job"].erase("seed");
  design["job_hash"] = hash;
  design["seed"] = 42;
  const auto out = scratch_beside(dir, "older");
  write_text_file_atomically(out / "design.json", design.dump());
  const Design read = load_design(out / "design.json");
  EXPECT_EQ(read.job_hash, hash);
  EXPECT_EQ(read.seed, 42u);
}

TEST(Pipeline, FitStageRejectsMissingOrBrokenClusters) {
  const auto dir = testing::fresh_temp_dir();
  EXPECT_THROW_NAMING((void)run_fit_stage(dir), IoError, "clusters.json", "file not found");
  write_text_file_atomically(dir / "clusters.json", "{\"schema\": \"other\"}");
  try {
    (void)run_fit_stage(dir);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("clusters.json"), std::string::npos);
  }
  write_text_file_atomically(dir / "clusters.json", "{not json");
  EXPECT_THROW_NAMING((void)run_fit_stage(dir), InvalidInput, "clusters.json", "not valid JSON");
}

TEST(Pipeline, FailedSolidStageKeepsEarlierOutputs) {
  std::filesystem::path dir;
  (void)example_run(&dir);
  const auto copy = dir.parent_path() / "copy";
  std::filesystem::remove_all(copy);
  std::filesystem::create_directories(copy);
  std::filesystem::copy_file(dir / "design.json", copy / "design.json");
  SolidStageOptions options;
  options.templates_dir = testing::source_dir() / "templates";
  const SolidStageResult good = run_solid_stage(copy / "design.json", copy, options);
  const std::string before = read_file(copy / "tip_I.stl");
  // A template override that cannot hold the pad fails the run: nothing may be replaced.
  options.mount_overrides["pad.max_height_mm"] = "0.01";
  options.solid.thin_wall = ThinWallPolicy::fail;
  EXPECT_ANY_THROW((void)run_solid_stage(copy / "design.json", copy, options));
  EXPECT_EQ(read_file(copy / "tip_I.stl"), before);
  for (const auto& entry : std::filesystem::directory_iterator(copy)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(good.tips.size(), 4u);
}

// A job built in code bypasses the job reader's checks: an unknown choice is an error naming the
// field, never a silent fallback to the default.
TEST(Pipeline, UnknownChoicesInAJobAreErrorsNamingTheField) {
  Job job = load_job(example_job());
  job.fit.parameterisation = "papr";
  try {
    (void)fit_stage_options_from_job(job);
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("fit.parameterisation: expected one of height_field, paper, got 'papr'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'paper'"), std::string::npos) << e.what();
  }
  job = load_job(example_job());
  job.solid.thin_wall = "fial";
  try {
    (void)solid_stage_options_from_job(job, testing::source_dir() / "templates");
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("solid.thin_wall"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'fail'"), std::string::npos) << e.what();
  }
}

TEST(Pipeline, UnknownMountTemplateNamesTheChoices) {
  try {
    (void)resolve_mount_template("robotiq", testing::source_dir() / "templates");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("baxter_electric"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tipforge
