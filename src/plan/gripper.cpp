// load_gripper_model: the YAML gripper models of templates/grippers/ (schema in docs/verification.md),
// validated like job files: "file:line: key: expected ..., got ...".

#include "tipforge/plan/gripper.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

namespace tipforge {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Where a value came from: "file:line: key".
struct Where {
  std::string file;
  int line = 0;
  std::string key;

  [[nodiscard]] std::string text() const {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (!key.empty()) s += (s.empty() ? "" : ": ") + key;
    return s;
  }
  [[noreturn]] void fail(const std::string& message) const { throw InvalidInput(text() + ": " + message); }
  [[nodiscard]] Where child(const std::string& sub, const YAML::Node& node) const {
    Where w = *this;
    w.key = key.empty() ? sub : key + "." + sub;
    const YAML::Mark mark = node.Mark();
    if (!mark.is_null()) w.line = mark.line + 1;
    return w;
  }
};

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "'" + node.Scalar() + "'";
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  const std::size_t limit = std::max<std::size_t>(2, (word.size() + 2) / 3);
  return !best.empty() && best_distance <= limit ? "; did you mean '" + best + "'?" : "";
}

/// Visits every key of a mapping; unknown (when `allowed` is not empty), duplicate and non-scalar
/// keys are errors.
void read_mapping(const YAML::Node& node, const Where& where, const std::vector<std::string>& allowed,
                  const std::function<void(const std::string&, const YAML::Node&, const Where&)>& visit) {
  if (!node.IsMap()) where.fail("expected a mapping of keys (" + join(allowed) + "), got " + describe(node));
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    Where at = where;
    const YAML::Mark mark = it->first.Mark();
    if (!mark.is_null()) at.line = mark.line + 1;
    if (!it->first.IsScalar()) at.fail("expected a plain key, got a list or mapping as a key");
    const std::string key = it->first.Scalar();
    at.key = where.key.empty() ? key : where.key + "." + key;
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      at.fail("unknown key" + suggestion(key, allowed) + " (allowed here: " + join(allowed) + ")");
    }
    if (!seen.insert(key).second) at.fail("duplicate key");
    visit(key, it->second, at);
  }
}

void require_keys(const std::set<std::string>& given, const std::vector<std::string>& required, const Where& where) {
  for (const std::string& key : required) {
    if (given.count(key) == 0) where.fail("missing required key '" + key + "'");
  }
}

double parse_number(const YAML::Node& node, const Where& where, const std::string& expected) {
  if (!node.IsDefined() || !node.IsScalar()) where.fail("expected " + expected + ", got " + describe(node));
  double value = 0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    where.fail("expected " + expected + ", got " + describe(node));
  }
  if (!std::isfinite(value)) where.fail("expected " + expected + ", got " + describe(node));
  return value;
}

int parse_integer(const YAML::Node& node, const Where& where, const std::string& expected) {
  const double v = parse_number(node, where, expected);
  if (v != std::floor(v) || std::abs(v) > 1e6) where.fail("expected " + expected + ", got " + describe(node));
  return static_cast<int>(v);
}

std::string parse_text(const YAML::Node& node, const Where& where) {
  if (!node.IsDefined() || !node.IsScalar()) where.fail("expected a text, got " + describe(node));
  return node.Scalar();
}

std::vector<double> parse_list(const YAML::Node& node, const Where& where, std::size_t count) {
  const std::string expected = "a list of " + std::to_string(count) + " finite numbers";
  if (!node.IsSequence() || node.size() != count) {
    where.fail("expected " + expected + ", got " +
               (node.IsSequence() ? "a list of " + std::to_string(node.size()) : describe(node)));
  }
  std::vector<double> values;
  for (std::size_t k = 0; k < count; ++k) {
    Where item = where.child("", node[k]);
    item.key = where.key + "[" + std::to_string(k) + "]";
    values.push_back(parse_number(node[k], item, "a finite number (mm)"));
  }
  return values;
}

std::vector<GripperBox> parse_boxes(const YAML::Node& node, const Where& where) {
  if (!node.IsSequence()) where.fail("expected a list of boxes {name, centre_mm, size_mm}, got " + describe(node));
  std::vector<GripperBox> boxes;
  for (std::size_t k = 0; k < node.size(); ++k) {
    Where at = where.child("", node[k]);
    at.key = where.key + "[" + std::to_string(k) + "]";
    GripperBox box;
    std::set<std::string> given;
    read_mapping(node[k], at, {"name", "centre_mm", "size_mm"},
                 [&](const std::string& key, const YAML::Node& value, const Where& w) {
                   given.insert(key);
                   if (key == "name") {
                     box.name = parse_text(value, w);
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
    require_keys(given, {"name", "centre_mm", "size_mm"}, at);
    boxes.push_back(box);
  }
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

}  // namespace

void validate_gripper_model(const GripperModel& model) {
  const std::string name = model_name(model);
  if (!(std::isfinite(model.travel_min_mm) && std::isfinite(model.travel_max_mm) && model.travel_min_mm >= 0 &&
        model.travel_max_mm > model.travel_min_mm)) {
    throw InvalidInput(name + ": finger_travel_mm: expected [min, max] with 0 ≤ min < max, got [" +
                       num(model.travel_min_mm) + ", " + num(model.travel_max_mm) + "]");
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
  const std::string bytes = read_file(path);
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::Load(bytes);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    Where{file, line, ""}.fail("not valid YAML: " + e.msg);
  }
  const Where top{file, 1, ""};
  if (!root.IsMap()) top.fail("expected a mapping that starts with 'tipforge_gripper: 1', got " + describe(root));
  const YAML::Node& const_root = root;
  if (!const_root["tipforge_gripper"]) {
    top.fail("missing required key 'tipforge_gripper' (the schema version; this tipforge reads 1)");
  }
  GripperModel model;
  model.path = path;
  bool default_fingers_given = false;
  std::set<std::string> given;
  read_mapping(
      root, top,
      {"tipforge_gripper", "name", "description", "mount", "finger_travel_mm", "slots", "fingers", "base_boxes"},
      [&](const std::string& key, const YAML::Node& value, const Where& at) {
        given.insert(key);
        if (key == "tipforge_gripper") {
          if (!value.IsScalar() || value.Scalar() != "1") {
            at.fail("unsupported gripper schema version " + describe(value) + " (this tipforge reads version 1)");
          }
        } else if (key == "name") {
          model.name = parse_text(value, at);
        } else if (key == "description") {
          model.description = parse_text(value, at);
        } else if (key == "mount") {
          model.mount = parse_text(value, at);
        } else if (key == "finger_travel_mm") {
          const std::vector<double> v = parse_list(value, at, 2);
          model.travel_min_mm = v[0];
          model.travel_max_mm = v[1];
          if (!(v[0] >= 0 && v[1] > v[0])) {
            at.fail("expected [min, max] with 0 ≤ min < max (mm), got [" + num(v[0]) + ", " + num(v[1]) + "]");
          }
        } else if (key == "slots") {
          std::set<std::string> slot_keys;
          read_mapping(value, at, {"count", "step_mm", "default"},
                       [&](const std::string& sub, const YAML::Node& v, const Where& w) {
                         slot_keys.insert(sub);
                         if (sub == "count") {
                           model.slot_count = parse_integer(v, w, "a whole number ≥ 1");
                           if (model.slot_count < 1) w.fail("expected a whole number ≥ 1, got " + describe(v));
                         } else if (sub == "step_mm") {
                           model.slot_step_mm = parse_number(v, w, "a number ≥ 0 (mm)");
                           if (model.slot_step_mm < 0) w.fail("expected a number ≥ 0 (mm), got " + describe(v));
                         } else {
                           model.default_slot = parse_integer(v, w, "a slot number");
                         }
                       });
          require_keys(slot_keys, {"count", "step_mm"}, at);
          if (slot_keys.count("default") == 0) model.default_slot = 1;
          if (model.default_slot < 1 || model.default_slot > model.slot_count) {
            at.child("default", value["default"])
                .fail("expected a slot in 1 … " + std::to_string(model.slot_count) + ", got " +
                      std::to_string(model.default_slot));
          }
        } else if (key == "fingers") {
          read_mapping(value, at, {}, [&](const std::string& sub, const YAML::Node& v, const Where& w) {
            if (sub == "default") {
              model.default_fingers = parse_text(v, w);
              default_fingers_given = true;
              return;
            }
            FingerType finger;
            finger.name = sub;
            std::set<std::string> finger_keys;
            read_mapping(v, w, {"description", "tip_offset_mm", "boxes"},
                         [&](const std::string& fk, const YAML::Node& fv, const Where& fw) {
                           finger_keys.insert(fk);
                           if (fk == "description") {
                             finger.description = parse_text(fv, fw);
                           } else if (fk == "tip_offset_mm") {
                             finger.tip_offset_mm = parse_number(fv, fw, "a finite number (mm)");
                           } else {
                             finger.boxes = parse_boxes(fv, fw);
                           }
                         });
            require_keys(finger_keys, {"tip_offset_mm"}, w);
            model.fingers.push_back(finger);
          });
          if (model.fingers.empty()) at.fail("expected at least one finger type (e.g. 'narrow: {tip_offset_mm: …}')");
        } else {
          model.base_boxes = parse_boxes(value, at);
        }
      });
  require_keys(given, {"tipforge_gripper", "name", "mount", "finger_travel_mm", "slots", "fingers"}, top);
  if (!default_fingers_given) model.default_fingers = model.fingers.front().name;
  bool known = false;
  std::vector<std::string> names;
  for (const FingerType& f : model.fingers) {
    names.push_back(f.name);
    known = known || f.name == model.default_fingers;
  }
  if (!known) {
    top.child("fingers.default", root["fingers"]["default"])
        .fail("no finger type '" + model.default_fingers + "'" + suggestion(model.default_fingers, names) +
              " (finger types: " + join(names) + ")");
  }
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
