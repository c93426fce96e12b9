// The Franka hand and Robotiq 2F-85 gripper models: each template validates, the prismatic hand's
// tip frames, the 2F-85's pad position against the opening checked against the xacro's forward
// kinematics (joint chain read from ../shared/data), the four-bar's loader errors, and the planner
// placing its knuckles.

#include "expect_error.hpp"
#include "plan_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/constants.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <map>
#include <regex>
#include <string>

namespace tipforge {
namespace {

std::filesystem::path gripper_file(const std::string& name) {
  return testing::source_dir() / "templates" / "grippers" / (name + ".yaml");
}

TEST(GripperModels, FrankaHandTemplateValidates) {
  const GripperModel model = load_gripper_model(gripper_file("franka_hand"));
  EXPECT_EQ(model.name, "franka_hand");
  EXPECT_EQ(model.mount, "franka_hand");
  EXPECT_EQ(model.kinematics, GripperKinematics::prismatic);
  EXPECT_DOUBLE_EQ(model.travel_max_mm, 40.0);  // finger_joint1 upper="0.04"
  EXPECT_DOUBLE_EQ(model.grip_force_n, 100.0);  // effort="100"
  EXPECT_EQ(model.slot_count, 1);
  for (const double travel : {0.0, 12.5, 40.0}) {
    const RigidTransform t1 = tip_frame_in_gripper(model, {}, 1, travel);
    const RigidTransform t2 = tip_frame_in_gripper(model, {}, 2, travel);
    EXPECT_NEAR(t1.translation.y(), -travel, 1e-12);  // the finger frames sit on y = 0 closed
    EXPECT_NEAR(t2.translation.y(), travel, 1e-12);
    EXPECT_NEAR(t1.translation.z(), 0.0, 1e-12);
    EXPECT_TRUE(linkage_boxes(model, 1, travel).empty());
  }
  // The diagonal finger box is turned by −π/6 about x in T (the xacro's π/6 in the finger frame).
  const GripperBox& diagonal = finger_type(model, {}).boxes.at(2);
  EXPECT_EQ(diagonal.name, "diagonal finger");
  EXPECT_NEAR(std::atan2(diagonal.rotation(2, 1), diagonal.rotation(1, 1)), -pi / 6, 1e-12);
}

/// One joint of the xacro: origin (mm), axis and the mimic multiplier (1 without mimic).
struct XacroJoint {
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double multiplier = 1;
};

/// The joints of robotiq_2f_85_macro.urdf.xacro by name (without the ${prefix}), read with regular
/// expressions: enough for this file's flat <joint> blocks.
std::map<std::string, XacroJoint> read_xacro_joints(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  std::map<std::string, XacroJoint> joints;
  const std::regex block(R"re(<joint name="\$\{prefix\}(\w+)"[\s\S]*?</joint>)re");
  const std::regex origin(R"re(<origin xyz="([-\d.e]+) ([-\d.e]+) ([-\d.e]+)")re");
  const std::regex axis(R"re(<axis xyz="([-\d.e]+) ([-\d.e]+) ([-\d.e]+)")re");
  const std::regex mimic(R"re(<mimic joint="[^"]*"(?: multiplier="([-\d.e]+)")?)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), block); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[0];
    XacroJoint j;
    std::smatch m;
    if (std::regex_search(body, m, origin))
      j.origin_mm = 1000.0 * Eigen::Vector3d(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
    if (std::regex_search(body, m, axis)) j.axis = Eigen::Vector3d(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
    if (std::regex_search(body, m, mimic) && m[1].matched) j.multiplier = std::stod(m[1]);
    joints[(*it)[1]] = j;
  }
  return joints;
}

/// Forward kinematics of the xacro: the fingertip link of `side` ("left"/"right") in the base
/// frame (mm) at knuckle angle θ of the left knuckle joint.
RigidTransform xacro_fingertip(const std::map<std::string, XacroJoint>& joints, const std::string& side, double theta) {
  auto joint = [&](const std::string& name, bool revolute) {
    const XacroJoint& j = joints.at("robotiq_85_" + side + "_" + name + "_joint");
    RigidTransform t;
    t.translation = j.origin_mm;
    if (revolute) t.rotation = Eigen::AngleAxisd(j.multiplier * theta, j.axis.normalized()).toRotationMatrix();
    return t;
  };
  return joint("knuckle", true) * joint("finger", false) * joint("finger_tip", true);
}

TEST(GripperModels, Robotiq2f85PadPositionMatchesTheXacroKinematics) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const auto joints = read_xacro_joints(data / "robotiq_2f85" / "robotiq_2f_85_macro.urdf.xacro");
  ASSERT_EQ(joints.count("robotiq_85_left_finger_tip_joint"), 1U);
  const GripperModel model = load_gripper_model(gripper_file("robotiq_2f85"));
  ASSERT_EQ(model.kinematics, GripperKinematics::four_bar);
  // A point on the stock pad's face on the link's mid-plane, in left_finger_tip_link (mm), and the
  // same point in T (p_T = (y, −x, z) of the link): the contact reference of our flat pad.
  const Eigen::Vector3d pad_link(-25.26, 0.0, 32.02);
  RigidTransform pad_in_t;
  pad_in_t.translation = Eigen::Vector3d(pad_link.y(), -pad_link.x(), pad_link.z());
  const OpeningRange range = opening_range(model, {}, pad_in_t, pad_in_t);
  // G's axes in the base frame: x_G = −y, y_G = x, z_G = z.
  auto to_g = [](const Eigen::Vector3d& b) { return Eigen::Vector3d(-b.y(), b.x(), b.z()); };
  for (const double theta : {0.0, 0.2, 0.4, 0.6, 0.8}) {
    const Eigen::Vector3d left = to_g(xacro_fingertip(joints, "left", theta).apply(pad_link));
    // The right fingertip link is the left one mirrored in x of the base (its mesh too).
    const Eigen::Vector3d right =
        to_g(xacro_fingertip(joints, "right", theta).apply(Eigen::Vector3d(-pad_link.x(), pad_link.y(), pad_link.z())));
    const double opening = left.y() - right.y();
    // The model, given only the opening: travel, then both pads.
    const double travel = travel_for_opening(range, opening);
    EXPECT_NEAR(knuckle_angle(model, travel), theta, 1e-6) << "theta " << theta;
    const Eigen::Vector3d model_left = tip_frame_in_gripper(model, {}, 2, travel).apply(pad_in_t.translation);
    const Eigen::Vector3d model_right = tip_frame_in_gripper(model, {}, 1, travel).apply(pad_in_t.translation);
    EXPECT_LT((model_left - left).norm(), 0.1) << "theta " << theta << ", opening " << opening << " mm";
    EXPECT_LT((model_right - right).norm(), 0.1) << "theta " << theta << ", opening " << opening << " mm";
  }
  // The stroke: about 85 mm of opening, and the pads rise by about 13.5 mm as they close.
  EXPECT_NEAR(range.max_mm - range.min_mm, 2 * model.travel_max_mm, 1e-9);
  EXPECT_GT(range.max_mm, 84.0);
  EXPECT_LT(range.min_mm, 1.0);
  EXPECT_NEAR(tip_frame_height(model, 0.0) - tip_frame_height(model, model.travel_max_mm), 13.5, 0.2);
}

TEST(GripperModels, Robotiq2f85KnucklesTurnWithTheOpening) {
  const GripperModel model = load_gripper_model(gripper_file("robotiq_2f85"));
  EXPECT_EQ(model.name, "robotiq_2f85");
  EXPECT_EQ(model.mount, "robotiq_2f85");
  EXPECT_NEAR(model.travel_max_mm, 42.4, 0.1);
  EXPECT_DOUBLE_EQ(model.grip_force_n, 235.0);
  EXPECT_NEAR(knuckle_angle(model, 0.0), 0.8, 1e-12);
  EXPECT_NEAR(knuckle_angle(model, model.travel_max_mm), 0.0, 1e-9);
  EXPECT_THROW_NAMING((void)knuckle_angle(model, 200.0), InvalidInput, "robotiq_2f85", "knuckle angle");
  for (const double travel : {0.0, 20.0, model.travel_max_mm}) {
    const std::vector<PlacedGripperBox> boxes2 = linkage_boxes(model, 2, travel);
    const std::vector<PlacedGripperBox> boxes1 = linkage_boxes(model, 1, travel);
    ASSERT_EQ(boxes2.size(), 3U);
    ASSERT_EQ(boxes1.size(), 3U);
    const double theta = knuckle_angle(model, travel);
    for (std::size_t i = 0; i < boxes2.size(); ++i) {
      // Finger 2's links turn by θ about x; finger 1's are their half-turn about z of G.
      EXPECT_NEAR(Eigen::AngleAxisd(boxes2[i].frame.rotation).angle(), theta, 1e-9);
      const Eigen::Vector3d c2 = boxes2[i].frame.apply(boxes2[i].box.centre_mm);
      const Eigen::Vector3d c1 = boxes1[i].frame.apply(boxes1[i].box.centre_mm);
      EXPECT_NEAR((c1 - Eigen::Vector3d(-c2.x(), -c2.y(), c2.z())).norm(), 0.0, 1e-9);
      EXPECT_GT(c2.y(), 0.0);
    }
  }
}

TEST(GripperModels, FourBarLoaderErrorsNameFileLineAndKey) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::string good = read_file(gripper_file("robotiq_2f85"));
  const auto expect_error = [&](const std::string& text, const std::string& words) {
    const std::filesystem::path file = dir / "g.yaml";
    write_text_file_atomically(file, text);
    EXPECT_THROW_NAMING((void)load_gripper_model(file), InvalidInput, file.string(), words);
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  expect_error(replaced("kinematics: four_bar", "kinematics: four_bars"), "did you mean 'four_bar'");
  expect_error(replaced("angle_rad: [0, 0.8]", "angle_rad: [0.8, 0]"), "four_bar.angle_rad");
  expect_error(replaced("angle_rad: [0, 0.8]", "angle_rad: [0, 3]"), "four_bar.angle_rad");
  expect_error(replaced("angle_rad: [0, 0.8]", "angle_rad: [0]"), "angle_rad");
  expect_error(replaced("kinematics: four_bar\n", "kinematics: four_bar\nfinger_travel_mm: [0, 40]\n"),
               "finger_travel_mm");
  expect_error(replaced("kinematics: four_bar", "kinematics: prismatic"), "finger_travel_mm");
  expect_error(replaced("crank_mm: [37.1575, 43.42168]", "crank_mm: [37.1575, x]"), "four_bar.crank_mm");
  // The key's line is reported.
  const std::string bad = replaced("pivot_mm: [12.7, 61.42]", "pivot: [12.7, 61.42]");
  const auto key = static_cast<std::ptrdiff_t>(bad.find("pivot: [12.7"));
  const auto line = static_cast<std::size_t>(std::count(bad.begin(), bad.begin() + key, '\n')) + 1;
  expect_error(bad, ":" + std::to_string(line) + ":");
  EXPECT_NO_THROW((void)load_gripper_model(gripper_file("robotiq_2f85")));
}

}  // namespace
}  // namespace tipforge
