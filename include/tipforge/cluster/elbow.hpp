#pragma once
/// \file
/// Choice of the number of contact primitives K by the elbow method on the W(K) curve (paper §III-B,
/// docs/architecture.md, "Elbow").

#include <string>
#include <vector>

#include "tipforge/cluster/clustering.hpp"

namespace tipforge {

/// Options of `select_elbow_k`. Defaults are in the member initialisers.
struct ElbowOptions {
  /// The curve is flat when max W − min W ≤ flat_tolerance · max(|W|); then K = 1. Default 1e-9.
  double flat_tolerance = 1e-9;
  /// No point is an elbow when its normalised distance to the chord is ≤ this (a straight curve);
  /// then K = 1. Default 1e-9.
  double min_distance = 1e-9;
  /// `select_elbow_k(const ClusteringSweep&)` only: choose among the K whose W(K) is proven optimal
  /// (an unproven W(K) may be far from the true curve). When fewer than three are proven the whole
  /// curve is used and the reason says so. Default true.
  bool proven_only = true;
};

/// The elbow of a W(K) curve.
struct ElbowResult {
  /// Selected number of classes (1 … Kmax).
  int k = 1;
  /// distance[K−1]: distance of the normalised point (K, W(K)) to the chord between the first and
  /// the last point (both axes scaled to [0, 1]); 0 at the end points and for degenerate curves.
  std::vector<double> distance;
  /// How K was chosen: "elbow", "Kmax <= 2", "flat curve" or "straight curve"; for a sweep with
  /// unproven W(K), followed by "(proven W(K) only; K = … not proven, left out)" or "(from unproven
  /// W(K): only K = … proven)".
  std::string reason;
  /// K whose unproven W(K) the choice left out (their distance is 0).
  std::vector<int> left_out;
  /// K whose unproven W(K) the choice used.
  std::vector<int> unproven_used;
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

/// The elbow of a sweep's W(K) curve, by default over the proven-optimal K only
/// (`ElbowOptions::proven_only`): the chord then joins the first and last proven K and the x axis
/// maps K to (K − K_first)/(K_last − K_first).
/// \throws InvalidInput as the overload above, or when the sweep has fewer results than W values
[[nodiscard]] ElbowResult select_elbow_k(const ClusteringSweep& sweep, const ElbowOptions& options = {});

}  // namespace tipforge
