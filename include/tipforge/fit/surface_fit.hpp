#pragma once
/// \file
/// Fingertip surface optimisation for a contact primitive (paper §IV, eq. 8–10): the bicubic
/// Bézier surface whose discretisation τ(ρ) minimises Σ_{C_i ∈ Q} γ(τ(ρ), C_i), solved with NLopt's
/// SLSQP and analytic gradients. All points are in the fingertip frame F, mm.
///
/// The difference γ(A, B) (eq. 3, docs/architecture.md, "Difference") is the mean over the smaller set of the squared z
/// difference to its 3-D nearest neighbour in the other set. In γ(τ, C) the surface samples τ are
/// the first argument, so with equal sizes the mean runs over τ. At the default resolution τ has
/// about 4,900 samples on a 15 × 20 mm pad, so usually the mean runs over the area's points.
///
/// Smoothness (beyond the paper). A contact area often covers only part of the pad (a corner area
/// is a blob around the contact, an edge area a band, and points with |z| > h/2 are outside the
/// contact cuboid), and eq. 10 alone leaves the surface over the uncovered rest unconstrained: the
/// bicubic's polynomial extrapolation of the covered part can reach control heights of hundreds of
/// mm. The fit therefore minimises the regularised objective
///     F(ρ) = Σ_i γ(τ(ρ), C_i) + λ·E(ρ),   E(ρ) = ∫∫_pad (S_xx² + 2 S_xy² + S_yy²) dx dy,
/// the thin-plate bending energy of the height field S (thin_plate_energy_matrix(): an exact
/// quadratic form E = zᵀKz in the 16 control heights). E is invariant to planes, so tilt and offset
/// are never penalised, and over an uncovered region the minimiser extends the covered surface with
/// the least bending. The weight is λ = FitOptions::smoothness_weight · N · w·l (mm², N members):
/// each member's γ is a mean of squared z differences, so the data term of N members over a pad of
/// area A behaves like (N/A)∫∫(S − z)² dx dy, and λ/(N/A) = smoothness_weight · A² makes the relative
/// strength independent of the pad size, the number of members and the height scale. A surface
/// feature of wavelength L (mm) covered by data is scaled by about 1 / (1 + smoothness_weight · A² (2π/L)⁴):
/// with the default 1e-5 on the 15 × 20 mm pad a cradle across the pad (L ≈ 30 mm) loses 0.2 % of its
/// relief, L = 15 mm 2.7 %, L = 7.5 mm 31 %, whereas over an uncovered region E alone decides. On the
/// bundled Baxter example (corner, edge and curved primitives) the default keeps every control height
/// within 2.6 h of the pad (h = 10 mm; 304 mm without it) and each member still fits its own tip
/// best. Because γ matches by 3-D nearest neighbours, eq. 10 alone also rewards steep walls through
/// the data (small z differences to the nearest sample, large height residuals); the smoothness term
/// limits that too. Paper mode, with its extra x-y freedom, exploits this more: on the example it
/// needs smoothness_weight ≥ 3e-5 for every member to fit its own tip best. The residual maps' z
/// RMS is not what eq. 10 measures (γ discounts steep regions): on the example (`tipforge design`)
/// the own-member RMS rises with the default, tips I/II/III 0.58/1.21/0.75 → 0.73/1.62/0.83 mm. For
/// tip I that is mostly the price of a sane extension (the wild surface fitted the covered data more
/// closely); for II and III it is SLSQP, which accepted no round from the unregularised starts and
/// now lowers eq. 10 (II 2.06 → 1.36, III 0.94 → 0.72 mm²) at the expense of z RMS.
/// In paper mode E is applied to the z coordinates with the same matrix K, an approximation that
/// ignores the x-y displacement of the control points (bounded by the constraints below; exact
/// when they sit on the uniform grid).
///
/// How the solve works (decisions the paper leaves open):
/// - Start: the linear least-squares height field minimising Σ_i (1/|C_i|) Σ_p (S(x_p, y_p) − z_p)²
///   + λ·E (the point-wise counterpart of F) plus a tiny extra multiple of E (weight
///   FitOptions::start_regularisation relative to the data term's trace), which keeps the 16×16
///   system regular even with smoothness_weight = 0 when the points leave parts of the pad
///   uncovered; E's null space (planes) is fixed by any three non-collinear points.
/// - Outer loop: match every member to τ(ρ) by 3-D nearest neighbours exactly as γ does (k-d tree),
///   which also gives the exact objective (eq. 10). Inner solve: SLSQP on a smooth model of eq. 10
///   with those matches fixed (matched_objective()) plus λ·E; then re-match. Every round is judged
///   on the exact regularised F = eq. 10 + λ·E (the quantity minimised): the outer loop stops when
///   a round lowers F by less than FitOptions::outer_relative_tolerance (relative), does not lower
///   it, or after FitOptions::max_outer_rounds. In paper mode a round that does not improve halves
///   the x-y trust region (FitOptions::paper_step_mm) and is retried instead. The best surface by
///   the exact F is returned, so F is never worse than at the start. FitResult reports
///   eq. 10's data term (`objective`) and the smoothness energy separately; with smoothness on, the
///   data term alone may end slightly above its value at the start.
/// - Inner model: a data point d matched to the sample at fixed parameters (u, v) contributes the z
///   component of d's offset from its foot on the sample's tangent plane,
///   e = ((d − ω)·N) N_z / |N|², N = ω_u × ω_v. This is what γ's z difference tends to as the
///   resolution → 0 (the 3-D nearest surface point of d is its foot on the surface), without γ's
///   discretisation error (a point beside its sample no longer pays slope × offset). It is smooth in
///   ρ and depends on the sample's position ω(u, v), which is linear in ρ, so in paper mode the x, y
///   coordinates get a gradient (the plain z difference at fixed (u, v) depends on the z coordinates
///   only). The model is only trusted near the surface its matches were made on: paper mode bounds
///   the x-y moves of one inner solve, and every round is accepted or rejected by the exact F.

#include "tipforge/fit/bezier_patch.hpp"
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
  /// Weight of the thin-plate smoothness term (dimensionless, ≥ 0; beyond the paper, see the file
  /// comment): F = eq. 10 + λ·E with λ = smoothness_weight · (number of members) · w·l mm². 0 turns
  /// it off (the paper's objective).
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
  /// fraction of w·l (its value on the uniform grid), which makes (u, v) ↦ (x, y) injective.
  double jacobian_margin_fraction = 0.01;
  /// Paper mode: trust region of one inner solve — no control point's x or y moves more than this
  /// (mm) from where the matches were made. Halved after a round that does not lower F; the
  /// loop stops when it would fall below resolution_mm / 2.
  double paper_step_mm = 0.5;
  /// Paper mode: also pin x of the u = 0, 1 control rows and y of the v = 0, 1 rows to the pad's
  /// edges (straight boundary, x-y image = the whole pad). Off by default: eq. 8 as printed fixes
  /// only the four corners.
  bool paper_fix_edges = false;
};

/// One correspondence of an outer round: a member's data point and the τ sample matched with it.
struct MatchedPair {
  std::size_t sample = 0;                                ///< index into PrimitiveMatches::sample_parameters
  std::size_t member = 0;                                ///< index of the member contact area
  Eigen::Vector3d data_point = Eigen::Vector3d::Zero();  ///< the area's point, frame F, mm
  double weight = 0;                                     ///< 1 / size of the smaller set of γ
};

/// The nearest-neighbour correspondences of γ for every member, with the exact objective.
struct PrimitiveMatches {
  std::vector<Eigen::Vector2d> sample_parameters;  ///< (u, v) of every τ sample
  std::vector<MatchedPair> pairs;                  ///< sorted by sample
  std::vector<double> member_objectives;           ///< γ(τ(ρ), C_i) of each member, mm²
  double objective = 0;                            ///< eq. 10: Σ_i γ(τ(ρ), C_i), mm²
};

/// Matches every member to τ(surface) at `resolution_mm` as γ does (3-D nearest neighbours from a
/// k-d tree, the smaller set's points each matched once) and evaluates eq. 10 exactly.
/// \throws InvalidInput for an empty member, non-finite points or a bad resolution
[[nodiscard]] PrimitiveMatches match_primitive(const BezierPatch& surface, const std::vector<AreaPoints>& members,
                                               double resolution_mm);

/// γ(τ(surface), area) of eq. 9, mm².
/// \throws InvalidInput for an empty area, non-finite points or a bad resolution
[[nodiscard]] double surface_difference(const BezierPatch& surface, const AreaPoints& area, double resolution_mm);

/// Eq. 10's objective Σ_i γ(τ(surface), C_i), mm².
/// \throws InvalidInput for an empty member, non-finite points or a bad resolution
[[nodiscard]] double primitive_objective(const BezierPatch& surface, const std::vector<AreaPoints>& members,
                                         double resolution_mm);

/// Number of free coordinates: 16 (height_field: z of ρ_ij at index i·4 + j) or 48 (paper:
/// coordinate c ∈ {x, y, z} of ρ_ij at index (i·4 + j)·3 + c).
[[nodiscard]] int free_coordinate_count(SurfaceParameterisation parameterisation);
/// The free coordinates of `surface` in the order of free_coordinate_count().
[[nodiscard]] Eigen::VectorXd free_coordinates(const BezierPatch& surface, SurfaceParameterisation parameterisation);
/// `base` with its free coordinates replaced by `coordinates` (height_field keeps base's x, y).
/// \pre coordinates.size() == free_coordinate_count(parameterisation)
/// \throws InvalidInput on a size mismatch or a non-finite coordinate
[[nodiscard]] BezierPatch with_free_coordinates(const BezierPatch& base, SurfaceParameterisation parameterisation,
                                                const Eigen::VectorXd& coordinates);

/// λ of the regularised objective F = eq. 10 + λ·E: smoothness_weight · member_count · w·l, mm².
/// \throws InvalidInput when smoothness_weight is negative or not finite or the pad size is bad
[[nodiscard]] double smoothness_lambda(const PadSize& pad, std::size_t member_count, double smoothness_weight);

/// Thin-plate bending energy E of `surface` as the fit uses it: zᵀKz of the control heights with
/// K = thin_plate_energy_matrix(surface.pad()) (exact for a height field, the z-only approximation
/// in paper mode), dimensionless. When `gradient` is not null it receives ∂E/∂(free coordinates),
/// per mm (in paper mode the x, y entries are 0).
[[nodiscard]] double smoothness_energy(const BezierPatch& surface, SurfaceParameterisation parameterisation,
                                       Eigen::VectorXd* gradient = nullptr);

/// The smooth inner objective with fixed matches (see the file comment): Σ_pairs weight · e², with
/// e = ((d − ω)·N) N_z / |N|² the z difference between the data point d and its foot on the tangent
/// plane of the matched sample ω(u, v), N = ω_u × ω_v, mm². When `gradient` is not null it receives
/// the analytic derivative with respect to the free coordinates, mm² per mm.
/// \pre every pair's sample indexes matches.sample_parameters
[[nodiscard]] double matched_objective(const BezierPatch& surface, const PrimitiveMatches& matches,
                                       SurfaceParameterisation parameterisation, Eigen::VectorXd* gradient = nullptr);

/// The least-squares height-field start of the fit, including the smoothness term λ·E (see the file
/// comment).
/// \throws InvalidInput for the same bad inputs as fit_primitive_surface()
[[nodiscard]] BezierPatch least_squares_height_field(const std::vector<AreaPoints>& members, const PadSize& pad,
                                                     const FitOptions& options = {});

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
