// load_job: the YAML job file (schema in docs/job-file.md).
//
// Structure: `Value` is one YAML node with its key path and line, and knows how to read itself as
// a number, a vector, a list or a mapping (`Map`, which rejects unknown and duplicate keys); the
// checks and messages are the shared ones of yaml_fields.hpp (also used by mount templates and
// gripper models). Each top-level section has one parse function and a row in the `sections`
// table; adding a section (fit, solid, plan, ...) means one struct in job.hpp, one function here
// and one row in the table.

#include "tipforge/io/job.hpp"

#include "tipforge/core/content_hash.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/io/grasps_file.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "yaml_fields.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using yaml_detail::join;
using yaml_detail::suggestion;
using yaml_detail::Where;

struct Context {
  fs::path file;    ///< the job file as the caller named it (used in messages)
  fs::path folder;  ///< folder that relative mesh paths start from
};

class Map;

/// One YAML node with where it came from.
class Value {
 public:
  Value(const Context& context, const YAML::Node& node, Where where)
      : context_(&context), node_(node), where_(std::move(where)) {}

  [[nodiscard]] const std::string& path() const { return where_.key; }
  [[nodiscard]] int line() const { return where_.line; }
  [[nodiscard]] SourceLocation where() const { return {context_->file, where_.line, where_.key}; }
  [[nodiscard]] const Where& at() const { return where_; }
  [[nodiscard]] const Context& context() const { return *context_; }
  [[nodiscard]] bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }
  [[nodiscard]] bool is_map() const { return node_.IsMap(); }

  /// Throws InvalidInput "file:line: key.path: message".
  [[noreturn]] void fail(const std::string& message) const { where_.fail(message); }

  /// What the node holds, for "expected X, got Y".
  [[nodiscard]] std::string describe() const { return yaml_detail::describe(node_); }

  [[nodiscard]] std::string scalar(const std::string& expected) const {
    return yaml_detail::parse_scalar(node_, where_, expected);
  }

  [[nodiscard]] std::string text(const std::string& expected = "a text") const {
    return yaml_detail::parse_text(node_, where_, expected);
  }

  [[nodiscard]] double number(const std::string& expected = "a finite number") const {
    return yaml_detail::parse_number(node_, where_, expected);
  }

  /// A length or duration > 0.
  [[nodiscard]] double positive(const std::string& unit) const {
    return yaml_detail::parse_positive(node_, where_, "a positive number (" + unit + ")");
  }

  [[nodiscard]] long long integer(long long min, long long max, const std::string& expected) const {
    return yaml_detail::parse_integer(node_, where_, min, max, expected);
  }

  [[nodiscard]] std::uint64_t unsigned_integer(const std::string& expected) const {
    return yaml_detail::parse_unsigned(node_, where_, expected);
  }

  [[nodiscard]] bool boolean() const { return yaml_detail::parse_bool(node_, where_); }

  /// One of `choices`, with a suggestion for a typo.
  [[nodiscard]] std::string choice(const std::vector<std::string>& choices) const {
    return yaml_detail::parse_choice(node_, where_, choices);
  }

  /// [x, y, z] of three finite numbers.
  [[nodiscard]] Eigen::Vector3d vector3(const std::string& unit) const {
    return yaml_detail::parse_vector3(node_, where_, unit);
  }

  /// Items of a list; a null value is an empty list.
  [[nodiscard]] std::vector<Value> list(const std::string& expected) const {
    std::vector<Value> items;
    if (is_null()) return items;
    yaml_detail::read_list(node_, where_, expected, [&](std::size_t, const YAML::Node& item, const Where& at) {
      items.emplace_back(*context_, item, at);
    });
    return items;
  }

  /// A mapping of plain keys to scalar values, as text pairs in file order (the keys are checked by
  /// whoever uses them, e.g. the mount template loader).
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> scalar_pairs(const std::string& expected) const {
    std::vector<std::pair<std::string, std::string>> pairs;
    if (is_null()) return pairs;
    if (!node_.IsMap()) fail("expected " + expected + ", got " + describe());
    yaml_detail::read_mapping(node_, where_, {}, [&](const std::string& key, const YAML::Node& value, const Where& at) {
      if (key.empty()) at.fail("expected a plain key");
      pairs.emplace_back(key, yaml_detail::parse_scalar(value, at, "a single value"));
    });
    return pairs;
  }

  /// The node as a mapping whose keys must be among `allowed`; a null value is an empty mapping.
  [[nodiscard]] Map map(const std::vector<std::string>& allowed) const;

 private:
  const Context* context_;
  YAML::Node node_;
  Where where_;
};

/// A mapping whose keys were checked: scalar, unique, known.
class Map {
 public:
  Map(const Value& self, std::vector<std::pair<std::string, Value>> entries)
      : self_(self), entries_(std::move(entries)) {}

  [[nodiscard]] const Value& self() const { return self_; }

  [[nodiscard]] std::optional<Value> get(const std::string& key) const {
    for (const auto& [k, value] : entries_) {
      if (k == key) return value;
    }
    return std::nullopt;
  }

  [[nodiscard]] bool has(const std::string& key) const { return get(key).has_value(); }

  [[nodiscard]] Value required(const std::string& key, const std::string& expected) const {
    if (auto value = get(key)) return *value;
    yaml_detail::fail_missing_key(self_.at(), key, expected);
  }

 private:
  Value self_;
  std::vector<std::pair<std::string, Value>> entries_;
};

Map Value::map(const std::vector<std::string>& allowed) const {
  std::vector<std::pair<std::string, Value>> entries;
  if (is_null()) return {*this, entries};
  yaml_detail::read_mapping(node_, where_, allowed,
                            [&](const std::string& key, const YAML::Node& value, const Where& at) {
                              entries.emplace_back(key, Value(*context_, value, at));
                            });
  return {*this, entries};
}

// ---- sections -----------------------------------------------------------------------------

void parse_fingertip(const Value& section, Job& job) {
  const Map m = section.map({"width", "length", "depth", "sampling", "blue_noise"});
  FingertipSpec& f = job.fingertip;
  if (auto v = m.get("width")) f.width_mm = v->positive("mm");
  if (auto v = m.get("length")) f.length_mm = v->positive("mm");
  if (auto v = m.get("depth")) f.depth_mm = v->positive("mm");
  if (auto v = m.get("sampling")) {
    f.sampling_mm = v->positive("mm");
    if (!(f.sampling_mm < std::min(f.width_mm, f.length_mm))) {
      std::ostringstream s;
      s << "expected a sampling spacing smaller than the pad (width " << f.width_mm << " mm, length " << f.length_mm
        << " mm), got " << f.sampling_mm << " mm";
      v->fail(s.str());
    }
  }
  if (auto v = m.get("blue_noise")) f.blue_noise = v->boolean();
}

void parse_grasping(const Value& section, Job& job) {
  const Map m = section.map(
      {"min_opening", "max_opening", "antipodal_tolerance", "snap_warning", "snap_limit", "min_area_points"});
  GraspingSpec& g = job.grasping;
  if (auto v = m.get("min_opening")) g.min_opening_mm = v->positive("mm");
  if (auto v = m.get("max_opening")) g.max_opening_mm = v->positive("mm");
  if (!(g.min_opening_mm < g.max_opening_mm)) {
    std::ostringstream s;
    s << "expected min_opening < max_opening, got " << g.min_opening_mm << " mm and " << g.max_opening_mm << " mm";
    (m.has("max_opening") ? *m.get("max_opening") : *m.get("min_opening")).fail(s.str());
  }
  if (auto v = m.get("antipodal_tolerance")) {
    g.antipodal_tolerance = v->number("a number in (0, 2] (|n1 + n2| of unit normals)");
    if (!(g.antipodal_tolerance > 0 && g.antipodal_tolerance <= 2)) {
      v->fail("expected a number in (0, 2] (|n1 + n2| of unit normals), got " + v->describe());
    }
  }
  if (auto v = m.get("snap_warning")) g.snap_warning_mm = v->positive("mm");
  if (auto v = m.get("snap_limit")) g.snap_limit_mm = v->positive("mm");
  if (!(g.snap_warning_mm <= g.snap_limit_mm)) {
    std::ostringstream s;
    s << "expected snap_warning <= snap_limit, got " << g.snap_warning_mm << " mm and " << g.snap_limit_mm << " mm";
    (m.has("snap_limit") ? *m.get("snap_limit") : *m.get("snap_warning")).fail(s.str());
  }
  if (auto v = m.get("min_area_points")) {
    g.min_area_points = static_cast<int>(v->integer(1, 100000000, "a positive whole number of points"));
  }
}

void parse_cluster(const Value& section, Job& job) {
  const Map m = section.map({"k_max", "k", "search", "node_limit", "time_limit", "gap"});
  ClusterSpec& c = job.cluster;
  if (auto v = m.get("k_max")) c.k_max = static_cast<int>(v->integer(1, 1000, "a whole number in 1 … 1000"));
  if (auto v = m.get("k")) {
    c.k = static_cast<int>(v->integer(1, 1000, "a whole number in 1 … 1000"));
    if (*c.k > c.k_max) {
      v->fail("expected k <= k_max (" + std::to_string(c.k_max) + "), got " + std::to_string(*c.k) +
              "; raise cluster.k_max");
    }
  }
  if (auto v = m.get("search"))
    c.search = v->choice({"automatic", "branch_and_bound", "branch_and_price", "uniform_cost"});
  if (auto v = m.get("node_limit")) {
    c.node_limit = v->integer(1, std::numeric_limits<long long>::max(), "a positive whole number of nodes");
  }
  if (auto v = m.get("time_limit")) c.time_limit_s = v->positive("seconds");
  if (auto v = m.get("gap")) {
    c.gap = v->number("a relative gap in [0, 1), e.g. 0.01");
    if (!(*c.gap >= 0.0 && *c.gap < 1.0)) v->fail("expected a relative gap in [0, 1), e.g. 0.01, got " + v->describe());
  }
}

void parse_fit(const Value& section, Job& job) {
  const Map m = section.map({"parameterisation", "resolution", "max_outer_rounds", "max_inner_evaluations",
                             "outer_tolerance", "smoothness", "falloff", "falloff_mm"});
  FitSpec& f = job.fit;
  if (auto v = m.get("parameterisation")) f.parameterisation = v->choice({"height_field", "paper"});
  if (auto v = m.get("resolution")) {
    f.resolution_mm = v->positive("mm");
    if (f.resolution_mm > 5.0) v->fail("expected a resolution of at most 5 mm, got " + v->describe());
  }
  if (auto v = m.get("max_outer_rounds"))
    f.max_outer_rounds = static_cast<int>(v->integer(1, 1000, "a whole number in 1 … 1000"));
  if (auto v = m.get("max_inner_evaluations")) {
    f.max_inner_evaluations = static_cast<int>(v->integer(1, 1000000, "a whole number in 1 … 1000000"));
  }
  if (auto v = m.get("outer_tolerance")) f.outer_tolerance = v->positive("(relative)");
  if (auto v = m.get("smoothness")) {
    f.smoothness = v->number("a number >= 0 (dimensionless smoothness weight)");
    if (*f.smoothness < 0) v->fail("expected a number >= 0 (dimensionless smoothness weight), got " + v->describe());
  }
  if (auto v = m.get("falloff")) f.falloff = v->choice({"rim", "surface"});
  if (auto v = m.get("falloff_mm")) {
    f.falloff_mm = v->positive("mm");
    if (*f.falloff_mm > 100.0) v->fail("expected a fall-off of at most 100 mm, got " + v->describe());
  }
}

void parse_solid(const Value& section, Job& job) {
  const Map m = section.map({"mount", "resolution", "thin_wall", "overrides", "density"});
  SolidSpec& s = job.solid;
  s.where = section.where();
  if (auto v = m.get("mount")) {
    s.mount = v->scalar("a mount template name or a .yaml path");
    const std::filesystem::path path(s.mount);
    if (path.extension() == ".yaml" || path.extension() == ".yml") {
      s.mount = (job.path.parent_path() / path).lexically_normal().string();
      if (!std::filesystem::is_regular_file(s.mount)) v->fail("mount template file " + s.mount + " not found");
    }
  }
  if (auto v = m.get("resolution")) {
    s.resolution_mm = v->positive("mm");
    if (!resolution_in_range(s.resolution_mm))
      v->fail("expected a resolution in " + std::string(resolution_range_text) + " mm, got " + v->describe());
  }
  if (auto v = m.get("thin_wall")) s.thin_wall = v->choice({"shift", "fail"});
  if (auto v = m.get("density")) {
    s.density_kg_m3 = v->positive("kg/m^3");
    if (s.density_kg_m3 < 100 || s.density_kg_m3 > 25000) {
      v->fail("expected a density in [100, 25000] kg/m^3 (TPU 95A: 1210), got " + v->describe());
    }
  }
  if (auto v = m.get("overrides"))
    s.mount_overrides = v->scalar_pairs("a mapping of mount parameters (docs/mounts.md) to values");
}

/// A top-level section: its key and its parser. Sections are parsed after `objects`, in this
/// order; cross-section checks go in validate_job.
struct Section {
  const char* key;
  void (*parse)(const Value&, Job&);
};
const Section sections[] = {
    {"fingertip", parse_fingertip}, {"grasping", parse_grasping}, {"cluster", parse_cluster}, {"fit", parse_fit},
    {"solid", parse_solid},
};

// ---- objects ------------------------------------------------------------------------------

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' ||
           ch == '.';
  });
}

GraspSpec parse_grasp(const Value& item) {
  const Map m = item.map({"c1", "c2", "t", "label"});
  GraspSpec g;
  g.where = item.where();
  g.c1 = m.required("c1", "contact of finger 1, [x, y, z] in the mesh unit").vector3("mesh unit");
  const Value c2 = m.required("c2", "contact of finger 2, [x, y, z] in the mesh unit");
  g.c2 = c2.vector3("mesh unit");
  const Value t = m.required("t", "finger pointing direction, [x, y, z]");
  g.t = t.vector3("direction");
  if (auto v = m.get("label")) g.label = v->scalar("a text");
  const Eigen::Vector3d axis = g.c2 - g.c1;
  if (!(axis.norm() > 0)) c2.fail("expected c2 different from c1 (the two contacts of a grasp), got the same point");
  if (!(g.t.norm() > 0)) t.fail("expected a non-zero direction, got [0, 0, 0]");
  if (!(g.t.normalized().cross(axis.normalized()).norm() > 1e-3)) {
    t.fail("expected a finger direction not parallel to the grasp axis c2 - c1");
  }
  return g;
}

/// An axis of a grasp file's pose frame: x, y, z, -x, -y or -z.
Eigen::Vector3d pose_axis(const Value& value) {
  const std::string name = value.choice({"x", "y", "z", "-x", "-y", "-z"});
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  axis[name.back() - 'x'] = name.front() == '-' ? -1.0 : 1.0;
  return axis;
}

/// `grasps_file`: a path, or {path, unit, pose: {closing, approach, contact_centre}}.
GraspsFileSpec parse_grasps_file(const Value& value) {
  GraspsFileSpec spec;
  spec.where = value.where();
  std::optional<Value> path = value;
  std::optional<Map> m;
  if (value.is_map()) {
    m = value.map({"path", "unit", "pose"});
    path = m->required("path", "the grasp file, .csv or .json, relative to the job file");
  }
  const fs::path given = fs::u8path(path->text("a grasp file path (.csv or .json), relative to the job file"));
  spec.path = (given.is_absolute() ? given : value.context().folder / given).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(spec.path, ec))
    path->fail("grasp file " + spec.path.string() + " does not exist or is not a file");
  if (!m) return spec;
  if (auto v = m->get("unit")) {
    spec.unit = v->scalar("m, cm, mm, in or a positive number (scale to mm)");
    try {
      spec.scale_to_mm = parse_length_unit(spec.unit, v->path());
    } catch (const InvalidInput&) {
      v->fail("expected m, cm, mm, in or a positive number (scale to mm), got " + v->describe());
    }
  }
  if (auto v = m->get("pose")) {
    const Map pose = v->map({"closing", "approach", "contact_centre"});
    if (auto a = pose.get("closing")) spec.pose.closing = pose_axis(*a);
    if (auto a = pose.get("approach")) spec.pose.approach = pose_axis(*a);
    if (auto a = pose.get("contact_centre")) spec.pose.contact_centre = a->vector3("grasp file unit");
    if (std::abs(spec.pose.closing.dot(spec.pose.approach)) > 0.5) {
      (pose.has("approach") ? *pose.get("approach") : *pose.get("closing"))
          .fail("expected closing and approach along different axes");
    }
  }
  return spec;
}

/// `mesh` (resolved against the job's folder, must exist) or `shape` (a known built-in), exactly
/// one of them.
void parse_object_geometry(const Value& item, const Map& m, const std::vector<std::string>& known_shapes,
                           ObjectSpec& o) {
  const auto mesh = m.get("mesh");
  const auto shape = m.get("shape");
  if (mesh && shape) shape->fail("give either mesh or shape, not both");
  if (!mesh && !shape) {
    item.fail("missing required key 'mesh' (a mesh file, relative to the job file) or 'shape' (a built-in shape" +
              (known_shapes.empty() ? std::string(")") : ": " + join(known_shapes) + ")"));
  }
  if (shape) {
    o.shape = shape->text("a built-in shape name");
    if (!known_shapes.empty() && std::find(known_shapes.begin(), known_shapes.end(), o.shape) == known_shapes.end()) {
      shape->fail("unknown built-in shape '" + o.shape + "'" + suggestion(o.shape, known_shapes) +
                  " (expected one of " + join(known_shapes) + ")");
    }
  }
  if (mesh) {
    const fs::path given = fs::u8path(mesh->text("a mesh file path, relative to the job file"));
    const fs::path resolved = (given.is_absolute() ? given : item.context().folder / given).lexically_normal();
    std::error_code ec;
    if (fs::is_directory(resolved, ec)) mesh->fail("mesh file " + resolved.string() + " is a folder, expected a file");
    if (!fs::exists(resolved, ec)) mesh->fail("mesh file " + resolved.string() + " does not exist");
    o.mesh = resolved;
  }
}

/// `unit` (mesh files) or `scale` (built-in shapes) into the object's scale to mm.
void parse_object_scale(const Map& m, ObjectSpec& o) {
  const bool shape = m.has("shape");
  if (auto v = m.get("unit")) {
    o.unit = v->scalar("m, cm, mm or a positive number (scale to mm)");
    try {
      o.scale_to_mm = parse_length_unit(o.unit, v->path());
    } catch (const InvalidInput&) {
      v->fail("expected m, cm, mm or a positive number (scale to mm), got " + v->describe());
    }
    if (shape && o.scale_to_mm != 1.0) {
      v->fail(
          "built-in shapes are in mm; unit applies to mesh files only (remove it or use mm; to resize the shape "
          "give scale)");
    }
  }
  if (auto v = m.get("scale")) {
    if (!shape) v->fail("scale applies to built-in shapes only (a mesh file takes unit)");
    // The scale acts like a mesh unit: the grasps stay in the unscaled shape's millimetres.
    o.scale_to_mm = v->number("a number in 0.01 … 100 (the shape's size factor)");
    if (!(o.scale_to_mm >= 0.01 && o.scale_to_mm <= 100)) {
      v->fail("expected a number in 0.01 … 100 (the shape's size factor), got " + v->describe());
    }
    o.unit = format_number(o.scale_to_mm, 6);
  }
}

/// `name`, else the shape's name or the mesh file's stem; it names output files.
void parse_object_name(const Value& item, const Map& m, ObjectSpec& o) {
  if (auto v = m.get("name")) {
    o.name = v->text("an object name");
    if (!valid_name(o.name)) {
      v->fail("expected a name of letters, digits, '_', '-' and '.' (it names output files), got " + v->describe());
    }
    return;
  }
  o.name = m.has("shape") ? o.shape : o.mesh.stem().string();
  if (!valid_name(o.name)) {
    item.fail("the mesh file name '" + o.name + "' is not a valid object name; give one with 'name:'");
  }
}

ObjectSpec parse_object(const Value& item, const std::vector<std::string>& known_shapes) {
  const Map m = item.map({"name", "mesh", "shape", "scale", "unit", "grasps", "grasps_file", "auto"});
  ObjectSpec o;
  o.where = item.where();
  parse_object_geometry(item, m, known_shapes, o);
  parse_object_scale(m, o);
  parse_object_name(item, m, o);
  if (auto v = m.get("grasps")) {
    for (const Value& g : v->list("a list of grasps {c1, c2, t, label}")) o.grasps.push_back(parse_grasp(g));
  }
  if (auto v = m.get("grasps_file")) {
    const GraspsFileSpec file = parse_grasps_file(*v);
    o.grasps_file = file.path;
    for (GraspSpec& g : read_grasps_file(file, o.scale_to_mm)) o.grasps.push_back(std::move(g));
  }
  if (auto v = m.get("auto")) {
    const std::string range = "a whole number of grasps in 1 … " + std::to_string(max_job_grasps);
    o.auto_grasps = static_cast<int>(v->integer(1, max_job_grasps, range));
  }
  return o;
}

/// Grasps the job asks for in all: explicit ones, `auto: N`, and the 2 automatic grasps of an
/// object that gives neither (ContactOptions::default_auto_grasps).
void check_grasp_total(const Job& job) {
  long long total = 0;
  for (const ObjectSpec& o : job.objects) {
    total += static_cast<long long>(o.grasps.size()) + o.auto_grasps.value_or(o.grasps.empty() ? 2 : 0);
    if (total > max_job_grasps) {
      std::ostringstream s;
      s << format_location(o.where) << ": the job asks for more than " << max_job_grasps
        << " example grasps in all (explicit grasps plus auto, counted up to this object), the limit: the contact "
           "difference matrix grows with the square of the number of contact areas (two per grasp); use fewer "
           "grasps or auto";
      throw InvalidInput(s.str());
    }
  }
}

/// Checks that need more than one section: grasp openings against the gripper range, and the
/// total number of grasps.
void validate_job(const Job& job) {
  check_grasp_total(job);
  for (const ObjectSpec& o : job.objects) {
    for (const GraspSpec& g : o.grasps) {
      if (g.contacts_on_line) continue;  // the contacts are found on the mesh
      const double opening = (g.c2 - g.c1).norm() * o.scale_to_mm;
      if (opening < job.grasping.min_opening_mm || opening > job.grasping.max_opening_mm) {
        std::ostringstream s;
        s << format_location(g.where) << ": the grasp opening |c2 - c1| is " << opening
          << " mm, outside the gripper range grasping.min_opening … max_opening = " << job.grasping.min_opening_mm
          << " … " << job.grasping.max_opening_mm << " mm (check the object's unit, now " << o.unit << ")";
        throw InvalidInput(s.str());
      }
    }
  }
}

}  // namespace

std::string format_location(const SourceLocation& where) {
  return Where{where.file.string(), where.line, where.key}.text();
}

Job load_job(const fs::path& path, const std::vector<std::string>& known_shapes) {
  const std::string bytes = read_file(path, yaml_detail::max_yaml_file_bytes);
  Context context{path, fs::absolute(path).parent_path()};
  Job job;
  job.path = fs::absolute(path).lexically_normal();
  job.hash = content_hash(bytes);

  const std::string file = path.string();
  const YAML::Node root = yaml_detail::load_document(bytes, file);
  // The version first: a file of a newer schema should say so rather than list unknown keys.
  yaml_detail::check_schema_version(root, file, "tipforge_job", "job");
  const Value top(context, root, Where{file, 1, ""});
  std::vector<std::string> allowed = {"tipforge_job", "seed", "objects"};
  for (const Section& section : sections) allowed.emplace_back(section.key);
  const Map m = top.map(allowed);
  job.version = static_cast<int>(m.required("tipforge_job", "schema version 1").integer(1, 1, "1"));
  if (auto v = m.get("seed")) job.seed = v->unsigned_integer("a whole number in 0 … 2^64 - 1");

  const Value objects = m.required("objects", "a list of training objects");
  const std::vector<Value> items = objects.list("a list of objects {name, mesh or shape, unit, grasps, auto}");
  if (items.empty()) objects.fail("expected at least one object, got " + objects.describe());
  std::map<std::string, int> names;
  for (const Value& item : items) {
    ObjectSpec o = parse_object(item, known_shapes);
    if (const auto previous = names.find(o.name); previous != names.end()) {
      item.fail("duplicate object name '" + o.name + "' (first used on line " + std::to_string(previous->second) +
                "); give each object a unique 'name:'");
    }
    names.emplace(o.name, item.line());
    job.objects.push_back(std::move(o));
  }
  for (const Section& section : sections) {
    if (auto v = m.get(section.key)) section.parse(*v, job);
  }
  validate_job(job);
  return job;
}

}  // namespace tipforge
