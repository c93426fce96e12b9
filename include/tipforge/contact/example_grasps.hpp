#pragma once
/// \file
/// Example grasps for contact extraction: explicit grasps of the job snapped to the surface, and
/// automatic antipodal grasps by line casting (docs/architecture.md, "Planner"; paper §V-A).

#include "tipforge/contact/grasp.hpp"
#include "tipforge/core/point_cloud.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/io/job.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace tipforge {

/// How far a given contact may be from the surface (job `grasping` section).
struct SnapOptions {
  double warning_mm = 1.0;  ///< log a warning when a contact moves more than this, mm
  double limit_mm = 5.0;    ///< InvalidInput when a contact is farther than this, mm
};

/// Turns the job's grasp `objects[…].grasps[index]` into a Grasp in mm: c1, c2 are scaled by
/// `object.scale_to_mm` and moved to the closest surface point (normals from the hit faces);
/// t is scaled-free, made orthogonal to the grasp axis and normalised. When
/// `spec.contacts_on_line` (a pose imported without a width), c1 and c2 are instead the first and
/// last crossing of the line through them with the mesh.
/// \throws InvalidInput naming the job file, line, object and grasp when a contact is farther
///         than `options.limit_mm` from the surface, the snapped contacts coincide, or t is zero,
///         not finite or (nearly) parallel to c2 − c1, or a pose's closing line misses the mesh
[[nodiscard]] Grasp snap_grasp(const GraspSpec& spec, const ObjectSpec& object, std::size_t index, const AabbTree& tree,
                               const SnapOptions& options = {});

/// Options of automatic_grasps(). The gripper values come from the job's `grasping` section.
struct AutoGraspOptions {
  double min_opening_mm = 5.0;       ///< Ω1: smallest |c1 − c2|, mm
  double max_opening_mm = 80.0;      ///< Ω2: largest |c1 − c2|, mm
  double antipodal_tolerance = 0.3;  ///< ε: keep |n1 + n2| ≤ ε
  int lines = 3000;                  ///< candidate lines cast per object
  /// Grasp centres are uniform in a ball around the cloud's centroid whose radius is this
  /// fraction of the smallest half-extent of the cloud's bounding box.
  double centre_radius_fraction = 0.3;
};

/// Automatic example grasps (docs/architecture.md, "Planner"): `lines` lines through centres g_c near the
/// centroid of `cloud`, with direction d(α, β) = (cos β cos α, cos β sin α, sin β) (uniform on the
/// sphere); the two extreme intersections with the mesh are c1, c2 with normals n1, n2. Lines with
/// Ω1 ≤ |c1 − c2| ≤ Ω2 and |n1 + n2| ≤ ε are kept, each with a random t orthogonal to the axis.
/// Of those that `accept` (when given) takes, `count` diverse ones are chosen by greedy
/// farthest-point selection in the distance
///   D(a, b) = P(a, b) / diag + θ(a, b) / (π/2),
/// P the mean contact distance (mm, finger swap allowed), diag the bounding-box diagonal of the
/// cloud and θ ∈ [0, π/2] the angle between the unsigned grasp axes. The first pick is the most
/// antipodal candidate. Deterministic for a seed; fewer than `count` grasps are returned when
/// fewer candidates qualify.
/// \pre count ≥ 0, 0 < min_opening_mm ≤ max_opening_mm, lines > 0, cloud not empty
/// \throws InvalidInput when an option is out of range or the cloud is empty
[[nodiscard]] std::vector<Grasp> automatic_grasps(const AabbTree& tree, const PointCloud& cloud, int count,
                                                  const AutoGraspOptions& options, std::uint64_t seed,
                                                  const std::function<bool(const Grasp&)>& accept = {});

}  // namespace tipforge
