#pragma once
/// \file
/// Residual maps (docs/architecture.md, "Residual map"): how far each point of a contact area is from a
/// fingertip surface along Z^F. Positive residual = the object is above the pad surface (a gap the
/// soft material must bridge), negative = the pad would press into the object.

#include "tipforge/fit/bezier_patch.hpp"

#include <Eigen/Core>

#include <vector>

namespace tipforge {

/// Per-point z residuals of one contact area against one surface, with summary statistics, mm.
struct ResidualStats {
  std::vector<double> residuals_mm;  ///< r_p = p_z − S(x_p, y_p), same order as the area's points
  double rms_mm = 0;                 ///< sqrt(mean r_p²)
  double mean_abs_mm = 0;            ///< mean |r_p|
  double max_abs_mm = 0;             ///< max |r_p|
};

/// Residuals r_p = p_z − S(x_p, y_p) of `area` (points in frame F, mm) against `surface`, with S
/// from BezierPatch::height_at.
/// \throws InvalidInput when `area` is empty or holds a non-finite coordinate
[[nodiscard]] ResidualStats surface_residuals(const BezierPatch& surface, const std::vector<Eigen::Vector3d>& area);

/// Residuals against the flat tip S ≡ 0 (the paper's baseline): r_p = p_z.
/// \throws InvalidInput when `area` is empty or holds a non-finite coordinate
[[nodiscard]] ResidualStats flat_residuals(const std::vector<Eigen::Vector3d>& area);

}  // namespace tipforge
