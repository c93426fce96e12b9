#pragma once
/// \file
/// The difference γ between two contact areas (paper eq. 3) and the N×N difference matrix.

#include "tipforge/contact/contact_area.hpp"

#include <Eigen/Core>

#include <vector>

namespace tipforge {

/// γ(C_i, C_j) of eq. 3 (mm²): mean over the smaller area's points p of (p^z − q^z)², q the
/// nearest point of the other area to p in 3-D distance (ties: lowest index); with equal sizes `i`
/// (pass the lower index first) is the smaller, so γ is symmetric. Builds both areas' search
/// trees (use difference_matrix for many pairs; both give the same bits).
/// \throws InvalidInput when either area is empty
[[nodiscard]] double contact_difference(const ContactArea& i, const ContactArea& j);

/// Options of difference_matrix().
struct DifferenceOptions {
  /// Worker threads; 0 = std::thread::hardware_concurrency(). The result does not depend on it.
  unsigned threads = 0;
};

/// The symmetric N×N matrix D(i, j) = γ(C_i, C_j) (mm², zero diagonal) of eq. 3. Each area's
/// k-d tree (bucket leaves) is built once; cells are computed independently in parallel, so the matrix is
/// bit-identical whatever the thread count.
/// \throws InvalidInput when an area is empty (naming it)
[[nodiscard]] Eigen::MatrixXd difference_matrix(const std::vector<ContactArea>& areas,
                                                const DifferenceOptions& options = {});

}  // namespace tipforge
