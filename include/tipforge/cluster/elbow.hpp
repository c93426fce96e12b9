#pragma once
/// \file
/// Choice of the number of contact primitives K by the elbow method on the W(K) curve (paper §III-B,
/// DESIGN.md "Stage notes").

#include <string>
#include <vector>

namespace tipforge {

/// Options of `select_elbow_k`. Defaults are in the member initialisers.
struct ElbowOptions {
  /// The curve is flat when max W − min W ≤ flat_tolerance · max(|W|); then K = 1. Default 1e-9.
  double flat_tolerance = 1e-9;
  /// No point is an elbow when its normalised distance to the chord is ≤ this (a straight curve);
  /// then K = 1. Default 1e-9.
  double min_distance = 1e-9;
};

/// The elbow of a W(K) curve.
struct ElbowResult {
  /// Selected number of classes (1 … Kmax).
  int k = 1;
  /// distance[K−1]: distance of the normalised point (K, W(K)) to the chord between the first and
  /// the last point (both axes scaled to [0, 1]); 0 at the end points and for degenerate curves.
  std::vector<double> distance;
  /// How K was chosen: "elbow", "Kmax <= 2", "flat curve" or "straight curve".
  std::string reason;
};

/// Picks K as the point of the curve W(1) … W(Kmax) farthest from the chord between its end points,
/// with K mapped to [0, 1] by (K−1)/(Kmax−1) and W to [0, 1] by (W − min W)/(max W − min W). The
/// distance is unsigned, ties go to the smaller K.
/// Edge cases: Kmax ≤ 2 has no interior point, so K = 1 (reason "Kmax <= 2"); a flat curve (see
/// `ElbowOptions::flat_tolerance`) gives K = 1 ("flat curve"); when every interior point lies on
/// the chord (`ElbowOptions::min_distance`) there is no turning point and K = 1 ("straight curve").
/// \param w w[K−1] = W(K), e.g. `ClusteringSweep::w`.
/// \throws InvalidInput when `w` is empty or has a non-finite value, or an option is negative or nan
[[nodiscard]] ElbowResult select_elbow_k(const std::vector<double>& w, const ElbowOptions& options = {});

}  // namespace tipforge
