#include "tipforge/geometry/kd_tree.hpp"

#include "tipforge/core/errors.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace tipforge {
namespace {

/// nanoflann dataset adaptor over our point vector (the vector outlives the index: both live in Impl).
struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>* points = nullptr;

  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return (*points)[index][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;  // let nanoflann compute it
  }
};

using Metric = nanoflann::L2_Simple_Adaptor<double, PointsAdaptor, double, std::size_t>;
using Index = nanoflann::KDTreeSingleIndexAdaptor<Metric, PointsAdaptor, 3, std::size_t>;

/// Smallest double above d: nanoflann only offers points with dist < worstDist(), and we want
/// points at exactly the current bound too (ties by index, inclusive radius).
double just_above(double d) {
  return std::nextafter(d, std::numeric_limits<double>::infinity());
}

/// Lexicographic (distance, index) order: deterministic ties, lowest index first.
bool closer(double d_a, std::size_t i_a, double d_b, std::size_t i_b) {
  return d_a < d_b || (d_a == d_b && i_a < i_b);
}

/// k best neighbours ordered by (distance, index).
class KnnResult {
 public:
  explicit KnnResult(std::size_t k) : k_(k) { best_.reserve(k); }

  [[nodiscard]] std::size_t size() const { return best_.size(); }
  [[nodiscard]] bool full() const { return best_.size() == k_; }
  // NOLINTNEXTLINE(readability-identifier-naming): nanoflann result-set interface
  [[nodiscard]] double worstDist() const {
    return full() ? just_above(best_.back().squared_distance) : std::numeric_limits<double>::infinity();
  }
  // NOLINTNEXTLINE(readability-identifier-naming): nanoflann result-set interface
  bool addPoint(double dist, std::size_t index) {
    if (full() && !closer(dist, index, best_.back().squared_distance, best_.back().index)) return true;
    const auto pos =
        std::upper_bound(best_.begin(), best_.end(), Neighbor{index, dist}, [](const Neighbor& a, const Neighbor& b) {
          return closer(a.squared_distance, a.index, b.squared_distance, b.index);
        });
    if (full()) best_.pop_back();
    best_.insert(pos, Neighbor{index, dist});
    return true;
  }
  std::vector<Neighbor> take() { return std::move(best_); }

 private:
  std::size_t k_;
  std::vector<Neighbor> best_;
};

/// The single nearest point by (distance, index), without allocation and with the bound cached:
/// nanoflann asks for worstDist() at every node, so nearest() is ~1.4x faster than KnnResult(1).
class NearestResult {
 public:
  [[nodiscard]] std::size_t size() const { return found_ ? 1 : 0; }
  [[nodiscard]] bool full() const { return found_; }
  // NOLINTNEXTLINE(readability-identifier-naming): nanoflann result-set interface
  [[nodiscard]] double worstDist() const { return worst_; }
  // NOLINTNEXTLINE(readability-identifier-naming): nanoflann result-set interface
  bool addPoint(double dist, std::size_t index) {
    if (!found_ || closer(dist, index, best_.squared_distance, best_.index)) {
      best_ = Neighbor{index, dist};
      found_ = true;
      worst_ = just_above(dist);
    }
    return true;
  }
  [[nodiscard]] const Neighbor& best() const { return best_; }

 private:
  Neighbor best_;
  bool found_ = false;
  double worst_ = std::numeric_limits<double>::infinity();
};

/// Every point with squared distance ≤ bound (inclusive).
class RadiusResult {
 public:
  explicit RadiusResult(double squared_radius) : squared_radius_(squared_radius) {}

  [[nodiscard]] std::size_t size() const { return found_.size(); }
  [[nodiscard]] bool full() const { return true; }
  // NOLINTNEXTLINE(readability-identifier-naming): nanoflann result-set interface
  [[nodiscard]] double worstDist() const { return just_above(squared_radius_); }
  // NOLINTNEXTLINE(readability-identifier-naming): nanoflann result-set interface
  bool addPoint(double dist, std::size_t index) {
    if (dist <= squared_radius_) found_.push_back(Neighbor{index, dist});
    return true;
  }
  std::vector<Neighbor> take() {
    std::sort(found_.begin(), found_.end(), [](const Neighbor& a, const Neighbor& b) {
      return closer(a.squared_distance, a.index, b.squared_distance, b.index);
    });
    return std::move(found_);
  }

 private:
  double squared_radius_;
  std::vector<Neighbor> found_;
};

void require_finite_query(const Eigen::Vector3d& query, const char* what) {
  if (!query.allFinite()) throw InvalidInput(std::string("KdTree::") + what + ": query point is not finite");
}

}  // namespace

struct KdTree::Impl {
  std::vector<Eigen::Vector3d> points;
  PointsAdaptor adaptor;
  std::unique_ptr<Index> index;

  explicit Impl(std::vector<Eigen::Vector3d> pts) : points(std::move(pts)) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite()) {
        throw InvalidInput("KdTree: point " + std::to_string(i) + " is not finite (expected finite coordinates, mm)");
      }
    }
    adaptor.points = &points;
    if (!points.empty()) index = std::make_unique<Index>(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }

  template <class Result>
  void search(Result& result, const Eigen::Vector3d& query) const {
    if (!index) return;
    const double q[3] = {query.x(), query.y(), query.z()};
    index->findNeighbors(result, q, nanoflann::SearchParams(32, 0.0F, false));
  }
};

KdTree::KdTree(std::vector<Eigen::Vector3d> points) : impl_(std::make_unique<Impl>(std::move(points))) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&& other) noexcept = default;
KdTree& KdTree::operator=(KdTree&& other) noexcept = default;

std::size_t KdTree::size() const {
  return impl_->points.size();
}

const std::vector<Eigen::Vector3d>& KdTree::points() const {
  return impl_->points;
}

Neighbor KdTree::nearest(const Eigen::Vector3d& query) const {
  if (impl_->points.empty()) throw InvalidInput("KdTree::nearest: the tree holds no point (expected size() > 0)");
  require_finite_query(query, "nearest");
  NearestResult result;
  impl_->search(result, query);
  return result.best();
}

std::vector<Neighbor> KdTree::k_nearest(const Eigen::Vector3d& query, std::size_t k) const {
  require_finite_query(query, "k_nearest");
  k = std::min(k, impl_->points.size());
  if (k == 0) return {};
  KnnResult result(k);
  impl_->search(result, query);
  return result.take();
}

std::vector<Neighbor> KdTree::within_radius(const Eigen::Vector3d& query, double radius) const {
  require_finite_query(query, "within_radius");
  if (!(radius >= 0.0) || !std::isfinite(radius)) {
    throw InvalidInput("KdTree::within_radius: radius must be a finite number >= 0 mm, got " + std::to_string(radius));
  }
  RadiusResult result(radius * radius);
  impl_->search(result, query);
  return result.take();
}

}  // namespace tipforge
