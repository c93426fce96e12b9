#pragma once
/// \file
/// A fingertip as the grasp planner sees it (paper §V): the printed pad surface S(x, y) in the
/// fingertip frame F sampled on a regular grid (its discretisation τ(ρ) of eq. 12), where F sits on
/// the tip (frame T of the mount template), and the tip body as a convex collision piece. Built
/// once per tip, from a fitted Bézier surface (design.json) or from a printed STL.
///
/// Conventions (docs/verification.md, "Tips"): F's origin is the contact point, Z^F the pad normal toward the object,
/// Y^F the finger direction t; pad material lies at z ≤ S(x, y) over x ∈ [−w/2, w/2],
/// y ∈ [−l/2, l/2]. The surface is the printed pad of the tip (tipforge/fit/pad_support.hpp, the
/// solid stage prints that): S within the members' height range on the support, falling off to the
/// deepest measured level off it; a tip without a support is S clamped to ±h/2.

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/rigid_transform.hpp"
#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/fit/pad_support.hpp"
#include "tipforge/solid/mount.hpp"
#include "tipforge/solid/solid.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// Nearest-neighbour search structure over a tip's τ grid (private to the planner).
struct TipSurfaceIndex;

/// One fingertip ready for planning. Immutable once built; cheap to copy (the search index is shared).
struct PlanTip {
  std::string name;      ///< "I", "II", …, "flat", or the STL's file stem
  std::string source;    ///< where it came from: "design.json tip II", an STL path, "flat baseline"
  PadSize pad;           ///< w × l, mm
  double depth_mm = 10;  ///< h: contact cuboid depth (eq. 1) and the printed surface's range ±h/2, mm
  /// Spacing of τ (mm): the grid has count_x = ⌈w/r⌉ + 1 nodes along X^F, count_y = ⌈l/r⌉ + 1 along
  /// Y^F, x_i = −w/2 + i·w/(count_x − 1), y_j likewise — the (u, v) grid of discretise_surface() on a
  /// height-field patch.
  double resolution_mm = 0.25;
  int count_x = 0;              ///< grid nodes along X^F
  int count_y = 0;              ///< grid nodes along Y^F
  std::vector<double> heights;  ///< S at node (i, j), index j·count_x + i, frame F, mm (printed: clamped)
  bool flat = false;            ///< every height equal (the flat baseline): γ is computed in closed form
  /// F → T of the printed pad (mm): the mount template's fingertip frame moved by pad_shift_mm along Z^F.
  RigidTransform fingertip_to_tip;
  double pad_shift_mm = 0;  ///< how far the pad sits above the template's reference along Z^F, mm
  /// The tip body below the pad (slot, cap, walls), as one convex piece: an axis-aligned box in T, mm.
  Eigen::AlignedBox3d body_box_tip;
  /// z in F of the body's front face (the pad block sits on it): object points in the pad footprint
  /// between this and S count as pad penetration; deeper ones are body collisions. mm, < 0.
  double body_front_z_mm = -1;
  std::shared_ptr<const TipSurfaceIndex> index;  ///< τ search structure, built with the tip
  /// Where the tip's members touched the pad (fit/pad_support.hpp); null: the whole pad counts as
  /// designed (the flat baseline, a tip read from an STL, a design without a stored support).
  std::shared_ptr<const PadSupport> support;
  /// The largest |n1 + n2| over the training grasps of the tip's members (design.json's
  /// training_antipodal), 0 when unknown: the planner's default ε of a pair is at least this.
  double training_antipodal = 0;
  /// The member area and grasp that set training_antipodal, for plan.json (empty when unknown).
  std::string training_antipodal_source;

  /// Whether (x, y) lies on the support (always, without one).
  [[nodiscard]] bool on_support(double x, double y) const { return !support || support->contains(x, y); }

  /// S(x, y), mm: bilinear interpolation of the grid (exact at the nodes); outside the pad the
  /// border values extend.
  [[nodiscard]] double height_at(double x, double y) const;
  /// τ: the grid nodes (x_i, y_j, S_ij) in F, mm, index j·count_x + i.
  [[nodiscard]] std::vector<Eigen::Vector3d> samples() const;
  /// Number of τ samples, count_x · count_y.
  [[nodiscard]] std::size_t sample_count() const { return heights.size(); }
  /// Lowest and highest S, mm.
  [[nodiscard]] double min_height() const;
  /// Highest S, mm.
  [[nodiscard]] double max_height() const;
};

/// The default τ spacing for a pad, mm: 0.5 mm on pads up to 300 mm² (Baxter's 15 × 20 mm), and
/// 0.5 mm · √(w·l / 300 mm²) on larger ones (so a larger pad gets about as many nodes), at most
/// 0.75 mm (half the default object cloud spacing). The 2F-85's 22 × 38 mm pad: 0.75 mm, 1,612
/// nodes instead of 3,465. The planner's work per candidate grows with the nodes (γ's searches, the
/// pull test's pad points); γ changes by at most about (slope · r / 2)² per point
/// (docs/verification.md, "Tip surface resolution").
[[nodiscard]] double default_tau_resolution(const PadSize& pad);

/// Options shared by the tip builders.
struct PlanTipOptions {
  /// τ spacing, mm; unset: default_tau_resolution of the pad. Coarser than the fit's 0.25 mm: a
  /// nearest-node search costs about the number of nodes within the query's distance, so 0.5 mm
  /// makes the planner about 3× faster, while γ changes by at most about (slope · r / 2)² per point.
  std::optional<double> resolution_mm;
  /// Print resolution of the solid stage, mm: the grid on which it finds the lowest pad point to
  /// decide the pad shift (solid_pad_shift); by default the solid stage's own.
  double print_resolution_mm = SolidOptions{}.resolution_mm;

  /// The τ spacing for `pad`, mm: resolution_mm, else default_tau_resolution(pad).
  [[nodiscard]] double resolution_for(const PadSize& pad) const {
    return resolution_mm ? *resolution_mm : default_tau_resolution(pad);
  }
};

/// A tip from a printed pad (design.json's surface and support): S = pad.height_at(x, y) exactly as
/// the solid stage prints it, on `mount`, with pad.support as the tip's support. The pad shift is the solid stage's
/// (solid_pad_shift of tipforge/solid/solid.hpp, ThinWallPolicy::shift): the lowest S on the print grid must stay
/// pad.min_height_mm above the body's front face, else the whole surface moves out along +Z^F by the missing amount,
/// and a surface lying wholly above F's origin moves in until its lowest point is pad.min_height_mm above it
/// (docs/mounts.md, step 2); F's origin (the contact reference) moves with it, so S itself is unchanged. The body box
/// is the mount's body. \pre depth_mm > 0; mount valid \throws InvalidInput for a non-positive depth or resolution, or
/// a mount that does not validate
[[nodiscard]] PlanTip plan_tip_from_printed_pad(const std::string& name, const PrintedPad& pad, double depth_mm,
                                                const MountTemplate& mount, const PlanTipOptions& options = {});

/// A tip from a fitted surface without a support: plan_tip_from_printed_pad of the slab clamp,
/// S = clamp(patch.height_at(x, y), −h/2, h/2) over the whole pad (how designs without a stored
/// support are printed), with no support recorded (every contact counts as designed).
/// \throws InvalidInput as plan_tip_from_printed_pad
[[nodiscard]] PlanTip plan_tip_from_patch(const std::string& name, const BezierPatch& patch, double depth_mm,
                                          const MountTemplate& mount, const PlanTipOptions& options = {});

/// The flat tip S ≡ 0 (paper baseline) of size `pad` on `mount`.
/// \throws InvalidInput as plan_tip_from_patch
[[nodiscard]] PlanTip flat_plan_tip(const PadSize& pad, double depth_mm, const MountTemplate& mount,
                                    const PlanTipOptions& options = {});

/// How check finds the contact reference (S = 0) of a tip read from an STL.
struct StlPadReference {
  /// Height of the contact reference above the mount template's fingertip-frame origin along Z^F,
  /// mm: 0 for a tip printed without pad shift; the shift `tipforge solid` reported for a shifted
  /// one (an STL cannot tell: a shifted pad touches the minimum height above the body's front face,
  /// and so may an unshifted one). Ignored when `at_pad_centre` is set.
  double offset_mm = 0;
  /// Put the reference at the pad's centre height, S(0, 0) = 0 (for foreign tips whose pad face is
  /// not where the template puts F, e.g. Rethink's stock tips).
  bool at_pad_centre = false;
};

/// A tip from a printed solid as the solid stage writes it, in the mount's link frame L (mm; L = T
/// unless the mount gives a link_frame), moved into T first: the pad surface is recovered as a
/// height field by casting rays along −Z^F onto the STL from above the pad (AabbTree first hit) at
/// every τ node (nodes on the pad's border are moved 1 µm inward so rays never graze a side wall),
/// H(x, y) = z of the hit in the template's F; S = H − reference, clamped to ±h/2. The body box is
/// the bounding box of the STL's vertices more than 0.05 mm below the lowest pad point.
/// \param name tip name for reports; \param source file path for messages
/// \throws InvalidInput when a ray misses the STL (naming the point and suggesting a smaller pad),
///         the mesh has no positive-area face, or an option is out of range
[[nodiscard]] PlanTip plan_tip_from_stl(const std::string& name, const std::string& source, const TriangleMesh& stl,
                                        const MountTemplate& mount, const PadSize& pad, double depth_mm,
                                        const StlPadReference& reference = {}, const PlanTipOptions& options = {});

}  // namespace tipforge
