// load_mount_template: the YAML mount templates of templates/mounts/ (schema in docs/mounts.md).
//
// Every value the schema knows is one row of kFields (key path, kind, required, setter), so the
// file reader and the overrides (`slot.clearance_mm=-0.1` from a job) share one parser and the same
// messages: "file:line: key: expected ..., got ..." (the YAML checks are the shared ones of
// src/io/yaml_fields.hpp, as for job files and gripper models).

#include "tipforge/core/errors.hpp"
#include "tipforge/solid/mount.hpp"
#include "yaml_fields.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <set>

namespace tipforge {
namespace {
using yaml_detail::join;
using yaml_detail::suggestion;
using yaml_detail::Where;

enum class Kind { number, positive, non_negative, text, vector3 };

struct Field {
  const char* key;  ///< dotted path
  Kind kind;
  bool required;
  std::function<void(MountTemplate&, const Eigen::Vector3d&, const std::string&)> set;
};

#define TF_NUMBER(path, member, kind, required)                                                                   \
  Field {                                                                                                         \
    path, kind, required, [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.member = v[0]; } \
  }

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      {"name", Kind::text, true, [](MountTemplate& m, const Eigen::Vector3d&, const std::string& s) { m.name = s; }},
      {"description", Kind::text, false,
       [](MountTemplate& m, const Eigen::Vector3d&, const std::string& s) { m.description = s; }},
      {"tip_frame", Kind::text, false,
       [](MountTemplate& m, const Eigen::Vector3d&, const std::string& s) { m.tip_frame = s; }},
      TF_NUMBER("rail.centre_x_mm", rail.centre_x_mm, Kind::number, true),
      TF_NUMBER("rail.web_width_mm", rail.web_width_mm, Kind::positive, true),
      TF_NUMBER("rail.gusset_mm", rail.gusset_mm, Kind::non_negative, true),
      TF_NUMBER("rail.flange_width_mm", rail.flange_width_mm, Kind::positive, true),
      TF_NUMBER("rail.flange_bottom_y_mm", rail.flange_bottom_y_mm, Kind::number, true),
      TF_NUMBER("rail.flange_top_y_mm", rail.flange_top_y_mm, Kind::number, true),
      TF_NUMBER("rail.ridge_width_mm", rail.ridge_width_mm, Kind::non_negative, true),
      TF_NUMBER("rail.ridge_height_mm", rail.ridge_height_mm, Kind::non_negative, true),
      TF_NUMBER("rail.back_limit_y_mm", rail.back_limit_y_mm, Kind::number, true),
      TF_NUMBER("rail.end_z_mm", rail.end_z_mm, Kind::number, true),
      TF_NUMBER("slot.clearance_mm", slot.clearance_mm, Kind::number, false),
      TF_NUMBER("slot.neck_depth_mm", slot.neck_depth_mm, Kind::positive, false),
      TF_NUMBER("slot.cap_mm", slot.cap_mm, Kind::positive, false),
      TF_NUMBER("slot.min_wall_mm", slot.min_wall_mm, Kind::positive, false),
      TF_NUMBER("body.width_mm", body.width_mm, Kind::positive, true),
      TF_NUMBER("body.length_mm", body.length_mm, Kind::positive, true),
      TF_NUMBER("pad.width_mm", pad.width_mm, Kind::positive, false),
      TF_NUMBER("pad.length_mm", pad.length_mm, Kind::positive, false),
      TF_NUMBER("pad.max_height_mm", pad.max_height_mm, Kind::positive, false),
      TF_NUMBER("pad.min_height_mm", pad.min_height_mm, Kind::positive, false),
      {"fingertip_frame.origin_mm", Kind::vector3, true,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.translation = v; }},
      {"fingertip_frame.x_axis", Kind::vector3, true,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.rotation.col(0) = v; }},
      {"fingertip_frame.y_axis", Kind::vector3, true,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.rotation.col(1) = v; }},
      {"fingertip_frame.z_axis", Kind::vector3, true,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.rotation.col(2) = v; }},
  };
  return table;
}
#undef TF_NUMBER

const Field* find_field(const std::string& key) {
  for (const Field& f : fields()) {
    if (key == f.key) return &f;
  }
  return nullptr;
}

std::vector<std::string> all_keys() {
  std::vector<std::string> keys;
  for (const Field& f : fields()) keys.emplace_back(f.key);
  return keys;
}

/// Section names and the keys each allows.
std::vector<std::string> keys_of_section(const std::string& section) {
  std::vector<std::string> keys;
  for (const Field& f : fields()) {
    const std::string k = f.key;
    const auto dot = k.find('.');
    if (section.empty()) {
      const std::string top = dot == std::string::npos ? k : k.substr(0, dot);
      if (std::find(keys.begin(), keys.end(), top) == keys.end()) keys.push_back(top);
    } else if (dot != std::string::npos && k.substr(0, dot) == section) {
      keys.push_back(k.substr(dot + 1));
    }
  }
  return keys;
}

/// Parses `node` as the field's kind and stores it.
void set_field(MountTemplate& mount, const Field& field, const YAML::Node& node, const Where& where) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  std::string text;
  switch (field.kind) {
    case Kind::number:
      v[0] = yaml_detail::parse_number(node, where, "a finite number (mm)");
      break;
    case Kind::positive:
      v[0] = yaml_detail::parse_positive(node, where, "a positive number (mm)");
      break;
    case Kind::non_negative:
      v[0] = yaml_detail::parse_non_negative(node, where, "a number ≥ 0 (mm)");
      break;
    case Kind::text:
      text = yaml_detail::parse_scalar(node, where, "a text");
      break;
    case Kind::vector3:
      v = yaml_detail::parse_vector3(node, where, "");
      break;
  }
  field.set(mount, v, text);
}

}  // namespace

void validate_mount_template(const MountTemplate& mount) {
  (void)mount_geometry(mount);
}

MountTemplate load_mount_template(const std::filesystem::path& path,
                                  const std::map<std::string, std::string>& overrides) {
  const YAML::Node root = yaml_detail::load_versioned_file(path, "tipforge_mount", "mount");
  const std::string file = path.string();
  const Where top{file, 1, ""};

  MountTemplate mount;
  mount.path = path;
  mount.fingertip_to_tip.rotation.setZero();
  std::set<std::string> given;
  std::vector<std::string> allowed = keys_of_section("");
  allowed.insert(allowed.begin(), "tipforge_mount");
  yaml_detail::read_mapping(root, top, allowed, [&](const std::string& key, const YAML::Node& value, const Where& at) {
    if (key == "tipforge_mount") return;
    if (const Field* field = find_field(key)) {
      set_field(mount, *field, value, at);
      given.insert(key);
      return;
    }
    yaml_detail::read_mapping(value, at, keys_of_section(key),
                              [&](const std::string& sub, const YAML::Node& v, const Where& w) {
                                const std::string full = key + "." + sub;
                                set_field(mount, *find_field(full), v, w);
                                given.insert(full);
                              });
  });
  for (const Field& field : fields()) {
    if (field.required && given.count(field.key) == 0) {
      const std::string key = field.key;
      const auto dot = key.find('.');
      const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
      yaml_detail::fail_missing_key(
          top, key, section.empty() ? "" : "section '" + section + "' lists: " + join(keys_of_section(section)));
    }
  }
  try {
    validate_mount_template(mount);
  } catch (const InvalidInput& e) {
    throw InvalidInput(file + ": " + e.what());
  }
  if (!overrides.empty()) apply_mount_overrides(mount, overrides);
  return mount;
}

void apply_mount_overrides(MountTemplate& mount, const std::map<std::string, std::string>& overrides) {
  const std::string file = mount.path.empty() ? std::string("mount") : mount.path.string();
  for (const auto& [key, text] : overrides) {
    const Where at{file, 0, "override " + key};
    const Field* field = find_field(key);
    if (!field) at.fail("unknown mount key" + suggestion(key, all_keys()) + " (keys: " + join(all_keys()) + ")");
    YAML::Node node;
    try {
      node = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      at.fail("not a valid YAML value '" + text + "': " + e.msg);
    }
    set_field(mount, *field, node, at);
  }
  try {
    validate_mount_template(mount);
  } catch (const InvalidInput& e) {
    std::string keys;
    for (const auto& [key, text] : overrides) keys += (keys.empty() ? "" : ", ") + key + "=" + text;
    throw InvalidInput(file + ": after overrides " + keys + ": " + e.what());
  }
}

}  // namespace tipforge
