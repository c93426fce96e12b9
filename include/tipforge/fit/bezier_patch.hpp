#pragma once
/// \file
/// Bicubic Bézier patch of a fingertip pad surface (paper §IV-A, eq. 6–7) and its discretisation
/// τ(ρ) used by the surface difference γ (eq. 9–10). Everything is in the fingertip frame F, mm:
/// the pad occupies x ∈ [-w/2, w/2], y ∈ [-l/2, l/2] and z points out of the pad toward the object.
///
/// Control point ρ_ij (i, j ∈ {0 … 3}) is indexed with i along the parameter u and the pad's X^F
/// and j along v and Y^F, so on the uniform grid x_i = -w/2 + i·w/3 and y_j = -l/2 + j·l/3. (The
/// paper prints eq. 8 with the first index along y; that is only a relabelling i ↔ j.)

#include "tipforge/core/pad_size.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace tipforge {

/// A point of a patch with its first parametric derivatives, frame F, mm.
struct PatchPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< ω(u, v)
  Eigen::Vector3d du = Eigen::Vector3d::Zero();        ///< ∂ω/∂u, mm per unit u
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();        ///< ∂ω/∂v, mm per unit v
};

/// Cubic Bernstein polynomials B_i³(t), i = 0 … 3 (eq. 7), and their derivatives.
struct CubicBernstein {
  std::array<double, 4> value{};       ///< B_i(t)
  std::array<double, 4> derivative{};  ///< dB_i/dt
  /// Evaluates at parameter t (any real t; the patch uses t ∈ [0, 1]).
  explicit CubicBernstein(double t);
};

/// Bicubic Bézier patch ω(u, v) = Σ_ij B_i(u) B_j(v) ρ_ij over (u, v) ∈ [0, 1]² (eq. 6), 16 control
/// points in frame F (mm). Immutable value type.
///
/// A patch whose control points have the x, y of the uniform pad grid is a height field with
/// x = -w/2 + u·w, y = -l/2 + v·l (linear precision of the Bernstein basis), so S(x, y) is
/// evaluated directly. Otherwise (the paper parameterisation, all 48 coordinates free) height_at()
/// inverts (u, v) ↦ (x, y) by Newton's method; the fit keeps that map injective (monotone control
/// rows and a positive Jacobian, see surface_fit.hpp).
class BezierPatch {
 public:
  /// Control points in row-major order: index i·4 + j holds ρ_ij.
  using ControlPoints = std::array<Eigen::Vector3d, 16>;

  /// The flat patch S ≡ 0 on the uniform grid of `pad` (the paper's flat-tip baseline).
  /// \throws InvalidInput when the pad size is not finite and positive
  explicit BezierPatch(const PadSize& pad);
  /// A patch with the given control points (any x, y: paper parameterisation).
  /// \throws InvalidInput when the pad size is not finite and positive or a coordinate is not finite
  BezierPatch(const PadSize& pad, const ControlPoints& control_points);
  /// Height-field patch: control points on the uniform grid, ρ_ij = (x_i, y_j, heights(i, j)).
  /// \throws InvalidInput when the pad size is not finite and positive or a height is not finite
  [[nodiscard]] static BezierPatch from_heights(const PadSize& pad, const Eigen::Matrix4d& heights);
  /// x, y of the uniform grid point (i, j): (-w/2 + i·w/3, -l/2 + j·l/3), exactly ±w/2, ±l/2 at the ends.
  /// \pre 0 ≤ i, j ≤ 3
  [[nodiscard]] static Eigen::Vector2d grid_xy(const PadSize& pad, int i, int j);

  /// The pad the patch is defined over.
  [[nodiscard]] const PadSize& pad() const { return pad_; }
  /// All 16 control points, index i·4 + j.
  [[nodiscard]] const ControlPoints& control_points() const { return control_; }
  /// Control point ρ_ij. \pre 0 ≤ i, j ≤ 3
  [[nodiscard]] const Eigen::Vector3d& control_point(int i, int j) const { return control_[i * 4 + j]; }
  /// The 16 control heights z_ij as a matrix (row i, column j).
  [[nodiscard]] Eigen::Matrix4d heights() const;
  /// True when every control point lies (within 1e-12 mm) on the uniform pad grid in x and y,
  /// so that the patch is a height field with x linear in u and y linear in v.
  [[nodiscard]] bool has_uniform_xy() const { return uniform_xy_; }

  /// ω(u, v), mm.
  [[nodiscard]] Eigen::Vector3d position(double u, double v) const;
  /// ω(u, v) with ∂ω/∂u and ∂ω/∂v.
  [[nodiscard]] PatchPoint evaluate(double u, double v) const;
  /// Jacobian determinant of (u, v) ↦ (x, y) at (u, v), mm²: ∂x/∂u·∂y/∂v − ∂x/∂v·∂y/∂u.
  [[nodiscard]] double xy_jacobian(double u, double v) const;
  /// Bernstein coefficients D_pq (p, q = 0 … 5, index p·6 + q) of the xy Jacobian determinant, a
  /// polynomial of degree (5, 5): det(u, v) = Σ D_pq B_p⁵(u) B_q⁵(v). All D_pq > 0 is sufficient for
  /// a positive Jacobian over [0, 1]², mm².
  [[nodiscard]] std::array<double, 36> jacobian_bernstein_coefficients() const;

  /// Parameters (u, v) ∈ [0, 1]² whose surface point lies above (x, y). Direct for a uniform-xy
  /// patch; otherwise projected Newton on (u, v). Outside the patch's x-y image the parameters are
  /// clamped to [0, 1]² (the point of the image's boundary the projected iteration reaches).
  [[nodiscard]] Eigen::Vector2d parameters_at(double x, double y) const;
  /// Height S(x, y) of the surface above (x, y) in frame F, mm: ω_z at parameters_at(x, y).
  /// Outside the pad (or the x-y image of a paper-mode patch) the surface is extended by its
  /// boundary heights.
  [[nodiscard]] double height_at(double x, double y) const;

 private:
  PadSize pad_;
  ControlPoints control_;
  bool uniform_xy_ = true;
};

/// Matrix of the thin-plate bending energy of a height-field patch over `pad` (beyond the paper; the
/// smoothness term of the fit, see surface_fit.hpp): with control points on the uniform pad grid and
/// heights z (index i·4 + j),
///   E(z) = ∫∫_pad (S_xx² + 2 S_xy² + S_yy²) dx dy = zᵀ K z,
/// where S_xx = S''_uu / w², S_xy = S''_uv / (w·l), S_yy = S''_vv / l². K is computed by 4 × 4-point
/// Gauss–Legendre quadrature over (u, v) ∈ [0, 1]², exact because every integrand is a polynomial of
/// degree ≤ 6 in u and in v. K is symmetric positive semi-definite; its null space is the planes
/// z = a + b·x + c·y. Entries in mm⁻², so E (mm² height² · mm⁻⁴ curvature · mm² area) is dimensionless.
/// \throws InvalidInput when the pad size is not finite and positive
[[nodiscard]] Eigen::Matrix<double, 16, 16> thin_plate_energy_matrix(const PadSize& pad);

/// Thin-plate bending energy zᵀ K z of `patch`'s control heights with K = thin_plate_energy_matrix(patch.pad()),
/// dimensionless. Exact for a uniform-xy patch (a height field); for a paper-mode patch whose control
/// x, y have moved it is the energy of the height field with the same heights on the uniform grid, an
/// approximation of the true surface's bending (the fit uses it as such, see surface_fit.hpp).
[[nodiscard]] double thin_plate_energy(const BezierPatch& patch);

/// The discretised surface τ(ρ): patch points on a uniform (u, v) grid, u_k = k/n_u, v_m = m/n_v
/// with n_u = ⌈w / resolution⌉ and n_v = ⌈l / resolution⌉, so neighbouring samples are at most
/// `resolution` apart on a uniform-xy patch. Sample index = m·(n_u + 1) + k.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;      ///< ω(u_k, v_m), frame F, mm
  std::vector<Eigen::Vector2d> parameters;  ///< (u_k, v_m) of each point
  int count_u = 0;                          ///< n_u + 1 samples along u
  int count_v = 0;                          ///< n_v + 1 samples along v
};

/// Samples τ(ρ) of `patch` at `resolution_mm` (paper eq. 9: "τ(ρ) … is discretized for the
/// calculation of γ").
/// \throws InvalidInput when resolution_mm is not finite and positive or would give more than
///         4·10⁶ samples
[[nodiscard]] SurfaceSamples discretise_surface(const BezierPatch& patch, double resolution_mm);

}  // namespace tipforge
