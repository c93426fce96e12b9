#pragma once
// Private to the plan module: the τ nearest-neighbour index and γ (eq. 3) against a PlanTip.

#include "tipforge/plan/plan_tip.hpp"
#include "tipforge/plan/planner.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace tipforge {

/// Exact 3-D nearest-neighbour search over a tip's τ grid (a height field on a regular x-y grid).
/// Each row's nodes are grouped in runs of `block` with their height range; a query visits the
/// rows outward from the x-y nearest node and in each row the runs outward from it, skipping a run
/// whose lower bound (x-y distance to the run, z distance to its height range) exceeds the best
/// so far and stopping where the x-y distance alone does. Ties go to the lowest node index, as KdTree.
///
/// For γ's early stop it also keeps, around every node, the height range of the square windows of
/// half-sizes window_half[l] nodes (docs/design-notes.md, "γ's floor"): the nearest node lies
/// within |p − u| of p (u the node under p), so within the window that reach asks for, and its
/// height within that window's range; the z gap of p to that range bounds |p_z − z| from below.
struct TipSurfaceIndex {
  static constexpr int block = 4;  ///< run length, nodes

  int nx = 0;                      ///< nodes along x
  int ny = 0;                      ///< nodes along y
  double x0 = 0;                   ///< x of node column 0, mm
  double y0 = 0;                   ///< y of node row 0, mm
  double dx = 1;                   ///< node spacing along x, mm
  double dy = 1;                   ///< node spacing along y, mm
  std::vector<double> xs;          ///< x of each column
  std::vector<double> ys;          ///< y of each row
  std::vector<double> z;           ///< height of node (i, j) at j·nx + i
  int runs_x = 0;                  ///< runs per row
  std::vector<double> run_min;     ///< lowest height per run, index j·runs_x + run
  std::vector<double> run_max;     ///< highest height per run
  bool flat = false;               ///< all heights equal
  double flat_z = 0;               ///< that height
  double min_z = 0;                ///< lowest height, mm (PlanTip::min_height, kept: the search asks per candidate)
  double max_z = 0;                ///< highest height, mm
  std::vector<int> window_half;    ///< half-sizes of the windows, nodes (ascending; each ≤ twice the last + 1)
  std::vector<double> window_min;  ///< lowest height of window l around node k at l·(nx·ny) + k
  std::vector<double> window_max;  ///< highest height of window l around node k

  /// Builds the index over a tip's grid.
  explicit TipSurfaceIndex(const PlanTip& tip);

  /// Height of the τ node nearest to p in 3-D (ties: lowest index), mm.
  [[nodiscard]] double nearest_z(double px, double py, double pz) const;
  /// Height of the node nearest to (px, py) in x-y, mm (a cheap proxy).
  [[nodiscard]] double z_under(double px, double py) const;
  /// Index of that node.
  [[nodiscard]] std::size_t nearest_index(double px, double py, double pz) const;
  /// Index of the node nearest to (px, py) in x-y (z_under's node).
  [[nodiscard]] std::size_t under_index(double px, double py) const;
  /// A lower bound of |p_z − z[nearest_index(p)]|, mm, from node `under` = under_index(px, py):
  /// never above it (as computed: the floor's square is at most the computed term), cheap (no search).
  [[nodiscard]] double gap_floor(double px, double py, double pz, std::size_t under) const;
  /// The same with u given as its column i and row j.
  [[nodiscard]] double gap_floor(double px, double py, double pz, int i, int j) const;

 private:
  void build_windows();
};

namespace plan_detail {

/// std::clamp(static_cast<int>(std::lround(v)), 0, n − 1), the grid node nearest to grid
/// coordinate v (halves away from zero), without lround's library call where |v| < 2³⁰: the
/// truncation is exact there and so is v minus it (a double's fraction is representable).
[[nodiscard]] inline int nearest_node(double v, int n) {
  long i = 0;
  if (std::abs(v) < 1073741824.0) {
    i = static_cast<long>(v);
    const double fraction = v - static_cast<double>(i);
    i += fraction >= 0.5 ? 1 : fraction <= -0.5 ? -1 : 0;
  } else {
    i = std::lround(v);
  }
  return std::clamp(static_cast<int>(i), 0, n - 1);
}

/// γ(τ, C) of eq. 3 / eq. 9 with τ the tip's grid and C an area in F (mm²), and whether it is exact.
struct BoundedGamma {
  double value = 0;   ///< γ, or a lower bound of it when !exact
  bool exact = true;  ///< false when the sum exceeded the limit and the loop stopped early
};

/// The pad offset δ of a tip on a contact area (mm along Z^F), see PadPlacement: with r_p =
/// p_z − S(x_p, y_p), min(min r + press_mm, mean r) or 0, the minimum over every point (any part
/// of the pad may touch first), the mean over the points on the tip's support (over all when none
/// is on it: see placed_residuals). The pad then sits at z ≤ S(x, y) + δ in
/// the contact frame. δ lies in pad_offset_bounds(tip). 0 for an empty area.
[[nodiscard]] double pad_offset(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, PadPlacement placement,
                                double press_mm);

/// The residuals r_p = p_z − δ − S(x_p, y_p) of a tip placed at pad offset δ on an area.
struct PlacedResiduals {
  /// Area points on the tip's support (PlanTip::on_support): the residuals are taken over these,
  /// where the tip's members were fitted (so they compare with the training residuals); over all
  /// points when none is on it.
  std::size_t supported_points = 0;
  double rms_mm = 0;        ///< RMS of r_p, mm
  double max_mm = 0;        ///< max |r_p|, mm
  double shape_rms_mm = 0;  ///< RMS of r_p − mean(r): as at the least-squares offset, mm
};

/// placed_residuals over `area` (points in F, mm) with the tip at offset δ = `offset` (mm).
/// All zero for an empty area.
[[nodiscard]] PlacedResiduals placed_residuals(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area,
                                               double offset);

/// The range of δ: within the contact cuboid's half depth ±h/2 (the pad stays within h/2 of the
/// contact along Z^F, so c_i stays inside the cuboid its area was taken from), and within the
/// values any area can give (points at |p_z| ≤ h/2): [max(−h/2, −h/2 − max S), min(h/2, h/2 − min S)], mm.
[[nodiscard]] std::pair<double, double> pad_offset_bounds(const PlanTip& tip);

/// The order of gamma_bounded's sum when it has a limit (without one, always by index).
enum class GammaOrder {
  farthest_first,  ///< the points farthest from the node under them first: stops soonest
  index,           ///< by index: an exact result equals the unlimited γ to the bit
};

/// γ(τ(tip), area): mean over the smaller set of the squared z difference to the 3-D nearest point
/// of the other set (equal sizes: over τ, the first argument). Stops early, returning a lower bound
/// with exact = false, once the running mean is certain to exceed `limit` (pass +∞ for no limit).
/// With an `offset` δ the pad surface is S + δ (τ moved by δ along Z^F, see pad_offset()).
/// \pre area not empty
[[nodiscard]] BoundedGamma gamma_bounded(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double limit,
                                         double offset = 0.0, GammaOrder sum_order = GammaOrder::farthest_first);

/// γ(τ1 + δ1, area1) + γ(τ2 + δ2, area2) of eq. 12 (mm²), or +∞ once the sum provably exceeds
/// `limit`: to the bit what gamma_bounded on tip 1 against `limit` and then on tip 2 against
/// limit − γ1 give (+∞ when either is not exact), but searching the terms of both γ largest first
/// (by each point's z gap to the node under it), so that a pair ruled out by either stops after
/// few nearest-node searches. \pre both areas not empty
[[nodiscard]] double pair_gamma_bounded(const PlanTip& tip1, const std::vector<Eigen::Vector3d>& area1, double offset1,
                                        const PlanTip& tip2, const std::vector<Eigen::Vector3d>& area2, double offset2,
                                        double limit, GammaOrder sum_order = GammaOrder::farthest_first);

/// γ(τ(tip) + δ, area) without a limit, mm². \pre area not empty
[[nodiscard]] double gamma(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double offset = 0.0);

}  // namespace plan_detail
}  // namespace tipforge
