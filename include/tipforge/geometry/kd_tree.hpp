#pragma once
/// \file
/// k-d tree over 3-D points (nanoflann inside): nearest, k-nearest and radius queries.

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace tipforge {

/// A neighbour found by a query.
struct Neighbor {
  std::size_t index = 0;        ///< index into the points the tree was built on
  double squared_distance = 0;  ///< squared Euclidean distance, mm²
};

/// Static k-d tree over a copy of the given points. Queries are const and thread-safe.
class KdTree {
 public:
  /// Builds the tree over `points` (mm, any frame; queries use the same frame). An empty set is allowed.
  /// \throws InvalidInput when a point has a non-finite coordinate
  explicit KdTree(std::vector<Eigen::Vector3d> points);
  ~KdTree();
  KdTree(KdTree&& other) noexcept;
  KdTree& operator=(KdTree&& other) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  /// Number of points.
  [[nodiscard]] std::size_t size() const;
  /// The points the tree was built on.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& points() const;

  /// Nearest point to `query` (ties: lowest index).
  /// \pre size() > 0
  /// \throws InvalidInput when the tree is empty or the query is not finite
  [[nodiscard]] Neighbor nearest(const Eigen::Vector3d& query) const;
  /// Up to `k` nearest points, closest first (ties: lowest index first); min(k, size()) entries.
  /// \throws InvalidInput when the query is not finite
  [[nodiscard]] std::vector<Neighbor> k_nearest(const Eigen::Vector3d& query, std::size_t k) const;
  /// All points at distance ≤ `radius` (mm, inclusive) from `query`, closest first (ties: lowest index).
  /// \throws InvalidInput when the query is not finite or the radius is negative or not finite
  [[nodiscard]] std::vector<Neighbor> within_radius(const Eigen::Vector3d& query, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tipforge
