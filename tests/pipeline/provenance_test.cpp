// Issue 17: a folder that mixes files of two runs (a run killed mid-way, two runs into one --out,
// files copied by hand) is refused by every stage that reads it, `tipforge report` included, and
// the report reads the stage files as strictly as fit, solid and plan do. Two real runs of the
// bundled example (seeds 1 and 2) are made once; each case copies the first and plants a file of
// the second (or breaks one field).

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/pipeline/fit_stage.hpp"
#include "tipforge/pipeline/solid_stage.hpp"
#include "tipforge/report/report_page.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The bundled example designed with `seed` (cluster, fit, solid) into base/seed<N>/out.
fs::path example_run(const fs::path& base, int seed) {
  const fs::path root = base / ("seed" + std::to_string(seed));
  std::string job = slurp(testing::source_dir() / "examples" / "baxter" / "job.yaml");
  const std::size_t at = job.find("\nseed: 1\n");
  EXPECT_NE(at, std::string::npos);
  job.replace(at, 9, "\nseed: " + std::to_string(seed) + "\n");
  write_text_file_atomically(root / "job.yaml", job);
  DesignStageOptions options;
  options.templates_dir = testing::source_dir() / "templates";
  options.cluster.threads = 1;
  (void)run_design(load_job(root / "job.yaml"), root / "out", options);
  return root / "out";
}

/// Two runs of the example (seeds 1 and 2) in one test's folder; copies of the first to plant in.
struct Runs {
  fs::path base = testing::fresh_temp_dir();
  fs::path first = example_run(base, 1);
  fs::path second;
  [[nodiscard]] fs::path copy_of_first(const std::string& name) const {
    const fs::path dir = base / name;
    fs::copy(first, dir, fs::copy_options::recursive);
    return dir;
  }
};

ReportOptions report_options() {
  ReportOptions options;
  options.templates_dir = testing::source_dir() / "templates";
  return options;
}

/// `run` throws InvalidInput whose message holds every one of `needles`.
void expect_refused(const std::function<void()>& run, std::initializer_list<std::string> needles) {
  try {
    run();
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    for (const std::string& needle : needles)
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

void expect_report_refused(const fs::path& dir, std::initializer_list<std::string> needles) {
  fs::remove_all(dir / "report");  // a page of an earlier, accepted call
  expect_refused([&] { (void)write_report(dir, report_options()); }, needles);
  EXPECT_FALSE(fs::exists(dir / "report" / "index.html")) << "a page was written for a refused folder";
}

/// The folder's `file` with `change` applied to its JSON.
void change_json(const fs::path& dir, const std::string& file, const std::function<void(json&)>& change) {
  json doc = json::parse(slurp(dir / file));
  change(doc);
  write_text_file_atomically(dir / file, doc.dump(2) + "\n");
}

void StageFilesRecordTheJobAndTheirInputsHashes(const Runs& runs) {
  const fs::path& dir = runs.first;
  const json clusters = json::parse(slurp(dir / "clusters.json"));
  const json design = json::parse(slurp(dir / "design.json"));
  const json solids = json::parse(slurp(dir / "solids.json"));
  EXPECT_EQ(clusters["job"]["hash"], file_content_hash(dir.parent_path() / "job.yaml"));
  EXPECT_EQ(clusters["inputs"][0]["role"], "job");
  EXPECT_EQ(clusters["areas"][3]["hash"], file_content_hash(dir / "areas" / "area_03.ply"));
  EXPECT_EQ(design["job"]["hash"], clusters["job"]["hash"]);
  EXPECT_EQ(design["inputs"][0]["role"], "clusters");
  EXPECT_EQ(design["inputs"][0]["hash"], file_content_hash(dir / "clusters.json"));
  EXPECT_EQ(solids["job_hash"], clusters["job"]["hash"]);
  EXPECT_EQ(solids["inputs"][0]["role"], "design");
  EXPECT_EQ(solids["inputs"][0]["hash"], file_content_hash(dir / "design.json"));
  EXPECT_EQ(solids["inputs"][1]["role"], "mount");
  EXPECT_EQ(solids["tips"][0]["stl_hash"], file_content_hash(dir / solids["tips"][0]["stl"].get<std::string>()));
  EXPECT_EQ(solids["tips"][0]["three_mf_hash"],
            file_content_hash(dir / solids["tips"][0]["three_mf"].get<std::string>()));
  const json residuals = json::parse(slurp(dir / "residuals" / "residuals.json"));
  EXPECT_EQ(residuals["job"]["hash"], clusters["job"]["hash"]);
  EXPECT_EQ(residuals["inputs"][0]["role"], "design");
  EXPECT_EQ(residuals["inputs"][0]["hash"], file_content_hash(dir / "design.json"));
  // The unmixed folder reports.
  const fs::path copy = runs.copy_of_first("clean");
  EXPECT_NO_THROW((void)write_report(copy, report_options()));
}

void ReportRefusesStageFilesOfAnotherJob(const Runs& runs) {
  const fs::path design = runs.copy_of_first("design");
  fs::copy_file(runs.second / "design.json", design / "design.json", fs::copy_options::overwrite_existing);
  expect_report_refused(design, {"clusters.json", "design.json", "different jobs"});
  const fs::path solids = runs.copy_of_first("solids");
  fs::copy_file(runs.second / "solids.json", solids / "solids.json", fs::copy_options::overwrite_existing);
  expect_report_refused(solids, {"solids.json", "different jobs"});
}

void ReportRefusesATipOrAreaOfAnotherRun(const Runs& runs) {
  const fs::path tip = runs.copy_of_first("tip");
  fs::copy_file(runs.second / "tip_II.stl", tip / "tip_II.stl", fs::copy_options::overwrite_existing);
  expect_report_refused(tip, {"tip_II.stl", "stl_hash"});
  const fs::path area = runs.copy_of_first("area");
  fs::copy_file(runs.second / "areas" / "area_05.ply", area / "areas" / "area_05.ply",
                fs::copy_options::overwrite_existing);
  expect_report_refused(area, {"area_05.ply", "areas[5].hash"});
}

void ReportRefusesResidualMapsOfAnotherFit(const Runs& runs) {
  const fs::path other_job = runs.copy_of_first("residuals_job");
  fs::copy_file(runs.second / "residuals" / "residuals.json", other_job / "residuals" / "residuals.json",
                fs::copy_options::overwrite_existing);
  expect_report_refused(other_job, {"residuals.json", "different jobs"});
  // Same job, maps of another fit (a refit whose residuals were not rewritten).
  const fs::path refit = runs.copy_of_first("residuals_refit");
  change_json(refit, "residuals/residuals.json", [](json& d) { d["inputs"][0]["hash"] = "0123456789abcdef"; });
  expect_report_refused(refit, {"residuals.json", "design", "0123456789abcdef"});
}

/// A plan.json as `tipforge check` writes its provenance for the tip STL files `tips`.
json check_plan_of(const std::vector<fs::path>& tips) {
  json inputs = json::array();
  for (const fs::path& tip : tips)
    inputs.push_back({{"role", "tip"}, {"path", tip.string()}, {"hash", file_content_hash(tip)}});
  return json{{"schema", "tipforge.plan/1"},
              {"command", "check"},
              {"inputs", inputs},
              {"tips", {"tip_I.stl", "tip_II.stl"}},
              {"feasible", false},
              {"reason", "test"},
              {"flat", {{"tips", {"flat", "flat"}}, {"feasible", false}, {"reason", "test"}}}};
}

void ReportRefusesACheckOfAnotherRunsTips(const Runs& runs) {
  const fs::path dir = runs.copy_of_first("check");
  write_text_file_atomically(dir / "plan.json", check_plan_of({dir / "tip_I.stl", dir / "tip_II.stl"}).dump());
  EXPECT_NO_THROW((void)write_report(dir, report_options()));
  // The second run's tips, checked under the same names: not the folder's tips.
  write_text_file_atomically(dir / "plan.json",
                             check_plan_of({runs.second / "tip_I.stl", runs.second / "tip_II.stl"}).dump());
  expect_report_refused(dir, {"plan.json", "tip_I.stl", "inputs[0].hash"});
  // Tips that are not files of this folder at all (a scanned print, say) are shown, with a note.
  const fs::path scans = runs.base / "scans";
  fs::create_directories(scans);
  fs::copy_file(runs.second / "tip_I.stl", scans / "scan_I.stl");
  fs::copy_file(runs.second / "tip_II.stl", scans / "scan_II.stl");
  write_text_file_atomically(dir / "plan.json", check_plan_of({scans / "scan_I.stl", scans / "scan_II.stl"}).dump());
  fs::remove_all(dir / "report");
  const ReportResult shown = write_report(dir, report_options());
  bool noted = false;
  for (const std::string& n : shown.notes) noted = noted || n.find("not files of this folder") != std::string::npos;
  EXPECT_TRUE(noted);
}

void SameJobButAnotherClusteringIsRefused(const Runs& runs) {
  // clusters.json rewritten (as by a rerun of `tipforge cluster` with the same job): design.json
  // and solids.json were made from the old one.
  const fs::path dir = runs.copy_of_first("recluster");
  json clusters = json::parse(slurp(dir / "clusters.json"));
  clusters["time_s"] = clusters["time_s"].get<double>() + 1;
  write_text_file_atomically(dir / "clusters.json", clusters.dump(2) + "\n");
  expect_report_refused(dir, {"design.json", "clusters", "mixes files of two runs"});
  expect_refused([&] { (void)run_solid_stage(dir / "design.json", dir, SolidStageOptions{}); },
                 {"design.json", "clusters"});
}

void FitRefusesAnAreaOfAnotherRun(const Runs& runs) {
  const fs::path dir = runs.copy_of_first("fit");
  fs::copy_file(runs.second / "areas" / "area_00.ply", dir / "areas" / "area_00.ply",
                fs::copy_options::overwrite_existing);
  expect_refused([&] { (void)load_fit_stage_input(dir); }, {"area_00.ply", "areas[0].hash"});
}

void ReportRefusesAPlanOfAnotherDesign(const Runs& runs) {
  const fs::path dir = runs.copy_of_first("plan");
  // A plan.json as `tipforge plan` writes its provenance (the rest is not read for this check).
  const auto plan_of = [](const fs::path& run) {
    return json{{"schema", "tipforge.plan/1"},
                {"command", "plan"},
                {"job_hash", json::parse(slurp(run / "design.json"))["job"]["hash"]},
                {"inputs",
                 {{{"role", "design"},
                   {"path", (run / "design.json").string()},
                   {"hash", file_content_hash(run / "design.json")}}}},
                {"tips", {"I", "I"}},
                {"feasible", false},
                {"reason", "test"},
                {"flat", {{"tips", {"flat", "flat"}}, {"feasible", false}, {"reason", "test"}}}};
  };
  write_text_file_atomically(dir / "plan.json", plan_of(runs.first).dump());
  EXPECT_NO_THROW((void)write_report(dir, report_options()));
  write_text_file_atomically(dir / "plan.json", plan_of(runs.second).dump());
  expect_report_refused(dir, {"plan.json", "different jobs"});
  // Same job, another design.json (the file edited or refitted).
  json same_job = plan_of(runs.first);
  same_job["inputs"][0]["hash"] = "0123456789abcdef";
  write_text_file_atomically(dir / "plan.json", same_job.dump());
  expect_report_refused(dir, {"plan.json", "design", "0123456789abcdef"});
}

void ReportIsAsStrictAsTheStages(const Runs& runs) {
  // Each of the cases: fit, solid and plan refuse them, so the report does too.
  const struct {
    const char* name;
    const char* file;
    std::function<void(json&)> change;
    std::initializer_list<std::string> needles;
  } cases[] = {
      {"unknown_schema",
       "clusters.json",
       [](json& d) { d["schema"] = "tipforge.clusters/9"; },
       {"clusters.json", "schema", "tipforge.clusters/9"}},
      {"no_schema", "clusters.json", [](json& d) { d.erase("schema"); }, {"clusters.json", "schema"}},
      {"k_zero", "clusters.json", [](json& d) { d["K"] = 0; }, {"clusters.json", "K"}},
      {"assignment_out_of_range",
       "clusters.json",
       [](json& d) { d["assignment"][2] = 7; },
       {"clusters.json", "assignment[2]"}},
      {"negative_assignment",
       "clusters.json",
       [](json& d) { d["assignment"][0] = -1; },
       {"clusters.json", "assignment[0]"}},
      {"no_tips", "design.json", [](json& d) { d["tips"] = json::array(); }, {"design.json", "tips"}},
      {"design_unknown_schema",
       "design.json",
       [](json& d) { d["schema"] = "tipforge.design/2"; },
       {"design.json", "schema"}},
      {"residuals_unknown_schema",
       "residuals/residuals.json",
       [](json& d) { d["schema"] = "tipforge.residuals/7"; },
       {"residuals.json", "schema", "tipforge.residuals/7"}},
      {"solids_no_schema", "solids.json", [](json& d) { d.erase("schema"); }, {"solids.json", "schema"}},
      {"solids_bad_hash",
       "solids.json",
       [](json& d) { d["tips"][0]["stl_hash"] = "xyz"; },
       {"solids.json", "tips[0].stl_hash"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = runs.copy_of_first(c.name);
    change_json(dir, c.file, c.change);
    expect_report_refused(dir, c.needles);
  }
}

TEST(Provenance, RecordedAndTheReportIsAsStrictAsTheStages) {
  const Runs runs;
  StageFilesRecordTheJobAndTheirInputsHashes(runs);
  ReportIsAsStrictAsTheStages(runs);
}

TEST(Provenance, MixedFoldersAreRefused) {
  Runs runs;
  runs.second = example_run(runs.base, 2);
  ReportRefusesStageFilesOfAnotherJob(runs);
  ReportRefusesATipOrAreaOfAnotherRun(runs);
  SameJobButAnotherClusteringIsRefused(runs);
  FitRefusesAnAreaOfAnotherRun(runs);
  ReportRefusesAPlanOfAnotherDesign(runs);
  ReportRefusesResidualMapsOfAnotherFit(runs);
  ReportRefusesACheckOfAnotherRunsTips(runs);
}

}  // namespace
}  // namespace tipforge
