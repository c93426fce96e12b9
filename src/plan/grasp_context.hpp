#pragma once
// Private to the plan module: what one plan_grasp / evaluate_grasp call works with (the object's
// structures, the two tips, the gripper, the options and the quantities derived from them once),
// and the geometry of one grasp: contact normals, neighbourhoods and contact areas, the tip bodies,
// the gripper placement, the collision check and the metrics of a grasp.

#include "plan_object.hpp"
#include "tipforge/contact/contact_area.hpp"
#include "tipforge/contact/grasp.hpp"
#include "tipforge/plan/planner.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace tipforge::plan_detail {

/// A tip's body box expressed in its fingertip frame F: centre, axes (columns) and half extents.
struct BodyInF {
  bool valid = false;                                  ///< the tip has a body box
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    ///< in F, mm
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< T's axes in F
  Eigen::Vector3d half = Eigen::Vector3d::Zero();      ///< half extents, mm
};

/// Everything one plan_grasp call needs besides the object.
struct GraspContext {
  const PlanObjectAccess::Structures* object = nullptr;  ///< the object's structures
  const PlanTip* tip1 = nullptr;                         ///< tip on finger 1
  const PlanTip* tip2 = nullptr;                         ///< tip on finger 2
  const GripperSetup* gripper = nullptr;                 ///< may be null
  const PlanOptions* options = nullptr;                  ///< validated
  PadBox box;                                            ///< the contact cuboid w × l × h
  double radius = 0;                                     ///< of the sphere around the cuboid, mm
  double reach = 0;            ///< neighbourhood radius: the cuboid's sphere, or the bodies' reach
  BodyInF body1;               ///< tip1's body in its fingertip frame
  BodyInF body2;               ///< tip2's body
  std::size_t min_points = 1;  ///< smallest contact area, points
  double omega1 = 0;           ///< Ω1, mm
  double omega2 = 0;           ///< Ω2, mm
  /// Eq. 11 for a line: Ω1 ≤ |c1 − c2| − (δ at c1 + δ at c2) ≤ Ω2 can hold for some pad offsets the
  /// two tips allow (pad_offset_bounds) when line_min ≤ |c1 − c2| ≤ line_max.
  double line_min = 0;
  double line_max = 0;  ///< see line_min
  OpeningRange range;   ///< Ω1 … Ω2 with the gripper's misalignment
  /// Whether a line's γ limits use what its centre and the line itself already hold (the centre's
  /// least colliding grasp, the line's K best; same results, fewer nearest-node searches). False:
  /// each line on its own, the reference the tests compare with.
  bool shared_limits = true;
};

/// Validates the options and the tips and derives the context.
/// \throws InvalidInput as plan_grasp
[[nodiscard]] GraspContext make_context(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2,
                                        const GripperSetup* gripper, const PlanOptions& options);

/// Contact normal at c facing a finger whose pad normal is `z`: mean of the cloud normals within
/// the normal radius that face the pad (n·z < 0), else `fallback`.
[[nodiscard]] Eigen::Vector3d contact_normal(const GraspContext& ctx, const Eigen::Vector3d& c,
                                             const Eigen::Vector3d& z, const Eigen::Vector3d& fallback);

/// Neighbourhood of a contact: offsets p − c of every cloud point within the search radius (the
/// cuboid's sphere, or the tip bodies' reach when collisions are checked), and the indices and z of
/// those that may belong to a contact area (facing the pad, |z| ≤ h/2, inside the cuboid's sphere).
struct Neighbourhood {
  std::vector<Eigen::Vector3d> offsets;  ///< p − c, mm
  std::vector<double> along;             ///< (p − c)·axis of each offset, mm (body_depth's slab test)
  std::vector<std::uint32_t> area;       ///< indices into offsets of the area candidates
  std::vector<double> z;                 ///< their z along the axis
};

/// The neighbourhood of contact c with pad normal −axis (axis points into the object).
[[nodiscard]] Neighbourhood gather(const GraspContext& ctx, const Eigen::Vector3d& c, const Eigen::Vector3d& axis);

/// The contact area of eq. 1–2 from a neighbourhood in the frame (X, Y, axis), into `area`.
void area_in_frame(const GraspContext& ctx, const Neighbourhood& hood, const Eigen::Vector3d& x_axis,
                   const Eigen::Vector3d& y_axis, std::vector<Eigen::Vector3d>& area);

/// How deep the neighbourhood's cloud points reach into a tip's body placed with pad offset
/// `offset` (mm below the body's front face; negative when none is inside). A point inside is a
/// cheap, exact collision proof: the points are on the object's surface. Stops at the first point
/// inside unless `deepest` is asked for.
[[nodiscard]] double body_depth(const Neighbourhood& hood, const RigidTransform& frame, const BodyInF& body,
                                double offset, bool deepest);

/// The collision check of a grasp whose tips sit at pad offsets δ1, δ2 (nothing checked without a
/// gripper or with checks off).
[[nodiscard]] CollisionReport check_collision(const GraspContext& ctx, const Grasp& grasp, double offset1,
                                              double offset2, bool want_depth);

/// The metrics of one grasp (tip1 at c1): contact areas, pad offsets, γ, residuals, penetration,
/// contact fraction, normals, the gripper pose and the collision check; feasible and the reason
/// from eq. 11, the collision and the areas. Diagnostics hold only the collision timing.
[[nodiscard]] GraspPlan evaluate(const GraspContext& ctx, const Grasp& grasp);

}  // namespace tipforge::plan_detail
