// plan.json and summary.json: what write_plan_json writes, read_plan_json reads back (a second write
// gives the same text), and a missing or mistyped field is an error naming the file and the field.

#include "tipforge/plan/plan_file.hpp"
#include "expect_error.hpp"
#include "plan_test_support.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/template_file.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace tipforge {
namespace {

using plan_testing::baxter_gripper;
using plan_testing::baxter_mount;
using plan_testing::fast_options;

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A plan file of a box with the Baxter gripper: one feasible pair, and a flat baseline on a
/// sphere too large for the gripper (no grasp), so both kinds of block are written.
PlanFile sample_file() {
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  const GripperSetup gripper = baxter_gripper(2);
  PlanOptions options = fast_options(5, 2);
  options.pad_press_mm = std::numeric_limits<double>::infinity();  // written as null
  const PlanObject box(make_box(30, 40, 60), "box");
  const PlanObject large(make_sphere(60.0), "large");
  PlanFile file;
  file.tipforge_version = version();
  file.command = VerifyCommand::check;
  file.design = "design.json";
  file.object = PlanFileObject{
      "box.obj", "box", "mm", 1.0, box.mesh().faces.size(), box.closed(), bounding_box(box.mesh()), box.cloud().size()};
  file.gripper = PlanFileGripper{"baxter_electric", "baxter_electric.yaml", 2, "narrow"};
  file.options = options;
  file.objective = PlanObjective::stability;
  file.objective_candidates = 7;
  file.job_hash = "0123456789abcdef";
  file.inputs = {{"design", "design.json", "fedcba9876543210"}, {"object", "box.obj", "00000000000000ff"}};
  file.tips = {plan_file_tip(flat)};
  // The first pair carries a pull test (docs/stability.md), the flat baseline a null one.
  StabilityResult stability;
  stability.pull_n = {10, 10.5, 11, 11.5, 30, 29};
  stability.unbounded[4] = true;
  stability.min_n = 10;
  stability.min_all_n = 10;
  stability.contacts = {120, 130};
  RobustnessResult robustness;
  robustness.samples = 2;
  robustness.sigma_mm = 1;
  robustness.sigma_deg = 3;
  robustness.threshold_n = 5;
  robustness.min_n = {4, 8};
  robustness.hold_fraction = 0.5;
  robustness.mean_min_n = 6;
  robustness.p10_min_n = 4.4;
  file.pairs.push_back(PlanFilePair{
      {"flat", "flat"}, plan_grasp(box, flat, flat, &gripper, options), "a.ply", stability, robustness, true});
  file.pairs.push_back(PlanFilePair{
      {"flat", "flat"}, plan_grasp(large, flat, flat, &gripper, options), "", std::nullopt, std::nullopt, true});
  file.stability_run = true;
  file.flat = file.pairs.back().plan;
  file.flat_ply = "flat.ply";
  file.prepare_seconds = 0.25;
  file.object_total_seconds = 1.5;
  return file;
}

TEST(PlanFile, WrittenFileReadsBackToTheSameText) {
  const PlanFile file = sample_file();
  ASSERT_TRUE(file.pairs.front().plan.feasible) << file.pairs.front().plan.reason;
  ASSERT_FALSE(file.flat.feasible);
  const std::filesystem::path path = testing::fresh_temp_dir() / "plan.json";
  write_plan_json(path, file);
  const PlanFile read = read_plan_json(path);
  EXPECT_EQ(plan_json_text(read), slurp(path));

  EXPECT_EQ(read.command, VerifyCommand::check);
  // What chose the grasps, and what the plan was made from.
  EXPECT_EQ(read.objective, PlanObjective::stability);
  EXPECT_EQ(read.objective_candidates, 7);
  EXPECT_EQ(read.job_hash, "0123456789abcdef");
  ASSERT_EQ(read.inputs.size(), 2U);
  EXPECT_EQ(read.inputs[1].role, "object");
  EXPECT_EQ(read.inputs[1].path, "box.obj");
  EXPECT_EQ(read.inputs[0].hash, "fedcba9876543210");
  ASSERT_EQ(read.pairs.size(), 2U);
  const GraspPlan& a = file.pairs.front().plan;
  const GraspPlan& b = read.pairs.front().plan;
  EXPECT_TRUE(b.feasible);
  EXPECT_EQ(b.cost_mm2, a.cost_mm2);
  EXPECT_EQ(b.grasp.c1, a.grasp.c1);
  EXPECT_EQ(b.centre_index, a.centre_index);
  EXPECT_TRUE(b.gripper_pose.matrix().isApprox(a.gripper_pose.matrix(), 1e-12));
  EXPECT_EQ(b.fingers[1].residual_rms_mm, a.fingers[1].residual_rms_mm);
  EXPECT_EQ(b.fingers[1].supported_area_points, a.fingers[1].supported_area_points);
  EXPECT_EQ(b.fingers[1].supported_area_points, b.fingers[1].area_points);  // the flat tip has no support
  EXPECT_EQ(b.diagnostics.levels.size(), a.diagnostics.levels.size());
  EXPECT_EQ(b.diagnostics.levels.front().lines.size(), a.diagnostics.levels.front().lines.size());
  EXPECT_EQ(read.pairs.front().ply, "a.ply");
  EXPECT_TRUE(std::isinf(read.options.pad_press_mm));
  EXPECT_EQ(read.options.centre_count, 2);
  EXPECT_EQ(read.flat.reason, file.flat.reason);
  EXPECT_EQ(read.flat.fingers[0].area_points, 0U);
  EXPECT_EQ(read.flat_ply, "flat.ply");
  ASSERT_TRUE(read.gripper.has_value());
  EXPECT_EQ(read.gripper->slot, 2);
  EXPECT_DOUBLE_EQ(read.object_total_seconds, 1.5);
  // The pull test's blocks.
  ASSERT_TRUE(read.pairs.front().stability.has_value());
  EXPECT_EQ(read.pairs.front().stability->pull_n[3], 11.5);
  EXPECT_TRUE(read.pairs.front().stability->unbounded[4]);
  EXPECT_FALSE(read.pairs.front().stability->unbounded[5]);
  EXPECT_EQ(read.pairs.front().stability->contacts[1], 130U);
  ASSERT_TRUE(read.pairs.front().robustness.has_value());
  EXPECT_EQ(read.pairs.front().robustness->min_n, (std::vector<double>{4, 8}));
  EXPECT_EQ(read.pairs.front().robustness->hold_fraction, 0.5);
  EXPECT_TRUE(read.pairs.back().stability_run);
  EXPECT_FALSE(read.pairs.back().stability.has_value());
  EXPECT_TRUE(read.stability_run);
  EXPECT_FALSE(read.flat_stability.has_value());
}

TEST(PlanFile, GripperPoseIsAlsoInMetresWithAQuaternionAsRosNamesThem) {
  const PlanFile file = sample_file();
  const std::filesystem::path path = testing::fresh_temp_dir() / "plan.json";
  write_plan_json(path, file);
  const nlohmann::json doc = nlohmann::json::parse(slurp(path));
  const nlohmann::json& pose = doc.at("grasp").at("gripper_pose");
  const nlohmann::json& ros = pose.at("ros");
  const RigidTransform& g = file.pairs.front().plan.gripper_pose;
  EXPECT_NEAR(ros.at("position").at("x").get<double>(), g.translation.x() / 1000, 1e-15);
  EXPECT_NEAR(ros.at("position").at("y").get<double>(), g.translation.y() / 1000, 1e-15);
  EXPECT_NEAR(ros.at("position").at("z").get<double>(), g.translation.z() / 1000, 1e-15);
  const nlohmann::json& o = ros.at("orientation");
  const Eigen::Quaterniond q(o.at("w").get<double>(), o.at("x").get<double>(), o.at("y").get<double>(),
                             o.at("z").get<double>());
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_LT((q.toRotationMatrix() - g.rotation).norm(), 1e-9);
  EXPECT_GT(g.translation.norm(), 1.0);  // a real pose, not the identity
  // It reads back (the reader takes the matrix) and writes the same text.
  EXPECT_EQ(plan_json_text(read_plan_json(path)), slurp(path));
}

/// The message of read_plan_json on `doc`, or "" when it reads.
std::string read_error(const nlohmann::ordered_json& doc) {
  const std::filesystem::path path = testing::fresh_temp_dir() / "plan.json";
  std::ofstream(path) << doc.dump(1);
  try {
    (void)read_plan_json(path);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(PlanFile, MissingOrMistypedFieldsAreNamed) {
  const std::filesystem::path path = testing::fresh_temp_dir() / "plan.json";
  write_plan_json(path, sample_file());
  const auto good = nlohmann::ordered_json::parse(slurp(path));
  ASSERT_EQ(read_error(good), "");

  auto missing = good;
  missing["flat"]["collision"].erase("piece");
  EXPECT_NE(read_error(missing).find("/flat/collision/piece"), std::string::npos) << read_error(missing);
  auto mistyped = good;
  mistyped["grasp"]["level"] = "two";
  const std::string message = read_error(mistyped);
  EXPECT_NE(message.find("/grasp/level"), std::string::npos) << message;
  EXPECT_NE(message.find("whole number"), std::string::npos) << message;
  auto placement = good;
  placement["options"]["placement"] = "pressd";
  EXPECT_NE(read_error(placement).find("placement"), std::string::npos) << read_error(placement);
  auto objective = good;
  objective["options"]["objective"] = "stabilty";
  EXPECT_NE(read_error(objective).find("/options/objective"), std::string::npos) << read_error(objective);
  auto candidates = good;
  candidates["options"]["objective_candidates"] = 0;
  EXPECT_NE(read_error(candidates).find("objective_candidates"), std::string::npos) << read_error(candidates);
  auto inputs = good;
  inputs["inputs"][0].erase("hash");
  EXPECT_NE(read_error(inputs).find("/inputs/0/hash"), std::string::npos) << read_error(inputs);
  auto schema = good;
  schema["schema"] = "tipforge.plan/2";
  EXPECT_NE(read_error(schema).find("/schema"), std::string::npos) << read_error(schema);
  EXPECT_THROW_NAMING((void)read_plan_json(path.parent_path() / "none.json"), IoError, "none.json", "cannot open");
}

TEST(PlanFile, SummaryReadsBack) {
  const std::vector<PlanSummaryRow> rows{
      {"box", "I,II", true, "", 1.25, false, std::nullopt, "box/plan.json", 12.5, std::nullopt, 0},
      {"can", "I,II", false, "too large", std::nullopt, true, 0.5, "can/plan.json", std::nullopt, 7.25, 4}};
  const std::filesystem::path path = testing::fresh_temp_dir() / "summary.json";
  write_plan_summary_json(path, rows, PlanShard{0, 4, 7});
  const PlanSummary summary = read_plan_summary(path);
  ASSERT_TRUE(summary.shard.has_value());
  EXPECT_EQ(summary.shard->count, 4U);
  EXPECT_EQ(summary.shard->objects, 7U);
  EXPECT_EQ(summary.rows[1].object_index, 4U);
  const std::vector<PlanSummaryRow> read = read_plan_summary_json(path);
  ASSERT_EQ(read.size(), 2U);
  EXPECT_EQ(read[0].cost_mm2, 1.25);
  EXPECT_FALSE(read[0].flat_cost_mm2.has_value());
  EXPECT_EQ(read[1].reason, "too large");
  EXPECT_EQ(read[1].flat_cost_mm2, 0.5);
  EXPECT_EQ(read[0].stability_n, 12.5);
  EXPECT_FALSE(read[0].flat_stability_n.has_value());
  EXPECT_EQ(read[1].flat_stability_n, 7.25);
  EXPECT_EQ(read[1].plan, "can/plan.json");
  // Without a shard block (one run) there is none; a bad one names the field.
  write_plan_summary_json(path, rows);
  EXPECT_FALSE(read_plan_summary(path).shard.has_value());
  nlohmann::json doc = nlohmann::json::parse(slurp(path));
  doc["shard"] = {{"index", 3}, {"count", 2}, {"objects", 7}};
  std::ofstream(path) << doc.dump();
  EXPECT_THROW_NAMING((void)read_plan_summary(path), InvalidInput, "summary.json", "/shard/index");
}

TEST(PlanFile, ChoicesRejectUnknownWords) {
  EXPECT_EQ(from_string<PadPlacement>(enum_name(PadPlacement::contact_point), "x"), PadPlacement::contact_point);
  EXPECT_EQ(from_string<VerifyCommand>(enum_name(VerifyCommand::check), "x"), VerifyCommand::check);
  try {
    (void)from_string<PadPlacement>("presed", "--placement");
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("--placement"), std::string::npos) << message;
    EXPECT_NE(message.find("did you mean 'pressed'"), std::string::npos) << message;
  }
  EXPECT_THROW_NAMING((void)from_string<VerifyCommand>("Plan", "command"), InvalidInput, "command",
                      "did you mean 'plan'");
}

TEST(TemplateFile, NamesAndPathsResolveAndUnknownNamesListTheChoices) {
  const std::filesystem::path templates = testing::source_dir() / "templates";
  EXPECT_EQ(resolve_template_file("baxter_electric", templates, TemplateKind::gripper, "--gripper"),
            templates / "grippers" / "baxter_electric.yaml");
  const std::filesystem::path file = templates / "mounts" / "baxter_electric.yaml";
  EXPECT_EQ(resolve_template_file(file.string(), templates, TemplateKind::mount, "--mount"), file);
  try {
    (void)resolve_template_file("robotiq", templates, TemplateKind::mount, "--mount");
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("--mount"), std::string::npos) << message;
    EXPECT_NE(message.find("baxter_electric"), std::string::npos) << message;
  }
  EXPECT_THROW_NAMING((void)resolve_template_file("missing.yaml", templates, TemplateKind::gripper, "--gripper"),
                      InvalidInput, "--gripper", "missing.yaml not found");
}

}  // namespace
}  // namespace tipforge
