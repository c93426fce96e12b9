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

#include <Eigen/Geometry>

#include <algorithm>
#include <functional>
#include <set>

namespace tipforge {
namespace {
using yaml_detail::join;
using yaml_detail::Where;

enum class Kind { number, positive, non_negative, text, vector3, mount_kind };

/// Which templates need a key: every one, none, or those of one mount kind (the others must not give it).
enum class Need { optional, always, t_slot, block };
constexpr Need optional_key = Need::optional;
constexpr Need required_key = Need::always;
constexpr Need slot_key = Need::t_slot;

struct Field {
  const char* key;  ///< dotted path
  Kind kind;
  Need need;
  std::function<void(MountTemplate&, const Eigen::Vector3d&, const std::string&)> set;
};

#define TF_NUMBER(path, member, kind, need)                                                                   \
  Field {                                                                                                     \
    path, kind, need, [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.member = v[0]; } \
  }
#define TF_VECTOR(path, member, need)                                                                               \
  Field {                                                                                                           \
    path, Kind::vector3, need, [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.member = v; } \
  }

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      {"name", Kind::text, required_key,
       [](MountTemplate& m, const Eigen::Vector3d&, const std::string& s) { m.name = s; }},
      {"description", Kind::text, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d&, const std::string& s) { m.description = s; }},
      {"tip_frame", Kind::text, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d&, const std::string& s) { m.tip_frame = s; }},
      {"kind", Kind::mount_kind, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.kind = static_cast<MountKind>(v[0]); }},
      TF_VECTOR("block.base_centre_mm", block.base_centre_mm, Need::block),
      TF_VECTOR("block.base_size_mm", block.base_size_mm, Need::block),
      TF_VECTOR("link_frame.origin_mm", link_frame.translation, optional_key),
      TF_VECTOR("fit.mesh_origin_mm", fit.mesh_to_tip.translation, optional_key),
      {"fit.mesh_x_axis", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fit.mesh_to_tip.rotation.col(0) = v; }},
      {"fit.mesh_y_axis", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fit.mesh_to_tip.rotation.col(1) = v; }},
      {"fit.mesh_z_axis", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fit.mesh_to_tip.rotation.col(2) = v; }},
      {"fit.replaced_min_mm", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fit.replaced.min() = v; }},
      {"fit.replaced_max_mm", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fit.replaced.max() = v; }},
      TF_NUMBER("fit.clearance_mm", fit.clearance_mm, Kind::number, optional_key),
      {"link_frame.x_axis", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.link_frame.rotation.col(0) = v; }},
      {"link_frame.y_axis", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.link_frame.rotation.col(1) = v; }},
      {"link_frame.z_axis", Kind::vector3, optional_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.link_frame.rotation.col(2) = v; }},
      TF_NUMBER("rail.centre_x_mm", rail.centre_x_mm, Kind::number, slot_key),
      TF_NUMBER("rail.web_width_mm", rail.web_width_mm, Kind::positive, slot_key),
      TF_NUMBER("rail.gusset_mm", rail.gusset_mm, Kind::non_negative, slot_key),
      TF_NUMBER("rail.flange_width_mm", rail.flange_width_mm, Kind::positive, slot_key),
      TF_NUMBER("rail.flange_bottom_y_mm", rail.flange_bottom_y_mm, Kind::number, slot_key),
      TF_NUMBER("rail.flange_top_y_mm", rail.flange_top_y_mm, Kind::number, slot_key),
      TF_NUMBER("rail.ridge_width_mm", rail.ridge_width_mm, Kind::non_negative, slot_key),
      TF_NUMBER("rail.ridge_height_mm", rail.ridge_height_mm, Kind::non_negative, slot_key),
      TF_NUMBER("rail.back_limit_y_mm", rail.back_limit_y_mm, Kind::number, slot_key),
      TF_NUMBER("rail.end_z_mm", rail.end_z_mm, Kind::number, slot_key),
      TF_NUMBER("slot.clearance_mm", slot.clearance_mm, Kind::number, optional_key),
      TF_NUMBER("slot.neck_depth_mm", slot.neck_depth_mm, Kind::positive, optional_key),
      TF_NUMBER("slot.cap_mm", slot.cap_mm, Kind::positive, optional_key),
      TF_NUMBER("slot.min_wall_mm", slot.min_wall_mm, Kind::positive, optional_key),
      TF_NUMBER("body.width_mm", body.width_mm, Kind::positive, slot_key),
      TF_NUMBER("body.length_mm", body.length_mm, Kind::positive, slot_key),
      TF_NUMBER("pad.width_mm", pad.width_mm, Kind::positive, optional_key),
      TF_NUMBER("pad.length_mm", pad.length_mm, Kind::positive, optional_key),
      TF_NUMBER("pad.max_height_mm", pad.max_height_mm, Kind::positive, optional_key),
      TF_NUMBER("pad.min_height_mm", pad.min_height_mm, Kind::positive, optional_key),
      {"fingertip_frame.origin_mm", Kind::vector3, required_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.translation = v; }},
      {"fingertip_frame.x_axis", Kind::vector3, required_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.rotation.col(0) = v; }},
      {"fingertip_frame.y_axis", Kind::vector3, required_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.rotation.col(1) = v; }},
      {"fingertip_frame.z_axis", Kind::vector3, required_key,
       [](MountTemplate& m, const Eigen::Vector3d& v, const std::string&) { m.fingertip_to_tip.rotation.col(2) = v; }},
  };
  return table;
}
#undef TF_NUMBER
#undef TF_VECTOR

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
  if (section == "block") keys.insert(keys.end(), {"boxes", "holes"});  // lists, read by their own parsers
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
    case Kind::mount_kind:
      v[0] = static_cast<double>(from_string<MountKind>(yaml_detail::parse_scalar(node, where), where.text()));
      break;
  }
  field.set(mount, v, text);
}

/// URDF's rpy: R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<MountBox> parse_mount_boxes(const YAML::Node& node, const Where& where) {
  std::vector<MountBox> boxes;
  yaml_detail::read_list(node, where, "a list of boxes {name, centre_mm, size_mm, rpy_rad}",
                         [&](std::size_t, const YAML::Node& item, const Where& at) {
                           MountBox box;
                           std::set<std::string> keys;
                           yaml_detail::read_mapping(item, at, {"name", "centre_mm", "size_mm", "rpy_rad"},
                                                     [&](const std::string& key, const YAML::Node& v, const Where& w) {
                                                       keys.insert(key);
                                                       if (key == "name") {
                                                         box.name = yaml_detail::parse_scalar(v, w);
                                                       } else if (key == "centre_mm") {
                                                         box.centre_mm = yaml_detail::parse_vector3(v, w, "mm");
                                                       } else if (key == "size_mm") {
                                                         box.size_mm = yaml_detail::parse_vector3(v, w, "mm");
                                                         if (!(box.size_mm.minCoeff() > 0))
                                                           w.fail("expected three positive sizes (mm)");
                                                       } else {
                                                         box.rotation =
                                                             rotation_from_rpy(yaml_detail::parse_vector3(v, w, "rad"));
                                                       }
                                                     });
                           yaml_detail::require_keys(keys, {"name", "centre_mm", "size_mm"}, at);
                           boxes.push_back(box);
                         });
  return boxes;
}

MountHole parse_mount_hole(const YAML::Node& item, const Where& at) {
  MountHole hole;
  std::set<std::string> keys;
  yaml_detail::read_mapping(
      item, at,
      {"name", "start_mm", "axis", "diameter_mm", "depth_mm", "counterbore_diameter_mm", "counterbore_depth_mm"},
      [&](const std::string& key, const YAML::Node& v, const Where& w) {
        keys.insert(key);
        if (key == "name") {
          hole.name = yaml_detail::parse_scalar(v, w);
        } else if (key == "start_mm") {
          hole.start_mm = yaml_detail::parse_vector3(v, w, "mm");
        } else if (key == "axis") {
          hole.axis = yaml_detail::parse_vector3(v, w, "");
          if (!(hole.axis.norm() > 1e-9)) w.fail("expected a non-zero direction");
          hole.axis.normalize();
        } else if (key == "diameter_mm") {
          hole.diameter_mm = yaml_detail::parse_positive(v, w, "a positive diameter (mm)");
        } else if (key == "depth_mm") {
          hole.depth_mm = yaml_detail::parse_positive(v, w, "a positive depth (mm)");
        } else if (key == "counterbore_diameter_mm") {
          hole.counterbore_diameter_mm = yaml_detail::parse_non_negative(v, w, "a diameter ≥ 0 (mm)");
        } else {
          hole.counterbore_depth_mm = yaml_detail::parse_non_negative(v, w, "a depth ≥ 0 (mm)");
        }
      });
  yaml_detail::require_keys(keys, {"name", "start_mm", "axis", "diameter_mm", "depth_mm"}, at);
  return hole;
}

std::vector<MountHole> parse_mount_holes(const YAML::Node& node, const Where& where) {
  std::vector<MountHole> holes;
  yaml_detail::read_list(
      node, where, "a list of holes {name, start_mm, axis, diameter_mm, depth_mm, ...}",
      [&](std::size_t, const YAML::Node& item, const Where& at) { holes.push_back(parse_mount_hole(item, at)); });
  return holes;
}

/// Required keys are there, and keys of the other mount kind are not (a rail on a block mount
/// would be silently ignored otherwise).
void check_keys_for_kind(MountKind kind, const std::map<std::string, Where>& given, const Where& top) {
  const Need mine = kind == MountKind::block ? Need::block : Need::t_slot;
  const std::string kind_name(enum_name(kind));
  for (const auto& [key, where] : given) {
    const Field* field = find_field(key);
    const Need need = field ? field->need : Need::block;  // block.boxes / block.holes
    if ((need == Need::t_slot || need == Need::block) && need != mine) {
      where.fail("only for mounts of kind " + std::string(need == Need::block ? "block" : "t_slot") + " (this one is " +
                 kind_name + ")");
    }
  }
  for (const Field& field : fields()) {
    if ((field.need == Need::always || field.need == mine) && given.count(field.key) == 0) {
      const std::string key = field.key;
      const auto dot = key.find('.');
      const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
      yaml_detail::fail_missing_key(
          top, key, section.empty() ? "" : "section '" + section + "' lists: " + join(keys_of_section(section)));
    }
  }
}

/// The fit's mesh frame is given whole or not at all (default: the link frame L), and its replaced
/// box by both corners.
void check_fit_keys(MountTemplate& mount, const std::map<std::string, Where>& given, const Where& top) {
  const std::vector<std::string> frame = {"fit.mesh_origin_mm", "fit.mesh_x_axis", "fit.mesh_y_axis",
                                          "fit.mesh_z_axis"};
  std::size_t count = 0;
  for (const std::string& key : frame) count += given.count(key);
  if (count == 0) {
    mount.fit.mesh_to_tip = mount.link_frame.inverse();
  } else if (count != frame.size()) {
    for (const std::string& key : frame) {
      if (given.count(key) == 0)
        yaml_detail::fail_missing_key(top, key, "the fit's mesh frame needs all of " + join(frame));
    }
  }
  const bool lo = given.count("fit.replaced_min_mm") != 0, hi = given.count("fit.replaced_max_mm") != 0;
  if (lo != hi)
    yaml_detail::fail_missing_key(top, lo ? "fit.replaced_max_mm" : "fit.replaced_min_mm", "a box needs both corners");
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
  std::map<std::string, Where> given;
  std::vector<std::string> allowed = keys_of_section("");
  allowed.insert(allowed.begin(), "tipforge_mount");
  yaml_detail::read_mapping(root, top, allowed, [&](const std::string& key, const YAML::Node& value, const Where& at) {
    if (key == "tipforge_mount") return;
    if (const Field* field = find_field(key)) {
      set_field(mount, *field, value, at);
      given.emplace(key, at);
      return;
    }
    yaml_detail::read_mapping(value, at, keys_of_section(key),
                              [&](const std::string& sub, const YAML::Node& v, const Where& w) {
                                const std::string full = key + "." + sub;
                                if (full == "block.boxes") {
                                  mount.block.boxes = parse_mount_boxes(v, w);
                                } else if (full == "block.holes") {
                                  mount.block.holes = parse_mount_holes(v, w);
                                } else {
                                  set_field(mount, *find_field(full), v, w);
                                }
                                given.emplace(full, w);
                              });
  });
  check_keys_for_kind(mount.kind, given, top);
  check_fit_keys(mount, given, top);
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
