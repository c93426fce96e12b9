// Elbow method: the point of the W(K) curve farthest from the chord between its end points.

#include "tipforge/cluster/elbow.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

void check(const std::vector<double>& w, const ElbowOptions& options) {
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
}

// The elbow over the points (K, W(K)) for K in `ks` (increasing); `w` holds W(1) … W(Kmax).
ElbowResult elbow_of(const std::vector<int>& ks, const std::vector<double>& w, const ElbowOptions& options) {
  ElbowResult result;
  result.distance.assign(w.size(), 0.0);
  result.k = 1;
  if (ks.size() <= 2) {
    result.reason = "Kmax <= 2";
    return result;
  }
  const auto wk = [&](int k) { return w[static_cast<std::size_t>(k) - 1]; };
  double lo = wk(ks.front()), hi = lo;
  for (int k : ks) lo = std::min(lo, wk(k)), hi = std::max(hi, wk(k));
  const double range = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (range <= options.flat_tolerance * magnitude || range == 0.0) {
    result.reason = "flat curve";
    return result;
  }
  const auto span = static_cast<double>(ks.back() - ks.front());
  const auto y = [&](int k) { return (wk(k) - lo) / range; };
  // Chord from (0, y0) to (1, y1): distance of (x, y) is |(y1 − y0) x − (y − y0)| / sqrt(1 + (y1 − y0)²).
  const double y0 = y(ks.front()), dy = y(ks.back()) - y0;
  const double length = std::sqrt(1.0 + dy * dy);
  int best = ks.front();
  for (std::size_t i = 1; i + 1 < ks.size(); ++i) {
    const int k = ks[i];
    const double x = static_cast<double>(k - ks.front()) / span;
    const auto at = static_cast<std::size_t>(k) - 1;
    result.distance[at] = std::abs(dy * x - (y(k) - y0)) / length;
    if (result.distance[at] > result.distance[static_cast<std::size_t>(best) - 1] + 1e-12) best = k;
  }
  if (result.distance[static_cast<std::size_t>(best) - 1] <= options.min_distance) {
    result.reason = "straight curve";
    return result;
  }
  result.k = best;
  result.reason = "elbow";
  return result;
}

std::string list_of(const std::vector<int>& ks) {
  std::string s;
  for (int k : ks) s += (s.empty() ? "" : ", ") + std::to_string(k);
  return s;
}

}  // namespace

ElbowResult select_elbow_k(const std::vector<double>& w, const ElbowOptions& options) {
  check(w, options);
  std::vector<int> ks(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) ks[i] = static_cast<int>(i) + 1;
  return elbow_of(ks, w, options);
}

ElbowResult select_elbow_k(const ClusteringSweep& sweep, const ElbowOptions& options) {
  check(sweep.w, options);
  if (sweep.results.size() < sweep.w.size()) throw InvalidInput("elbow: the sweep has fewer results than W(K) values");
  std::vector<int> all, proven, unproven;
  for (std::size_t i = 0; i < sweep.w.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    all.push_back(k);
    (sweep.results[i].optimal ? proven : unproven).push_back(k);
  }
  if (!options.proven_only || unproven.empty()) {
    ElbowResult r = elbow_of(all, sweep.w, options);
    if (!unproven.empty()) r.unproven_used = unproven;
    return r;
  }
  if (proven.size() >= 3) {
    ElbowResult r = elbow_of(proven, sweep.w, options);
    r.left_out = unproven;
    r.reason += " (proven W(K) only; K = " + list_of(unproven) + " not proven, left out)";
    return r;
  }
  // Too few proven points for a turning point: the elbow of the whole curve, and say so.
  ElbowResult r = elbow_of(all, sweep.w, options);
  r.unproven_used = unproven;
  r.reason += " (from unproven W(K): only K = " + list_of(proven) + " proven)";
  return r;
}

}  // namespace tipforge
