#pragma once
/// \file
/// The difference γ between two contact areas (paper eq. 3) and the N×N difference matrix.

#include "tipforge/contact/contact_area.hpp"
#include "tipforge/geometry/kd_tree.hpp"

#include <Eigen/Core>

#include <vector>

namespace tipforge {

/// Eq. 3 with the query set given: mean over `from` of (p^z − q^z)², q the nearest point of the
/// tree to p in 3-D distance (ties: lowest index), mm². Both in the same frame (F).
/// \pre from is not empty, to.size() > 0
/// \throws InvalidInput when either set is empty
[[nodiscard]] double mean_squared_z_difference(const std::vector<Eigen::Vector3d>& from, const KdTree& to);

/// γ(C_i, C_j) of eq. 3 (mm²) from the k-d trees of two areas: the smaller set is queried in the
/// larger one's tree; with equal sizes `i` (pass the lower index first) is the smaller, so the
/// difference matrix is symmetric.
/// \throws InvalidInput when either tree is empty
[[nodiscard]] double contact_difference(const KdTree& i, const KdTree& j);

/// γ(C_i, C_j) of eq. 3 (mm²); builds both trees (use difference_matrix for many pairs).
/// With equal sizes `i` is the smaller.
/// \throws InvalidInput when either area is empty
[[nodiscard]] double contact_difference(const ContactArea& i, const ContactArea& j);

/// Options of difference_matrix().
struct DifferenceOptions {
  /// Worker threads; 0 = std::thread::hardware_concurrency(). The result does not depend on it.
  unsigned threads = 0;
};

/// The symmetric N×N matrix D(i, j) = γ(C_i, C_j) (mm², zero diagonal) of eq. 3. Each area's
/// k-d tree is built once; cells are computed independently in parallel, so the matrix is
/// bit-identical whatever the thread count.
/// \throws InvalidInput when an area is empty (naming it)
[[nodiscard]] Eigen::MatrixXd difference_matrix(const std::vector<ContactArea>& areas,
                                                const DifferenceOptions& options = {});

}  // namespace tipforge
