// Geometry of a pad that sinks into the body where the slot leaves room (docs/mounts.md, steps 2
// and 4): the slot's height over an x interval, the cut under the pad and the integral of a polyline.

#include "solid_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tipforge::solid_detail {

double polygon_top_over(const std::vector<Eigen::Vector2d>& polygon, double lo, double hi) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
    if (std::max(a.x(), b.x()) < lo || std::min(a.x(), b.x()) > hi) continue;
    if (a.x() == b.x()) {
      top = std::max({top, a.y(), b.y()});
      continue;
    }
    // y is linear along the edge, so its largest value on the clipped part is at a clipped end.
    const auto y_at = [&](double x) { return a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x()); };
    const double x0 = std::max(lo, std::min(a.x(), b.x()));
    const double x1 = std::min(hi, std::max(a.x(), b.x()));
    top = std::max({top, y_at(x0), y_at(x1)});
  }
  return top;
}

double offset_top_over(const std::vector<Eigen::Vector2d>& polygon, double lo, double hi, double radius) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
    const auto value = [&](double t) {
      const Eigen::Vector2d q = a + t * (b - a);
      const double d = std::max({0.0, lo - q.x(), q.x() - hi});
      return d > radius ? -std::numeric_limits<double>::infinity() : q.y() + std::sqrt(radius * radius - d * d);
    };
    // Along the edge the value is concave between the parameters where q.x crosses lo, hi and
    // lo − radius, hi + radius (y is linear, √(r² − d²) concave in a linear d): a ternary search
    // on each piece finds its largest value.
    std::vector<double> cuts = {0.0, 1.0};
    if (a.x() != b.x()) {
      for (const double x : {lo - radius, lo, hi, hi + radius}) {
        const double t = (x - a.x()) / (b.x() - a.x());
        if (t > 0 && t < 1) cuts.push_back(t);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      double l = cuts[c], r = cuts[c + 1];
      top = std::max({top, value(l), value(r)});
      if (!std::isfinite(value(0.5 * (l + r)))) continue;
      for (int iteration = 0; iteration < 100 && r - l > 1e-13; ++iteration) {
        const double m1 = l + (r - l) / 3, m2 = r - (r - l) / 3;
        if (value(m1) < value(m2))
          l = m1;
        else
          r = m2;
      }
      top = std::max(top, value(0.5 * (l + r)));
    }
  }
  return top;
}

double distance_to_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

double integrate_polyline(const std::vector<double>& xs, const std::vector<double>& values, double lo, double hi) {
  double total = 0;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double a = std::max(lo, xs[k]);
    const double b = std::min(hi, xs[k + 1]);
    if (!(b > a)) continue;
    const auto at = [&](double x) {
      return values[k] + (values[k + 1] - values[k]) * (x - xs[k]) / (xs[k + 1] - xs[k]);
    };
    total += 0.5 * (at(a) + at(b)) * (b - a);
  }
  return total;
}

TriangleMesh pad_cut_prism(const std::vector<double>& xs, const std::vector<double>& bottom_y, double top_y, double z0,
                           double z1) {
  // Counter-clockwise seen from +z: along the bottom toward +x, then back along the top.
  std::vector<Eigen::Vector2d> profile;
  profile.reserve(xs.size() + 2);
  for (std::size_t k = 0; k < xs.size(); ++k) profile.emplace_back(xs[k], bottom_y[k]);
  profile.emplace_back(xs.back(), top_y);
  profile.emplace_back(xs.front(), top_y);
  return make_prism(clean_polygon(std::move(profile)), z0, z1);
}

}  // namespace tipforge::solid_detail
