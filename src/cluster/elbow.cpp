// Elbow method: the point of the W(K) curve farthest from the chord between its end points.

#include "tipforge/cluster/elbow.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tipforge/core/errors.hpp"

namespace tipforge {

ElbowResult select_elbow_k(const std::vector<double>& w, const ElbowOptions& options) {
  if (w.empty()) throw InvalidInput("elbow: the W(K) curve is empty, expected W(1) ... W(Kmax) with Kmax >= 1");
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!std::isfinite(w[i])) {
      std::ostringstream msg;
      msg << "elbow: W(" << i + 1 << ") is " << w[i] << ", expected a finite value";
      throw InvalidInput(msg.str());
    }
  }
  if (!(options.flat_tolerance >= 0.0) || !(options.min_distance >= 0.0))
    throw InvalidInput("elbow options: flat_tolerance and min_distance must be >= 0");

  ElbowResult result;
  result.distance.assign(w.size(), 0.0);
  result.k = 1;
  if (w.size() <= 2) {
    result.reason = "Kmax <= 2";
    return result;
  }
  const auto extremes = std::minmax_element(w.begin(), w.end());
  const double lo = *extremes.first;
  const double hi = *extremes.second;
  const double range = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (range <= options.flat_tolerance * magnitude || range == 0.0) {
    result.reason = "flat curve";
    return result;
  }
  const auto last = static_cast<double>(w.size() - 1);
  const auto y = [&](std::size_t i) { return (w[i] - lo) / range; };
  // Chord from (0, y0) to (1, y1): distance of (x, y) is |(y1 − y0) x − (y − y0)| / sqrt(1 + (y1 − y0)²).
  const double y0 = y(0), dy = y(w.size() - 1) - y0;
  const double length = std::sqrt(1.0 + dy * dy);
  std::size_t best = 0;
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    const double x = static_cast<double>(i) / last;
    result.distance[i] = std::abs(dy * x - (y(i) - y0)) / length;
    if (result.distance[i] > result.distance[best] + 1e-12) best = i;
  }
  if (result.distance[best] <= options.min_distance) {
    result.reason = "straight curve";
    return result;
  }
  result.k = static_cast<int>(best) + 1;
  result.reason = "elbow";
  return result;
}

}  // namespace tipforge
