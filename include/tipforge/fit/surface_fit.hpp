#pragma once
/// \file
/// Fingertip surface optimisation for a contact primitive (paper §IV, eq. 8–10): the bicubic
/// Bézier surface whose discretisation τ(ρ) minimises Σ_{C_i ∈ Q} γ(τ(ρ), C_i), solved with NLopt's
/// SLSQP and analytic gradients. All points are in the fingertip frame F, mm.
///
/// Beyond the paper the fit adds a thin-plate smoothness term, F = eq. 10 + λ·E (FitOptions::
/// smoothness_weight), so that the surface over the pad's uncovered parts extends the covered part
/// with the least bending; it starts from a linear least-squares height field and alternates
/// nearest-neighbour matching (exactly as γ) with SLSQP on a smooth model of eq. 10. The reasons,
/// the inner model and the figures measured on the bundled example are in docs/design-notes.md,
/// "Surface fit".

#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/fit/pad_support.hpp"
#include "tipforge/fit/residual.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace tipforge {

/// Points of one contact area C_i^F in the fingertip frame F, mm (x ∈ [-w/2, w/2], y ∈ [-l/2, l/2]).
using AreaPoints = std::vector<Eigen::Vector3d>;

/// Which control coordinates the fit may change.
enum class SurfaceParameterisation {
  /// Control points on the fixed uniform x-y grid, only the 16 heights free: S(x, y) is a height
  /// field by construction (the default, docs/architecture.md, "Bézier surface").
  height_field,
  /// All 48 coordinates free (the paper): eq. 8 as equality constraints (x, y of the four corner
  /// control points at the pad corners) and monotone control rows plus a positive xy Jacobian as
  /// inequality constraints, so the surface stays a height field over the pad.
  paper,
};

/// "height_field" or "paper".
[[nodiscard]] const char* to_string(SurfaceParameterisation parameterisation);

/// Options of fit_primitive_surface().
struct FitOptions {
  /// Free coordinates; height_field by default.
  SurfaceParameterisation parameterisation = SurfaceParameterisation::height_field;
  /// Spacing of the discretised surface τ(ρ), mm (at most this far apart on a uniform-xy patch).
  double resolution_mm = 0.25;
  /// NLopt relative tolerance on the inner objective (ftol_rel) of one inner solve.
  double inner_relative_tolerance = 1e-8;
  /// Most objective evaluations of one inner SLSQP solve.
  int max_inner_evaluations = 40;
  /// Most outer rounds (re-matching followed by an inner solve).
  int max_outer_rounds = 10;
  /// The outer loop stops once a round lowers F = eq. 10 + λ·E by less than this fraction of its value.
  double outer_relative_tolerance = 1e-4;
  /// Weight of the thin-plate smoothness term (dimensionless, ≥ 0; beyond the paper, see
  /// docs/design-notes.md, "Surface fit"): F = eq. 10 + λ·E with
  /// λ = smoothness_weight · (number of members) · w·l mm². 0 turns it off (the paper's objective).
  double smoothness_weight = 1e-5;
  /// Extra weight of the bending energy in the least-squares start only, relative to the data
  /// term's trace: keeps the start's 16×16 system regular also with smoothness_weight = 0.
  double start_regularisation = 1e-6;
  /// A member contact area with fewer points than this is an input error (3: a plane).
  int min_member_points = 3;
  /// Paper mode: least spacing of neighbouring control points, x_{i+1,j} − x_ij ≥ margin and
  /// y_{i,j+1} − y_ij ≥ margin, mm.
  double monotone_margin_mm = 0.25;
  /// Paper mode: every Bernstein coefficient of the xy Jacobian determinant must be at least this
  /// fraction of w·l (its value on the uniform grid), in (0, 1). Any positive value makes
  /// (u, v) ↦ (x, y) injective; the default also bounds how much the map may compress the pad
  /// locally (by 1/0.75), because the smoothness term bends z over (u, v) and does not see a
  /// compressed map: without the bound eq. 10's 3-D nearest-neighbour γ is lowered by steep walls
  /// placed beside the data, whose z residuals stay large (docs/design-notes.md, "Paper
  /// parameterisation"; 0.01 until December 2026).
  double jacobian_margin_fraction = 0.75;
  /// Paper mode: trust region of one inner solve — no control point's x or y moves more than this
  /// (mm) from where the matches were made. Halved after a round that does not lower F; the
  /// loop stops when it would fall below resolution_mm / 2.
  double paper_step_mm = 0.5;
  /// The primitive's support on the pad (fit/pad_support.hpp), computed at resolution_mm (its own
  /// resolution_mm is not used): coverage radius and dilation.
  SupportOptions support;
  /// Match only the τ samples on the support in eq. 10 (beyond the paper, issue 13): the surface
  /// over pad regions no member touched then offers no nearest neighbours to the data, so it cannot
  /// lower γ with steep walls there; the smoothness term alone shapes it. false: the whole τ (the
  /// paper's eq. 10).
  bool fit_on_support = true;
  /// Paper mode: also pin x of the u = 0, 1 control rows and y of the v = 0, 1 rows to the pad's
  /// edges (straight boundary, x-y image = the whole pad). Off by default: eq. 8 as printed fixes
  /// only the four corners.
  bool paper_fix_edges = false;
};

/// γ(τ(surface), area) of eq. 9, mm².
/// \throws InvalidInput for an empty area, non-finite points or a bad resolution
[[nodiscard]] double surface_difference(const BezierPatch& surface, const AreaPoints& area, double resolution_mm);

/// Eq. 10's objective Σ_i γ(τ(surface), C_i), mm².
/// \throws InvalidInput for an empty member, non-finite points or a bad resolution
[[nodiscard]] double primitive_objective(const BezierPatch& surface, const std::vector<AreaPoints>& members,
                                         double resolution_mm);

/// The paper's baseline, a flat tip S ≡ 0, against every member.
struct FlatTipEvaluation {
  double objective = 0;                   ///< eq. 10 for the flat tip, mm²
  std::vector<double> member_objectives;  ///< γ(τ_flat, C_i), mm²
  std::vector<ResidualStats> residuals;   ///< per member, r_p = p_z
};

/// Evaluates the flat tip S ≡ 0 (paper baseline) on a primitive at options.resolution_mm.
/// \throws InvalidInput for the same bad inputs as fit_primitive_surface()
[[nodiscard]] FlatTipEvaluation evaluate_flat_tip(const std::vector<AreaPoints>& members, const PadSize& pad,
                                                  const FitOptions& options = {});

/// Result of fit_primitive_surface(). A fit that stops early is still a result (see stop_reason).
struct FitResult {
  BezierPatch surface{PadSize{}};  ///< the best surface found by F (never worse than the start)
  SurfaceParameterisation parameterisation = SurfaceParameterisation::height_field;  ///< as requested
  double objective_start = 0;             ///< eq. 10 (data term) at the least-squares start, mm²
  double objective = 0;                   ///< eq. 10 (data term) at `surface`, mm²
  double smoothness_lambda_mm2 = 0;       ///< λ of F = eq. 10 + λ·E, mm² (0 with smoothness_weight = 0)
  double smoothness_energy_start = 0;     ///< E at the start, dimensionless
  double smoothness_energy = 0;           ///< E at `surface`, dimensionless
  double total_objective_start = 0;       ///< F = objective_start + λ·smoothness_energy_start, mm²
  double total_objective = 0;             ///< F = objective + λ·smoothness_energy, mm² (≤ total_objective_start)
  std::vector<double> member_objectives;  ///< γ(τ(ρ*), C_i) of each member, mm²
  std::vector<ResidualStats> residuals;   ///< per member: r_p = p_z − S(x_p, y_p)
  FlatTipEvaluation flat;                 ///< the flat-tip baseline on the same members
  PadSupport support{PadSize{}, 0.25, 0, 0};  ///< the members' support (FitOptions::support), always computed
  std::string
      nlopt_status;  ///< NLopt's result of the last inner solve, e.g. "MAXEVAL_REACHED"; empty when no round ran
  std::vector<std::string> round_statuses;  ///< NLopt's result of every inner solve
  int inner_evaluations = 0;                ///< objective evaluations over all inner solves
  int outer_rounds = 0;                     ///< inner solves run
  std::string stop_reason;                  ///< why the outer loop stopped, one sentence
  bool improved = false;                    ///< total_objective < total_objective_start
  double max_constraint_violation_mm = 0;   ///< paper mode: largest violation of eq. 8 / monotone rows at `surface`
  double min_jacobian_coefficient_mm2 = 0;  ///< smallest Bernstein coefficient of the xy Jacobian at `surface`
};

/// Fits the fingertip surface of one contact primitive (eq. 10) and evaluates the flat baseline.
/// \param members the primitive's contact areas C_i^F, frame F, mm, inside the pad's footprint
/// \throws InvalidInput when there is no member, a member has fewer than options.min_member_points
///         points, all members hold fewer than 16 points together, a point is non-finite or outside
///         the pad (beyond 1e-6 mm), or an option / the pad size is out of range; the message names it
/// \throws SolverError when NLopt cannot be set up (out of memory, invalid arguments)
[[nodiscard]] FitResult fit_primitive_surface(const std::vector<AreaPoints>& members, const PadSize& pad,
                                              const FitOptions& options = {});

}  // namespace tipforge
