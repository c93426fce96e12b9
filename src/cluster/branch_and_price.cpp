// Branch-and-price for min-sum clustering into exactly K classes (docs/design-notes.md,
// "Clustering bound").
//
// Set-partitioning relaxation: a column is a class S with cost c(S) = Σ pairs inside S (half
// objective), constraints "every area in exactly one class" (duals π_i) and "exactly K classes"
// (dual μ). The master LP (master_lp.hpp) is grown by column generation; pricing (pricing.hpp) finds
// the class of largest g(S) = π(S) − c(S), i.e. of most negative reduced cost −g(S) − μ.
//
// Bound: for ANY multipliers π, μ and every fractional partition x (Σ x_S = K),
//   Σ c(S) x_S = Σ π_i + K μ + Σ x_S (c(S) − π(S) − μ) ≥ Σ π_i + K μ − K max(0, max_S g(S) + μ),
// so the bound holds whatever accuracy the LP solver reached, as long as max g is bounded exactly
// (the exact pricer, or its bound when a budget stopped it). At convergence it is the LP optimum.
//
// Branching (Ryan–Foster): a pair i, j with Σ_{S ∋ i, j} x_S fractional; children keep i, j
// together (contracted into one pricing group) or apart (a pricing conflict). Nodes are taken best
// bound first, so the global bound is the smallest open node bound.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <set>

#include "cluster_internal.hpp"
#include "master_lp.hpp"
#include "pricing.hpp"

namespace tipforge::cluster_detail {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr double prune_tolerance = 1e-9;  // relative: a node whose bound is this close to the best is done
constexpr int columns_per_round = 16;
// Cap of the central duals' common slack, relative to the master's optimum per area (it only keeps
// that LP bounded; measured slacks stay below it).
constexpr double central_slack_cap = 0.1;

struct Branch {
  int i, j;
  bool together;
};

struct Node {
  std::vector<Branch> branches;
  double lb;
  std::int64_t id;
};

struct NodeOrder {
  bool operator()(const Node& a, const Node& b) const { return a.lb != b.lb ? a.lb > b.lb : a.id > b.id; }
};

struct Column {
  std::vector<int> members;  // sorted area indices
  std::vector<char> in;      // membership flags
  double cost;               // half cost
};

// Areas grouped by "together" branches; conflicts between groups from "apart" branches.
struct Grouping {
  std::vector<int> group_of;
  std::vector<std::vector<int>> members;
  std::vector<std::pair<int, int>> apart;  // group pairs
};

Grouping make_grouping(int n, const std::vector<Branch>& branches) {
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)];
    return a;
  };
  for (const Branch& b : branches)
    if (b.together) {
      const int x = find(b.i), y = find(b.j);
      parent[static_cast<std::size_t>(std::max(x, y))] = std::min(x, y);
    }
  Grouping g;
  g.group_of.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> index_of_root(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (index_of_root[static_cast<std::size_t>(r)] < 0) {
      index_of_root[static_cast<std::size_t>(r)] = static_cast<int>(g.members.size());
      g.members.emplace_back();
    }
    g.group_of[static_cast<std::size_t>(i)] = index_of_root[static_cast<std::size_t>(r)];
    g.members[static_cast<std::size_t>(g.group_of[static_cast<std::size_t>(i)])].push_back(i);
  }
  for (const Branch& b : branches)
    if (!b.together)
      g.apart.emplace_back(g.group_of[static_cast<std::size_t>(b.i)], g.group_of[static_cast<std::size_t>(b.j)]);
  return g;
}

bool compatible(const Column& c, const std::vector<Branch>& branches) {
  for (const Branch& b : branches) {
    const bool a = c.in[static_cast<std::size_t>(b.i)] != 0, d = c.in[static_cast<std::size_t>(b.j)] != 0;
    if (b.together ? a != d : a && d) return false;
  }
  return true;
}

class BranchAndPrice {
 public:
  BranchAndPrice(const Eigen::MatrixXd& s, int k, const std::vector<int>& initial, Budget& budget,
                 const ProgressFn& progress, std::int64_t stabilise_after_nodes, double dual_smoothing)
      : s_(s),
        n_(static_cast<int>(s.rows())),
        k_(k),
        budget_(budget),
        progress_(progress),
        stabilise_after_(stabilise_after_nodes),
        stabilise_(stabilise_after_nodes == 0),
        smoothing_(std::clamp(dual_smoothing, 0.0, 0.99)) {
    best_ = initial;
    ub_ = half_objective(s, initial);
    big_m_ = 1.0 + 2.0 * s.sum();
    for (const std::vector<int>& members : classes_of(initial)) add_to_pool(members);
  }

  SearchOutcome run(BranchAndPriceStats& stats);

 private:
  struct NodeOutcome {
    double lb = -infinity;
    bool stopped = false;
    bool resolved = false;  // pruned by bound or integral
    std::pair<int, int> pair{-1, -1};
  };

  std::vector<std::vector<int>> classes_of(const std::vector<int>& a) const {
    std::vector<std::vector<int>> classes(static_cast<std::size_t>(k_));
    for (int i = 0; i < n_; ++i) classes[static_cast<std::size_t>(a[static_cast<std::size_t>(i)])].push_back(i);
    return classes;
  }

  double class_cost(const std::vector<int>& members) const {
    double c = 0.0;
    for (std::size_t a = 1; a < members.size(); ++a)
      for (std::size_t b = 0; b < a; ++b) c += s_(members[a], members[b]);
    return c;
  }

  // Adds a class to the pool unless present; returns its index or −1 when already there.
  int add_to_pool(std::vector<int> members) {
    std::sort(members.begin(), members.end());
    if (!seen_.insert(members).second) return -1;
    Column c;
    c.in.assign(static_cast<std::size_t>(n_), 0);
    for (int m : members) c.in[static_cast<std::size_t>(m)] = 1;
    c.cost = class_cost(members);
    c.members = std::move(members);
    pool_.push_back(std::move(c));
    return static_cast<int>(pool_.size()) - 1;
  }

  [[nodiscard]] bool closed(double lb) const { return lb >= ub_ - prune_tolerance * std::abs(ub_); }

  // What one pricing round of a node led to.
  enum class Round { added, closed, stopped, converged, check_vertex, mispriced };

  PricingProblem pricing_problem(const Grouping& g, const MasterSolution& sol) const;
  MasterSolution central_or_vertex(const MasterSolution& sol, const std::vector<int>& in_lp) const;
  MasterSolution smoothed(const MasterSolution& centre) const;
  double lagrangian_bound(const MasterSolution& duals, double max_g) const;
  Round price_round(const Grouping& g, const MasterSolution& sol, bool central, MasterLp& lp, std::vector<int>& in_lp,
                    NodeOutcome& out);
  NodeOutcome solve_node(const Node& node);
  bool add_priced(const Grouping& g, const PricingResult& r, MasterLp& lp, std::vector<int>& in_lp);
  void use_solution(const MasterSolution& sol, const std::vector<int>& in_lp, NodeOutcome& out);
  void try_partition(std::vector<int> a);

  // The classes of the LP solution's support as group sets: starts of the heuristic pricing.
  std::vector<std::vector<int>> support_groups(const Grouping& g, const MasterSolution& sol,
                                               const std::vector<int>& in_lp) const {
    std::vector<std::vector<int>> starts;
    for (std::size_t c = 0; c < in_lp.size(); ++c) {
      if (sol.x[c] <= 1e-9) continue;
      std::vector<int> groups;
      for (int m : pool_[static_cast<std::size_t>(in_lp[c])].members)
        groups.push_back(g.group_of[static_cast<std::size_t>(m)]);
      std::sort(groups.begin(), groups.end());
      groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
      starts.push_back(std::move(groups));
    }
    return starts;
  }

  const Eigen::MatrixXd& s_;
  int n_, k_;
  Budget& budget_;
  const ProgressFn& progress_;
  std::vector<int> best_;
  double ub_;
  double big_m_;
  std::vector<Column> pool_;
  std::set<std::vector<int>> seen_;
  std::int64_t lp_solves_ = 0;
  double root_lb_ = -infinity;
  std::int64_t stabilise_after_;  // ClusteringOptions::stabilise_after_nodes
  bool stabilise_;                // price at central duals (set once an exact pricing search was long)
  double smoothing_;              // ClusteringOptions::dual_smoothing
  // The duals of the best bound of the node being solved (empty before its first exact pricing).
  MasterSolution best_duals_;
  double best_duals_bound_ = -infinity;
};

PricingProblem BranchAndPrice::pricing_problem(const Grouping& g, const MasterSolution& sol) const {
  PricingProblem pr;
  pr.n = static_cast<int>(g.members.size());
  const auto m = static_cast<std::size_t>(pr.n);
  pr.weight.assign(m, 0.0);
  pr.pair.assign(m * m, 0.0);
  pr.conflict.assign(m * m, 0);
  for (int i = 0; i < n_; ++i) {
    const auto gi = static_cast<std::size_t>(g.group_of[static_cast<std::size_t>(i)]);
    pr.weight[gi] += sol.pi[static_cast<std::size_t>(i)];
    for (int j = 0; j < i; ++j) {
      const auto gj = static_cast<std::size_t>(g.group_of[static_cast<std::size_t>(j)]);
      if (gi == gj) {
        pr.weight[gi] -= s_(i, j);
      } else {
        pr.pair[gi * m + gj] += s_(i, j);
        pr.pair[gj * m + gi] += s_(i, j);
      }
    }
  }
  for (const auto& [a, b] : g.apart) {
    pr.conflict[static_cast<std::size_t>(a) * m + static_cast<std::size_t>(b)] = 1;
    pr.conflict[static_cast<std::size_t>(b) * m + static_cast<std::size_t>(a)] = 1;
  }
  pr.sort_rows();
  return pr;
}

// Expands priced group sets to areas, adds the new ones to pool and LP; false when none was new.
bool BranchAndPrice::add_priced(const Grouping& g, const PricingResult& r, MasterLp& lp, std::vector<int>& in_lp) {
  bool added = false;
  for (const std::vector<int>& set : r.sets) {
    std::vector<int> members;
    for (int group : set)
      for (int i : g.members[static_cast<std::size_t>(group)]) members.push_back(i);
    const int index = add_to_pool(members);
    if (index < 0) continue;
    lp.add_column(pool_[static_cast<std::size_t>(index)].members, pool_[static_cast<std::size_t>(index)].cost);
    in_lp.push_back(index);
    added = true;
  }
  return added;
}

// A partition with exactly K classes from a fractional solution: the disjoint columns of largest
// value first, leftover areas to their cheapest class (or a new one while fewer than K), then
// local search.
void BranchAndPrice::use_solution(const MasterSolution& sol, const std::vector<int>& in_lp, NodeOutcome& out) {
  std::vector<std::pair<double, int>> ranked;
  for (std::size_t c = 0; c < in_lp.size(); ++c)
    if (sol.x[c] > 1e-9) ranked.emplace_back(-sol.x[c], in_lp[c]);
  std::sort(ranked.begin(), ranked.end());
  std::vector<int> a(static_cast<std::size_t>(n_), -1);
  int classes = 0;
  bool integral = sol.artificial < 1e-9;
  for (const auto& [neg_x, index] : ranked) {
    if (-neg_x < 1.0 - 1e-9) integral = false;
    const Column& c = pool_[static_cast<std::size_t>(index)];
    if (classes == k_) break;
    if (std::any_of(c.members.begin(), c.members.end(), [&](int m) { return a[static_cast<std::size_t>(m)] >= 0; }))
      continue;
    for (int m : c.members) a[static_cast<std::size_t>(m)] = classes;
    ++classes;
  }
  for (int i = 0; i < n_; ++i) {
    if (a[static_cast<std::size_t>(i)] >= 0) continue;
    if (classes < k_) {
      a[static_cast<std::size_t>(i)] = classes++;
      continue;
    }
    std::vector<double> cost(static_cast<std::size_t>(k_), 0.0);
    for (int j = 0; j < n_; ++j)
      if (a[static_cast<std::size_t>(j)] >= 0)
        cost[static_cast<std::size_t>(a[static_cast<std::size_t>(j)])] += s_(i, j);
    a[static_cast<std::size_t>(i)] = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  }
  if (classes < k_) return;  // cannot happen with k ≤ n, kept as a guard
  if (integral) out.resolved = true;
  try_partition(a);
  if (out.resolved) return;
  // Branching pair: the fractional together-value closest to ½ (smallest indices on ties).
  std::vector<double> y(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0);
  for (const auto& [neg_x, index] : ranked) {
    const Column& c = pool_[static_cast<std::size_t>(index)];
    for (std::size_t p = 0; p < c.members.size(); ++p)
      for (std::size_t q = p + 1; q < c.members.size(); ++q)
        y[static_cast<std::size_t>(c.members[p]) * static_cast<std::size_t>(n_) +
          static_cast<std::size_t>(c.members[q])] -= neg_x;
  }
  double best = 1.0;
  for (int i = 0; i < n_; ++i)
    for (int j = i + 1; j < n_; ++j) {
      const double v = y[static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j)];
      if (v > 1e-6 && v < 1.0 - 1e-6 && std::abs(v - 0.5) < best) best = std::abs(v - 0.5), out.pair = {i, j};
    }
  if (out.pair.first < 0) out.resolved = true;  // no fractional pair: the columns form a partition
}

void BranchAndPrice::try_partition(std::vector<int> a) {
  local_search(s_, k_, a);
  canonicalize(a);
  const double value = half_objective(s_, a);
  if (value < ub_) {
    ub_ = value;
    best_ = std::move(a);
  }
}

// Duals for the exact pricing: the centre of the restricted master's optimal dual face
// (central_duals) once the master is feasible without artificials, else the simplex vertex. The
// vertex GLPK returns on this highly degenerate master is one of many optimal duals, typically an
// extreme one at which many classes price out and the exact pricing search is long; the central
// point keeps a common slack to every known column outside the support.
MasterSolution BranchAndPrice::central_or_vertex(const MasterSolution& sol, const std::vector<int>& in_lp) const {
  if (sol.artificial >= 1e-9) return sol;
  std::vector<DualColumn> columns;
  columns.reserve(in_lp.size());
  for (std::size_t c = 0; c < in_lp.size(); ++c) {
    const Column& column = pool_[static_cast<std::size_t>(in_lp[c])];
    columns.push_back({&column.members, column.cost, sol.x[c] > 1e-9});
  }
  const double cap = central_slack_cap * std::max(1.0, std::abs(sol.objective)) / n_;
  MasterSolution central;
  if (!central_duals(n_, k_, columns, sol.objective, cap, central)) return sol;
  return central;
}

// In-out separation point: α · (duals of the node's best bound) + (1 − α) · centre. Pricing there
// either finds columns or, when none prices out, gives a bound of at least α · (best bound) +
// (1 − α) · (master optimum) (the Lagrangian function is concave and equals Σπ + Kμ where nothing
// prices out), so the best bound moves towards the master's optimum.
MasterSolution BranchAndPrice::smoothed(const MasterSolution& centre) const {
  if (smoothing_ <= 0.0 || best_duals_.pi.empty()) return centre;
  MasterSolution mix = centre;
  for (std::size_t i = 0; i < mix.pi.size(); ++i)
    mix.pi[i] = smoothing_ * best_duals_.pi[i] + (1.0 - smoothing_) * centre.pi[i];
  mix.mu = smoothing_ * best_duals_.mu + (1.0 - smoothing_) * centre.mu;
  return mix;
}

// Lagrangian bound of the duals given an upper bound on max g (see the file comment).
double BranchAndPrice::lagrangian_bound(const MasterSolution& duals, double max_g) const {
  const double pi_sum = std::accumulate(duals.pi.begin(), duals.pi.end(), 0.0);
  return pi_sum + k_ * duals.mu - k_ * std::max(0.0, max_g + duals.mu);
}

// One pricing round at the master solution `sol`: heuristic at the simplex duals, then (with
// `central`) heuristic and exact pricing at the central duals, else exact at the vertex. Updates
// out.lb; returns what the loop of solve_node does next.
BranchAndPrice::Round BranchAndPrice::price_round(const Grouping& g, const MasterSolution& sol, bool central,
                                                  MasterLp& lp, std::vector<int>& in_lp, NodeOutcome& out) {
  const double eps = 1e-10 * std::max(1.0, std::abs(ub_));
  const std::vector<std::vector<int>> starts = support_groups(g, sol, in_lp);
  if (add_priced(g, price_heuristic(pricing_problem(g, sol), -sol.mu + eps, columns_per_round, starts), lp, in_lp))
    return Round::added;
  central = central && stabilise_;
  const MasterSolution centre = central ? central_or_vertex(sol, in_lp) : sol;
  const bool mixed = central && smoothing_ > 0.0 && !best_duals_.pi.empty() && sol.artificial < 1e-9;
  const MasterSolution duals = mixed ? smoothed(centre) : centre;
  const PricingProblem pr = pricing_problem(g, duals);
  const double threshold = -duals.mu + eps;
  if (central && add_priced(g, price_heuristic(pr, threshold, columns_per_round, starts), lp, in_lp))
    return Round::added;
  const std::int64_t nodes_before = budget_.nodes();
  const PricingResult exact = price_exact(pr, threshold, columns_per_round, budget_);
  if (stabilise_after_ >= 0 && budget_.nodes() - nodes_before > stabilise_after_) stabilise_ = true;
  const double bound = lagrangian_bound(duals, exact.upper_bound);
  const double previous_best = best_duals_bound_;
  if (exact.complete && bound > best_duals_bound_) {
    best_duals_bound_ = bound;
    best_duals_ = duals;
  }
  out.lb = std::max(out.lb, bound);
  if (progress_) progress_(std::min(out.lb, ub_), ub_);
  if (closed(out.lb)) return Round::closed;
  if (!exact.complete) return Round::stopped;
  if (add_priced(g, exact, lp, in_lp)) return Round::added;
  // Nothing new prices out. At the vertex that is convergence (as without stabilisation); at the
  // central duals only when their bound reaches the master's optimum, otherwise the vertex decides.
  const bool at_optimum = bound >= sol.objective - prune_tolerance * std::max(1.0, std::abs(sol.objective));
  if (!central || at_optimum) return Round::converged;
  // A mixed point that prices nothing out moved the best bound: price again nearer the centre.
  const double progress = prune_tolerance * std::max(1.0, std::abs(sol.objective));
  return mixed && bound > previous_best + progress ? Round::mispriced : Round::check_vertex;
}

BranchAndPrice::NodeOutcome BranchAndPrice::solve_node(const Node& node) {
  NodeOutcome out;
  out.lb = node.lb;
  const Grouping g = make_grouping(n_, node.branches);
  MasterLp lp(n_, k_, big_m_);
  std::vector<int> in_lp;
  for (std::size_t c = 0; c < pool_.size(); ++c)
    if (compatible(pool_[c], node.branches)) {
      lp.add_column(pool_[c].members, pool_[c].cost);
      in_lp.push_back(static_cast<int>(c));
    }
  MasterSolution sol;
  bool central = true;
  best_duals_ = MasterSolution{};
  best_duals_bound_ = -infinity;
  while (true) {
    if (!budget_.time_left() || !lp.solve(sol)) {
      out.stopped = true;
      return out;
    }
    ++lp_solves_;
    const Round round = price_round(g, sol, central, lp, in_lp, out);
    if (round == Round::closed) {
      out.resolved = true;
      return out;
    }
    if (round == Round::stopped) {
      out.stopped = true;
      return out;
    }
    if (round == Round::converged) break;
    central = round != Round::check_vertex;
    // After a mispriced round the master is unchanged; the loop re-solves it (a no-op for the
    // simplex) and prices at the point moved towards the centre.
  }
  use_solution(sol, in_lp, out);
  if (closed(out.lb)) out.resolved = true;
  return out;
}

SearchOutcome BranchAndPrice::run(BranchAndPriceStats& stats) {
  std::priority_queue<Node, std::vector<Node>, NodeOrder> open;
  std::int64_t next_id = 0;
  open.push({{}, -infinity, next_id++});
  double stopped_lb = infinity;
  while (!open.empty()) {
    if (closed(open.top().lb)) break;
    Node node = open.top();
    open.pop();
    const NodeOutcome r = solve_node(node);
    ++stats.nodes;
    if (node.id == 0) root_lb_ = r.lb;
    if (r.stopped) {
      stopped_lb = std::min(stopped_lb, r.lb);
      break;
    }
    if (r.resolved || r.pair.first < 0) continue;
    for (const bool together : {true, false}) {
      Node child{node.branches, r.lb, next_id++};
      child.branches.push_back({r.pair.first, r.pair.second, together});
      open.push(std::move(child));
    }
    if (progress_) progress_(std::min(open.top().lb, ub_), ub_);
  }
  double lb = stopped_lb;
  if (!open.empty()) lb = std::min(lb, open.top().lb);
  SearchOutcome out;
  out.assignment = best_;
  out.half_objective = ub_;
  out.complete = lb == infinity || closed(lb);
  out.half_lower_bound = out.complete ? ub_ : std::min(ub_, lb);
  stats.columns = static_cast<std::int64_t>(pool_.size());
  stats.lp_solves = lp_solves_;
  stats.root_half_bound = std::min(root_lb_, ub_);
  return out;
}

}  // namespace

SearchOutcome branch_and_price(const Eigen::MatrixXd& s, int k, const std::vector<int>& initial, Budget& budget,
                               const ProgressFn& progress, std::int64_t stabilise_after_nodes, double dual_smoothing,
                               BranchAndPriceStats& stats) {
  const int n = static_cast<int>(s.rows());
  if (k <= 1 || k >= n) {
    SearchOutcome out;
    out.assignment.assign(static_cast<std::size_t>(n), 0);
    if (k >= n) std::iota(out.assignment.begin(), out.assignment.end(), 0);
    out.half_objective = out.half_lower_bound = half_objective(s, out.assignment);
    out.complete = true;
    return out;
  }
  std::vector<int> start = initial;
  canonicalize(start);
  return BranchAndPrice(s, k, start, budget, progress, stabilise_after_nodes, dual_smoothing).run(stats);
}

}  // namespace tipforge::cluster_detail
