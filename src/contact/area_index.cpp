#include "area_index.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TIPFORGE_AREA_INDEX_AVX2 1
#else
#define TIPFORGE_AREA_INDEX_AVX2 0
#endif

namespace tipforge::contact_detail {
namespace {

// Exactness: every bound below is computed with the same rounded operations, in the same order,
// as the distances it bounds, and rounding is monotone, so "bound > best" never discards a point
// whose computed distance is ≤ best. Ties are therefore seen and resolved by index, and both
// compiled instances compute identical distances (AVX2 does not bring fused multiply-add).

constexpr std::size_t slots = AreaIndex::leaf_size;
constexpr std::size_t leaf_stride = 3 * slots;
constexpr std::uint32_t no_point = std::numeric_limits<std::uint32_t>::max();

/// Four doubles in the compiler's generic vectors: one AVX2 register in the AVX2 instance of the
/// kernel below (the portable instance uses the SSE2 versions further down on x86-64, these
/// elsewhere). Same operations either way, same bits.
using Vec4 = double __attribute__((vector_size(32)));  // NOLINT: GCC/Clang vector extension

/// Squared distances from q to the leaf's slots into `out`; returns their minimum.
inline __attribute__((always_inline)) double leaf_distances(const double* leaf, double qx, double qy, double qz,
                                                            double* out) {
  static_assert(slots % 4 == 0 && slots <= 64, "leaf slots come in fours, at most 64 (lane masks)");
  const Vec4 vx = {qx, qx, qx, qx};
  const Vec4 vy = {qy, qy, qy, qy};
  const Vec4 vz = {qz, qz, qz, qz};
  const double inf = std::numeric_limits<double>::infinity();
  Vec4 low = {inf, inf, inf, inf};
  for (std::size_t k = 0; k < slots; k += 4) {
    Vec4 px;
    Vec4 py;
    Vec4 pz;
    std::memcpy(&px, leaf + k, sizeof px);
    std::memcpy(&py, leaf + slots + k, sizeof py);
    std::memcpy(&pz, leaf + 2 * slots + k, sizeof pz);
    const Vec4 dx = px - vx;
    const Vec4 dy = py - vy;
    const Vec4 dz = pz - vz;
    const Vec4 d = dx * dx + dy * dy + dz * dz;
    std::memcpy(out + k, &d, sizeof d);
    low = d < low ? d : low;
  }
  const double low01 = low[1] < low[0] ? low[1] : low[0];
  const double low23 = low[3] < low[2] ? low[3] : low[2];
  return low23 < low01 ? low23 : low01;
}

/// Squared distances from a point to four boxes stored as rows (lo[d][i..i+4), hi[d][i..i+4)).
/// Returned through `out`: a vector return would change the ABI of the portable instance.
inline __attribute__((always_inline)) void four_box_gaps(double x, double y, double z,
                                                         const std::array<std::vector<double>, 3>& lo,
                                                         const std::array<std::vector<double>, 3>& hi, std::size_t i,
                                                         double* out) {
  const std::array<double, 3> q = {x, y, z};
  const Vec4 zero = {0, 0, 0, 0};
  Vec4 sum = zero;
  for (std::size_t d = 0; d < 3; ++d) {
    Vec4 l;
    Vec4 h;
    std::memcpy(&l, lo[d].data() + i, sizeof l);
    std::memcpy(&h, hi[d].data() + i, sizeof h);
    const Vec4 v = {q[d], q[d], q[d], q[d]};
    const Vec4 below = l - v;
    const Vec4 above = v - h;
    Vec4 g = below < above ? above : below;
    g = g < zero ? zero : g;
    sum += g * g;
  }
  std::memcpy(out, &sum, sizeof sum);
}

#if defined(__SSE2__)
/// leaf_distances with SSE2 (two lanes, minpd): the portable instance's version; GCC lowers the
/// four-lane generic vectors to SSE2 with a slower compare-and-select for the minimum.
inline __attribute__((always_inline)) double leaf_distances_sse2(const double* leaf, double qx, double qy, double qz,
                                                                 double* out) {
  const __m128d vx = _mm_set1_pd(qx);
  const __m128d vy = _mm_set1_pd(qy);
  const __m128d vz = _mm_set1_pd(qz);
  __m128d low = _mm_set1_pd(std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < slots; k += 2) {
    const __m128d dx = _mm_sub_pd(_mm_loadu_pd(leaf + k), vx);
    const __m128d dy = _mm_sub_pd(_mm_loadu_pd(leaf + slots + k), vy);
    const __m128d dz = _mm_sub_pd(_mm_loadu_pd(leaf + 2 * slots + k), vz);
    const __m128d d = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
    _mm_storeu_pd(out + k, d);
    low = _mm_min_pd(d, low);
  }
  const double a = _mm_cvtsd_f64(low);
  const double b = _mm_cvtsd_f64(_mm_unpackhi_pd(low, low));
  return b < a ? b : a;
}

/// four_box_gaps with SSE2 (maxpd), for the portable instance.
inline __attribute__((always_inline)) void four_box_gaps_sse2(double x, double y, double z,
                                                              const std::array<std::vector<double>, 3>& lo,
                                                              const std::array<std::vector<double>, 3>& hi,
                                                              std::size_t i, double* out) {
  const std::array<double, 3> q = {x, y, z};
  const __m128d zero = _mm_setzero_pd();
  for (std::size_t half = 0; half < 4; half += 2) {
    __m128d sum = zero;
    for (std::size_t d = 0; d < 3; ++d) {
      const __m128d v = _mm_set1_pd(q[d]);
      const __m128d below = _mm_sub_pd(_mm_loadu_pd(lo[d].data() + i + half), v);
      const __m128d above = _mm_sub_pd(v, _mm_loadu_pd(hi[d].data() + i + half));
      const __m128d g = _mm_max_pd(zero, _mm_max_pd(above, below));
      sum = _mm_add_pd(sum, _mm_mul_pd(g, g));
    }
    _mm_storeu_pd(out + half, sum);
  }
}
#endif

/// For every leaf t of `target`: gap[t] = the smallest squared distance between the box
/// [lo, hi] and t's box. Returns the smallest over t of the largest squared distance between the
/// two boxes: every point in [lo, hi] has a target point at most that far.
double block_bounds(const std::array<std::vector<double>, 3>& target_lo,
                    const std::array<std::vector<double>, 3>& target_hi, const std::array<double, 3>& lo,
                    const std::array<double, 3>& hi, std::vector<double>& gap) {
  const std::size_t leaves = gap.size();
  double reach = std::numeric_limits<double>::infinity();
  std::size_t t = 0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  __m128d reach2 = _mm_set1_pd(reach);
  for (; t + 2 <= leaves; t += 2) {
    __m128d near = zero;
    __m128d far = zero;
    for (std::size_t d = 0; d < 3; ++d) {
      const __m128d tlo = _mm_loadu_pd(target_lo[d].data() + t);
      const __m128d thi = _mm_loadu_pd(target_hi[d].data() + t);
      const __m128d blo = _mm_set1_pd(lo[d]);
      const __m128d bhi = _mm_set1_pd(hi[d]);
      const __m128d g = _mm_max_pd(_mm_max_pd(_mm_sub_pd(tlo, bhi), _mm_sub_pd(blo, thi)), zero);
      const __m128d s = _mm_max_pd(_mm_sub_pd(bhi, tlo), _mm_sub_pd(thi, blo));
      near = _mm_add_pd(near, _mm_mul_pd(g, g));
      far = _mm_add_pd(far, _mm_mul_pd(s, s));
    }
    _mm_storeu_pd(gap.data() + t, near);
    reach2 = _mm_min_pd(far, reach2);
  }
  reach = std::min(_mm_cvtsd_f64(reach2), _mm_cvtsd_f64(_mm_unpackhi_pd(reach2, reach2)));
#endif
  for (; t < leaves; ++t) {
    double near = 0.0;
    double far = 0.0;
    for (std::size_t d = 0; d < 3; ++d) {
      const double g = std::max(std::max(target_lo[d][t] - hi[d], lo[d] - target_hi[d][t]), 0.0);
      const double s = std::max(hi[d] - target_lo[d][t], target_hi[d][t] - lo[d]);
      near += g * g;
      far += s * s;
    }
    gap[t] = near;
    reach = std::min(reach, far);
  }
  return reach;
}

/// Bit k set when distance[k] == value.
std::uint64_t equal_lanes(const double* distance, double value) {
  std::uint64_t lanes = 0;
#if defined(__SSE2__)
  const __m128d v = _mm_set1_pd(value);
  for (std::size_t k = 0; k < slots; k += 2) {
    lanes |= static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(distance + k), v))) << k;
  }
#else
  for (std::size_t k = 0; k < slots; ++k) lanes |= static_cast<std::uint64_t>(distance[k] == value ? 1 : 0) << k;
#endif
  return lanes;
}

#if TIPFORGE_AREA_INDEX_AVX2
/// equal_lanes with 256-bit compares, for the AVX2 instance.
__attribute__((target("avx2"))) inline std::uint64_t equal_lanes_avx2(const double* distance, double value) {
  std::uint64_t lanes = 0;
  const __m256d v = _mm256_set1_pd(value);
  for (std::size_t k = 0; k < slots; k += 4) {
    const __m256d equal = _mm256_cmp_pd(_mm256_loadu_pd(distance + k), v, _CMP_EQ_OQ);
    lanes |= static_cast<std::uint64_t>(_mm256_movemask_pd(equal)) << k;
  }
  return lanes;
}
#endif

}  // namespace

AreaIndex::AreaIndex(const std::vector<Eigen::Vector3d>& points) : size_(points.size()) {
  const auto n = static_cast<std::uint32_t>(points.size());
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0U);
  if (n > 0) build(order, 0, n, points);
}

void AreaIndex::build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                      const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = points[order[begin]];
  Eigen::Vector3d hi = lo;
  for (std::uint32_t k = begin + 1; k < end; ++k) {
    lo = lo.cwiseMin(points[order[k]]);
    hi = hi.cwiseMax(points[order[k]]);
  }
  const std::uint32_t count = end - begin;
  if (count <= slots) {
    for (std::size_t d = 0; d < 3; ++d) {
      box_lo_[d].push_back(lo[static_cast<Eigen::Index>(d)]);
      box_hi_[d].push_back(hi[static_cast<Eigen::Index>(d)]);
    }
    leaf_count_.push_back(count);
    const std::size_t base = coordinates_.size();
    coordinates_.resize(base + leaf_stride, std::numeric_limits<double>::infinity());
    for (std::uint32_t k = 0; k < slots; ++k) {
      const bool used = k < count;
      original_.push_back(used ? order[begin + k] : no_point);
      if (!used) continue;
      const Eigen::Vector3d& p = points[order[begin + k]];
      coordinates_[base + k] = p.x();
      coordinates_[base + slots + k] = p.y();
      coordinates_[base + 2 * slots + k] = p.z();
    }
    return;
  }
  Eigen::Index axis = 0;
  (hi - lo).maxCoeff(&axis);
  // The left part gets half the leaves, all full, so only the very last leaf is partial.
  const std::uint32_t leaves = (count + static_cast<std::uint32_t>(slots) - 1) / static_cast<std::uint32_t>(slots);
  const std::uint32_t middle = begin + static_cast<std::uint32_t>(slots) * ((leaves + 1) / 2);
  // A strict total order (coordinate, then index): the split, hence the tree, is deterministic.
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&points, axis](std::uint32_t a, std::uint32_t b) {
                     const double ca = points[a][axis];
                     const double cb = points[b][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  build(order, begin, middle, points);
  build(order, middle, end, points);
}

/// The query loop, compiled twice (baseline x86-64 and AVX2) from one source. Every step is
/// always_inline so that the AVX2 instance compiles all of it for AVX2.
struct AreaIndex::SearchKernel {
  /// The target leaves that can hold the nearest point of some query in one block, nearest box
  /// first, with their boxes as rows padded to fours with empty boxes at +∞ (never within reach).
  struct Candidates {
    std::vector<double> block_gap;  // per target leaf: squared gap to the block's box
    std::vector<std::uint32_t> leaves;
    std::vector<double> gap;
    std::array<std::vector<double>, 3> lo;
    std::array<std::vector<double>, 3> hi;
    std::size_t padded = 0;
  };

  static inline __attribute__((always_inline)) void find_candidates(const AreaIndex& self, const AreaIndex& target,
                                                                    std::size_t block, Candidates& c) {
    // Any query in the block has its nearest point within `reach` (the smallest box-to-box
    // farthest distance), so only target leaves whose box comes that close can hold it.
    std::array<double, 3> block_lo{};
    std::array<double, 3> block_hi{};
    for (std::size_t d = 0; d < 3; ++d) {
      block_lo[d] = self.box_lo_[d][block];
      block_hi[d] = self.box_hi_[d][block];
    }
    const double reach = block_bounds(target.box_lo_, target.box_hi_, block_lo, block_hi, c.block_gap);
    c.leaves.clear();
    for (std::size_t t = 0; t < c.block_gap.size(); ++t) {
      if (c.block_gap[t] <= reach) c.leaves.push_back(static_cast<std::uint32_t>(t));
    }
    // Nearest boxes first: a query stops at the first leaf whose box is farther than its best.
    const std::vector<double>& block_gap = c.block_gap;
    std::sort(c.leaves.begin(), c.leaves.end(), [&block_gap](std::uint32_t a, std::uint32_t b) {
      return block_gap[a] < block_gap[b] || (block_gap[a] == block_gap[b] && a < b);
    });
    c.padded = (c.leaves.size() + 3) / 4 * 4;
    const double inf = std::numeric_limits<double>::infinity();
    c.gap.assign(c.padded, inf);
    for (std::size_t d = 0; d < 3; ++d) {
      c.lo[d].assign(c.padded, inf);
      c.hi[d].assign(c.padded, inf);
    }
    for (std::size_t i = 0; i < c.leaves.size(); ++i) {
      c.gap[i] = block_gap[c.leaves[i]];
      for (std::size_t d = 0; d < 3; ++d) {
        c.lo[d][i] = target.box_lo_[d][c.leaves[i]];
        c.hi[d][i] = target.box_hi_[d][c.leaves[i]];
      }
    }
  }

  /// Squared distances from q to target leaf t's slots into `distance`; returns their minimum.
  template <bool Avx2>
  static inline __attribute__((always_inline)) double leaf_minimum(const AreaIndex& target, std::size_t t, double qx,
                                                                   double qy, double qz, double* distance) {
    const double* leaf = target.coordinates_.data() + t * leaf_stride;
#if defined(__SSE2__)
    return Avx2 ? leaf_distances(leaf, qx, qy, qz, distance) : leaf_distances_sse2(leaf, qx, qy, qz, distance);
#else
    return leaf_distances(leaf, qx, qy, qz, distance);
#endif
  }

  template <bool Avx2>
  static inline __attribute__((always_inline)) std::uint64_t lanes_equal(const double* distance, double value) {
#if TIPFORGE_AREA_INDEX_AVX2
    if constexpr (Avx2) return equal_lanes_avx2(distance, value);
#endif
    return equal_lanes(distance, value);
  }

  template <bool Avx2>
  static inline __attribute__((always_inline)) void box_gaps(double qx, double qy, double qz, const Candidates& c,
                                                             std::size_t i, double* gap) {
#if defined(__SSE2__)
    if constexpr (!Avx2) {
      four_box_gaps_sse2(qx, qy, qz, c.lo, c.hi, i, gap);
      return;
    }
#endif
    four_box_gaps(qx, qy, qz, c.lo, c.hi, i, gap);
  }

  /// The target slot nearest to q (ties: the smaller original index), starting from the squared
  /// distance to `seed`, the previous query's nearest slot.
  template <bool Avx2>
  static inline __attribute__((always_inline)) std::size_t nearest_slot(const AreaIndex& target, const Candidates& c,
                                                                        double qx, double qy, double qz,
                                                                        std::size_t seed) {
    const double* seed_leaf = target.coordinates_.data() + (seed / slots) * leaf_stride + seed % slots;
    const double sx = seed_leaf[0] - qx;
    const double sy = seed_leaf[slots] - qy;
    const double sz = seed_leaf[2 * slots] - qz;
    double best = sx * sx + sy * sy + sz * sz;
    std::size_t best_slot = seed;
    std::array<double, slots> distance;  // written by leaf_minimum before any read
    for (std::size_t i = 0; i < c.padded && c.gap[i] <= best; i += 4) {
      std::array<double, 4> gap{};
      box_gaps<Avx2>(qx, qy, qz, c, i, gap.data());
      for (std::size_t j = 0; j < 4 && c.gap[i + j] <= best; ++j) {
        if (gap[j] > best) continue;
        const std::size_t t = c.leaves[i + j];
        const double low = leaf_minimum<Avx2>(target, t, qx, qy, qz, distance.data());
        if (low > best) continue;
        for (std::uint64_t lanes = lanes_equal<Avx2>(distance.data(), low); lanes != 0; lanes &= lanes - 1) {
          const std::size_t slot = t * slots + static_cast<std::size_t>(__builtin_ctzll(lanes));
          if (low < best || target.original_[slot] < target.original_[best_slot]) {
            best = low;
            best_slot = slot;
          }
        }
      }
    }
    return best_slot;
  }

  template <bool Avx2>
  static inline __attribute__((always_inline)) double run(const AreaIndex& self, const AreaIndex& target) {
    Candidates candidates;
    candidates.block_gap.resize(target.leaf_count_.size());
    candidates.leaves.reserve(target.leaf_count_.size());
    double sum = 0.0;
    std::size_t seed = 0;  // slot of the previous query's nearest point
    for (std::size_t block = 0; block < self.leaf_count_.size(); ++block) {
      find_candidates(self, target, block, candidates);
      const double* query = self.coordinates_.data() + block * leaf_stride;
      for (std::size_t q = 0; q < self.leaf_count_[block]; ++q) {
        const double qz = query[2 * slots + q];
        seed = nearest_slot<Avx2>(target, candidates, query[q], query[slots + q], qz, seed);
        const double dz = qz - target.coordinates_[(seed / slots) * leaf_stride + 2 * slots + seed % slots];
        sum += dz * dz;
      }
    }
    return sum;
  }
  static double portable(const AreaIndex& self, const AreaIndex& target) {
    return run<false>(self, target);
  }
#if TIPFORGE_AREA_INDEX_AVX2
  __attribute__((target("avx2"))) static double avx2(const AreaIndex& self, const AreaIndex& target) {
    return run<true>(self, target);
  }
#endif
};

double AreaIndex::sum_squared_z_difference(const AreaIndex& target, InstructionSet instructions) const {
#if TIPFORGE_AREA_INDEX_AVX2
  // Both instances compute the same operations in the same order (AVX2 without FMA), so the
  // answer does not depend on the machine.
  static const bool has_avx2 = __builtin_cpu_supports("avx2") != 0;
  if (has_avx2 && instructions == InstructionSet::automatic) return SearchKernel::avx2(*this, target);
#else
  (void)instructions;
#endif
  return SearchKernel::portable(*this, target);
}

}  // namespace tipforge::contact_detail
