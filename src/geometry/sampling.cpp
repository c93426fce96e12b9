#include "tipforge/geometry/sampling.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_check.hpp"
#include "tipforge/core/parallel.hpp"
#include "tipforge/core/random.hpp"
#include "tipforge/geometry/kd_tree.hpp"

#include "morton_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace tipforge {
namespace {

/// Samples per chunk: each chunk has its own generator seeded from (seed, chunk index), so the
/// cloud does not depend on how chunks are spread over threads.
constexpr std::size_t chunk_size = 16384;

/// Refuse clouds that would not fit in memory rather than crash in an allocation: 1e7 samples of
/// point and normal are 480 MB, and the cloud is indexed and cut into contact areas after (2e8,
/// the former cap, let `fingertip.sampling: 0.007` reach 9.7 GB).
constexpr double max_samples = 1.0e7;

/// Face areas as a cumulative table for area-weighted face choice by binary search. (A guide
/// table for O(1) picks measured no faster on a 1.3M-face mesh: the vertex fetches dominate.)
struct AreaTable {
  std::vector<double> cumulative;  ///< cumulative[f] = area of faces 0..f, mm²
  std::size_t last_positive = 0;   ///< last face of positive area (guards rounding at the top end)

  [[nodiscard]] double total() const { return cumulative.back(); }

  /// Face of the first cumulative area above u·total, u in [0, 1); never a zero-area face.
  [[nodiscard]] std::size_t pick(double u) const {
    const double target = u * total();
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
    return std::min(static_cast<std::size_t>(it - cumulative.begin()), last_positive);
  }
};

void validate(const TriangleMesh& mesh, const SamplingOptions& options) {
  if (!(options.spacing_mm > 0.0) || !std::isfinite(options.spacing_mm)) {
    throw InvalidInput("sample_surface: spacing_mm must be a finite number > 0 mm, got " +
                       std::to_string(options.spacing_mm));
  }
  if (options.blue_noise &&
      (!(options.blue_noise_oversampling >= 1.0) || !std::isfinite(options.blue_noise_oversampling))) {
    throw InvalidInput("sample_surface: blue_noise_oversampling must be a finite number >= 1, got " +
                       std::to_string(options.blue_noise_oversampling));
  }
  require_usable_mesh(mesh, "sample_surface", "a surface to sample");
}

AreaTable build_area_table(const TriangleMesh& mesh) {
  AreaTable table;
  table.cumulative.resize(mesh.faces.size());
  double sum = 0.0;
  bool any = false;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d n = face_area_normal(mesh, f);
    const double twice_area = n.norm();
    if (twice_area > 0.0) {
      sum += 0.5 * twice_area;
      table.last_positive = f;
      any = true;
    }
    table.cumulative[f] = sum;
  }
  if (!any || !(sum > 0.0) || !std::isfinite(sum)) {
    throw InvalidInput("sample_surface: the mesh has no area (expected at least one face of positive area)");
  }
  return table;
}

/// `count` area-weighted uniform samples; chunk c uses a generator seeded from (seed, c).
PointCloud uniform_samples(const TriangleMesh& mesh, const AreaTable& table, std::size_t count, std::uint64_t seed,
                           unsigned threads) {
  PointCloud cloud;
  cloud.points.resize(count);
  cloud.normals.resize(count);
  const std::size_t chunks = (count + chunk_size - 1) / chunk_size;
  parallel_for(chunks, threads, [&](std::size_t chunk) {
    std::mt19937_64 rng(split_mix64(seed ^ split_mix64(chunk)));
    const std::size_t end = std::min(count, (chunk + 1) * chunk_size);
    for (std::size_t i = chunk * chunk_size; i < end; ++i) {
      const std::size_t f = table.pick(unit_uniform(rng));
      // Uniform point in a triangle (Osada et al. 2002): p = (1−√r1)a + √r1(1−r2)b + √r1·r2·c.
      const double s = std::sqrt(unit_uniform(rng));
      const double r2 = unit_uniform(rng);
      const Eigen::Vector3d& a = mesh.corner(f, 0);
      const Eigen::Vector3d& b = mesh.corner(f, 1);
      const Eigen::Vector3d& c = mesh.corner(f, 2);
      cloud.points[i] = (1.0 - s) * a + (s * (1.0 - r2)) * b + (s * r2) * c;
      cloud.normals[i] = (b - a).cross(c - a).normalized();  // as face_normal()
    }
  });
  return cloud;
}

/// Indexed binary max-heap on (weight, lowest index) with key updates, for sample elimination.
/// (A lazy heap that re-pushes stale entries measured 1.7× slower: most popped entries are stale.)
class EliminationHeap {
 public:
  explicit EliminationHeap(const std::vector<double>& weights) : weights_(weights), position_(weights.size()) {
    heap_.resize(weights.size());
    for (std::size_t i = 0; i < heap_.size(); ++i) {
      heap_[i] = i;
      position_[i] = i;
    }
    for (std::size_t i = heap_.size() / 2; i-- > 0;) sift_down(i);
  }

  /// Removes and returns the sample of largest weight (ties: lowest index).
  [[nodiscard]] std::size_t pop() {
    const std::size_t top = heap_.front();
    move(heap_.size() - 1, 0);
    heap_.pop_back();
    position_[top] = not_in_heap;
    if (!heap_.empty()) sift_down(0);
    return top;
  }

  /// The weight of `item` decreased (weights only ever decrease during elimination).
  void decreased(std::size_t item) {
    if (position_[item] != not_in_heap) sift_down(position_[item]);
  }

 private:
  static constexpr std::size_t not_in_heap = static_cast<std::size_t>(-1);

  [[nodiscard]] bool above(std::size_t a, std::size_t b) const {
    return weights_[a] > weights_[b] || (weights_[a] == weights_[b] && a < b);
  }
  void move(std::size_t from, std::size_t to) {
    heap_[to] = heap_[from];
    position_[heap_[to]] = to;
  }
  void sift_down(std::size_t i) {
    const std::size_t item = heap_[i];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && above(heap_[child + 1], heap_[child])) ++child;
      if (!above(heap_[child], item)) break;
      move(child, i);
      i = child;
    }
    heap_[i] = item;
    position_[item] = i;
  }

  const std::vector<double>& weights_;
  std::vector<std::size_t> heap_;
  std::vector<std::size_t> position_;
};

/// Yuksel's weight kernel w(d) = (1 − d̂ / (2 r_max))^α with the surface constants (see
/// `eliminate`).
struct EliminationKernel {
  double r_min = 0.0;  ///< weight limiting distance, mm
  double reach = 0.0;  ///< 2 r_max: neighbours at or beyond it weigh nothing, mm

  EliminationKernel(double area, std::size_t target, std::size_t count) {
    constexpr double wse_gamma = 1.5;
    constexpr double wse_beta = 0.65;
    const double r_max = std::sqrt(area / (2.0 * std::sqrt(3.0) * static_cast<double>(target)));
    r_min = r_max * (1.0 - std::pow(static_cast<double>(target) / static_cast<double>(count), wse_gamma)) * wse_beta;
    reach = 2.0 * r_max;
  }

  /// α = 8, computed by squaring.
  [[nodiscard]] double weight(double squared_distance) const {
    const double d = std::max(std::sqrt(squared_distance), r_min);
    const double x2 = (1.0 - d / reach) * (1.0 - d / reach);
    const double x4 = x2 * x2;
    return x4 * x4;
  }
};

/// Neighbour lists (excluding the sample itself) with their weights, one compact list per chunk
/// so that chunks can be filled in parallel.
struct ChunkNeighbours {
  std::vector<std::size_t> begin;  ///< per sample of the chunk, offset into index/contribution; one extra
  std::vector<std::uint32_t> index;
  std::vector<float> contribution;
};

/// Every sample's neighbours within the kernel's reach and its total weight W_i (into `weights`).
std::vector<ChunkNeighbours> neighbour_lists(const std::vector<Eigen::Vector3d>& points,
                                             const EliminationKernel& kernel, unsigned threads,
                                             std::vector<double>& weights) {
  const std::size_t m = points.size();
  const KdTree tree(points);
  std::vector<ChunkNeighbours> lists((m + chunk_size - 1) / chunk_size);
  weights.assign(m, 0.0);
  const double reach = kernel.reach;
  parallel_for(lists.size(), threads, [&](std::size_t chunk) {
    ChunkNeighbours& list = lists[chunk];
    const std::size_t first = chunk * chunk_size;
    const std::size_t end = std::min(m, first + chunk_size);
    list.begin.reserve(end - first + 1);
    for (std::size_t i = first; i < end; ++i) {
      list.begin.push_back(list.index.size());
      double sum = 0.0;
      for (const Neighbor& n : tree.within_radius(points[i], reach)) {
        if (n.index == i || n.squared_distance >= reach * reach) continue;
        const auto w = static_cast<float>(kernel.weight(n.squared_distance));
        list.index.push_back(static_cast<std::uint32_t>(n.index));
        list.contribution.push_back(w);
        sum += static_cast<double>(w);
      }
      weights[i] = sum;
    }
    list.begin.push_back(list.index.size());
  });
  return lists;
}

/// Removes the heaviest sample and takes its contribution off its neighbours until `target`
/// remain; returns which were removed.
std::vector<bool> eliminate_heaviest(const std::vector<ChunkNeighbours>& lists, std::vector<double>& weights,
                                     std::size_t target) {
  const std::size_t m = weights.size();
  EliminationHeap heap(weights);
  std::vector<bool> removed(m, false);
  for (std::size_t remaining = m; remaining > target; --remaining) {
    const std::size_t worst = heap.pop();
    removed[worst] = true;
    const ChunkNeighbours& list = lists[worst / chunk_size];
    const std::size_t local = worst % chunk_size;
    for (std::size_t k = list.begin[local]; k < list.begin[local + 1]; ++k) {
      const std::size_t j = list.index[k];
      if (removed[j]) continue;
      weights[j] -= static_cast<double>(list.contribution[k]);
      heap.decreased(j);
    }
  }
  return removed;
}

/// The samples not removed (`removed` is indexed in `order`), in their input order.
PointCloud survivors(const PointCloud& input, const std::vector<std::size_t>& order, const std::vector<bool>& removed,
                     std::size_t target) {
  std::vector<std::size_t> kept;
  kept.reserve(target);
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (!removed[i]) kept.push_back(order[i]);
  }
  std::sort(kept.begin(), kept.end());
  PointCloud out;
  out.points.reserve(kept.size());
  out.normals.reserve(kept.size());
  for (const std::size_t i : kept) {
    out.points.push_back(input.points[i]);
    out.normals.push_back(input.normals[i]);
  }
  return out;
}

/// Weighted sample elimination (Yuksel 2015, "Sample Elimination for Generating Poisson Disk
/// Sample Sets", §3–4): repeatedly removes the sample of largest weight
/// W_i = Σ_j (1 − d̂_ij / (2 r_max))^α over neighbours closer than 2 r_max, until `target` remain.
/// Surface (2-D) constants: r_max = √(A / (2√3 N)), α = 8, weight limiting
/// d̂ = max(d, r_min), r_min = r_max·(1 − (N/M)^γ)·β with γ = 1.5, β = 0.65.
PointCloud eliminate(const PointCloud& input, std::size_t target, double area, unsigned threads) {
  const std::size_t m = input.size();
  if (target >= m) return input;
  if (m > std::numeric_limits<std::uint32_t>::max()) {
    throw InvalidInput("sample_surface: blue noise supports at most 2^32 oversampled points, got " + std::to_string(m));
  }
  // Work in Morton (Z-curve) order: neighbours are then close in memory, which makes the m radius
  // queries several times faster than on the randomly ordered input. Deterministic (ties by index).
  const std::vector<std::size_t> order = detail::morton_order(input.points);
  std::vector<Eigen::Vector3d> points(m);
  for (std::size_t i = 0; i < m; ++i) points[i] = input.points[order[i]];

  std::vector<double> weights;
  const std::vector<ChunkNeighbours> lists =
      neighbour_lists(points, EliminationKernel(area, target, m), threads, weights);
  return survivors(input, order, eliminate_heaviest(lists, weights, target), target);
}

}  // namespace

PointCloud sample_surface(const TriangleMesh& mesh, const SamplingOptions& options) {
  validate(mesh, options);
  const AreaTable table = build_area_table(mesh);
  const double area = table.total();
  const double wanted = std::ceil(area / (options.spacing_mm * options.spacing_mm));
  const double drawn = options.blue_noise ? std::ceil(wanted * options.blue_noise_oversampling) : wanted;
  if (!(drawn <= max_samples)) {
    throw InvalidInput("sample_surface: spacing_mm " + std::to_string(options.spacing_mm) + " on " +
                       std::to_string(area) + " mm² would draw " + std::to_string(drawn) +
                       " samples (expected at most 1e7, about 480 MB): increase spacing_mm");
  }
  const auto count = static_cast<std::size_t>(wanted);
  if (!options.blue_noise) return uniform_samples(mesh, table, count, options.seed, options.threads);
  const PointCloud dense = uniform_samples(mesh, table, static_cast<std::size_t>(drawn), options.seed, options.threads);
  return eliminate(dense, count, area, options.threads);
}

}  // namespace tipforge
