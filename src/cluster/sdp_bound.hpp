#pragma once
// Lower bound for K = 2 from the semidefinite relaxation of the two-class partition (max-cut form)
// with triangle cuts, solved by CSDP's `csdp` program (docs/design-notes.md, "Clustering bound").
//
// A two-class partition is x ∈ {±1}^N, X = x xᵀ, and its half objective is
//   Σ_{i<j} S(i, j) (1 + X_ij) / 2 = ½ Σ_{i<j} S(i, j) − max tr(C X),  C_ij = −¼ S(i, j) (i ≠ j).
// Relaxation: X ⪰ 0, X_ii = 1 and the triangle inequalities X_ij + X_jk + X_ik ≥ −1 (and the three
// with two signs flipped), which every x xᵀ satisfies. The bound is certified from CSDP's dual
// solution (y for the diagonal, w ≥ 0 for the cuts) independently of its accuracy:
//   max tr(C X) ≤ Σ y_i + Σ w_p + N · λ_max(C − Diag(y) + Σ_p w_p T_p)
// for every feasible X, so a poor or wrong solution only weakens the bound.

#include <Eigen/Core>

#include <string>

namespace tipforge::cluster_detail {

/// Limits of `two_class_sdp_bound`.
struct SdpBoundLimits {
  int rounds = 3;              ///< SDP solves (the first without cuts, each later one with new cuts)
  int cuts_per_area = 5;       ///< most violated triangle cuts added per round, per area
  double time_limit_s = 60.0;  ///< wall-clock limit (a running csdp is stopped), ≤ 0 = unlimited
};

/// What `two_class_sdp_bound` did.
struct SdpBoundResult {
  bool ran = false;               ///< csdp was found and at least one solve gave a certified bound
  double half_lower_bound = 0.0;  ///< certified lower bound on the K = 2 half objective (valid when ran)
  int rounds = 0;                 ///< solves that gave a certified bound
  int cuts = 0;                   ///< triangle cuts in the last solve
  std::string note;               ///< why it did not run or stopped early (empty otherwise)
};

/// Path of the `csdp` program on PATH, or empty when there is none.
std::string find_csdp();

/// Certified lower bound on min over two-class partitions of the half objective of `s` (symmetric,
/// zero diagonal, N ≥ 2). Runs `csdp` in a private temporary folder with OMP_NUM_THREADS=1, so the
/// result does not depend on the machine's cores; the number of rounds and cuts is fixed, so the
/// bound is deterministic unless the time limit stops a solve.
SdpBoundResult two_class_sdp_bound(const Eigen::MatrixXd& s, const SdpBoundLimits& limits);

}  // namespace tipforge::cluster_detail
