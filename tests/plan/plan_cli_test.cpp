// `tipforge plan` and `tipforge check` run through the built executable: plan.json contents, PLY
// files, batches, exit codes (0, 2, 4) and check reproducing plan on our own printed STLs.

#include "cli_run.hpp"
#include "plan_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <iomanip>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <map>
#include <sstream>

#ifdef TIPFORGE_EXECUTABLE

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using plan_testing::bundled_design;
using plan_testing::BundledDesign;

using RunResult = testing::CliRun;

RunResult run(const fs::path& dir, const std::string& arguments) {
  return testing::run_in(dir, TIPFORGE_EXECUTABLE, arguments);
}

json read_json(const fs::path& file) {
  return json::parse(read_file(file));
}

const char* const kFast = " --iterations 6 --centres 2 --threads 2";

/// A bottle-sized cylinder (r 16, 90 long) written as STL in mm.
fs::path cylinder_stl(const fs::path& dir) {
  const fs::path file = dir / "cylinder.stl";
  write_stl(file, make_cylinder(16, 90, 96, 2.0));
  return file;
}

TEST(PlanCli, PlanWritesTheReport) {
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path design = bundled_design().dir / "design.json";
  const fs::path object = cylinder_stl(dir);
  const RunResult r = run(dir, "plan --design '" + design.string() + "' --object '" + object.string() +
                                   "' --pair I,II --pair II,III --out out" + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("I,II"), std::string::npos) << r.out;
  const json plan = read_json(dir / "out" / "plan.json");
  EXPECT_EQ(plan["schema"], "tipforge.plan/1");
  EXPECT_EQ(plan["pair"], "I,II");
  // Provenance: the design's job hash, and the design, object and gripper files with their hashes.
  EXPECT_EQ(plan["job_hash"], read_json(design)["job"]["hash"]);
  std::map<std::string, json> inputs;
  for (const json& input : plan["inputs"]) inputs[input["role"].get<std::string>()] = input;
  ASSERT_EQ(inputs.count("design"), 1U);
  EXPECT_EQ(inputs["design"]["hash"], file_content_hash(design));
  EXPECT_EQ(inputs["object"]["hash"], file_content_hash(object));
  EXPECT_EQ(inputs["gripper"]["hash"].get<std::string>().size(), 16U);
  EXPECT_TRUE(plan["feasible"].get<bool>());
  for (const char* key : {"grasp", "cost_mm2", "residual", "contact_fraction", "penetration_mm", "search", "timings",
                          "flat", "collision", "fingers"}) {
    EXPECT_TRUE(plan.contains(key)) << key;
  }
  const json& grasp = plan["grasp"];
  for (const char* key : {"c1", "c2", "t", "width_mm", "gripper_pose"}) EXPECT_TRUE(grasp.contains(key)) << key;
  EXPECT_EQ(grasp["gripper_pose"]["matrix"].size(), 4U);
  EXPECT_EQ(grasp["gripper_pose"]["quaternion_wxyz"].size(), 4U);
  EXPECT_EQ(grasp["gripper_pose"]["position_mm"].size(), 3U);
  // The pose's rotation is the quaternion's.
  const json& m = grasp["gripper_pose"]["matrix"];
  const json& q = grasp["gripper_pose"]["quaternion_wxyz"];
  const Eigen::Quaterniond quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  EXPECT_NEAR(quat.toRotationMatrix()(0, 1), m[0][1].get<double>(), 1e-9);
  EXPECT_NEAR(quat.toRotationMatrix()(2, 0), m[2][0].get<double>(), 1e-9);
  for (const char* f : {"finger1", "finger2"}) {
    EXPECT_TRUE(plan["residual"][f].contains("rms_mm"));
    EXPECT_TRUE(plan["residual"][f].contains("max_mm"));
  }
  EXPECT_EQ(plan["search"]["levels"].size(), 3U);
  EXPECT_FALSE(plan["search"]["levels"][0]["points"].empty());
  EXPECT_TRUE(plan["flat"]["feasible"].get<bool>());
  EXPECT_EQ(plan["flat"]["tips"][0], "flat");
  ASSERT_EQ(plan["other_pairs"].size(), 1U);
  EXPECT_EQ(plan["other_pairs"][0]["pair"], "II,III");
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "plan_I_II.ply"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "plan_II_III.ply"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "plan_flat.ply"));
  // The pull test (docs/stability.md) for the pairs and the flat baseline, with the gripper's F.
  for (const json* block : {&plan, &plan["flat"], &plan["other_pairs"][0]}) {
    ASSERT_TRUE(block->contains("stability"));
    ASSERT_TRUE((*block)["stability"].is_object());
    const json& s = (*block)["stability"];
    EXPECT_EQ(s["model"]["grip_force_n"], 20.0);  // templates/grippers/baxter_electric.yaml
    EXPECT_LE(s["min_n"].get<double>(), s["model"]["cap_n"].get<double>());
    EXPECT_GE(s["min_n"].get<double>(), s["min_all_n"].get<double>());
    EXPECT_EQ((*block)["robustness"]["samples"], 32);
  }
  EXPECT_NE(r.out.find("stab N"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("designed holds more than flat on "), std::string::npos) << r.out;
}

TEST(PlanCli, StabilityFlagsReachThePullTest) {
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path design = bundled_design().dir / "design.json";
  const fs::path object = cylinder_stl(dir);
  const std::string base =
      "plan --design '" + design.string() + "' --object '" + object.string() + "' --no-ply" + kFast;
  const RunResult a =
      run(dir, base + " --out a --friction 0.3 --grip-force 12 --compliance 0.5 --pull-cap 25 --perturb 4");
  ASSERT_EQ(a.exit_code, 0) << a.out << a.err;
  const json s = read_json(dir / "a" / "plan.json")["stability"];
  EXPECT_EQ(s["model"]["friction"], 0.3);
  EXPECT_EQ(s["model"]["grip_force_n"], 12.0);
  EXPECT_EQ(s["model"]["compliance_mm"], 0.5);
  EXPECT_EQ(s["model"]["cap_n"], 25.0);
  for (const auto& [key, value] : s["pull_n"].items()) EXPECT_LE(value.get<double>(), 25.0) << key;
  EXPECT_EQ(read_json(dir / "a" / "plan.json")["robustness"]["min_n"].size(), 4U);
  const RunResult b = run(dir, base + " --out b --perturb 0");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_TRUE(read_json(dir / "b" / "plan.json")["robustness"].is_null());
  const RunResult c = run(dir, base + " --out c --no-stability");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_FALSE(read_json(dir / "c" / "plan.json").contains("stability"));
  EXPECT_EQ(c.out.find("stab N"), std::string::npos) << c.out;
  // Beyond the paper: of the 16 best candidates by eq. 12, the one that holds best; the residual
  // objective's grasp is among them, so the chosen one holds at least as much.
  const RunResult e = run(dir, base + " --out e --perturb 0 --objective stability");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_GE(read_json(dir / "e" / "plan.json")["stability"]["min_n"].get<double>(),
            read_json(dir / "b" / "plan.json")["stability"]["min_n"].get<double>() - 1e-9);
  EXPECT_GE(read_json(dir / "e" / "plan.json")["flat"]["stability"]["min_n"].get<double>(),
            read_json(dir / "b" / "plan.json")["flat"]["stability"]["min_n"].get<double>() - 1e-9);
  // plan.json says which objective chose the grasps.
  EXPECT_EQ(read_json(dir / "e" / "plan.json")["options"]["objective"], "stability");
  EXPECT_EQ(read_json(dir / "e" / "plan.json")["options"]["objective_candidates"], 16);
  EXPECT_EQ(read_json(dir / "b" / "plan.json")["options"]["objective"], "residual");
  EXPECT_NE(run(dir, base + " --out f --objective stability --no-stability").exit_code, 0);
  // --objective-candidates sets N; the 4 best are among the 16, so they hold at most as much.
  const RunResult g = run(dir, base + " --out g --perturb 0 --objective stability --objective-candidates 4");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(read_json(dir / "g" / "plan.json")["options"]["objective_candidates"], 4);
  EXPECT_LE(read_json(dir / "g" / "plan.json")["stability"]["min_n"].get<double>(),
            read_json(dir / "e" / "plan.json")["stability"]["min_n"].get<double>() + 1e-9);
  EXPECT_NE(run(dir, base + " --out h --objective stability --objective-candidates 0").exit_code, 0);
  const RunResult bad = run(dir, base + " --out d --friction -1");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--friction"), std::string::npos) << bad.err;
}

TEST(PlanCli, TooLargeIsExitCodeFourWithAReason) {
  const fs::path dir = testing::fresh_temp_dir();
  write_stl(dir / "big.stl", make_sphere(60, 64, 4.0));
  const fs::path design = bundled_design().dir / "design.json";
  const RunResult r = run(dir, "plan --design '" + design.string() + "' --object big.stl --out out --no-ply" + kFast);
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  const json plan = read_json(dir / "out" / "plan.json");
  EXPECT_FALSE(plan["feasible"].get<bool>());
  EXPECT_NE(plan["reason"].get<std::string>().find("too large"), std::string::npos) << plan["reason"];
  EXPECT_FALSE(fs::exists(dir / "out" / "plan_I_I.ply"));
}

TEST(PlanCli, AnObjectWhoseSizeLooksWrongForTheUnitIsAWarning) {
  // A 120 mm sphere read with --unit 0.01 is 1.2 mm across: the warning names mm.
  const fs::path dir = testing::fresh_temp_dir();
  write_stl(dir / "ball.stl", make_sphere(60, 32, 8.0));
  const fs::path design = bundled_design().dir / "design.json";
  const RunResult r = run(dir, "plan --design '" + design.string() +
                                   "' --object ball.stl --unit 0.01 --out out --no-ply --no-stability" + kFast);
  EXPECT_GE(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ball.stl: the mesh is 1.2 mm long"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("likely mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("set --unit to mm"), std::string::npos) << r.err;
}

TEST(PlanCli, BatchWritesOneFolderPerObjectAndASummary) {
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path object = cylinder_stl(dir);
  write_stl(dir / "box.stl", make_box(30, 40, 60, 2.0));
  const fs::path design = bundled_design().dir / "design.json";
  const RunResult r = run(dir, "plan --design '" + design.string() + "' --objects '" + object.string() +
                                   "' box.stl --pair II,II --out out --no-ply" + kFast);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "cylinder" / "plan.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "box" / "plan.json"));
  const json summary = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(summary["results"].size(), 2U);
  EXPECT_NE(r.out.find("cylinder"), std::string::npos);
  EXPECT_NE(r.out.find("box"), std::string::npos);
}

/// `json` without its timing fields (wall times differ between any two runs) and the thread count
/// (results do not depend on it).
json without_timings(json j) {
  if (j.is_object()) {
    j.erase("timings");
    j.erase("threads");
    for (auto& [key, value] : j.items()) value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timings(value);
  }
  return j;
}

/// A batch of five objects, two with the same file stem (their folders are numbered): the
/// objects of the sharding tests and of docs/scale-out.md's scripts.
std::vector<std::string> shard_batch(const fs::path& dir) {
  fs::create_directories(dir / "more");
  write_stl(dir / "cylinder.stl", make_cylinder(16, 90, 48, 4.0));
  write_stl(dir / "box.stl", make_box(30, 40, 60, 4.0));
  write_stl(dir / "ball.stl", make_sphere(20, 24, 4.0));
  write_stl(dir / "more" / "cylinder.stl", make_cylinder(12, 70, 48, 4.0));
  write_stl(dir / "slab.stl", make_box(25, 50, 20, 4.0));
  return {"cylinder.stl", "box.stl", "ball.stl", "more/cylinder.stl", "slab.stl"};
}

/// The rows of a summary.json with their plan.json read in (timings left out), object by object.
json results_with_plans(const fs::path& summary) {
  json out = json::array();
  for (json row : read_json(summary)["results"]) {
    row["plan_json"] = without_timings(read_json(summary.parent_path() / row["plan"].get<std::string>()));
    row.erase("plan");
    out.push_back(row);
  }
  return out;
}

TEST(PlanCli, ShardedBatchMergesIntoWhatOneRunGives) {
  const fs::path dir = testing::fresh_temp_dir();
  std::string objects;
  for (const std::string& o : shard_batch(dir)) objects += " '" + o + "'";
  const std::string base = "plan --design '" + (bundled_design().dir / "design.json").string() + "' --objects" +
                           objects + " --pair I,II --no-ply --perturb 2" + kFast;
  const RunResult whole = run(dir, base + " --out whole");
  ASSERT_TRUE(whole.exit_code == 0 || whole.exit_code == 4) << whole.err;
  for (const int n : {2, 3}) {
    std::string shards;
    for (int i = 0; i < n; ++i) {
      const std::string out = "s" + std::to_string(n) + "_" + std::to_string(i);
      const RunResult r = run(dir, base + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " --out " + out);
      ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.err;
      EXPECT_EQ(read_json(dir / out / "summary.json")["shard"]["count"], n);
      shards += " " + out;
    }
    const RunResult merged = run(dir, "merge" + shards + " --out m" + std::to_string(n));
    EXPECT_EQ(merged.exit_code, whole.exit_code) << merged.err;
    EXPECT_NE(merged.out.find("merged " + std::to_string(n) + " shards, 5 objects"), std::string::npos) << merged.out;
    // Same rows in the same order, the same plans (the numbered folder included), whatever N.
    const fs::path summary = dir / ("m" + std::to_string(n)) / "summary.json";
    EXPECT_EQ(results_with_plans(summary), results_with_plans(dir / "whole" / "summary.json")) << n << " shards";
  }
  EXPECT_TRUE(fs::is_regular_file(dir / "s2_1" / "cylinder_2" / "plan.json"));  // more/cylinder.stl, object 3
}

TEST(PlanCli, GnuParallelScriptOfScaleOutDocsGivesTheUnshardedResult) {
  // examples/scale-out/plan_parallel.sh (docs/scale-out.md): 2 shards of 1 thread with GNU parallel.
  if (std::system("command -v parallel > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "GNU parallel not installed (Debian: parallel): scale-out script test skipped";
  }
  const fs::path dir = testing::fresh_temp_dir();
  std::string list;
  for (const std::string& o : shard_batch(dir)) list += o + "\n";
  write_text_file_atomically(dir / "objects.txt", list);
  const std::string design = (bundled_design().dir / "design.json").string();
  const std::string flags = " --pair I,II --no-ply --perturb 2 --iterations 6 --centres 2";
  const RunResult whole =
      run(dir, "plan --design '" + design + "' --objects $(cat objects.txt) --threads 2 --out whole" + flags);
  ASSERT_TRUE(whole.exit_code == 0 || whole.exit_code == 4) << whole.err;
  const std::string script = (testing::source_dir() / "examples" / "scale-out" / "plan_parallel.sh").string();
  const std::string command = "cd '" + dir.string() + "' && TIPFORGE='" + std::string(TIPFORGE_EXECUTABLE) + "' '" +
                              script + "' 2 par '" + design + "' objects.txt" + flags + " > par.txt 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << read_file(dir / "par.txt");
  EXPECT_TRUE(fs::is_regular_file(dir / "par" / "shard-0" / "summary.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "par" / "shard-1" / "summary.json"));
  EXPECT_EQ(results_with_plans(dir / "par" / "merged" / "summary.json"),
            results_with_plans(dir / "whole" / "summary.json"));
}

TEST(PlanCli, SlurmJobArrayScriptOnASingleNodeSlurm) {
  // examples/scale-out/plan_slurm.sh (docs/scale-out.md) on a single-node Slurm that
  // slurm_single_node.sh starts in the test's folder (munged, slurmctld, slurmd) and stops again.
  const fs::path dir = testing::fresh_temp_dir();
  std::string list;
  for (const std::string& o : shard_batch(dir)) list += (dir / o).string() + "\n";  // the jobs run elsewhere
  write_text_file_atomically(dir / "objects.txt", list);
  const std::string design = (bundled_design().dir / "design.json").string();
  const std::string flags = " --pair I,II --no-ply --perturb 2 --iterations 6 --centres 2";
  const std::string runner = (testing::source_dir() / "tests" / "plan" / "slurm_single_node.sh").string();
  const std::string script = (testing::source_dir() / "examples" / "scale-out" / "plan_slurm.sh").string();
  const std::string command = "TIPFORGE='" + std::string(TIPFORGE_EXECUTABLE) + "' '" + runner + "' '" +
                              (dir / "slurm").string() + "' '" + script + "' 2 out '" + design + "' '" +
                              (dir / "objects.txt").string() + "'" + flags + " > '" + (dir / "slurm.txt").string() +
                              "' 2>&1";
  fs::create_directories(dir / "slurm");
  const int status = std::system(command.c_str());
  const std::string log = read_file(dir / "slurm.txt");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) GTEST_SKIP() << log;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  const RunResult whole = run(dir, "plan --design '" + design + "' --objects $(cat objects.txt) --out whole" + flags);
  ASSERT_TRUE(whole.exit_code == 0 || whole.exit_code == 4) << whole.err;
  EXPECT_EQ(results_with_plans(dir / "slurm" / "out" / "merged" / "summary.json"),
            results_with_plans(dir / "whole" / "summary.json"));
}

TEST(PlanCli, MergeRefusesIncompleteOrMixedShards) {
  const fs::path dir = testing::fresh_temp_dir();
  const std::vector<std::string> objects = shard_batch(dir);
  const std::string base = "plan --design '" + (bundled_design().dir / "design.json").string() + "' --objects '" +
                           objects[0] + "' '" + objects[1] + "' '" + objects[2] +
                           "' --pair I,I --no-ply --no-stability" + kFast;
  ASSERT_LE(run(dir, base + " --shard 0/2 --out a").exit_code, 4);
  ASSERT_LE(run(dir, base + " --shard 1/2 --out b").exit_code, 4);
  RunResult r = run(dir, "merge a --out m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard(s) 1 of 2 are missing"), std::string::npos) << r.err;
  r = run(dir, "merge a a b --out m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
  r = run(dir, "merge a nowhere --out m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nowhere: no summary.json"), std::string::npos) << r.err;
  r = run(dir, base + " --shard 2/2 --out c");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard: expected I/N"), std::string::npos) << r.err;
  r = run(dir, base + " --shard 1/x --out c");
  EXPECT_EQ(r.exit_code, 2);
  // A shard from another batch (3 objects vs 1) is refused.
  ASSERT_LE(run(dir, "plan --design '" + (bundled_design().dir / "design.json").string() + "' --object '" + objects[0] +
                         "' --pair I,I --no-ply --no-stability --shard 0/2 --out d" + kFast)
                .exit_code,
            4);
  r = run(dir, "merge d b --out m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("expected the shards of one batch"), std::string::npos) << r.err;
}

TEST(PlanCli, BadInputIsExitCodeTwo) {
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path object = cylinder_stl(dir);
  const fs::path design = bundled_design().dir / "design.json";
  const std::string base = "plan --design '" + design.string() + "' --object '" + object.string() + "' --out out";
  RunResult r = run(dir, base + " --pair I,IX");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("IX"), std::string::npos) << r.err;
  r = run(dir, base + " --slot 7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("slot"), std::string::npos) << r.err;
  r = run(dir, base + " --fingers medium");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("medium"), std::string::npos) << r.err;
  r = run(dir, "plan --design missing.json --object '" + object.string() + "' --out out");
  EXPECT_EQ(r.exit_code, 2);
  r = run(dir, "check --tip missing.stl --object '" + object.string() + "' --out out");
  EXPECT_EQ(r.exit_code, 2);
}

// check takes a tip's support from the design.json solids.json records only while its bytes are
// those recorded; otherwise every pad point counts, as for a foreign tip.
TEST(PlanCli, CheckTakesTheSupportOnlyFromTheRecordedDesign) {
  const fs::path dir = testing::fresh_temp_dir();
  const BundledDesign& b = bundled_design();
  const fs::path object = cylinder_stl(dir);
  for (const char* name : {"tip_I.stl", "solids.json", "design.json"}) {
    fs::create_directories(dir / "same");
    fs::copy_file(b.dir / name, dir / "same" / name);
  }
  fs::create_directories(dir / "edited");
  fs::copy_file(b.dir / "tip_I.stl", dir / "edited" / "tip_I.stl");
  fs::copy_file(b.dir / "solids.json", dir / "edited" / "solids.json");
  write_text_file_atomically(dir / "edited" / "design.json", read_file(b.dir / "design.json") + "\n");
  std::map<std::string, json> plans;
  for (const char* which : {"same", "edited"}) {
    const RunResult r = run(dir, "check --tip '" + (dir / which / "tip_I.stl").string() + "' --object '" +
                                     object.string() + "' --out out_" + which + " --no-ply" + kFast);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const bool taken = r.err.find("tip I: support (where its members touched the pad) from") != std::string::npos;
    EXPECT_EQ(taken, std::string(which) == "same") << which << ": " << r.err;
    plans[which] = read_json(dir / ("out_" + std::string(which)) / "plan.json");
  }
  for (const json& f : plans["same"]["fingers"]) {
    EXPECT_LT(f["supported_area_points"].get<double>(), f["area_points"].get<double>());
    EXPECT_LT(f["designed_contact_fraction"].get<double>(), 1.0);
  }
  for (const json& f : plans["edited"]["fingers"]) {
    EXPECT_EQ(f["supported_area_points"], f["area_points"]);
    EXPECT_DOUBLE_EQ(f["designed_contact_fraction"].get<double>(), 1.0);
  }
}

TEST(PlanCli, CheckOnOurOwnStlsReproducesPlan) {
  const fs::path dir = testing::fresh_temp_dir();
  const BundledDesign& b = bundled_design();
  const fs::path object = cylinder_stl(dir);
  double shift_i = 0;
  double shift_ii = 0;
  for (const SolidStageTip& t : b.solids.tips) {
    if (t.name == "I") shift_i = t.solid.pad_shift_mm;
    if (t.name == "II") shift_ii = t.solid.pad_shift_mm;
  }
  // The full search (not kFast): on the symmetric cylinder the fast search's two centres land on
  // either of two mirror-image optima whose costs differ by 17 %, and the STL's print-grid heights
  // against the exact pad decide which; the full search finds the same grasp for both.
  const std::string search = " --threads 2";
  RunResult r = run(dir, "plan --design '" + (b.dir / "design.json").string() + "' --object '" + object.string() +
                             "' --pair I,II --out planned --no-ply" + search);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ostringstream offsets;
  offsets << std::setprecision(17) << shift_i << "," << shift_ii;  // solids.json's shifts to the bit
  r = run(dir, "check --tip '" + (b.dir / "tip_I.stl").string() + "' --tip '" + (b.dir / "tip_II.stl").string() +
                   "' --pad-offset " + offsets.str() + " --object '" + object.string() + "' --out checked --no-ply" +
                   search);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The supports come from design.json (named by solids.json beside the STLs), so residuals and
  // offsets are taken on the same points as in plan.
  EXPECT_NE(r.err.find("tip II: support (where its members touched the pad) from"), std::string::npos) << r.err;
  const json planned = read_json(dir / "planned" / "plan.json");
  const json checked = read_json(dir / "checked" / "plan.json");
  EXPECT_EQ(checked["command"], "check");
  ASSERT_TRUE(checked["feasible"].get<bool>());
  const auto point = [](const json& v) {
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  for (const char* key : {"c1", "c2"}) {
    EXPECT_LT((point(planned["grasp"][key]) - point(checked["grasp"][key])).norm(), 0.2) << key;
  }
  EXPECT_LT((point(planned["grasp"]["t"]) - point(checked["grasp"]["t"])).norm(), 0.02);
  // The same cost within the print resolution (heights agree to < 0.1 mm).
  const double a = planned["cost_mm2"].get<double>();
  const double c = checked["cost_mm2"].get<double>();
  EXPECT_NEAR(c, a, 0.02 * a + 0.01);
  EXPECT_NEAR(checked["flat"]["cost_mm2"].get<double>(), planned["flat"]["cost_mm2"].get<double>(), 1e-9);
  // Without --pad-offset, the shifts come from solids.json beside the STLs: the same result.
  r = run(dir, "check --tip '" + (b.dir / "tip_I.stl").string() + "' --tip '" + (b.dir / "tip_II.stl").string() +
                   "' --object '" + object.string() + "' --out automatic --no-ply" + search);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("solids.json"), std::string::npos) << r.err;
  const json automatic = read_json(dir / "automatic" / "plan.json");
  EXPECT_NEAR(automatic["cost_mm2"].get<double>(), checked["cost_mm2"].get<double>(), 1e-6 * a);
  EXPECT_LT((point(automatic["grasp"]["c1"]) - point(checked["grasp"]["c1"])).norm(), 1e-6);
}

}  // namespace
}  // namespace tipforge

#endif
