#pragma once
// Private helpers of the fit module shared by its translation units.

#include "surface_fit_steps.hpp"
#include "tipforge/fit/surface_fit.hpp"
#include "tipforge/geometry/kd_tree.hpp"

#include <Eigen/StdVector>

#include <memory>
#include <vector>

namespace tipforge::fit_detail {

/// Throws InvalidInput unless every option is in range (the message names the field).
void validate_options(const FitOptions& options);

/// Throws InvalidInput unless the pad is valid, there is at least one member, each member has at
/// least options.min_member_points finite points inside the pad and all members have ≥ 16 points.
void validate_members(const std::vector<AreaPoints>& members, const PadSize& pad, const FitOptions& options);

/// Throws InvalidInput unless there is a member and every member is non-empty with finite points.
void validate_finite_members(const std::vector<AreaPoints>& members);

/// Matches a fixed set of members to τ(ρ) of successive surfaces over one pad; k-d trees of the
/// members that are the larger set of γ (τ matched into them) are built once.
class PrimitiveMatcher {
 public:
  /// \pre members (and `support`, when not null) outlive the matcher and members pass
  ///      validate_finite_members(). With a support only the τ samples on it are matched.
  PrimitiveMatcher(const std::vector<AreaPoints>& members, const PadSize& pad, double resolution_mm,
                   const PadSupport* support = nullptr);
  /// Matches (γ's nearest neighbours) and exact objective of eq. 10 for `surface`.
  [[nodiscard]] PrimitiveMatches match(const BezierPatch& surface) const;

 private:
  /// τ of `surface`, restricted to the support when there is one.
  [[nodiscard]] SurfaceSamples samples(const BezierPatch& surface) const;

  const std::vector<AreaPoints>* members_;
  const PadSupport* support_;
  double resolution_mm_;
  std::size_t sample_count_;
  std::vector<std::unique_ptr<KdTree>> member_trees_;  // null where the area is the smaller set
};

/// The inner model of matched_objective() for fixed matches, with the per-sample Bernstein weights
/// precomputed (one inner solve evaluates it hundreds of times).
class MatchedModel {
 public:
  explicit MatchedModel(const PrimitiveMatches& matches);
  /// Value (mm²) and, when `gradient` is not null, gradient w.r.t. the free coordinates.
  [[nodiscard]] double evaluate(const BezierPatch::ControlPoints& control, SurfaceParameterisation parameterisation,
                                Eigen::VectorXd* gradient) const;

 private:
  // Rows B_i(u) B_j(v), B_i'(u) B_j(v), B_i(u) B_j'(v) (column i·4 + j) of each used sample.
  std::vector<Eigen::Matrix<double, 3, 16, Eigen::RowMajor>,
              Eigen::aligned_allocator<Eigen::Matrix<double, 3, 16, Eigen::RowMajor>>>
      weights_;
  std::vector<std::size_t> pair_sample_;  // used sample of each pair, grouped (pairs of a sample adjacent)
  Eigen::Matrix3Xd data_;                 // data point of each pair
  std::vector<double> weight_;            // weight of each pair
};

/// The smoothness term λ·E = λ·zᵀKz of the regularised objective (surface_fit.hpp), with K computed
/// once.
class SmoothnessTerm {
 public:
  /// K = thin_plate_energy_matrix(pad); `lambda` in mm² (1 gives E itself).
  SmoothnessTerm(const PadSize& pad, double lambda);
  /// λ·E of the control heights and, when `gradient` is not null, its gradient w.r.t. the free
  /// coordinates (x, y entries 0 in paper mode), mm² and mm² per mm.
  [[nodiscard]] double evaluate(const BezierPatch::ControlPoints& control, SurfaceParameterisation parameterisation,
                                Eigen::VectorXd* gradient) const;
  /// λ, mm².
  [[nodiscard]] double lambda() const { return lambda_; }

 private:
  Eigen::Matrix<double, 16, 16> k_;
  double lambda_;
};

/// Paper-mode constraints on the 48 free coordinates (order of free_coordinate_count()):
/// equalities h(x) = 0 — eq. 8, x and y of the four corner control points at the pad corners (and,
/// with FitOptions::paper_fix_edges, x of rows i = 0, 3 and y of columns j = 0, 3 on the pad edges);
/// inequalities c(x) ≤ 0 — monotone rows, margin − (x_{i+1,j} − x_ij) and margin − (y_{i,j+1} − y_ij),
/// then jacobian margin − D_pq(x) for the 36 Bernstein coefficients of the xy Jacobian.
class PaperConstraints {
 public:
  PaperConstraints(const PadSize& pad, const FitOptions& options);
  /// Number of equality constraints (8, or 16 with fixed edges).
  [[nodiscard]] unsigned equality_count() const { return static_cast<unsigned>(equalities_.size()); }
  /// Number of inequality constraints (24 monotone + 36 Jacobian).
  [[nodiscard]] unsigned inequality_count() const { return static_cast<unsigned>(monotone_.size() + 36); }
  /// h(x) into `result`; when `gradient` is not null its m × 48 row-major Jacobian.
  void equalities(const double* x, double* result, double* gradient) const;
  /// c(x) into `result`; when `gradient` is not null its m × 48 row-major Jacobian.
  void inequalities(const double* x, double* result, double* gradient) const;
  /// Largest violation of the equalities and the monotone rows, mm.
  [[nodiscard]] double linear_violation(const Eigen::VectorXd& x) const;
  /// Largest violation of the Jacobian inequalities, mm².
  [[nodiscard]] double jacobian_violation(const Eigen::VectorXd& x) const;

 private:
  struct Fixed {
    int index;
    double value;
  };
  struct Monotone {
    int high;
    int low;
  };
  std::vector<Fixed> equalities_;
  std::vector<Monotone> monotone_;
  double monotone_margin_;
  double jacobian_margin_;
};

/// Bernstein coefficients D_pq (index p·6 + q) of the xy Jacobian of the 48 paper coordinates `x`,
/// and, when `gradient` is not null, ∂D_pq/∂x as a 36 × 48 row-major matrix.
void jacobian_coefficients(const double* x, double* coefficients, double* gradient);

}  // namespace tipforge::fit_detail
