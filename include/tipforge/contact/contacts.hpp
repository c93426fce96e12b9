#pragma once
/// \file
/// The contact stage (paper §III-A): objects of a job are loaded and sampled, their example
/// grasps (explicit or automatic) give two contact areas each, in the fingertip frame.

#include "tipforge/contact/contact_area.hpp"
#include "tipforge/contact/example_grasps.hpp"
#include "tipforge/contact/grasp.hpp"
#include "tipforge/core/mesh.hpp"
#include "tipforge/core/point_cloud.hpp"
#include "tipforge/geometry/sampling.hpp"
#include "tipforge/io/job.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace tipforge {

/// An object of the job, loaded in mm with its sampled surface cloud P.
struct LoadedObject {
  ObjectSpec spec;    ///< the job's description (name, grasps, auto count)
  TriangleMesh mesh;  ///< the mesh in mm (object frame)
  PointCloud cloud;   ///< sampled surface points with unit outward normals, mm
};

/// Loads one object: its mesh file through load_mesh() (scaled by spec.scale_to_mm) or the
/// built-in training shape `spec.shape` (make_training_shape, already in mm), then samples the
/// surface with `sampling`.
/// \throws IoError / InvalidInput from loading (naming the file), InvalidInput for an unknown
///         shape or when neither mesh nor shape is given (naming the object)
[[nodiscard]] LoadedObject load_object(const ObjectSpec& spec, const SamplingOptions& sampling);

/// Sampling options of object `index` of a job: spacing and blue noise from the `fingertip`
/// section and a seed derived from the job seed and the object's name (stable when objects are
/// reordered).
[[nodiscard]] SamplingOptions object_sampling_options(const Job& job, const ObjectSpec& object);

/// load_object() for every object of the job, in job order.
/// \throws as load_object
[[nodiscard]] std::vector<LoadedObject> load_objects(const Job& job);

/// Options of extract_contact_areas(); contact_options_from_job() fills them from a job.
struct ContactOptions {
  PadBox pad;                   ///< cuboid ψ of eq. 1 (defaults of FingertipSpec: 15 × 20 × 10 mm)
  int min_area_points = 50;     ///< an area with fewer points is InvalidInput (GraspingSpec::min_area_points)
  SnapOptions snap;             ///< explicit grasps: snapping tolerances (GraspingSpec)
  AutoGraspOptions automatic;   ///< automatic grasps: gripper range, ε, line count
  int default_auto_grasps = 2;  ///< grasps planned for an object that lists none and gives no `auto: N`
  std::uint64_t seed = 1;       ///< job seed; each object's planner seed derives from it and the name
};

/// ContactOptions from a job's `fingertip`, `grasping` and `seed`.
[[nodiscard]] ContactOptions contact_options_from_job(const Job& job);

/// The grasps used on one object, in the order their areas appear.
struct ObjectGrasps {
  std::string object;         ///< object name
  std::vector<Grasp> grasps;  ///< explicit grasps (job order) followed by automatic ones
};

/// Result of the contact stage.
struct ContactSet {
  std::vector<ObjectGrasps> objects;  ///< per object, in input order
  /// Two areas per grasp, in object order, grasp order, finger 1 then finger 2;
  /// ContactArea::grasp_index indexes ObjectGrasps::grasps of its object.
  std::vector<ContactArea> areas;
};

/// The stage entry point: for every object, its explicit grasps snapped to the surface
/// (snap_grasp), plus `auto: N` automatic grasps (or default_auto_grasps when it lists none),
/// then the two contact areas of each grasp (extract_contact_area with the fingertip frames of
/// docs/architecture.md, "Frames"). Automatic grasps whose areas would be too small are skipped by the planner; an
/// object for which fewer automatic grasps qualify than asked (possibly none: a cone has no
/// antipodal pair) is a logged warning, not an error — the set may then hold fewer areas.
/// Deterministic for the options' seed.
/// \throws InvalidInput for a bad snap (see snap_grasp), an explicit grasp whose area has fewer
///         than min_area_points points (naming the object, grasp and finger), an object without
///         normals, or duplicate object names
[[nodiscard]] ContactSet extract_contact_areas(const std::vector<LoadedObject>& objects, const ContactOptions& options);

}  // namespace tipforge
