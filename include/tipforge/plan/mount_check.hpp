#pragma once
/// \file
/// The fit of a printed tip on the maker's finger (`tipforge mount-check`, docs/mounts.md, "Fit"):
/// the tip placed on the maker's finger mesh as the xacro places it (the mount's `fit.mesh_to_tip`),
/// the parts of the mesh the tip replaces left out (`fit.replaced`), then whether they intersect,
/// the least distance between them against the stated clearance (or, for a stated press fit, how
/// deep they overlap against what it allows), and the pad-to-pad opening range
/// that results on the gripper.

#include "tipforge/core/mesh.hpp"
#include "tipforge/plan/gripper.hpp"
#include "tipforge/solid/mount.hpp"

#include <optional>
#include <string>

namespace tipforge {

/// Options of check_mount_fit.
struct MountCheckOptions {
  /// The tip to check, in the mount's tip frame T (mm; a tip STL as written is in the link frame L:
  /// bring it back with mesh_in_tip_frame). Unset: the mount's flat tip, built by the solid stage.
  std::optional<TriangleMesh> tip;
  /// Height of the tip's contact reference above the template's fingertip-frame origin along Z^F,
  /// mm (the pad shift the solid stage reported; 0 for the flat tip). Used for the opening range.
  double pad_offset_mm = 0;
};

/// What check_mount_fit found, all in T (mm).
struct MountCheckResult {
  std::size_t finger_triangles = 0;  ///< triangles of the maker's mesh
  std::size_t kept_triangles = 0;    ///< those not in the replaced part (the ones checked)
  std::size_t tip_triangles = 0;     ///< triangles of the tip
  bool intersects = false;           ///< some kept triangle meets the tip, or one contains the other
  /// Least vertex-to-surface distance, both ways, mm (0 when they intersect, ∞ when nothing is kept).
  double clearance_mm = 0;
  /// How deep they overlap when they intersect, mm: the deepest point of either inside the other
  /// (the kept mesh's vertices and points every 0.25 mm along its edges inside the tip; the tip's
  /// vertices inside the kept mesh when that is closed). 0 when they do not intersect.
  double overlap_mm = 0;
  double stated_clearance_mm = 0;  ///< the mount's fit.clearance_mm (negative: a press fit)
  /// The stated fit holds: for a stated clearance ≥ 0, no intersection and clearance_mm ≥ stated −
  /// 0.01 mm; for a press fit (stated < 0), overlap_mm ≤ −stated + 0.01 mm.
  bool clearance_kept = false;
  /// The tip's point of the least distance (when they intersect: the deepest point of the overlap).
  Eigen::Vector3d closest_tip = Eigen::Vector3d::Zero();
  Eigen::Vector3d closest_finger = Eigen::Vector3d::Zero();  ///< the finger's point of it
  OpeningRange range;                                        ///< Ω1 … Ω2 of two such tips on the gripper
  /// They collide: they intersect more than the stated press fit allows (any intersection when the
  /// stated clearance is ≥ 0). Exit code 4 in the CLI, as is !clearance_kept.
  [[nodiscard]] bool collides() const { return intersects && !(stated_clearance_mm < 0 && clearance_kept); }
};

/// Checks the tip against the maker's finger mesh `finger` (in the maker's mesh frame, mm).
/// \throws InvalidInput for an empty finger or tip mesh, a non-finite vertex, or a mount or gripper
///         configuration that does not validate
[[nodiscard]] MountCheckResult check_mount_fit(const MountTemplate& mount, const GripperModel& gripper,
                                               const GripperConfiguration& config, const TriangleMesh& finger,
                                               const MountCheckOptions& options = {});

}  // namespace tipforge
