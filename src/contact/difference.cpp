#include "tipforge/contact/difference.hpp"

#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

namespace tipforge {
namespace {

/// Spreads the low 10 bits of v to every third bit (Morton code helper).
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3FFU;
  v = (v | (v << 16U)) & 0x030000FFU;
  v = (v | (v << 8U)) & 0x0300F00FU;
  v = (v | (v << 4U)) & 0x030C30C3U;
  v = (v | (v << 2U)) & 0x09249249U;
  return v;
}

/// The points in Morton (Z-curve) order over their bounding box, so that consecutive queries are
/// close and the k-d tree's leaves are contiguous in memory: about 1.5× faster queries. The
/// order is a strict total order (code, then coordinates, then index), hence deterministic;
/// γ does not depend on the order except for the rounding of its sum, and every γ goes through
/// here so the results agree to the bit.
std::vector<Eigen::Vector3d> spatially_sorted(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return points;
  Eigen::Vector3d lo = points.front();
  Eigen::Vector3d hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d scale = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-12)).cwiseInverse() * 1023.0;
  struct Keyed {
    std::uint32_t code;
    std::size_t index;
  };
  std::vector<Keyed> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = (points[i] - lo).cwiseProduct(scale);
    keyed[i] = {spread_bits(static_cast<std::uint32_t>(q.x())) |
                    (spread_bits(static_cast<std::uint32_t>(q.y())) << 1U) |
                    (spread_bits(static_cast<std::uint32_t>(q.z())) << 2U),
                i};
  }
  std::sort(keyed.begin(), keyed.end(), [&points](const Keyed& a, const Keyed& b) {
    if (a.code != b.code) return a.code < b.code;
    const Eigen::Vector3d& pa = points[a.index];
    const Eigen::Vector3d& pb = points[b.index];
    for (int d = 0; d < 3; ++d) {
      if (pa[d] != pb[d]) return pa[d] < pb[d];
    }
    return a.index < b.index;
  });
  std::vector<Eigen::Vector3d> sorted;
  sorted.reserve(points.size());
  for (const Keyed& k : keyed) sorted.push_back(points[k.index]);
  return sorted;
}

}  // namespace

double mean_squared_z_difference(const std::vector<Eigen::Vector3d>& from, const KdTree& to) {
  if (from.empty() || to.size() == 0) {
    throw InvalidInput("contact difference: a contact area holds no point (expected at least one point per area)");
  }
  const std::vector<Eigen::Vector3d>& target = to.points();
  double sum = 0.0;
  for (const Eigen::Vector3d& p : from) {
    const double dz = p.z() - target[to.nearest(p).index].z();
    sum += dz * dz;
  }
  return sum / static_cast<double>(from.size());
}

double contact_difference(const KdTree& i, const KdTree& j) {
  // Eq. 3 queries the smaller set; equal sizes: i (the lower index) is the smaller.
  if (j.size() < i.size()) return mean_squared_z_difference(j.points(), i);
  return mean_squared_z_difference(i.points(), j);
}

double contact_difference(const ContactArea& i, const ContactArea& j) {
  if (i.points.empty() || j.points.empty()) {
    throw InvalidInput("contact difference: the contact area of " + (i.points.empty() ? i.describe() : j.describe()) +
                       " holds no point (expected at least one point)");
  }
  const KdTree tree_i(spatially_sorted(i.points));
  const KdTree tree_j(spatially_sorted(j.points));
  return contact_difference(tree_i, tree_j);
}

Eigen::MatrixXd difference_matrix(const std::vector<ContactArea>& areas, const DifferenceOptions& options) {
  const std::size_t n = areas.size();
  for (const ContactArea& area : areas) {
    if (area.points.empty()) {
      throw InvalidInput("difference matrix: the contact area of " + area.describe() +
                         " holds no point (expected at least one point)");
    }
  }
  unsigned threads = options.threads == 0 ? std::max(1U, std::thread::hardware_concurrency()) : options.threads;

  // Trees first (one per area), then every cell i < j independently.
  std::vector<KdTree> trees;
  trees.reserve(n);
  for (const ContactArea& area : areas) trees.emplace_back(spatially_sorted(area.points));

  std::vector<std::pair<std::size_t, std::size_t>> cells;
  cells.reserve(n * (n > 0 ? n - 1 : 0) / 2);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) cells.emplace_back(i, j);
  }
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, cells.size())));

  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      for (;;) {
        const std::size_t c = next.fetch_add(1);
        if (c >= cells.size()) return;
        const auto [i, j] = cells[c];
        const double gamma = contact_difference(trees[i], trees[j]);
        matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = gamma;
        matrix(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = gamma;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(cells.size());
    }
  };
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& thread : pool) thread.join();
  }
  if (failure) std::rethrow_exception(failure);
  return matrix;
}

}  // namespace tipforge
