// Exact min-sum clustering by repetitive depth-first branch-and-bound.
//
// The areas are put in a static order (decreasing total difference to the other areas: the most
// distant first). Stage d solves the problem restricted to the suffix d … N−1 of that
// order with min(K, N−d) classes, for d = N−1 down to 0; the optimum opt[d] of every stage is a
// lower bound on what the unassigned areas of a later stage cost among themselves (with D ≥ 0,
// splitting a class never costs more, so "at most K classes" and "exactly min(K, r) classes" have
// the same optimum). The bound of a node that has assigned areas d … t−1:
//   g (pairs already inside classes)
//   + Σ over unassigned u of min over the classes c that u may still join of cost(u, c) — the pairs
//     between u and the current members of c, each counted once; 0 while a class is unopened
//   + opt[t] (pairs among the unassigned areas).
// These three parts count disjoint sets of pairs, each at or below its final value, so the bound is
// admissible. Symmetry breaking: the first area of the stage opens class 0 and a new class is always
// the next unused index; a branch is cut when fewer areas remain than classes still to open.

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <numeric>

#include "cluster_internal.hpp"

namespace tipforge::cluster_detail {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr double relative_tolerance = 1e-12;

// Static variable order: decreasing total difference to all other areas (the most distant areas
// first, ties by input index). Outlying areas assigned first make the attachment costs of the
// unassigned areas large early, and the suffixes solved first are the central, cheap areas, so the
// bound is tight near the root. On the real 30-area instance of the benchmark (K = 4) this order
// needs 9.3 M nodes where the round-robin order over the heuristic classes (most central first)
// did not finish in 50 M.
std::vector<int> variable_order(const Eigen::MatrixXd& s) {
  const int n = static_cast<int>(s.rows());
  std::vector<double> spread(static_cast<std::size_t>(n), 0.0);
  for (int u = 0; u < n; ++u) spread[static_cast<std::size_t>(u)] = s.row(u).sum();
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return spread[static_cast<std::size_t>(x)] > spread[static_cast<std::size_t>(y)];
  });
  return order;
}

// Adds area `d` to the class of the suffix partition `part` (areas d+1 … N−1, `k` classes) where it
// costs least; returns the partition of areas d … N−1 (index 0 = area d).
std::vector<int> extend_by_one(const Eigen::MatrixXd& p, int d, int k, const std::vector<int>& part) {
  std::vector<double> cost(static_cast<std::size_t>(k), 0.0);
  for (std::size_t i = 0; i < part.size(); ++i)
    cost[static_cast<std::size_t>(part[i])] += p(d, d + 1 + static_cast<Eigen::Index>(i));
  const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  std::vector<int> out;
  out.reserve(part.size() + 1);
  out.push_back(best);
  out.insert(out.end(), part.begin(), part.end());
  return out;
}

// One stage: areas d … N−1 of the permuted matrix, exactly `k` classes (k < N − d).
class Stage {
 public:
  Stage(const Eigen::MatrixXd& p, int d, int k, const std::vector<double>& opt, Budget& budget)
      : p_(p),
        n_(static_cast<int>(p.rows())),
        d_(d),
        k_(k),
        opt_(opt),
        budget_(budget),
        cls_(static_cast<std::size_t>(n_), -1),
        a_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(k), 0.0),
        best1_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0),
        best2_(best1_.size(), 0.0),
        arg1_(best1_.size(), -1),
        saved_(best1_.size(), 0.0),
        children_(static_cast<std::size_t>(n_) * (static_cast<std::size_t>(k) + 1)) {}

  // Runs the search from an initial partition of the stage's areas (index 0 = area d).
  // Returns the lower bound of the unresolved part (+inf when the search completed).
  double run(const std::vector<int>& initial) {
    best_ = initial;
    ub_ = 0.0;
    for (std::size_t i = 0; i < initial.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (initial[i] == initial[j]) ub_ += p_(d_ + static_cast<Eigen::Index>(i), d_ + static_cast<Eigen::Index>(j));
    return dfs(d_, 0, 0.0, opt_[static_cast<std::size_t>(d_) + 1]);
  }

  [[nodiscard]] double upper_bound() const { return ub_; }
  [[nodiscard]] const std::vector<int>& best() const { return best_; }

 private:
  [[nodiscard]] double& a(int u, int c) {
    return a_[static_cast<std::size_t>(u) * static_cast<std::size_t>(k_) + static_cast<std::size_t>(c)];
  }
  [[nodiscard]] bool prunable(double lb) const { return lb >= ub_ - relative_tolerance * ub_; }

  // Node with areas d … t−1 assigned, `used` classes open, cost `g`, bound `lb`.
  double dfs(int t, int used, double g, double lb) {
    if (t == n_) {
      if (g < ub_) {
        ub_ = g;
        best_.assign(cls_.begin() + d_, cls_.end());
      }
      return infinity;
    }
    if (!budget_.expand()) return lb;

    // Cheapest and second cheapest open class of each unassigned area (for children that leave no
    // class unopened).
    const std::size_t row = static_cast<std::size_t>(t) * static_cast<std::size_t>(n_);
    double* best1 = &best1_[row];
    double* best2 = &best2_[row];
    int* arg1 = &arg1_[row];
    if (used >= k_ - 1) {
      for (int u = t + 1; u < n_; ++u) {
        double b1 = infinity, b2 = infinity;
        int i1 = -1;
        for (int c = 0; c < used; ++c) {
          const double v = a(u, c);
          if (v < b1) {
            b2 = b1;
            b1 = v;
            i1 = c;
          } else if (v < b2) {
            b2 = v;
          }
        }
        best1[u] = b1;
        best2[u] = b2;
        arg1[u] = i1;
      }
    }

    Child* children = &children_[static_cast<std::size_t>(t) * (static_cast<std::size_t>(k_) + 1)];
    std::size_t count = 0;
    const int remaining_after = n_ - t - 1;
    const double rest = opt_[static_cast<std::size_t>(t) + 1];
    for (int c = 0; c <= used && c < k_; ++c) {
      const int used_after = c == used ? used + 1 : used;
      if (k_ - used_after > remaining_after) continue;  // too few areas left to open every class
      const double g_child = g + (c < used ? a(t, c) : 0.0);
      double attributable = 0.0;
      if (used_after == k_) {
        for (int u = t + 1; u < n_; ++u) {
          const double joined = (c < used ? a(u, c) : 0.0) + p_(u, t);
          const double other = (c < used && arg1[u] == c) ? best2[u] : best1[u];
          attributable += std::min(joined, other);
        }
      }
      // Insertion in bound order (at most K + 1 children).
      std::size_t at = count++;
      const Child child{g_child + attributable + rest, g_child, c};
      while (at > 0 && children[at - 1].lb > child.lb) {
        children[at] = children[at - 1];
        --at;
      }
      children[at] = child;
    }

    double unresolved = infinity;
    double* saved = &saved_[row];
    for (std::size_t i = 0; i < count; ++i) {
      const Child& ch = children[i];
      if (prunable(ch.lb)) break;  // sorted: every later child is prunable too
      if (budget_.stopped()) {
        unresolved = std::min(unresolved, ch.lb);
        break;
      }
      for (int u = t + 1; u < n_; ++u) {
        saved[u] = a(u, ch.c);
        a(u, ch.c) += p_(u, t);
      }
      cls_[static_cast<std::size_t>(t)] = ch.c;
      const double r = dfs(t + 1, ch.c == used ? used + 1 : used, ch.g, ch.lb);
      for (int u = t + 1; u < n_; ++u) a(u, ch.c) = saved[u];
      cls_[static_cast<std::size_t>(t)] = -1;
      unresolved = std::min(unresolved, r);
    }
    return unresolved;
  }

  struct Child {
    double lb;  // bound of the child node
    double g;   // its cost so far
    int c;      // class the area joins
  };

  const Eigen::MatrixXd& p_;
  int n_, d_, k_;
  const std::vector<double>& opt_;
  Budget& budget_;
  std::vector<int> cls_;
  std::vector<double> a_;  // a(u, c) = Σ over assigned members j of class c of p(u, j)
  std::vector<double> best1_, best2_;
  std::vector<int> arg1_;
  std::vector<double> saved_;
  std::vector<Child> children_;  // per depth, K + 1 slots
  std::vector<int> best_;
  double ub_ = infinity;
};

}  // namespace

SearchOutcome branch_and_bound(const Eigen::MatrixXd& s, int k, const std::vector<int>& initial, Budget& budget) {
  const int n = static_cast<int>(s.rows());
  SearchOutcome out;
  if (k <= 1 || k >= n) {  // a single partition is possible
    out.assignment.assign(static_cast<std::size_t>(n), 0);
    if (k >= n) std::iota(out.assignment.begin(), out.assignment.end(), 0);
    out.half_objective = out.half_lower_bound = half_objective(s, out.assignment);
    out.complete = true;
    return out;
  }

  const std::vector<int> order = variable_order(s);
  Eigen::MatrixXd p(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p(i, j) = s(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  const auto to_original = [&](const std::vector<int>& permuted) {
    std::vector<int> a(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      a[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = permuted[static_cast<std::size_t>(i)];
    canonicalize(a);
    return a;
  };
  std::vector<int> initial_permuted(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    initial_permuted[static_cast<std::size_t>(i)] =
        initial[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
  canonicalize(initial_permuted);

  // opt[d]: optimum of areas d … N−1 with min(K, N−d) classes; 0 while every area can be alone.
  std::vector<double> opt(static_cast<std::size_t>(n) + 1, 0.0);
  std::vector<int> suffix(static_cast<std::size_t>(k));  // optimum of stage N−K: all singletons
  std::iota(suffix.begin(), suffix.end(), 0);
  double stopped_bound = -infinity;
  int stopped_stage = -1;
  for (int d = n - k - 1; d >= 0; --d) {
    std::vector<int> start = extend_by_one(p, d, k, suffix);
    const auto r = static_cast<Eigen::Index>(n - d);
    const Eigen::MatrixXd block = p.block(d, d, r, r);
    local_search(block, k, start);
    canonicalize(start);
    if (d == 0 && half_objective(p, initial_permuted) < half_objective(p, start)) start = initial_permuted;
    Stage stage(p, d, k, opt, budget);
    const double unresolved = stage.run(start);
    suffix = stage.best();
    if (budget.stopped()) {
      stopped_bound = std::min(stage.upper_bound(), unresolved);
      stopped_stage = d;
      break;
    }
    opt[static_cast<std::size_t>(d)] = stage.upper_bound();
  }

  if (stopped_stage < 0) {
    out.assignment = to_original(suffix);
    out.half_objective = half_objective(s, out.assignment);
    out.half_lower_bound = out.half_objective;
    out.complete = true;
    return out;
  }
  // Stopped in stage d: its bound (and opt[d+1]) bound the full optimum from below. The best full
  // partition is the initial one or the stage's incumbent extended greedily to areas d−1 … 0.
  std::vector<int> full = suffix;
  for (int d = stopped_stage - 1; d >= 0; --d) full = extend_by_one(p, d, k, full);
  local_search(p, k, full);
  std::vector<int> a = to_original(full);
  double value = half_objective(s, a);
  const double initial_value = half_objective(s, initial);
  if (initial_value <= value) {
    a = initial;
    canonicalize(a);
    value = initial_value;
  }
  out.assignment = a;
  out.half_objective = value;
  out.half_lower_bound = std::min(value, std::max(stopped_bound, opt[static_cast<std::size_t>(stopped_stage) + 1]));
  out.complete = false;
  return out;
}

}  // namespace tipforge::cluster_detail
