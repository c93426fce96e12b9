// Pricing searches of the column generation (see pricing.hpp).

#include "pricing.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <numeric>

namespace tipforge::cluster_detail {
namespace {

constexpr double minus_infinity = -std::numeric_limits<double>::infinity();

std::size_t at(int a, int b, int n) {
  return static_cast<std::size_t>(a) * static_cast<std::size_t>(n) + static_cast<std::size_t>(b);
}

// Keeps the `max_sets` distinct sets of largest value.
class SetCollector {
 public:
  explicit SetCollector(int max_sets) : max_sets_(static_cast<std::size_t>(std::max(1, max_sets))) {}

  void offer(std::vector<int> set, double value) {
    std::sort(set.begin(), set.end());
    for (const Entry& e : entries_)
      if (e.set == set) return;
    entries_.push_back({std::move(set), value});
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.value > b.value; });
    if (entries_.size() > max_sets_) entries_.pop_back();
  }

  void move_into(PricingResult& result) {
    for (Entry& e : entries_) {
      result.sets.push_back(std::move(e.set));
      result.values.push_back(e.value);
    }
    entries_.clear();
  }

 private:
  struct Entry {
    std::vector<int> set;
    double value;
  };
  std::size_t max_sets_;
  std::vector<Entry> entries_;
};

// Greedy ascent from one seed; `marginal` is w − P(·, S) for every group.
double ascend(const PricingProblem& pr, int seed, std::vector<int>& set, std::vector<double>& marginal,
              std::vector<int>& blocked, std::vector<char>& member) {
  const int n = pr.n;
  set.clear();
  std::copy(pr.weight.begin(), pr.weight.end(), marginal.begin());
  std::fill(blocked.begin(), blocked.end(), 0);
  std::fill(member.begin(), member.end(), 0);
  const auto add = [&](int g, int sign) {
    for (int j = 0; j < n; ++j) {
      marginal[static_cast<std::size_t>(j)] -= sign * pr.p(g, j);
      if (pr.conflicts(g, j)) blocked[static_cast<std::size_t>(j)] += sign;
    }
    member[static_cast<std::size_t>(g)] = sign > 0 ? 1 : 0;
  };
  add(seed, 1);
  double value = pr.weight[static_cast<std::size_t>(seed)];
  for (int round = 0; round < 4 * n; ++round) {
    int best = -1;
    double best_gain = 0.0;
    for (int j = 0; j < n; ++j) {
      const double m = marginal[static_cast<std::size_t>(j)];
      if (member[static_cast<std::size_t>(j)] != 0) {
        if (-m > best_gain && j != seed) best = j, best_gain = -m;  // dropping j gains −m
      } else if (blocked[static_cast<std::size_t>(j)] == 0 && m > best_gain) {
        best = j, best_gain = m;
      }
    }
    if (best < 0 || best_gain <= 1e-12 * std::max(1.0, value)) break;
    add(best, member[static_cast<std::size_t>(best)] != 0 ? -1 : 1);
    value += best_gain;
  }
  for (int j = 0; j < n; ++j)
    if (member[static_cast<std::size_t>(j)] != 0) set.push_back(j);
  return value;
}

// Depth-first branch-and-bound on max g (pricing.hpp). A node holds the chosen set, its value g and
// the candidates with their marginal m_r = w_r − P(r, S) > 0 (a group of non-positive marginal never
// helps: with P ≥ 0 its marginal can only fall, so dropping it from any solution loses nothing).
class ExactPricer {
 public:
  ExactPricer(const PricingProblem& pr, double threshold, int max_sets, Budget& budget)
      : pr_(pr),
        best_(threshold),
        collector_(max_sets),
        budget_(budget),
        mark_(static_cast<std::size_t>(pr.n), -1),
        sigma_(static_cast<std::size_t>(pr.n) * static_cast<std::size_t>(pr.n), 0.0),
        values_(static_cast<std::size_t>(pr.n), 0.0) {}

  PricingResult run() {
    // Singletons first: when no w_G is positive, the best non-empty class is a singleton (a second
    // group never adds value), and the search below only grows positive marginals.
    std::vector<Candidate> root;
    for (int g = 0; g < pr_.n; ++g) {
      const double w = pr_.weight[static_cast<std::size_t>(g)];
      if (w > best_ && w <= 0.0) {
        best_ = w;
        collector_.offer({g}, w);
      }
      if (w > 0.0) root.push_back({g, w});
    }
    const double unresolved = dfs(root, 0.0);
    PricingResult result;
    collector_.move_into(result);
    result.complete = unresolved == minus_infinity;
    result.upper_bound = std::max(best_, unresolved);
    return result;
  }

 private:
  struct Candidate {
    int g;
    double m;
  };

  // Returns the bound of the part left unexplored (−inf when the subtree was resolved).
  double dfs(const std::vector<Candidate>& cand, double value) {
    if (value > best_ && !chosen_.empty()) {
      best_ = value;
      collector_.offer(chosen_, value);
    }
    if (cand.empty()) return minus_infinity;
    double optimistic = value;
    for (const Candidate& c : cand) optimistic += c.m;
    if (optimistic <= best_) return minus_infinity;
    if (!budget_.expand()) return optimistic;
    const double bound = value + pair_bound(cand);
    if (bound <= best_) return minus_infinity;

    std::size_t pick = 0;
    for (std::size_t i = 1; i < cand.size(); ++i)
      if (cand[i].m > cand[pick].m) pick = i;
    const int r = cand[pick].g;
    std::vector<Candidate> with;
    std::vector<Candidate> without;
    with.reserve(cand.size());
    without.reserve(cand.size());
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (i == pick) continue;
      without.push_back(cand[i]);
      if (pr_.conflicts(r, cand[i].g)) continue;
      const double m = cand[i].m - pr_.p(r, cand[i].g);
      if (m > 0.0) with.push_back({cand[i].g, m});
    }
    chosen_.push_back(r);
    const double u1 = dfs(with, value + cand[pick].m);
    chosen_.pop_back();
    if (budget_.stopped()) return std::max(u1, bound);
    const double u2 = dfs(without, value);
    return std::max(u1, u2);
  }

  // Bound on the gain of adding any T ⊆ candidates: gain(T) = Σ_{r∈T} (m_r − ½ Σ_{j∈T∖r} P(r, j))
  // ≤ Σ_{r∈T} (m_r − ½ σ_r(|T|−1)), σ_r(q) = the q smallest P(r, ·) over the other candidates; so
  // gain ≤ max over t of the sum of the t largest m_r − ½ σ_r(t−1).
  double pair_bound(const std::vector<Candidate>& cand) {
    const int c = static_cast<int>(cand.size());
    for (int a = 0; a < c; ++a) mark_[static_cast<std::size_t>(cand[static_cast<std::size_t>(a)].g)] = a;
    for (int a = 0; a < c; ++a) {
      const int g = cand[static_cast<std::size_t>(a)].g;
      double* sigma = &sigma_[at(a, 0, c)];
      sigma[0] = 0.0;
      int q = 1;
      for (int j : pr_.by_cost[static_cast<std::size_t>(g)]) {
        if (q >= c) break;
        if (mark_[static_cast<std::size_t>(j)] < 0) continue;
        sigma[q] = sigma[q - 1] + pr_.p(g, j);
        ++q;
      }
    }
    for (const Candidate& cd : cand) mark_[static_cast<std::size_t>(cd.g)] = -1;
    double best = 0.0;
    for (int t = 1; t <= c; ++t) {
      for (int a = 0; a < c; ++a)
        values_[static_cast<std::size_t>(a)] = cand[static_cast<std::size_t>(a)].m - 0.5 * sigma_[at(a, t - 1, c)];
      std::nth_element(values_.begin(), values_.begin() + (t - 1), values_.begin() + c, std::greater<>());
      if (values_[static_cast<std::size_t>(t) - 1] <= 0.0) break;  // larger t only loses (see header)
      best = std::max(best, std::accumulate(values_.begin(), values_.begin() + t, 0.0));
    }
    return best;
  }

  const PricingProblem& pr_;
  double best_;
  SetCollector collector_;
  Budget& budget_;
  std::vector<int> chosen_;
  std::vector<int> mark_;
  std::vector<double> sigma_;
  std::vector<double> values_;
};

}  // namespace

void PricingProblem::sort_rows() {
  by_cost.assign(static_cast<std::size_t>(n), {});
  for (int g = 0; g < n; ++g) {
    std::vector<int>& row = by_cost[static_cast<std::size_t>(g)];
    for (int j = 0; j < n; ++j)
      if (j != g) row.push_back(j);
    std::stable_sort(row.begin(), row.end(), [&](int a, int b) { return p(g, a) < p(g, b); });
  }
}

PricingResult price_heuristic(const PricingProblem& pr, double threshold, int max_sets) {
  const auto n = static_cast<std::size_t>(pr.n);
  std::vector<double> marginal(n);
  std::vector<int> blocked(n);
  std::vector<char> member(n);
  std::vector<int> set;
  SetCollector collector(max_sets);
  for (int seed = 0; seed < pr.n; ++seed) {
    if (pr.weight[static_cast<std::size_t>(seed)] <= 0.0 && threshold >= 0.0) continue;
    const double value = ascend(pr, seed, set, marginal, blocked, member);
    if (value > threshold) collector.offer(set, value);
  }
  PricingResult result;
  collector.move_into(result);
  result.upper_bound = std::numeric_limits<double>::infinity();
  return result;
}

PricingResult price_exact(const PricingProblem& problem, double threshold, int max_sets, Budget& budget) {
  return ExactPricer(problem, threshold, max_sets, budget).run();
}

}  // namespace tipforge::cluster_detail
