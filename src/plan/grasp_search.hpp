#pragma once
// Private to the plan module: the search engine of plan_grasp (Algorithm 2). GraspSearch holds the
// state of one search (the grasp centres, each centre's ranking of collision-free candidates and
// its α*, β*, θ*, the least colliding candidates, the levels searched and the running totals) and
// exposes the algorithm's steps; plan_grasp (planner.cpp) calls them in order.

#include "grasp_context.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace tipforge::plan_detail {

/// One candidate (c1, c2, t, finger order) of the search.
struct Candidate {
  double cost = std::numeric_limits<double>::infinity();  ///< eq. 12 with the pad offsets, mm²
  int level = 0;                                          ///< level that found it
  int centre_index = 0;                                   ///< its grasp centre
  std::size_t task = 0;                                   ///< its line, in the level's task order
  int theta_index = 0;                                    ///< 2·(θ index) + finger order
  double alpha = 0;                                       ///< α of the line
  double beta = 0;                                        ///< β
  double theta = 0;                                       ///< θ of t
  bool swapped = false;                                   ///< tip1 at the line's far intersection
  Grasp grasp;                                            ///< reported orientation: tip1 at grasp.c1
  double offset1 = 0;                                     ///< δ of tip1 (at grasp.c1)
  double offset2 = 0;                                     ///< δ of tip2
  CollisionReport collision;                              ///< its check (when it reached one)
  /// Colliding: depth into a tip body (mm), or a large constant plus the cost for other pieces.
  double severity = 0;
};

/// One line of a level: its centre, direction and the θ values of its finger directions.
struct LineTask;

/// The running totals of a search, over every level and attempt.
struct SearchTotals {
  std::size_t hit_lines = 0;                                      ///< lines that met the mesh twice
  std::size_t reachable_lines = 0;                                ///< of those, passing eq. 11's line test
  std::size_t evaluations = 0;                                    ///< candidates evaluated
  std::size_t outside = 0;                                        ///< candidates whose pad opening missed Ω1 … Ω2
  double min_width = std::numeric_limits<double>::infinity();     ///< narrowest |c1 − c2| of a hit line
  double max_width = 0;                                           ///< widest
  double min_opening = std::numeric_limits<double>::infinity();   ///< narrowest pad opening of a candidate
  double max_opening = -std::numeric_limits<double>::infinity();  ///< widest
  std::size_t checks = 0;                                         ///< full collision checks
  std::size_t rejections = 0;                                     ///< candidates rejected for collisions
  double collision_seconds = 0;                                   ///< time in collision checks, summed over threads
};

/// The state and steps of one hierarchical search.
class GraspSearch {
 public:
  /// A search of `ctx` (which must outlive it), no centre yet.
  explicit GraspSearch(const GraspContext& ctx);

  /// The whole search (Alg. 2): each worthwhile attempt of `PlanOptions::restarts` adds its
  /// centres, then every level up to `PlanOptions::levels` is searched and narrowed.
  void run();

  /// Whether attempt `attempt` should run: always the first; a restart only while nothing
  /// collision-free was found and the opening range does not rule the object out altogether.
  [[nodiscard]] bool attempt_worthwhile(int attempt) const;
  /// Adds the attempt's grasp centres: the centroid first (attempt 0), then seeded points in a ball
  /// around it; a restart adds as many fresh points from the same generator.
  void add_centres(int attempt);
  /// Searches level `level` over the attempt's centres: every line of their ranges, in chunks whose
  /// pruning bound is each centre's K-th best cost before the chunk, merged in a fixed order.
  void search_level(int level, int attempt);
  /// Narrows the next level around each centre's best collision-free grasp so far (while it has
  /// none, around its least colliding one: a finer angle may clear the collision).
  void narrow();

  /// The best collision-free candidate over all centres, or null.
  [[nodiscard]] const Candidate* best_free() const;
  /// The `n` best collision-free candidates over all centres (each centre keeps its K best), best
  /// first in the ranking order.
  [[nodiscard]] std::vector<const Candidate*> best_free(std::size_t n) const;
  /// K, the collision-free candidates ranked per centre.
  [[nodiscard]] std::size_t kept() const { return keep_; }
  /// The least colliding candidate over all centres, or null.
  [[nodiscard]] const Candidate* least_colliding() const;
  /// The grasp centres so far, mm.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& centres() const { return centres_; }
  /// The running totals.
  [[nodiscard]] const SearchTotals& totals() const { return totals_; }
  /// The levels searched, in order; moved out.
  [[nodiscard]] std::vector<SearchLevel> take_levels() { return std::move(levels_); }

 private:
  [[nodiscard]] std::vector<LineTask> line_tasks(const SearchLevel& info) const;
  void search_chunk(const std::vector<LineTask>& tasks, std::size_t first, std::size_t last, int level,
                    SearchLevel& info);

  const GraspContext& ctx_;
  unsigned threads_ = 1;   // worker threads
  std::size_t keep_ = 1;   // K, ranked candidates per centre
  std::mt19937_64 rng_;    // the grasp centres' generator
  double spread_ = 0;      // radius of the ball of centres, mm
  std::size_t first_ = 0;  // first centre of the current attempt
  std::vector<Eigen::Vector3d> centres_;
  std::vector<std::vector<Candidate>> ranked_;       // per centre, best first, at most K
  std::vector<std::array<double, 3>> star_;          // α*, β*, θ* per centre
  std::vector<std::optional<Candidate>> colliding_;  // per centre, the least colliding
  std::optional<Candidate> least_colliding_;         // over all centres
  std::vector<SearchLevel> levels_;
  SearchTotals totals_;
};

/// Why a search found no candidate at all (none passed eq. 11 with large enough contact areas):
/// one sentence naming what ruled the object out (no hit, too large, too small, no antipodal pair,
/// every pad opening outside Ω1 … Ω2, areas too small), with the figures.
[[nodiscard]] std::string explain_no_candidate(const GraspContext& ctx, const SearchTotals& totals);

/// Why every candidate found collides, naming the least colliding piece.
[[nodiscard]] std::string explain_all_colliding(const SearchTotals& totals, std::size_t centres,
                                                const Candidate& least);

}  // namespace tipforge::plan_detail
