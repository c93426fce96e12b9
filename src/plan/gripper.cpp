// load_gripper_model: the YAML gripper models of templates/grippers/ (schema in docs/verification.md),
// validated like job files: "file:line: key: expected ..., got ...".

#include "tipforge/plan/gripper.hpp"

#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "yaml_fields.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <set>

namespace tipforge {
namespace {
using yaml_detail::join;
using yaml_detail::num;
using yaml_detail::parse_number;
using yaml_detail::parse_scalar;
using yaml_detail::read_mapping;
using yaml_detail::require_keys;
using yaml_detail::suggestion;
using yaml_detail::Where;

/// A list of `count` finite numbers in mm.
std::vector<double> parse_list(const YAML::Node& node, const Where& where, std::size_t count) {
  return yaml_detail::parse_numbers(node, where, count, "a list of " + std::to_string(count) + " finite numbers",
                                    "a finite number (mm)");
}

/// URDF's rpy: R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Matrix3d rotation_from_rpy(const std::vector<double>& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

GripperBox parse_box(const YAML::Node& node, const Where& where) {
  GripperBox box;
  std::set<std::string> given;
  read_mapping(node, where, {"name", "centre_mm", "size_mm", "rpy_rad"},
               [&](const std::string& key, const YAML::Node& value, const Where& w) {
                 given.insert(key);
                 if (key == "name") {
                   box.name = parse_scalar(value, w);
                 } else if (key == "rpy_rad") {
                   box.rotation = rotation_from_rpy(yaml_detail::parse_numbers(
                       value, w, 3, "a list of 3 angles [roll, pitch, yaw] (rad)", "a finite angle (rad)"));
                 } else {
                   const std::vector<double> v = parse_list(value, w, 3);
                   const Eigen::Vector3d vec(v[0], v[1], v[2]);
                   if (key == "centre_mm") {
                     box.centre_mm = vec;
                   } else {
                     if (!(vec.minCoeff() > 0)) w.fail("expected three positive sizes (mm), got a non-positive one");
                     box.size_mm = vec;
                   }
                 }
               });
  require_keys(given, {"name", "centre_mm", "size_mm"}, where);
  return box;
}

std::vector<GripperBox> parse_boxes(const YAML::Node& node, const Where& where) {
  std::vector<GripperBox> boxes;
  yaml_detail::read_list(
      node, where, "a list of boxes {name, centre_mm, size_mm}",
      [&](std::size_t, const YAML::Node& item, const Where& at) { boxes.push_back(parse_box(item, at)); });
  return boxes;
}

std::string model_name(const GripperModel& model) {
  if (!model.path.empty()) return model.path.string();
  return "gripper '" + model.name + "'";
}

void validate_box(const GripperBox& box, const std::string& where) {
  if (!box.centre_mm.allFinite() || !box.size_mm.allFinite() || !(box.size_mm.minCoeff() > 0)) {
    throw InvalidInput(where + ": box '" + box.name + "' needs a finite centre and three positive sizes (mm)");
  }
  if (!box.rotation.allFinite() ||
      !((box.rotation.transpose() * box.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9)) {
    throw InvalidInput(where + ": box '" + box.name + "' needs a rotation (rpy_rad of finite angles)");
  }
}

void parse_travel(const YAML::Node& value, const Where& at, GripperModel& model) {
  const std::vector<double> v = parse_list(value, at, 2);
  model.travel_min_mm = v[0];
  model.travel_max_mm = v[1];
  if (!(v[0] >= 0 && v[1] > v[0])) {
    at.fail("expected [min, max] with 0 ≤ min < max (mm), got [" + num(v[0]) + ", " + num(v[1]) + "]");
  }
}

void parse_slots(const YAML::Node& value, const Where& at, GripperModel& model) {
  std::set<std::string> slot_keys;
  read_mapping(
      value, at, {"count", "step_mm", "default"}, [&](const std::string& sub, const YAML::Node& v, const Where& w) {
        slot_keys.insert(sub);
        if (sub == "count") {
          model.slot_count = static_cast<int>(yaml_detail::parse_integer(v, w, 1, 1000000, "a whole number ≥ 1"));
        } else if (sub == "step_mm") {
          model.slot_step_mm = yaml_detail::parse_non_negative(v, w, "a number ≥ 0 (mm)");
        } else {
          model.default_slot = static_cast<int>(yaml_detail::parse_integer(v, w, -1000000, 1000000, "a slot number"));
        }
      });
  require_keys(slot_keys, {"count", "step_mm"}, at);
  if (slot_keys.count("default") == 0) model.default_slot = 1;
  if (model.default_slot < 1 || model.default_slot > model.slot_count) {
    at.child("default", value["default"])
        .fail("expected a slot in 1 … " + std::to_string(model.slot_count) + ", got " +
              std::to_string(model.default_slot));
  }
}

FingerType parse_finger(const std::string& name, const YAML::Node& value, const Where& where) {
  FingerType finger;
  finger.name = name;
  std::set<std::string> finger_keys;
  read_mapping(value, where, {"description", "tip_offset_mm", "boxes"},
               [&](const std::string& key, const YAML::Node& v, const Where& w) {
                 finger_keys.insert(key);
                 if (key == "description") {
                   finger.description = parse_scalar(v, w);
                 } else if (key == "tip_offset_mm") {
                   finger.tip_offset_mm = parse_number(v, w, "a finite number (mm)");
                 } else {
                   finger.boxes = parse_boxes(v, w);
                 }
               });
  require_keys(finger_keys, {"tip_offset_mm"}, where);
  return finger;
}

/// The finger types and the default's name; whether a default was given.
bool parse_fingers(const YAML::Node& value, const Where& at, GripperModel& model) {
  bool default_given = false;
  read_mapping(value, at, {}, [&](const std::string& sub, const YAML::Node& v, const Where& w) {
    if (sub == "default") {
      model.default_fingers = parse_scalar(v, w);
      default_given = true;
      return;
    }
    model.fingers.push_back(parse_finger(sub, v, w));
  });
  if (model.fingers.empty()) at.fail("expected at least one finger type (e.g. 'narrow: {tip_offset_mm: …}')");
  return default_given;
}

Eigen::Vector2d parse_pair(const YAML::Node& node, const Where& where) {
  const std::vector<double> v =
      yaml_detail::parse_numbers(node, where, 2, "a list [y, z] of 2 finite numbers (mm)", "a finite number (mm)");
  return {v[0], v[1]};
}

FourBarLink parse_link(const YAML::Node& node, const Where& where) {
  FourBarLink link;
  std::set<std::string> given;
  read_mapping(node, where, {"name", "pivot_mm", "boxes"},
               [&](const std::string& key, const YAML::Node& v, const Where& w) {
                 given.insert(key);
                 if (key == "name") {
                   link.name = parse_scalar(v, w);
                 } else if (key == "pivot_mm") {
                   link.pivot_mm = parse_pair(v, w);
                 } else {
                   link.boxes = parse_boxes(v, w);
                 }
               });
  require_keys(given, {"name", "pivot_mm"}, where);
  return link;
}

void parse_four_bar(const YAML::Node& value, const Where& at, FourBarSpec& spec) {
  std::set<std::string> given;
  read_mapping(value, at, {"pivot_mm", "crank_mm", "angle_rad", "links"},
               [&](const std::string& key, const YAML::Node& v, const Where& w) {
                 given.insert(key);
                 if (key == "pivot_mm") {
                   spec.pivot_mm = parse_pair(v, w);
                 } else if (key == "crank_mm") {
                   spec.crank_mm = parse_pair(v, w);
                 } else if (key == "angle_rad") {
                   const std::vector<double> a = yaml_detail::parse_numbers(
                       v, w, 2, "a list [open, closed] of 2 angles (rad)", "a finite angle (rad)");
                   spec.open_rad = a[0];
                   spec.closed_rad = a[1];
                 } else {
                   yaml_detail::read_list(v, w, "a list of links {name, pivot_mm, boxes}",
                                          [&](std::size_t, const YAML::Node& item, const Where& it) {
                                            spec.links.push_back(parse_link(item, it));
                                          });
                 }
               });
  require_keys(given, {"pivot_mm", "crank_mm", "angle_rad"}, at);
}

/// y(θ) and z(θ) of finger 2's fingertip link origin in G.
Eigen::Vector2d crank_end(const FourBarSpec& f, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return f.pivot_mm + Eigen::Vector2d(f.crank_mm.x() * c - f.crank_mm.y() * s, f.crank_mm.x() * s + f.crank_mm.y() * c);
}

/// The four-bar must move the fingertip link monotonically toward the mid-plane from open to
/// closed (so each opening has one angle): θ + φ stays inside (0, π), φ = atan2(crank_z, crank_y).
void validate_four_bar(const FourBarSpec& f, const std::string& name) {
  const double phi = std::atan2(f.crank_mm.y(), f.crank_mm.x());
  const double lo = std::min(f.open_rad, f.closed_rad) + phi;
  const double hi = std::max(f.open_rad, f.closed_rad) + phi;
  if (!(f.pivot_mm.allFinite() && f.crank_mm.allFinite() && f.crank_mm.norm() > 0)) {
    throw InvalidInput(name + ": four_bar: expected a finite pivot and a non-zero crank (mm)");
  }
  if (!(f.closed_rad > f.open_rad) || !(lo > 0 && hi < pi)) {
    throw InvalidInput(name +
                       ": four_bar.angle_rad: expected open < closed with the fingertip link moving toward the "
                       "mid-plane all the way (θ + atan2(crank_z, crank_y) in (0, π)), got [" +
                       num(f.open_rad) + ", " + num(f.closed_rad) + "]");
  }
  for (const FourBarLink& link : f.links) {
    if (!link.pivot_mm.allFinite()) throw InvalidInput(name + ": four_bar.links: " + link.name + ": pivot not finite");
    for (const GripperBox& b : link.boxes) validate_box(b, name + ": four_bar.links." + link.name + ".boxes");
  }
}

void check_default_fingers(const GripperModel& model, const YAML::Node& root, const Where& top) {
  std::vector<std::string> names;
  for (const FingerType& f : model.fingers) {
    if (f.name == model.default_fingers) return;
    names.push_back(f.name);
  }
  top.child("fingers.default", root["fingers"]["default"])
      .fail("no finger type '" + model.default_fingers + "'" + suggestion(model.default_fingers, names) +
            " (finger types: " + join(names) + ")");
}

/// A prismatic model gives its travel; a four-bar one its linkage, from which the travel follows
/// (giving both would state the travel twice).
void check_kinematics_keys(GripperModel& model, const std::set<std::string>& given, const YAML::Node& root,
                           const Where& top) {
  if (model.kinematics == GripperKinematics::prismatic) {
    if (given.count("finger_travel_mm") == 0) yaml_detail::fail_missing_key(top, "finger_travel_mm");
    if (given.count("four_bar") != 0) {
      top.child("four_bar", root["four_bar"]).fail("only for 'kinematics: four_bar' (this model is prismatic)");
    }
    return;
  }
  if (given.count("four_bar") == 0) yaml_detail::fail_missing_key(top, "four_bar", "kinematics is four_bar");
  if (given.count("finger_travel_mm") != 0) {
    top.child("finger_travel_mm", root["finger_travel_mm"])
        .fail("a four-bar model's travel follows from four_bar.angle_rad; leave finger_travel_mm out");
  }
  validate_four_bar(model.four_bar, top.file);
  model.travel_min_mm = 0;
  model.travel_max_mm =
      crank_end(model.four_bar, model.four_bar.open_rad).x() - crank_end(model.four_bar, model.four_bar.closed_rad).x();
}

}  // namespace

void validate_gripper_model(const GripperModel& model) {
  const std::string name = model_name(model);
  if (model.kinematics == GripperKinematics::four_bar) validate_four_bar(model.four_bar, name);
  if (!(std::isfinite(model.travel_min_mm) && std::isfinite(model.travel_max_mm) && model.travel_min_mm >= 0 &&
        model.travel_max_mm > model.travel_min_mm)) {
    throw InvalidInput(name + ": finger_travel_mm: expected [min, max] with 0 ≤ min < max, got [" +
                       num(model.travel_min_mm) + ", " + num(model.travel_max_mm) + "]");
  }
  if (!(std::isfinite(model.grip_force_n) && model.grip_force_n >= 0)) {
    throw InvalidInput(name + ": grip_force_n: expected a force > 0 (N), got " + num(model.grip_force_n));
  }
  if (model.slot_count < 1) {
    throw InvalidInput(name + ": slots.count: expected at least 1, got " + std::to_string(model.slot_count));
  }
  if (!(std::isfinite(model.slot_step_mm) && model.slot_step_mm >= 0)) {
    throw InvalidInput(name + ": slots.step_mm: expected a number ≥ 0, got " + num(model.slot_step_mm));
  }
  if (model.default_slot < 1 || model.default_slot > model.slot_count) {
    throw InvalidInput(name + ": slots.default: expected a slot in 1 … " + std::to_string(model.slot_count) + ", got " +
                       std::to_string(model.default_slot));
  }
  if (model.fingers.empty()) throw InvalidInput(name + ": fingers: expected at least one finger type");
  bool found_default = false;
  std::set<std::string> names;
  for (const FingerType& f : model.fingers) {
    if (!names.insert(f.name).second) throw InvalidInput(name + ": fingers: duplicate finger type '" + f.name + "'");
    if (!std::isfinite(f.tip_offset_mm)) {
      throw InvalidInput(name + ": fingers." + f.name + ".tip_offset_mm: expected a finite number (mm)");
    }
    for (const GripperBox& b : f.boxes) validate_box(b, name + ": fingers." + f.name + ".boxes");
    found_default = found_default || f.name == model.default_fingers;
  }
  if (!found_default) {
    throw InvalidInput(name + ": fingers.default: no finger type '" + model.default_fingers + "'");
  }
  for (const GripperBox& b : model.base_boxes) validate_box(b, name + ": base_boxes");
}

GripperModel load_gripper_model(const std::filesystem::path& path) {
  const YAML::Node root = yaml_detail::load_versioned_file(path, "tipforge_gripper", "gripper");
  const Where top{path.string(), 1, ""};
  GripperModel model;
  model.path = path;
  bool default_fingers_given = false;
  std::set<std::string> given;
  read_mapping(root, top,
               {"tipforge_gripper", "name", "description", "mount", "kinematics", "four_bar", "finger_travel_mm",
                "grip_force_n", "slots", "fingers", "base_boxes"},
               [&](const std::string& key, const YAML::Node& value, const Where& at) {
                 given.insert(key);
                 if (key == "tipforge_gripper") return;  // checked by check_schema_version
                 if (key == "name") {
                   model.name = parse_scalar(value, at);
                 } else if (key == "description") {
                   model.description = parse_scalar(value, at);
                 } else if (key == "mount") {
                   model.mount = parse_scalar(value, at);
                 } else if (key == "kinematics") {
                   model.kinematics = from_string<GripperKinematics>(parse_scalar(value, at), at.text());
                 } else if (key == "four_bar") {
                   parse_four_bar(value, at, model.four_bar);
                 } else if (key == "finger_travel_mm") {
                   parse_travel(value, at, model);
                 } else if (key == "grip_force_n") {
                   model.grip_force_n = parse_number(value, at, "a force > 0 (N)");
                   if (!(model.grip_force_n > 0)) at.fail("expected a force > 0 (N), got " + num(model.grip_force_n));
                 } else if (key == "slots") {
                   parse_slots(value, at, model);
                 } else if (key == "fingers") {
                   default_fingers_given = parse_fingers(value, at, model);
                 } else {
                   model.base_boxes = parse_boxes(value, at);
                 }
               });
  require_keys(given, {"tipforge_gripper", "name", "mount", "fingers"}, top);
  check_kinematics_keys(model, given, root, top);
  if (!default_fingers_given) model.default_fingers = model.fingers.front().name;
  check_default_fingers(model, root, top);
  validate_gripper_model(model);
  return model;
}

const FingerType& finger_type(const GripperModel& model, const GripperConfiguration& config) {
  const std::string wanted = config.fingers.empty() ? model.default_fingers : config.fingers;
  std::vector<std::string> names;
  for (const FingerType& f : model.fingers) {
    if (f.name == wanted) return f;
    names.push_back(f.name);
  }
  throw InvalidInput(model_name(model) + ": no finger type '" + wanted + "'" + suggestion(wanted, names) +
                     " (finger types: " + join(names) + ")");
}

int resolved_slot(const GripperModel& model, const GripperConfiguration& config) {
  const int slot = config.slot == 0 ? model.default_slot : config.slot;
  if (slot < 1 || slot > model.slot_count) {
    throw InvalidInput(model_name(model) + ": slot " + std::to_string(slot) + " does not exist (expected 1 … " +
                       std::to_string(model.slot_count) + ")");
  }
  return slot;
}

double knuckle_angle(const GripperModel& model, double travel_mm) {
  if (model.kinematics != GripperKinematics::four_bar) {
    throw InvalidInput(model_name(model) + ": knuckle_angle: the model is not a four-bar");
  }
  const FourBarSpec& f = model.four_bar;
  const double r = f.crank_mm.norm();
  const double phi = std::atan2(f.crank_mm.y(), f.crank_mm.x());
  const double lateral = crank_end(f, f.closed_rad).x() + travel_mm - f.pivot_mm.x();  // = r·cos(θ + φ)
  if (!(std::abs(lateral) <= r)) {
    throw InvalidInput(model_name(model) + ": no knuckle angle gives a finger travel of " + num(travel_mm) + " mm");
  }
  return std::acos(lateral / r) - phi;
}

double tip_frame_height(const GripperModel& model, double travel_mm) {
  if (model.kinematics != GripperKinematics::four_bar) return 0.0;
  return crank_end(model.four_bar, knuckle_angle(model, travel_mm)).y();
}

double tip_frame_offset(const GripperModel& model, const GripperConfiguration& config, double travel_mm) {
  const FingerType& fingers = finger_type(model, config);
  const int slot = resolved_slot(model, config);
  // A four-bar's tip frames sit on the fingertip links, which are crank_end(closed) off the mid-plane closed.
  const double closed =
      model.kinematics == GripperKinematics::four_bar ? crank_end(model.four_bar, model.four_bar.closed_rad).x() : 0.0;
  return closed + fingers.tip_offset_mm + model.slot_step_mm * static_cast<double>(slot - 1) + travel_mm;
}

std::vector<PlacedGripperBox> linkage_boxes(const GripperModel& model, int finger, double travel_mm) {
  std::vector<PlacedGripperBox> out;
  if (model.kinematics != GripperKinematics::four_bar) return out;
  if (finger != 1 && finger != 2) {
    throw InvalidInput("linkage_boxes: finger must be 1 or 2, got " + std::to_string(finger));
  }
  const double theta = knuckle_angle(model, travel_mm);
  const Eigen::Matrix3d half_turn = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  for (const FourBarLink& link : model.four_bar.links) {
    RigidTransform frame;  // finger 2's link: turned by θ about x at its pivot
    frame.rotation = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()).toRotationMatrix();
    frame.translation = Eigen::Vector3d(0, link.pivot_mm.x(), link.pivot_mm.y());
    if (finger == 1) {
      frame.rotation = half_turn * frame.rotation;
      frame.translation = half_turn * frame.translation;
    }
    for (const GripperBox& box : link.boxes) out.push_back({link.name + ": " + box.name, frame, box});
  }
  return out;
}

RigidTransform tip_frame_in_gripper(const GripperModel& model, const GripperConfiguration& config, int finger,
                                    double travel_mm) {
  if (finger != 1 && finger != 2) {
    throw InvalidInput("tip_frame_in_gripper: finger must be 1 or 2, got " + std::to_string(finger));
  }
  const double offset = tip_frame_offset(model, config, travel_mm);
  const double height = tip_frame_height(model, travel_mm);
  RigidTransform t;
  if (finger == 1) {
    t.translation = Eigen::Vector3d(0, -offset, height);
  } else {
    t.rotation = Eigen::Vector3d(-1, -1, 1).asDiagonal();  // half a turn about z
    t.translation = Eigen::Vector3d(0, offset, height);
  }
  return t;
}

OpeningRange opening_range(const GripperModel& model, const GripperConfiguration& config,
                           const RigidTransform& f1_to_tip, const RigidTransform& f2_to_tip) {
  const RigidTransform g1 = tip_frame_in_gripper(model, config, 1, 0.0) * f1_to_tip;
  const RigidTransform g2 = tip_frame_in_gripper(model, config, 2, 0.0) * f2_to_tip;
  OpeningRange range;
  range.closed_opening_mm = g2.translation.y() - g1.translation.y();
  range.misalignment_mm = g2.translation.x() - g1.translation.x();
  range.min_mm = std::max(0.0, range.closed_opening_mm + 2.0 * model.travel_min_mm);
  range.max_mm = std::max(0.0, range.closed_opening_mm + 2.0 * model.travel_max_mm);
  return range;
}

double travel_for_opening(const OpeningRange& range, double width_mm) {
  return 0.5 * (width_mm - range.closed_opening_mm);
}

}  // namespace tipforge
