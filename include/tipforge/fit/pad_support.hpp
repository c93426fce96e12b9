#pragma once
/// \file
/// A contact primitive's support on the pad and the printed pad built from it (issue 13;
/// docs/design-notes.md, "Support and printed pad"). All lengths in the fingertip frame F, mm.
///
/// The support is where the primitive's member contact areas have points: the grid nodes of the
/// fitting resolution within SupportOptions::coverage_radius_mm (x-y distance) of some member
/// point, dilated by SupportOptions::dilation_mm. Only there did any training object touch the
/// pad. It also records the members' height range [L, H]: the lowest and highest z of their points
/// over the pad.
///
/// The printed pad P follows the fitted surface S within the members' height range on the support,
/// and off the support falls off smoothly (C¹ in the x-y distance d to the support, over
/// PrintedPadOptions::falloff_mm) to the deepest printed point of the support F. What it falls
/// off from is PrintedPadOptions::falloff (docs/design-notes.md, "The fall-off from the rim"):
/// - `rim` (default): from the rim's own height. R is the harmonic extension of the supported
///   printed heights clamp(S, L, H) over the unsupported nodes (ΔR = 0 there, R = clamp(S, L, H) on
///   the support, a zero normal derivative at the pad's border), so near the support R is the
///   height of the nearest rim and farther out a smooth blend of the rims around; by the maximum
///   principle F ≤ R ≤ the highest supported printed height. Then
///   P = F + w(d)·(B − F),   B = clamp(v·clamp(S, L, H) + (1 − v)·R, F, H),   v = w(d / step),
///   with step the support grid's resolution (B follows S across the support's boundary cells).
/// - `surface`: from the fitted surface's own extrapolation, P = F + w(d)·(clamp(S, L, H) − F): the
///   rule of designs written before the rim rule.
/// with w(d) = 1 − 3t² + 2t³, t = min(d / falloff, 1), and F = the lowest clamp(S, L, H) over the
/// support's nodes (≥ L), so P = clamp(S, L, H) on the support (d = 0) and P = F beyond the
/// fall-off. P never rises above the highest point a member measured and never dips below the
/// deepest supported point of the pad, so no unsupported dip pushes the tip outward and no
/// unsupported rise makes it thicker. Where S stays in [L, H] (it does wherever it follows the
/// data) P = S on the support; where S leaves [L, H] it extrapolates beyond every measured point,
/// and the clamp moves P toward every member point there, so a member's residual against P is never
/// larger than against S. A whole-pad support with [L, H] = [−h/2, h/2] is the slab clamp that
/// designs written before the support existed are printed with.

#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/pad_size.hpp"
#include "tipforge/fit/bezier_patch.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tipforge {

/// Options of compute_pad_support().
struct SupportOptions {
  /// Spacing of the support grid, mm (> 0): the fit's τ resolution, FitOptions::resolution_mm.
  double resolution_mm = 0.25;
  /// A node is covered when a member point lies within this x-y distance of it, mm (> 0): bridges
  /// the areas' sample spacing, so a contact area covers the nodes between its points (a node is at
  /// most 0.35 mm from the nearest point of the job's default 0.5 mm sampling).
  double coverage_radius_mm = 0.4;
  /// The covered nodes are dilated by this, mm (≥ 0; one step of the default resolution): every
  /// grid cell that holds a member point has its four nodes on the support.
  double dilation_mm = 0.25;
};

/// The support of a contact primitive: a node mask on a regular grid over the pad, with the x-y
/// distance of every node to the nearest supported node. Node (i, j) sits at
/// x_i = −w/2 + i·w/(count_x − 1), y_j = −l/2 + j·l/(count_y − 1) (the τ grid of a height-field
/// patch), index j·count_x + i.
class PadSupport {
 public:
  /// The whole pad supported (one node per resolution step) with the height range [low, high]:
  /// with ±h/2, what a design without a stored support means (the slab clamp).
  /// \throws InvalidInput for a non-positive pad size or resolution, more than 4e6 nodes, or
  ///         low > high / a non-finite bound
  PadSupport(const PadSize& pad, double resolution_mm, double low_mm, double high_mm);
  /// A support from a node mask (1 = supported) and a height range, e.g. read back from design.json.
  /// \throws InvalidInput when the mask's size is not count_x·count_y for the pad and resolution, or
  ///         as the other constructor
  PadSupport(const PadSize& pad, double resolution_mm, std::vector<std::uint8_t> mask, double low_mm, double high_mm);

  [[nodiscard]] const PadSize& pad() const { return pad_; }                      ///< the pad
  [[nodiscard]] double resolution_mm() const { return resolution_mm_; }          ///< grid spacing, mm
  [[nodiscard]] int count_x() const { return count_x_; }                         ///< nodes along X^F
  [[nodiscard]] int count_y() const { return count_y_; }                         ///< nodes along Y^F
  [[nodiscard]] const std::vector<std::uint8_t>& mask() const { return mask_; }  ///< 1 = supported
  [[nodiscard]] double low_mm() const { return low_mm_; }    ///< L: the lowest z a member measured, mm
  [[nodiscard]] double high_mm() const { return high_mm_; }  ///< H: the highest z a member measured, mm
  [[nodiscard]] double node_x(int i) const;                  ///< x_i, mm
  [[nodiscard]] double node_y(int j) const;                  ///< y_j, mm
  /// Whether node (i, j) is supported. \pre 0 ≤ i < count_x, 0 ≤ j < count_y
  [[nodiscard]] bool supported(int i, int j) const;
  /// Share of the nodes that are supported, in [0, 1].
  [[nodiscard]] double fraction() const;
  /// x-y distance from (x, y) to the support, mm: bilinear in the nodes' exact distances to the
  /// nearest supported node (0 wherever the four surrounding nodes are supported); outside the pad
  /// the border values extend. +∞ when no node is supported.
  [[nodiscard]] double distance_mm(double x, double y) const;
  /// True where distance_mm(x, y) is 0: inside a grid cell whose four nodes are supported.
  [[nodiscard]] bool contains(double x, double y) const { return distance_mm(x, y) == 0.0; }
  /// The mask as count_y strings of count_x characters '1' / '0' (row j = y_j), design.json's form.
  [[nodiscard]] std::vector<std::string> rows() const;
  /// The inverse of rows(). \throws InvalidInput naming `where` for a row of the wrong length or a
  /// character other than '0' / '1', or the wrong number of rows
  [[nodiscard]] static PadSupport from_rows(const PadSize& pad, double resolution_mm,
                                            const std::vector<std::string>& rows, double low_mm, double high_mm,
                                            const std::string& where);

 private:
  void compute_distances();

  PadSize pad_;
  double resolution_mm_ = 0.25;
  int count_x_ = 0;
  int count_y_ = 0;
  std::vector<std::uint8_t> mask_;
  std::vector<double> distance_;  // per node, mm
  double low_mm_ = 0;
  double high_mm_ = 0;
};

/// The support of a primitive whose members are `members` (points in F, mm; points outside the
/// pad's footprint are ignored, for the mask and the height range alike).
/// \throws InvalidInput for an option out of range (naming it), a non-finite point, no member point
///         on the pad, or a non-positive pad size
[[nodiscard]] PadSupport compute_pad_support(const std::vector<std::vector<Eigen::Vector3d>>& members,
                                             const PadSize& pad, const SupportOptions& options = {});

/// What the printed pad falls off from outside the support (see the file comment).
enum class PadFalloff {
  rim,      ///< the rim's height, harmonically extended (default)
  surface,  ///< the fitted surface's extrapolation, clamped to [L, H] (designs before the rim rule)
};

/// Spellings of PadFalloff in job files and design.json.
constexpr std::array<EnumName<PadFalloff>, 2> enum_names(PadFalloff /*unused*/) {
  return {{{PadFalloff::rim, "rim"}, {PadFalloff::surface, "surface"}}};
}

/// Options of make_printed_pad().
struct PrintedPadOptions {
  /// Width of the fall-off from the support to the deepest supported level, mm (> 0). 6 mm: the
  /// measured choice between the plateau, the pad's reach and stability (docs/design-notes.md, "The
  /// fall-off from the rim").
  double falloff_mm = 6.0;
  /// What the pad falls off from.
  PadFalloff falloff = PadFalloff::rim;
};

/// The printed pad surface of one tip (see the file comment for the rule).
struct PrintedPad {
  BezierPatch surface{PadSize{}};              ///< the fitted S
  PadSupport support{PadSize{}, 0.25, -5, 5};  ///< where S is data, and the members' height range
  double falloff_mm = 6.0;                     ///< fall-off width
  PadFalloff falloff = PadFalloff::rim;        ///< what the pad falls off from
  /// F: the lowest clamp(S, L, H) over the support's nodes (L when no node is supported), the
  /// level the pad falls off to.
  double floor_mm = 0;
  /// R per node of the support's grid (index j·count_x + i), mm: clamp(S, L, H) on the support,
  /// its harmonic extension elsewhere. Empty for PadFalloff::surface.
  std::vector<double> rim_mm;
  /// P(x, y), mm (x, y in the pad; outside it the border values extend).
  [[nodiscard]] double height_at(double x, double y) const;
  /// R(x, y), bilinear in rim_mm, mm (the fitted surface, clamped, for PadFalloff::surface).
  [[nodiscard]] double rim_at(double x, double y) const;
  /// P as a function object (shares this pad's data).
  [[nodiscard]] std::function<double(double, double)> height_function() const;
};

/// The printed pad of `surface` on `support`.
/// \throws InvalidInput when the support does not cover `surface`'s pad or the fall-off is not
///         positive
[[nodiscard]] PrintedPad make_printed_pad(const BezierPatch& surface, const PadSupport& support,
                                          const PrintedPadOptions& options = {});

/// How a printed surface relates to the fitted one and its support, on a grid of `resolution_mm`
/// over the pad (docs/design-notes.md, "Support and printed pad").
struct PrintedPadFigures {
  double support_fraction = 0;  ///< share of the grid nodes on the support
  /// Share of the nodes where the printed surface leaves S (by more than 1e-6 mm) to stand flat
  /// (all four neighbours within 1e-9 mm) above its lowest supported height: a raised plateau
  /// that no contact asked for (the slab clamp's +h/2 plateau, or the rule's clamp at H).
  double plateau_fraction = 0;
  /// Share of the nodes off the support where the printed surface lies at its lowest supported
  /// height (the recess the rule leaves where no member touched).
  double recess_fraction = 0;
  /// Share of the nodes off the support where the printed surface stands above its lowest supported
  /// height (+0.01 mm): unsupported geometry that is raised, flat or not (the fall-off's ramp).
  double raised_unsupported_fraction = 0;
  /// Share of the nodes off the support, above the lowest supported height (+0.01 mm), where the
  /// printed surface is nearly flat: no neighbour differs by more than 0.05 × the grid step (a
  /// slope under 2.9°). A stricter reading of "flat" than plateau_fraction's, for comparison.
  double near_flat_unsupported_fraction = 0;
  /// Share of the supported nodes where the printed surface differs from S by more than 1e-6 mm.
  double clamped_on_support_fraction = 0;
  double max_deviation_on_support_mm = 0;  ///< largest |printed − S| over the supported nodes
  double lowest_supported_fitted_mm = 0;   ///< lowest S over the supported nodes
  double lowest_supported_printed_mm = 0;  ///< lowest printed height over the supported nodes
  double highest_supported_fitted_mm = 0;  ///< highest S over the supported nodes
  double printed_low_mm = 0;               ///< lowest printed height (any node)
  double printed_high_mm = 0;              ///< highest printed height (any node)
  double fitted_low_mm = 0;                ///< lowest S (any node)
  double fitted_high_mm = 0;               ///< highest S (any node)
};

/// Figures of any printed height function (the rule above, or another one for comparison) against
/// the fitted `surface` and `support`.
/// \throws InvalidInput for a resolution that is not positive or gives more than 4e6 nodes
[[nodiscard]] PrintedPadFigures printed_pad_figures(const std::function<double(double, double)>& printed,
                                                    const BezierPatch& surface, const PadSupport& support,
                                                    double resolution_mm);

}  // namespace tipforge
