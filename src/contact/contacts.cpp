#include "tipforge/contact/contacts.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/random.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <set>
#include <string>

namespace tipforge {
namespace {

/// FNV-1a 64 of a name: a per-object seed that does not depend on the object's position.
std::uint64_t name_hash(const std::string& name) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

/// SplitMix64 finaliser of (seed, stream, name): independent seeds per object and purpose.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, const std::string& name) {
  return split_mix64((seed ^ name_hash(name)) + 0x9E3779B97F4A7C15ULL * stream);
}

constexpr std::uint64_t sampling_stream = 1;
constexpr std::uint64_t planner_stream = 2;

std::string object_location(const ObjectSpec& spec) {
  std::string where;
  if (!spec.where.file.empty()) {
    where = spec.where.file.string();
    if (spec.where.line > 0) where += ":" + std::to_string(spec.where.line);
    where += ": ";
  }
  return where + "objects '" + spec.name + "'";
}

std::string grasp_location(const ObjectSpec& spec, const GraspSpec* grasp, std::size_t index) {
  if (grasp == nullptr) return object_location(spec) + " automatic grasp " + std::to_string(index);
  std::string where;
  const SourceLocation& loc = grasp->where.file.empty() ? spec.where : grasp->where;
  if (!loc.file.empty()) {
    where = loc.file.string();
    if (loc.line > 0) where += ":" + std::to_string(loc.line);
    where += ": ";
  }
  return where + "objects '" + spec.name + "' grasps[" + std::to_string(index) + "]";
}

std::string format_mm(double value) {
  return format_number(value, 2, NumberStyle::fixed);
}

/// The two areas of a grasp (finger 1, finger 2), identity fields filled in.
std::pair<ContactArea, ContactArea> grasp_areas(const LoadedObject& object, const Grasp& grasp, std::size_t index,
                                                const PadBox& pad) {
  ContactArea first = extract_contact_area(object.cloud, fingertip_frame(grasp, 1), pad);
  ContactArea second = extract_contact_area(object.cloud, fingertip_frame(grasp, 2), pad);
  for (ContactArea* area : {&first, &second}) {
    area->object = object.spec.name;
    area->grasp_index = index;
    area->label = grasp.label;
  }
  first.finger = 1;
  second.finger = 2;
  return {std::move(first), std::move(second)};
}

}  // namespace

LoadedObject load_object(const ObjectSpec& spec, const SamplingOptions& sampling) {
  LoadedObject object;
  object.spec = spec;
  if (!spec.shape.empty()) {
    if (!spec.mesh.empty()) {
      throw InvalidInput(object_location(spec) + ": gives both `mesh` and `shape` (expected exactly one)");
    }
    try {
      object.mesh = make_training_shape(spec.shape).mesh;
      // `scale` (job-file.md): about the shape's centre, the origin, like a mesh unit.
      for (Eigen::Vector3d& v : object.mesh.vertices) v *= spec.scale_to_mm;
    } catch (const InvalidInput& error) {
      throw InvalidInput(object_location(spec) + ".shape: " + error.what());
    }
  } else if (!spec.mesh.empty()) {
    MeshLoadResult loaded = load_mesh(spec.mesh, spec.scale_to_mm);
    const std::string unit_key = spec.where.key.empty() ? "unit" : spec.where.key + ".unit";
    if (const std::string warning = unit_size_warning(loaded.mesh, spec.scale_to_mm, unit_key); !warning.empty()) {
      log_warning(object_location(spec) + " (" + spec.mesh.filename().string() + ", unit " + spec.unit +
                  "): " + warning);
    }
    object.mesh = std::move(loaded.mesh);
  } else {
    throw InvalidInput(object_location(spec) + ": gives neither `mesh` nor `shape` (expected exactly one)");
  }
  try {
    object.cloud = sample_surface(object.mesh, sampling);
  } catch (const InvalidInput& error) {
    throw InvalidInput(object_location(spec) + ": fingertip.sampling " + std::to_string(sampling.spacing_mm) +
                       " mm: " + error.what());
  }
  return object;
}

SamplingOptions object_sampling_options(const Job& job, const ObjectSpec& object) {
  SamplingOptions sampling;
  sampling.spacing_mm = job.fingertip.sampling_mm;
  sampling.blue_noise = job.fingertip.blue_noise;
  sampling.seed = derive_seed(job.seed, sampling_stream, object.name);
  return sampling;
}

std::vector<LoadedObject> load_objects(const Job& job) {
  std::vector<LoadedObject> objects;
  objects.reserve(job.objects.size());
  for (const ObjectSpec& spec : job.objects) objects.push_back(load_object(spec, object_sampling_options(job, spec)));
  return objects;
}

ContactOptions contact_options_from_job(const Job& job) {
  ContactOptions options;
  options.pad.width_mm = job.fingertip.width_mm;
  options.pad.length_mm = job.fingertip.length_mm;
  options.pad.depth_mm = job.fingertip.depth_mm;
  options.min_area_points = job.grasping.min_area_points;
  options.snap.warning_mm = job.grasping.snap_warning_mm;
  options.snap.limit_mm = job.grasping.snap_limit_mm;
  options.automatic.min_opening_mm = job.grasping.min_opening_mm;
  options.automatic.max_opening_mm = job.grasping.max_opening_mm;
  options.automatic.antipodal_tolerance = job.grasping.antipodal_tolerance;
  options.seed = job.seed;
  return options;
}

namespace {

/// The object's example grasps, snapped to its surface, with their two contact areas each.
void add_example_grasps(const LoadedObject& object, const AabbTree& tree, const ContactOptions& options,
                        ObjectGrasps& grasps, ContactSet& result) {
  const ObjectSpec& spec = object.spec;
  const auto min_points = static_cast<std::size_t>(options.min_area_points);
  for (std::size_t g = 0; g < spec.grasps.size(); ++g) {
    const Grasp grasp = snap_grasp(spec.grasps[g], spec, g, tree, options.snap);
    const double opening = (grasp.c2 - grasp.c1).norm();
    if (opening < options.automatic.min_opening_mm || opening > options.automatic.max_opening_mm) {
      log_warning(grasp_location(spec, &spec.grasps[g], g) + ": the opening " + format_mm(opening) +
                  " mm is outside the gripper range [" + format_mm(options.automatic.min_opening_mm) + ", " +
                  format_mm(options.automatic.max_opening_mm) + "] mm of the grasping section");
    }
    auto [first, second] = grasp_areas(object, grasp, g, options.pad);
    for (const ContactArea* area : {&first, &second}) {
      if (area->size() < min_points) {
        throw InvalidInput(grasp_location(spec, &spec.grasps[g], g) + " finger " + std::to_string(area->finger) +
                           ": the contact area holds " + std::to_string(area->size()) +
                           " points (expected at least grasping.min_area_points = " + std::to_string(min_points) +
                           "; is the contact on the object and is t sensible?)");
      }
    }
    grasps.grasps.push_back(grasp);
    result.areas.push_back(std::move(first));
    result.areas.push_back(std::move(second));
  }
}

/// `wanted` automatic grasps planned on the object (warning when fewer qualify), with their areas.
void add_automatic_grasps(const LoadedObject& object, const AabbTree& tree, int wanted, const ContactOptions& options,
                          ObjectGrasps& grasps, ContactSet& result) {
  const ObjectSpec& spec = object.spec;
  const auto min_points = static_cast<std::size_t>(options.min_area_points);
  const auto accept = [&](const Grasp& candidate) {
    return extract_contact_area(object.cloud, fingertip_frame(candidate, 1), options.pad).size() >= min_points &&
           extract_contact_area(object.cloud, fingertip_frame(candidate, 2), options.pad).size() >= min_points;
  };
  const std::vector<Grasp> planned = automatic_grasps(tree, object.cloud, wanted, options.automatic,
                                                      derive_seed(options.seed, planner_stream, spec.name), accept);
  if (planned.empty()) {
    log_warning(
        object_location(spec) + ": no automatic grasp qualifies among " + std::to_string(options.automatic.lines) +
        " lines (an opening in [" + format_mm(options.automatic.min_opening_mm) + ", " +
        format_mm(options.automatic.max_opening_mm) +
        "] mm with |n1 + n2| <= grasping.antipodal_tolerance = " + format_mm(options.automatic.antipodal_tolerance) +
        " and areas of at least grasping.min_area_points points); give explicit grasps");
  } else if (static_cast<int>(planned.size()) < wanted) {
    log_warning(object_location(spec) + ": only " + std::to_string(planned.size()) + " of " + std::to_string(wanted) +
                " automatic grasps qualify");
  }
  for (const Grasp& grasp : planned) {
    const std::size_t index = grasps.grasps.size();
    auto [first, second] = grasp_areas(object, grasp, index, options.pad);
    grasps.grasps.push_back(grasp);
    result.areas.push_back(std::move(first));
    result.areas.push_back(std::move(second));
  }
}

}  // namespace

ContactSet extract_contact_areas(const std::vector<LoadedObject>& objects, const ContactOptions& options) {
  if (options.min_area_points < 1) {
    throw InvalidInput("grasping.min_area_points: expected a positive number of points, got " +
                       std::to_string(options.min_area_points));
  }
  if (options.default_auto_grasps < 0) {
    throw InvalidInput("contact options: default_auto_grasps must be >= 0, got " +
                       std::to_string(options.default_auto_grasps));
  }
  std::set<std::string> names;
  ContactSet result;
  for (const LoadedObject& object : objects) {
    const ObjectSpec& spec = object.spec;
    if (!names.insert(spec.name).second) {
      throw InvalidInput(object_location(spec) + ": the name is used by another object (expected unique names)");
    }
    if (object.cloud.empty() || object.cloud.normals.size() != object.cloud.points.size()) {
      throw InvalidInput(object_location(spec) + ": the sampled cloud is empty or has no normals");
    }
    const AabbTree tree(object.mesh);
    ObjectGrasps grasps{spec.name, {}};
    add_example_grasps(object, tree, options, grasps, result);
    const int wanted = spec.auto_grasps.value_or(spec.grasps.empty() ? options.default_auto_grasps : 0);
    if (wanted < 0) {
      throw InvalidInput(object_location(spec) + ".auto: expected a number of grasps >= 0, got " +
                         std::to_string(wanted));
    }
    if (wanted > 0) add_automatic_grasps(object, tree, wanted, options, grasps, result);
    if (grasps.grasps.empty() && wanted == 0)
      log_warning(object_location(spec) + ": contributes no contact area (auto: 0)");
    result.objects.push_back(std::move(grasps));
  }
  return result;
}

}  // namespace tipforge
