#pragma once
/// \file
/// The printable fingertip solid (docs/architecture.md, "Solid", "Mount"): the pad height field
/// S(x, y), triangulated at the print resolution and closed by side walls down to a flat floor that
/// lies inside the tip body, unioned with the mount body minus its T-slot (CGAL corefinement), then
/// validated (closed, 2-manifold, outward, no self-intersection, one shell, volume).

#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/mesh.hpp"
#include "tipforge/core/rigid_transform.hpp"
#include "tipforge/solid/mount.hpp"

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// A pad surface as a height field in the fingertip frame F: pad material lies at z ≤ S(x, y)
/// (Z^F toward the object), over x ∈ [−width/2, width/2], y ∈ [−length/2, length/2] (mm).
struct PadSurface {
  std::function<double(double x, double y)> height;  ///< S(x, y), mm; finite over the pad
  double width_mm = 15.0;                            ///< w, extent along X^F
  double length_mm = 20.0;                           ///< l, extent along Y^F
};

/// Where a pad surface is data (a member touched the pad there), x, y in F (mm); empty = everywhere.
/// The shift keeps every supported print-grid node above the wall; an unsupported node that dips
/// below it is raised to it instead (SolidResult::lifted_fraction), so no unsupported dip moves the
/// pad outward (issue 13).
using PadSupportTest = std::function<bool(double x, double y)>;

/// What to do when the surface would leave less than the minimum wall over the slot.
enum class ThinWallPolicy {
  shift,  ///< move the whole surface along +Z^F until it clears the wall (reported as pad_shift_mm)
  fail,   ///< throw InvalidInput
};

/// The spellings of ThinWallPolicy in job files ("shift", "fail"), for from_string.
constexpr std::array<EnumName<ThinWallPolicy>, 2> enum_names(ThinWallPolicy) {
  return {{{ThinWallPolicy::shift, "shift"}, {ThinWallPolicy::fail, "fail"}}};
}

/// Options of build_fingertip_solid.
struct SolidOptions {
  double resolution_mm = 0.2;                        ///< pad grid spacing (print resolution), in [0.02, 5]
  ThinWallPolicy thin_wall = ThinWallPolicy::shift;  ///< surface too low over the slot: shift or fail
  double volume_tolerance = 0.01;                    ///< allowed relative volume difference to the estimate
  bool throw_on_invalid = true;                      ///< throw SolverError when a validation check fails
  PadSupportTest supported;                          ///< where S is data; empty = everywhere
};

/// One validation check of a solid.
struct ValidationCheck {
  std::string name;     ///< e.g. "closed", "no_self_intersections"
  bool passed = false;  ///< whether the solid passed
  std::string detail;   ///< what was measured
};

/// The fingertip solid and how it was made, in the template's tip frame T (mm).
struct SolidResult {
  TriangleMesh mesh;                        ///< closed outward-oriented solid, T, mm
  double volume_mm3 = 0;                    ///< volume of `mesh`
  double expected_volume_mm3 = 0;           ///< independent estimate: ∫∫ pad + analytic mount − overlap
  std::size_t triangles = 0;                ///< face count of `mesh`
  std::vector<ValidationCheck> validation;  ///< every check, in order
  bool valid = false;                       ///< all checks passed
  /// How far the surface was moved along +Z^F (solid_pad_shift): > 0 out for the wall over the slot,
  /// < 0 in, to pad.min_height_mm above the flat pad's face, for a surface lying wholly above it.
  double pad_shift_mm = 0;
  /// F → T of the printed pad: the template's frame moved by pad_shift_mm along Z^F, so a point
  /// (x, y, S(x, y)) of the input surface is at fingertip_to_tip.apply({x, y, S}) on the solid.
  RigidTransform fingertip_to_tip;
  double min_wall_over_slot_mm = 0;  ///< thinnest material between the slot's roof and the pad surface
  double max_pad_height_mm = 0;      ///< highest pad point above the body's front face
  double thickness_mm =
      0;                  ///< from the body's back face to the highest point of the solid (the pad's top), along y of T
  double floor_y_mm = 0;  ///< y in T of the pad block's floor (inside the body; its lowest point where it sinks)
  /// Share of the print grid's nodes raised to the wall (unsupported nodes that dipped below it): a
  /// flat plateau no member asked for, to be counted with the printed pad's plateau.
  double lifted_fraction = 0;
  /// Whether the pad sinks below the body's front face (+ pad.min_height_mm) where the slot leaves
  /// room: the body is then cut under the pad's footprint (docs/mounts.md, step 4).
  bool sunk = false;
  /// y in T of the body's top under the pad: front_y, or the lowest level of the cut where it sinks.
  double body_top_under_pad_y_mm = 0;
  std::size_t grid_x = 0;  ///< pad grid cells along X^F
  std::size_t grid_y = 0;  ///< pad grid cells along Y^F
};

/// Builds the fingertip solid of `surface` on `mount`.
/// Construction (docs/mounts.md): the pad block (surface, vertical side walls, flat floor at
/// floor_y inside the body's front wall) is unioned with the body box minus the slot prism. When
/// the surface comes closer than pad.min_height_mm to the body's front face (which lies
/// slot.min_wall_mm above the slot's roof), it is shifted along +Z^F by the missing amount
/// (policy `shift`) or rejected (`fail`).
/// \pre mount is valid (load_mount_template validates)
/// \throws InvalidInput for an empty height function, a non-positive pad size, a bad resolution,
///         a pad centre off the body, a non-finite S (naming the point), a surface too low with
///         policy `fail`, or a surface higher than pad.max_height_mm above the body's front after the shift
/// \throws SolverError when a boolean operation fails or (throw_on_invalid) a validation check fails;
///         the message lists the failed checks
[[nodiscard]] SolidResult build_fingertip_solid(const PadSurface& surface, const MountTemplate& mount,
                                                const SolidOptions& options = {});

/// Where build_fingertip_solid prints a surface on a mount (docs/mounts.md, step 2), without
/// building it: the planner places a designed tip with it exactly where the solid stage prints it.
struct SolidPadPlacement {
  double pad_shift_mm = 0;          ///< SolidResult::pad_shift_mm
  std::vector<double> column_x_mm;  ///< x in F of the print grid's node columns, increasing
  /// Per column: the lowest printed height, z in F of the input surface (before the shift), mm. A
  /// node of S below it is raised to it (only unsupported nodes can be: the shift keeps the others).
  std::vector<double> lowest_z_mm;
  bool sunk = false;                   ///< SolidResult::sunk
  double body_top_under_pad_y_mm = 0;  ///< SolidResult::body_top_under_pad_y_mm
  /// The lowest printed height at pad x (F), linear between columns, clamped at the ends, mm.
  [[nodiscard]] double lowest_at(double x) const;
};

/// The wall limit per x, the shift and the lift of build_fingertip_solid (docs/mounts.md, step 2).
/// With m = pad.min_height_mm and, on a t_slot mount whose X^F is ±x of T, W(x) = min(front_y,
/// mw + the highest y of the slot or the back face within mw (+ a grid step) of x) (mw =
/// slot.min_wall_mm; W = front_y on any other mount): shift = max over the supported nodes of
/// W(x) + m − (y of F's origin in T + S), and at least min(0, m − s_min) (s_min the lowest S on the
/// grid), so a surface lying wholly above F's origin moves in, no further than m above it. Every
/// printed node then keeps m above W: over the ridge channel that is the body's front face, over
/// the chamber and beside the flange the pad may sink below it.
/// \throws InvalidInput for an empty height function, a non-positive pad size, a resolution outside
///         [0.02, 5] mm, a bad mount geometry or a non-finite S (naming the point)
[[nodiscard]] SolidPadPlacement solid_pad_placement(const PadSurface& surface, const MountTemplate& mount,
                                                    double resolution_mm, const PadSupportTest& supported = {});

/// solid_pad_placement(surface, mount, resolution_mm, supported).pad_shift_mm.
/// \throws InvalidInput for an empty height function, a non-positive pad size, a resolution outside
///         [0.02, 5] mm, a bad mount geometry or a non-finite S (naming the point)
[[nodiscard]] double solid_pad_shift(const PadSurface& surface, const MountTemplate& mount, double resolution_mm,
                                     const PadSupportTest& supported = {});

/// Validates a closed solid, e.g. a printed STL read back: triangle mesh, closed, 2-manifold,
/// consistently and outward oriented, no self-intersection, one connected component, one shell,
/// positive volume and, when `expected_volume_mm3` is given, volume within `volume_tolerance`
/// (relative) of it. Never throws for a bad mesh: failures are reported as checks.
[[nodiscard]] std::vector<ValidationCheck> validate_solid_mesh(const TriangleMesh& mesh,
                                                               std::optional<double> expected_volume_mm3 = std::nullopt,
                                                               double volume_tolerance = 0.01);

/// True when the two meshes touch or intersect: some triangle of `a` meets some triangle of `b`
/// (exact predicates), or, when no surface meets, a closed mesh contains a vertex of the other.
/// Works on triangle soups (open, non-manifold meshes too); both in the same frame (mm).
/// \throws InvalidInput when a mesh has a non-finite vertex or a face indexes a missing vertex
[[nodiscard]] bool meshes_intersect(const TriangleMesh& a, const TriangleMesh& b);

}  // namespace tipforge
