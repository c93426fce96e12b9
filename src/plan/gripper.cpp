// load_gripper_model: the YAML gripper models of templates/grippers/ (schema in docs/verification.md),
// validated like job files: "file:line: key: expected ..., got ...".

#include "tipforge/plan/gripper.hpp"

#include "tipforge/core/errors.hpp"
#include "yaml_fields.hpp"

#include <yaml-cpp/yaml.h>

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

GripperBox parse_box(const YAML::Node& node, const Where& where) {
  GripperBox box;
  std::set<std::string> given;
  read_mapping(node, where, {"name", "centre_mm", "size_mm"},
               [&](const std::string& key, const YAML::Node& value, const Where& w) {
                 given.insert(key);
                 if (key == "name") {
                   box.name = parse_scalar(value, w);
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

}  // namespace

void validate_gripper_model(const GripperModel& model) {
  const std::string name = model_name(model);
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
               {"tipforge_gripper", "name", "description", "mount", "finger_travel_mm", "grip_force_n", "slots",
                "fingers", "base_boxes"},
               [&](const std::string& key, const YAML::Node& value, const Where& at) {
                 given.insert(key);
                 if (key == "tipforge_gripper") return;  // checked by check_schema_version
                 if (key == "name") {
                   model.name = parse_scalar(value, at);
                 } else if (key == "description") {
                   model.description = parse_scalar(value, at);
                 } else if (key == "mount") {
                   model.mount = parse_scalar(value, at);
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
  require_keys(given, {"tipforge_gripper", "name", "mount", "finger_travel_mm", "slots", "fingers"}, top);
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

double tip_frame_offset(const GripperModel& model, const GripperConfiguration& config, double travel_mm) {
  const FingerType& fingers = finger_type(model, config);
  const int slot = resolved_slot(model, config);
  return fingers.tip_offset_mm + model.slot_step_mm * static_cast<double>(slot - 1) + travel_mm;
}

RigidTransform tip_frame_in_gripper(const GripperModel& model, const GripperConfiguration& config, int finger,
                                    double travel_mm) {
  if (finger != 1 && finger != 2) {
    throw InvalidInput("tip_frame_in_gripper: finger must be 1 or 2, got " + std::to_string(finger));
  }
  const double offset = tip_frame_offset(model, config, travel_mm);
  RigidTransform t;
  if (finger == 1) {
    t.translation = Eigen::Vector3d(0, -offset, 0);
  } else {
    t.rotation = Eigen::Vector3d(-1, -1, 1).asDiagonal();  // half a turn about z
    t.translation = Eigen::Vector3d(0, offset, 0);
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
