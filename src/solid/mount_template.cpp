// load_mount_template: the YAML mount templates of templates/mounts/ (schema in docs/mounts.md).
//
// Every value the schema knows is one row of kFields (key path, kind, required, setter), so the
// file reader and the overrides (`slot.clearance_mm=-0.1` from a job) share one parser and the same
// messages: "file:line: key: expected ..., got ...".

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/solid/mount.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

namespace tipforge {
namespace {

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
};

int line_of(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? fallback : mark.line + 1;
}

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

/// "; did you mean 'x'?" for a close candidate.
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

/// Parses `node` as the field's kind and stores it.
void set_field(MountTemplate& mount, const Field& field, const YAML::Node& node, const Where& where) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  std::string text;
  switch (field.kind) {
    case Kind::number:
      v[0] = parse_number(node, where, "a finite number (mm)");
      break;
    case Kind::positive:
      v[0] = parse_number(node, where, "a positive number (mm)");
      if (!(v[0] > 0)) where.fail("expected a positive number (mm), got " + describe(node));
      break;
    case Kind::non_negative:
      v[0] = parse_number(node, where, "a number ≥ 0 (mm)");
      if (!(v[0] >= 0)) where.fail("expected a number ≥ 0 (mm), got " + describe(node));
      break;
    case Kind::text:
      if (!node.IsDefined() || !node.IsScalar()) where.fail("expected a text, got " + describe(node));
      text = node.Scalar();
      break;
    case Kind::vector3: {
      const std::string expected = "a list of 3 finite numbers [x, y, z]";
      if (!node.IsSequence() || node.size() != 3) {
        where.fail("expected " + expected + ", got " +
                   (node.IsSequence() ? "a list of " + std::to_string(node.size()) : describe(node)));
      }
      for (std::size_t k = 0; k < 3; ++k) {
        Where item = where;
        item.key += "[" + std::to_string(k) + "]";
        item.line = line_of(node[k], where.line);
        v[static_cast<Eigen::Index>(k)] = parse_number(node[k], item, "a finite number");
      }
      break;
    }
  }
  field.set(mount, v, text);
}

/// Reads one mapping level: rejects unknown, duplicate and non-scalar keys; calls `visit` per key.
void read_mapping(const YAML::Node& node, const Where& where, const std::vector<std::string>& allowed,
                  const std::function<void(const std::string&, const YAML::Node&, const Where&)>& visit) {
  if (!node.IsMap()) where.fail("expected a mapping of keys (" + join(allowed) + "), got " + describe(node));
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    Where at = where;
    at.line = line_of(it->first, where.line);
    if (!it->first.IsScalar()) at.fail("expected a plain key, got a list or mapping as a key");
    const std::string key = it->first.Scalar();
    at.key = where.key.empty() ? key : where.key + "." + key;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      at.fail("unknown key" + suggestion(key, allowed) + " (allowed here: " + join(allowed) + ")");
    }
    if (!seen.insert(key).second) at.fail("duplicate key");
    visit(key, it->second, at);
  }
}

}  // namespace

void validate_mount_template(const MountTemplate& mount) {
  (void)mount_geometry(mount);
}

MountTemplate load_mount_template(const std::filesystem::path& path,
                                  const std::map<std::string, std::string>& overrides) {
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
  if (!root.IsMap()) top.fail("expected a mapping that starts with 'tipforge_mount: 1', got " + describe(root));
  const YAML::Node& const_root = root;
  if (!const_root["tipforge_mount"]) {
    top.fail("missing required key 'tipforge_mount' (the schema version; this tipforge reads 1)");
  }
  {
    const YAML::Node version = const_root["tipforge_mount"];
    const Where at{file, line_of(version, 1), "tipforge_mount"};
    if (!version.IsScalar() || version.Scalar() != "1") {
      at.fail("unsupported mount schema version " + describe(version) + " (this tipforge reads version 1)");
    }
  }

  MountTemplate mount;
  mount.path = path;
  mount.fingertip_to_tip.rotation.setZero();
  std::set<std::string> given;
  std::vector<std::string> allowed = keys_of_section("");
  allowed.insert(allowed.begin(), "tipforge_mount");
  read_mapping(root, top, allowed, [&](const std::string& key, const YAML::Node& value, const Where& at) {
    if (key == "tipforge_mount") return;
    if (const Field* field = find_field(key)) {
      set_field(mount, *field, value, at);
      given.insert(key);
      return;
    }
    if (value.IsNull()) at.fail("expected a mapping of keys (" + join(keys_of_section(key)) + "), got nothing");
    read_mapping(value, at, keys_of_section(key), [&](const std::string& sub, const YAML::Node& v, const Where& w) {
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
      top.fail("missing required key '" + key + "'" +
               (section.empty() ? "" : " (section '" + section + "' lists: " + join(keys_of_section(section)) + ")"));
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
