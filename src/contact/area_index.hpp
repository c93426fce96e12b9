#pragma once
/// \file
/// Private: the search structure behind γ (eq. 3). Not installed.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tipforge::contact_detail {

/// A contact area's points in a k-d tree with bucket leaves, for exact nearest-neighbour queries
/// from another area's points (3-D Euclidean distance, ties: lowest index in the area's point list).
///
/// Why not the general KdTree: γ asks N²/2 × 2,000 nearest neighbours between small, sheet-like
/// sets. Queried leaf by leaf, a whole leaf of query points shares one pass over the target's leaf
/// boxes (a box-to-box bound culls most and orders the rest), the previous query's answer seeds
/// the next one's bound, and each remaining leaf is a fixed-size SIMD scan (AVX2 where the
/// processor has it): about 2× faster than one nanoflann descent per point (docs/benchmarks.md),
/// with the same answers. (An oriented box per leaf was tried: it halves the leaves scanned but
/// costs as much as it saves.)
class AreaIndex {
 public:
  /// Points per leaf; every leaf but the last is full (a left-balanced tree). Measured on the
  /// difference-matrix benchmark: 64 beats 16, 32 and 48 (fewer boxes to test, SIMD scans).
  /// At most 64: a leaf's ties are found through a 64-bit lane mask.
  static constexpr std::size_t leaf_size = 64;

  /// Which compiled instance of the search runs.
  enum class InstructionSet { automatic, portable };

  /// Builds the tree over `points` (frame F, mm): splits on the widest axis at a multiple of
  /// leaf_size near the median.
  /// \pre points.size() < 2^32 − 1
  explicit AreaIndex(const std::vector<Eigen::Vector3d>& points);

  /// Number of points.
  [[nodiscard]] std::size_t size() const { return size_; }

  /// Σ over this area's points p of (p^z − q^z)², q the nearest point of `target` to p
  /// (3-D distance; ties: lowest index in target's point list), mm². Summed in this index's leaf
  /// order, so the value depends only on the two point lists.
  /// `automatic` takes the AVX2 instance where the processor has it; `portable` (for tests) the
  /// baseline one. Both give the same bits.
  /// \pre size() > 0, target.size() > 0
  [[nodiscard]] double sum_squared_z_difference(const AreaIndex& target,
                                                InstructionSet instructions = InstructionSet::automatic) const;

 private:
  struct SearchKernel;
  friend struct SearchKernel;

  void build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
             const std::vector<Eigen::Vector3d>& points);

  std::size_t size_ = 0;
  /// Leaf l's slots: x at [3 l leaf_size, 3 l leaf_size + leaf_size), then y, then z; unused
  /// slots of the last leaf hold +∞ (never nearest).
  std::vector<double> coordinates_;
  std::vector<std::uint32_t> original_;        ///< per slot: index in the area's point list
  std::vector<std::uint32_t> leaf_count_;      ///< points in each leaf
  std::array<std::vector<double>, 3> box_lo_;  ///< leaf bounding boxes by axis
  std::array<std::vector<double>, 3> box_hi_;
};

}  // namespace tipforge::contact_detail
