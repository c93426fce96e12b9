// The search engine of plan_grasp (Algorithm 2): the lines of a level, each line's candidates with
// the finger swap, the pad offsets, the early-stopped cost and the lazy collision check, and the
// deterministic merge into each centre's ranking.

#include "grasp_search.hpp"

#include "plan_internal.hpp"
#include "plan_support.hpp"

#include <algorithm>
#include <cmath>

namespace tipforge::plan_detail {
namespace {

/// Lines per chunk: the pruning bound is refreshed between chunks (fixed, so results do not depend
/// on the thread count).
constexpr std::size_t chunk_lines = 16;

/// Severity of a collision with a finger, knuckle, base or the other tip (worse than any tip-body depth).
constexpr double severity_other = 1e6;

std::vector<double> linspace(double lo, double hi, int n) {
  if (n == 1) return {0.5 * (lo + hi)};
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) v.push_back(lo + (hi - lo) * k / (n - 1));
  return v;
}

Eigen::Vector3d direction(double alpha, double beta) {
  return {std::cos(beta) * std::cos(alpha), std::cos(beta) * std::sin(alpha), std::sin(beta)};
}

/// t(θ) = cos θ·e_β + sin θ·e_α, orthogonal to d(α, β).
Eigen::Vector3d pointing(double alpha, double beta, double theta) {
  const Eigen::Vector3d e_alpha(-std::sin(alpha), std::cos(alpha), 0.0);
  const Eigen::Vector3d e_beta(-std::sin(beta) * std::cos(alpha), -std::sin(beta) * std::sin(alpha), std::cos(beta));
  return std::cos(theta) * e_beta + std::sin(theta) * e_alpha;
}

/// The ranking order: cost, then the search order (level, centre, line, θ), so ties are deterministic.
bool before(const Candidate& a, const Candidate& b) {
  if (a.cost != b.cost) return a.cost < b.cost;
  if (a.level != b.level) return a.level < b.level;
  if (a.centre_index != b.centre_index) return a.centre_index < b.centre_index;
  if (a.task != b.task) return a.task < b.task;
  return a.theta_index < b.theta_index;
}

/// Order of colliding candidates for the next level's centre: shallowest first, then the usual order.
bool less_severe(const Candidate& a, const Candidate& b) {
  if (a.severity != b.severity) return a.severity < b.severity;
  return before(a, b);
}

/// What one line gave: its record, its collision-free candidates within the bound, its least
/// colliding one (while its centre has no collision-free grasp) and its counts.
struct LineResult {
  SearchedLine line;
  std::vector<Candidate> candidates;
  std::optional<Candidate> best_colliding;
  std::size_t evaluated = 0;
  std::size_t pruned = 0;
  std::size_t checks = 0;
  std::size_t collided = 0;
  std::size_t outside = 0;    // candidates whose pad opening missed Ω1 … Ω2
  double min_opening = inf;   // narrowest pad opening of a candidate
  double max_opening = -inf;  // widest
  double collision_seconds = 0;
};

}  // namespace

/// One line of a level: its centre, direction and the θ values of its finger directions.
struct LineTask {
  int centre_index = 0;
  double alpha = 0;
  double beta = 0;
  std::vector<double> thetas;
};

namespace {

/// The candidates of one line g_c + s·d(α, β): its two extreme contacts, then for every θ the two
/// contact areas and, for each finger order, the pad offsets, eq. 11, the tip-body test, the cost
/// (stopped early past `bound`) and the collision check.
class LineSearch {
 public:
  /// `centre_least`: the centre's least colliding candidate before this chunk (null when none).
  LineSearch(const GraspContext& ctx, const LineTask& task, double bound, bool have_free, const Candidate* centre_least,
             int level, std::size_t task_index)
      : ctx_(ctx),
        task_(task),
        bound_(bound),
        have_free_(have_free),
        centre_least_(centre_least),
        level_(level),
        task_index_(task_index) {}

  LineResult run(const Eigen::Vector3d& centre) {
    out_.line.centre_index = task_.centre_index;
    out_.line.alpha_rad = task_.alpha;
    out_.line.beta_rad = task_.beta;
    if (!probe(centre)) return std::move(out_);
    hood1_ = gather(ctx_, c1_, z1_);
    hood2_ = gather(ctx_, c2_, -z1_);
    if (hood1_.area.size() < ctx_.min_points || hood2_.area.size() < ctx_.min_points) return std::move(out_);
    const bool same_tip = ctx_.tip1 == ctx_.tip2;
    for (std::size_t k = 0; k < task_.thetas.size(); ++k) {
      const Eigen::Vector3d t = pointing(task_.alpha, task_.beta, task_.thetas[k]);
      const RigidTransform f1 = frame_from_z_and_y(c1_, z1_, t);
      const RigidTransform f2 = frame_from_z_and_y(c2_, -z1_, t);
      area_in_frame(ctx_, hood1_, f1.rotation.col(0), f1.rotation.col(1), area1_);
      area_in_frame(ctx_, hood2_, f2.rotation.col(0), f2.rotation.col(1), area2_);
      if (area1_.size() < ctx_.min_points || area2_.size() < ctx_.min_points) continue;
      // Orientation 0: tip1 at c1, tip2 at c2; orientation 1 (the finger swap): tip1 at c2, tip2 at
      // c1. With the same tip on both fingers the swap is the same gripper turned half a turn about t.
      for (int o = 0; o < (same_tip ? 1 : 2); ++o) orientation(k, o == 1, f1, f2, t);
    }
    return std::move(out_);
  }

 private:
  /// The line's contacts and normals and eq. 11's line test; false when the line is skipped.
  bool probe(const Eigen::Vector3d& centre) {
    const std::vector<LineHit> hits = ctx_.object->tree->line_intersections(centre, direction(task_.alpha, task_.beta));
    if (hits.size() < 2) return false;
    c1_ = hits.front().point;
    c2_ = hits.back().point;
    width_ = (c2_ - c1_).norm();
    if (!(width_ > 0)) return false;
    SearchedLine& line = out_.line;
    line.hit = true;
    line.c1 = c1_;
    line.c2 = c2_;
    line.width_mm = width_;
    z1_ = (c2_ - c1_) / width_;
    n1_ = contact_normal(ctx_, c1_, z1_, hits.front().normal);
    n2_ = contact_normal(ctx_, c2_, -z1_, hits.back().normal);
    line.antipodal = (n1_ + n2_).norm();
    line.reachable =
        ctx_.line_min <= width_ && width_ <= ctx_.line_max && line.antipodal <= ctx_.options->antipodal_tolerance;
    return line.reachable;
  }

  /// One finger order at θ index k: tip1 at c1 (or at c2 when swapped).
  void orientation(std::size_t k, bool swapped, const RigidTransform& f1, const RigidTransform& f2,
                   const Eigen::Vector3d& t) {
    ++out_.evaluated;
    // Each tip sits at its pad offset on its area (PlanOptions::placement: touching, then pressed);
    // the pads must open to |c1 − c2| − δ(c1) − δ(c2) within Ω1 … Ω2 (eq. 11).
    const PlanOptions& options = *ctx_.options;
    const double offset_c1 =
        pad_offset(swapped ? *ctx_.tip2 : *ctx_.tip1, area1_, options.placement, options.pad_press_mm);
    const double offset_c2 =
        pad_offset(swapped ? *ctx_.tip1 : *ctx_.tip2, area2_, options.placement, options.pad_press_mm);
    const double opening = width_ - offset_c1 - offset_c2;
    out_.min_opening = std::min(out_.min_opening, opening);
    out_.max_opening = std::max(out_.max_opening, opening);
    if (!(ctx_.omega1 <= opening && opening <= ctx_.omega2)) {
      ++out_.outside;
      return;
    }
    // Cheap, exact rejection first: a cloud point inside a tip body. While the centre has no
    // collision-free grasp yet, colliding grasps are kept by how deep they reach into a body (the
    // next level narrows around the shallowest), without their γ.
    const double depth1 = body_depth(hood1_, f1, swapped ? ctx_.body2 : ctx_.body1, offset_c1, !have_free_);
    const double depth2 = body_depth(hood2_, f2, swapped ? ctx_.body1 : ctx_.body2, offset_c2, !have_free_);
    const double offset1 = swapped ? offset_c2 : offset_c1;  // tip1's
    const double offset2 = swapped ? offset_c1 : offset_c2;  // tip2's
    const bool body_collides = depth1 >= 0 || depth2 >= 0;
    if (body_collides && have_free_) {
      ++out_.collided;
      return;
    }
    // Without a bound (no collision-free grasp ranked yet) γ prunes nothing, and a grasp that
    // collides needs its γ only to rank it among the colliding ones: then the collision check
    // goes first (the same candidates are checked either way).
    const bool check_first = !body_collides && !std::isfinite(bound_);
    const double cost = body_collides || check_first ? inf : bounded_cost(swapped, offset1, offset2);
    if (!body_collides && !check_first && cost == inf) {
      ++out_.pruned;
      return;
    }
    Candidate c = candidate(k, swapped, cost, t, offset1, offset2);
    if (body_collides) {
      record_body_collision(c, swapped, depth1, depth2);
    } else {
      // Only grasps that could enter the ranking get the full (costlier) collision check.
      const Stopwatch watch;
      c.collision = check_collision(ctx_, c.grasp, c.offset1, c.offset2, false);
      out_.collision_seconds += watch.seconds();
      if (c.collision.checked) ++out_.checks;
    }
    if (check_first && !c.collision.collides) {
      // Summed by index against the line's own K-th best: an exact γ is the unlimited one to the
      // bit, and a grasp past it cannot enter its centre's K best (the line's are merged first).
      c.cost = bounded_cost(swapped, offset1, offset2, line_bound(), GammaOrder::index);
      if (c.cost == inf) return;
    }
    if (c.collision.collides) {
      ++out_.collided;
      if (check_first && !ranks_colliding(c, swapped)) return;
      if (!body_collides) c.severity = severity_other + c.cost;
      if (!have_free_ && (!out_.best_colliding || less_severe(c, *out_.best_colliding))) out_.best_colliding = c;
      return;
    }
    out_.candidates.push_back(c);
  }

  /// For a grasp colliding with a gripper piece, found before its γ (check_first): whether it may
  /// become the line's least colliding one (severity_other + γ), with c.cost set when it may.
  /// Not once a collision-free grasp is ranked, nor after a tip-body collision (always less
  /// severe), nor when γ provably exceeds the least colliding one's (summed by index, an exact γ
  /// is the one the ranking always used; the slack lies far above rounding).
  /// The centre's least colliding candidate before this chunk counts as well: a grasp that cannot
  /// beat it cannot change the centre's (nor the search's) least colliding one, whichever the
  /// line's is.
  [[nodiscard]] bool ranks_colliding(Candidate& c, bool swapped) const {
    if (have_free_) return false;
    const std::optional<Candidate>& least = out_.best_colliding;
    if (least && least->severity < severity_other) return false;
    const Candidate* centre = ctx_.shared_limits ? centre_least_ : nullptr;
    if (centre != nullptr && centre->severity < severity_other) return false;
    double limit = least ? slack_limit(least->cost) : inf;
    if (centre != nullptr) limit = std::min(limit, slack_limit(centre->cost));
    c.cost = bounded_cost(swapped, c.offset1, c.offset2, limit, GammaOrder::index);
    return c.cost != inf;
  }

  /// A limit on γ that keeps every cost equal to `cost` exact (the slack lies far above rounding).
  static double slack_limit(double cost) { return cost * (1 + 1e-9) + 1e-12; }

  /// The K-th best cost of this line's collision-free candidates so far (with slack), or +∞.
  [[nodiscard]] double line_bound() const {
    const std::size_t keep = static_cast<std::size_t>(ctx_.options->ranked_candidates);
    if (!ctx_.shared_limits || out_.candidates.size() < keep) return inf;
    thread_local std::vector<double> costs;
    costs.clear();
    for (const Candidate& k : out_.candidates) costs.push_back(k.cost);
    std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(keep - 1), costs.end());
    return slack_limit(costs[keep - 1]);
  }

  /// γ(τ1, C at tip1) + γ(τ2, C at tip2) of eq. 12, or +∞ once it provably exceeds the bound.
  [[nodiscard]] double bounded_cost(bool swapped, double offset1, double offset2) const {
    return bounded_cost(swapped, offset1, offset2, bound_);
  }
  /// The same against `bound`, summed in `order`.
  [[nodiscard]] double bounded_cost(bool swapped, double offset1, double offset2, double bound,
                                    GammaOrder order = GammaOrder::farthest_first) const {
    const std::vector<Eigen::Vector3d>& first = swapped ? area2_ : area1_;
    const std::vector<Eigen::Vector3d>& second = swapped ? area1_ : area2_;
    return pair_gamma_bounded(*ctx_.tip1, first, offset1, *ctx_.tip2, second, offset2, bound, order);
  }

  /// The candidate at θ index k in the reported orientation (tip1 at grasp.c1).
  [[nodiscard]] Candidate candidate(std::size_t k, bool swapped, double cost, const Eigen::Vector3d& t, double offset1,
                                    double offset2) const {
    Candidate c;
    c.swapped = swapped;
    c.cost = cost;
    c.level = level_;
    c.centre_index = task_.centre_index;
    c.task = task_index_;
    c.theta_index = 2 * static_cast<int>(k) + (swapped ? 1 : 0);
    c.alpha = task_.alpha;
    c.beta = task_.beta;
    c.theta = task_.thetas[k];
    c.grasp.c1 = swapped ? c2_ : c1_;
    c.grasp.c2 = swapped ? c1_ : c2_;
    c.grasp.n1 = swapped ? n2_ : n1_;
    c.grasp.n2 = swapped ? n1_ : n2_;
    c.grasp.t = t;
    c.grasp.label = "planned";
    c.grasp.automatic = true;
    c.offset1 = offset1;
    c.offset2 = offset2;
    return c;
  }

  /// Marks a candidate whose tip body holds object points as colliding, by its deeper body.
  void record_body_collision(Candidate& c, bool swapped, double depth1, double depth2) const {
    c.collision.checked = true;
    c.collision.collides = true;
    const bool at_c1 = depth1 >= depth2;          // the body hit deeper sits at the line's c1 …
    const int finger = at_c1 != swapped ? 1 : 2;  // … which is finger 1 unless swapped
    c.collision.piece =
        "finger " + std::to_string(finger) + ": tip " + (finger == 1 ? ctx_.tip1->name : ctx_.tip2->name) + " body";
    c.collision.depth_mm = std::max(depth1, depth2);
    c.severity = c.collision.depth_mm;
  }

  const GraspContext& ctx_;
  const LineTask& task_;
  double bound_;
  bool have_free_;
  const Candidate* centre_least_;
  int level_;
  std::size_t task_index_;
  LineResult out_;
  Eigen::Vector3d c1_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d c2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d n1_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d n2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d z1_ = Eigen::Vector3d::Zero();  // c1 → c2, unit
  double width_ = 0;
  Neighbourhood hood1_;
  Neighbourhood hood2_;
  std::vector<Eigen::Vector3d> area1_;
  std::vector<Eigen::Vector3d> area2_;
};

}  // namespace

GraspSearch::GraspSearch(const GraspContext& ctx)
    : ctx_(ctx),
      threads_(resolve_thread_count(ctx.options->threads)),
      keep_(static_cast<std::size_t>(ctx.options->ranked_candidates)),
      rng_(ctx.options->seed),
      spread_(ctx.options->centre_spread * (ctx.object->box.max() - ctx.object->box.min()).norm()) {}

void GraspSearch::run() {
  const PlanOptions& options = *ctx_.options;
  for (int attempt = 0; attempt <= options.restarts && attempt_worthwhile(attempt); ++attempt) {
    add_centres(attempt);
    for (int level = 1; level <= options.levels; ++level) {
      search_level(level, attempt);
      narrow();
    }
  }
}

bool GraspSearch::attempt_worthwhile(int attempt) const {
  if (attempt == 0) return true;
  if (best_free() != nullptr) return false;
  return !(totals_.hit_lines > 0 && (totals_.min_width > ctx_.line_max || totals_.max_width < ctx_.line_min));
}

void GraspSearch::add_centres(int attempt) {
  first_ = centres_.size();
  if (attempt == 0) centres_.push_back(ctx_.object->centroid);
  while (centres_.size() < first_ + static_cast<std::size_t>(ctx_.options->centre_count)) {
    const Eigen::Vector3d u(2 * unit_uniform(rng_) - 1, 2 * unit_uniform(rng_) - 1, 2 * unit_uniform(rng_) - 1);
    if (u.squaredNorm() > 1.0) continue;
    centres_.push_back(ctx_.object->centroid + spread_ * u);
  }
  ranked_.resize(centres_.size());
  star_.resize(centres_.size(), {0.0, 0.0, 0.0});
  colliding_.resize(centres_.size());
}

std::vector<LineTask> GraspSearch::line_tasks(const SearchLevel& info) const {
  const int iterations = ctx_.options->iterations;
  std::vector<LineTask> tasks;
  for (std::size_t c = first_; c < centres_.size(); ++c) {
    const auto& [a_star, b_star, t_star] = star_[c];
    const std::vector<double> alphas =
        linspace(a_star - info.alpha_half_range_rad, a_star + info.alpha_half_range_rad, iterations);
    const std::vector<double> betas =
        linspace(b_star - info.alpha_half_range_rad, b_star + info.alpha_half_range_rad, iterations);
    std::vector<double> thetas;
    if (info.level == 1) {
      // The full turn without its duplicate end.
      for (int k = 0; k < iterations; ++k) thetas.push_back(-pi + 2 * pi * k / iterations);
    } else {
      thetas = linspace(t_star - info.theta_half_range_rad, t_star + info.theta_half_range_rad, iterations);
    }
    for (const double a : alphas) {
      for (const double b : betas) tasks.push_back(LineTask{static_cast<int>(c), a, b, thetas});
    }
  }
  return tasks;
}

void GraspSearch::search_level(int level, int attempt) {
  SearchLevel info;
  info.level = level;
  info.attempt = attempt;
  info.alpha_half_range_rad = pi / (2 * std::pow(ctx_.options->kappa, level - 1));
  info.theta_half_range_rad = pi / std::pow(ctx_.options->kappa, level - 1);
  info.best_cost_mm2 = inf;
  const std::vector<LineTask> tasks = line_tasks(info);
  for (std::size_t first = 0; first < tasks.size(); first += chunk_lines) {
    search_chunk(tasks, first, std::min(tasks.size(), first + chunk_lines), level, info);
  }
  totals_.evaluations += info.candidates;
  levels_.push_back(std::move(info));
}

void GraspSearch::search_chunk(const std::vector<LineTask>& tasks, std::size_t first, std::size_t last, int level,
                               SearchLevel& info) {
  std::vector<double> bounds(centres_.size(), inf);
  std::vector<char> have_free(centres_.size(), 0);
  for (std::size_t c = first_; c < centres_.size(); ++c) {
    if (ranked_[c].size() >= keep_) bounds[c] = ranked_[c][keep_ - 1].cost;
    have_free[c] = ranked_[c].empty() ? 0 : 1;
  }
  std::vector<LineResult> results(last - first);
  parallel_for(last - first, threads_, [&](std::size_t i) {
    const LineTask& task = tasks[first + i];
    const auto c = static_cast<std::size_t>(task.centre_index);
    const Candidate* least = colliding_[c] ? &*colliding_[c] : nullptr;
    results[i] = LineSearch(ctx_, task, bounds[c], have_free[c] != 0, least, level, first + i).run(centres_[c]);
  });
  // Merged in line order, whatever the thread count.
  for (LineResult& r : results) {
    const auto c = static_cast<std::size_t>(r.line.centre_index);
    std::vector<Candidate>& list = ranked_[c];
    for (const Candidate& cand : r.candidates) {
      info.best_cost_mm2 = std::min(info.best_cost_mm2, cand.cost);
      if (list.size() >= keep_ && !before(cand, list.back())) continue;
      list.insert(std::upper_bound(list.begin(), list.end(), cand, before), cand);
      if (list.size() > keep_) list.pop_back();
    }
    if (r.best_colliding) {
      if (!least_colliding_ || less_severe(*r.best_colliding, *least_colliding_)) least_colliding_ = r.best_colliding;
      if (!colliding_[c] || less_severe(*r.best_colliding, *colliding_[c])) colliding_[c] = r.best_colliding;
    }
    info.candidates += r.evaluated;
    info.pruned += r.pruned;
    info.outside_range += r.outside;
    info.collision_checks += r.checks;
    info.collisions += r.collided;
    totals_.outside += r.outside;
    totals_.min_opening = std::min(totals_.min_opening, r.min_opening);
    totals_.max_opening = std::max(totals_.max_opening, r.max_opening);
    totals_.checks += r.checks;
    totals_.rejections += r.collided;
    totals_.collision_seconds += r.collision_seconds;
    if (r.line.hit) {
      ++totals_.hit_lines;
      totals_.min_width = std::min(totals_.min_width, r.line.width_mm);
      totals_.max_width = std::max(totals_.max_width, r.line.width_mm);
    }
    if (r.line.reachable) ++totals_.reachable_lines;
    info.lines.push_back(r.line);
  }
}

void GraspSearch::narrow() {
  for (std::size_t c = first_; c < centres_.size(); ++c) {
    const Candidate* pick = !ranked_[c].empty() ? &ranked_[c].front() : colliding_[c] ? &*colliding_[c] : nullptr;
    if (pick != nullptr) star_[c] = {pick->alpha, pick->beta, pick->theta};
  }
}

const Candidate* GraspSearch::best_free() const {
  const Candidate* chosen = nullptr;
  for (const std::vector<Candidate>& list : ranked_) {
    if (!list.empty() && (chosen == nullptr || before(list.front(), *chosen))) chosen = &list.front();
  }
  return chosen;
}

std::vector<const Candidate*> GraspSearch::best_free(std::size_t n) const {
  std::vector<const Candidate*> all;
  for (const std::vector<Candidate>& list : ranked_) {
    for (const Candidate& c : list) all.push_back(&c);
  }
  std::sort(all.begin(), all.end(), [](const Candidate* a, const Candidate* b) { return before(*a, *b); });
  if (all.size() > n) all.resize(n);
  return all;
}

const Candidate* GraspSearch::least_colliding() const {
  return least_colliding_ ? &*least_colliding_ : nullptr;
}

std::string explain_no_candidate(const GraspContext& ctx, const SearchTotals& totals) {
  const std::string range = "Ω1 … Ω2 = " + num(ctx.omega1) + " … " + num(ctx.omega2) + " mm";
  const std::string offsets = "pad offsets of these tips " + num(ctx.line_min - ctx.omega1) + " … " +
                              num(ctx.line_max - ctx.omega2) + " mm in sum";
  const bool all_outside = totals.outside > 0 && totals.outside == totals.evaluations;
  if (totals.hit_lines == 0) {
    return "no line through the grasp centres meets the object twice (an open or flat mesh?)";
  }
  if (totals.min_width > ctx.line_max) {
    return "the object is too large for the opening range: every line searched crosses it over at least " +
           num(totals.min_width) + " mm, more than Ω2 plus the largest " + offsets + " (" + range + ")";
  }
  if (totals.max_width < ctx.line_min) {
    return "the object is too small for the opening range: every line searched crosses it over at most " +
           num(totals.max_width) + " mm, less than Ω1 plus the smallest " + offsets + " (" + range + ")";
  }
  if (totals.reachable_lines == 0) {
    return "no line searched has an antipodal contact pair (|n1 + n2| ≤ ε = " + num(ctx.options->antipodal_tolerance) +
           ") with a width in " + num(ctx.line_min) + " … " + num(ctx.line_max) + " mm (" + range + ", " + offsets +
           ")";
  }
  if (all_outside && totals.min_opening > ctx.omega2) {
    return "the object is too large for the opening range with these pads: every candidate's pad opening "
           "|c1 − c2| − δ1 − δ2 is at least " +
           num(totals.min_opening) + " mm, more than Ω2 (" + range + ")";
  }
  if (all_outside && totals.max_opening < ctx.omega1) {
    return "the object is too small for the opening range with these pads: every candidate's pad opening "
           "|c1 − c2| − δ1 − δ2 is at most " +
           num(totals.max_opening) + " mm, less than Ω1 (" + range + ")";
  }
  if (all_outside) {
    return "no candidate's pad opening |c1 − c2| − δ1 − δ2 lies in " + range + " (they span " +
           num(totals.min_opening) + " … " + num(totals.max_opening) + " mm)";
  }
  return "no reachable line has contact areas of at least " + std::to_string(ctx.min_points) +
         " points on both fingers";
}

std::string explain_all_colliding(const SearchTotals& totals, std::size_t centres, const Candidate& least) {
  return "every reachable grasp tried collides with the gripper or the other tip (" +
         std::to_string(totals.rejections) + " rejected from " + std::to_string(centres) +
         " grasp centres; the least colliding: " + least.collision.piece + ")";
}

}  // namespace tipforge::plan_detail
