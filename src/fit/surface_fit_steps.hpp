#pragma once
// Private to the fit module: the steps of fit_primitive_surface() (matching, free coordinates,
// smoothness, the inner model, the least-squares start), declared here so that the fit's
// translation units share them and tests/fit checks them one by one. Tests and benchmarks reach
// this folder through tipforge_add_test(... PRIVATE_HEADERS fit) (docs/contributing.md, "Tests").

#include "tipforge/fit/surface_fit.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace tipforge {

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

/// The smooth inner objective with fixed matches (docs/design-notes.md, "Surface fit", inner
/// model): Σ_pairs weight · e², with e = ((d − ω)·N) N_z / |N|² the z difference between the data
/// point d and its foot on the tangent plane of the matched sample ω(u, v), N = ω_u × ω_v, mm².
/// When `gradient` is not null it receives the analytic derivative with respect to the free
/// coordinates, mm² per mm.
/// \pre every pair's sample indexes matches.sample_parameters
[[nodiscard]] double matched_objective(const BezierPatch& surface, const PrimitiveMatches& matches,
                                       SurfaceParameterisation parameterisation, Eigen::VectorXd* gradient = nullptr);

/// The least-squares height-field start of the fit, including the smoothness term λ·E
/// (docs/design-notes.md, "Surface fit", start).
/// \throws InvalidInput for the same bad inputs as fit_primitive_surface()
[[nodiscard]] BezierPatch least_squares_height_field(const std::vector<AreaPoints>& members, const PadSize& pad,
                                                     const FitOptions& options = {});

}  // namespace tipforge
