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

  [[nodiscard]] bool full() const { return entries_.size() >= max_sets_; }
  [[nodiscard]] double smallest() const { return entries_.back().value; }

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

// Local search on g from a start set: best add (positive marginal, no conflict) or drop (negative
// marginal) while one improves, then the best swap of a member for a non-member.
class Ascent {
 public:
  explicit Ascent(const PricingProblem& pr)
      : pr_(pr),
        marginal_(static_cast<std::size_t>(pr.n)),
        blocked_(static_cast<std::size_t>(pr.n)),
        member_(static_cast<std::size_t>(pr.n)) {}

  // Returns g of the local optimum; `set` receives its groups.
  double run(const std::vector<int>& start, std::vector<int>& set) {
    std::copy(pr_.weight.begin(), pr_.weight.end(), marginal_.begin());
    std::fill(blocked_.begin(), blocked_.end(), 0);
    std::fill(member_.begin(), member_.end(), 0);
    value_ = 0.0;
    size_ = 0;
    for (int g : start) toggle(g);
    for (int round = 0; round < 8 * pr_.n; ++round)
      if (!add_or_drop() && !swap()) break;
    set.clear();
    for (int j = 0; j < pr_.n; ++j)
      if (member_[static_cast<std::size_t>(j)] != 0) set.push_back(j);
    return value_;
  }

 private:
  [[nodiscard]] double eps() const { return 1e-12 * std::max(1.0, std::abs(value_)); }

  void toggle(int g) {
    const bool in = member_[static_cast<std::size_t>(g)] != 0;
    value_ += in ? -marginal_[static_cast<std::size_t>(g)] : marginal_[static_cast<std::size_t>(g)];
    const double sign = in ? -1.0 : 1.0;
    for (int j = 0; j < pr_.n; ++j) {
      marginal_[static_cast<std::size_t>(j)] -= sign * pr_.p(g, j);
      if (pr_.conflicts(g, j)) blocked_[static_cast<std::size_t>(j)] += in ? -1 : 1;
    }
    member_[static_cast<std::size_t>(g)] = in ? 0 : 1;
    size_ += in ? -1 : 1;
  }

  bool add_or_drop() {
    int best = -1;
    double gain = eps();
    for (int j = 0; j < pr_.n; ++j) {
      const double m = marginal_[static_cast<std::size_t>(j)];
      if (member_[static_cast<std::size_t>(j)] != 0) {
        if (-m > gain && size_ > 1) best = j, gain = -m;
      } else if (blocked_[static_cast<std::size_t>(j)] == 0 && m > gain) {
        best = j, gain = m;
      }
    }
    if (best < 0) return false;
    toggle(best);
    return true;
  }

  // Swapping member a for non-member b changes g by m_b + P(a, b) − m_a.
  bool swap() {
    int best_a = -1, best_b = -1;
    double gain = eps();
    for (int a = 0; a < pr_.n; ++a) {
      if (member_[static_cast<std::size_t>(a)] == 0) continue;
      for (int b = 0; b < pr_.n; ++b) {
        if (member_[static_cast<std::size_t>(b)] != 0) continue;
        if (blocked_[static_cast<std::size_t>(b)] - (pr_.conflicts(a, b) ? 1 : 0) != 0) continue;
        const double d = marginal_[static_cast<std::size_t>(b)] + pr_.p(a, b) - marginal_[static_cast<std::size_t>(a)];
        if (d > gain) best_a = a, best_b = b, gain = d;
      }
    }
    if (best_a < 0) return false;
    toggle(best_a);
    toggle(best_b);
    return true;
  }

  const PricingProblem& pr_;
  std::vector<double> marginal_;  // w − P(·, S)
  std::vector<int> blocked_;      // members each group conflicts with
  std::vector<char> member_;
  double value_ = 0.0;
  int size_ = 0;
};

// Depth-first branch-and-bound on max g (pricing.hpp). A node holds the chosen set, its value g and
// the candidates with their marginal m_r = w_r − P(r, S) > 0 (a group of non-positive marginal never
// helps: with P ≥ 0 its marginal can only fall, so dropping it from any solution loses nothing).
class ExactPricer {
 public:
  ExactPricer(const PricingProblem& pr, double threshold, int max_sets, Budget& budget)
      : pr_(pr),
        best_(threshold),
        level_(threshold),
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
      if (w > level_ && w <= 0.0) {
        best_ = std::max(best_, w);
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
    // Prunes at the smallest of the best `max_sets` values found (the threshold until there are
    // that many), so one search returns several columns.
    if (value > level_ && !chosen_.empty()) {
      best_ = std::max(best_, value);
      collector_.offer(chosen_, value);
      if (collector_.full()) level_ = std::max(level_, collector_.smallest());
    }
    if (cand.empty()) return minus_infinity;
    double optimistic = value;
    for (const Candidate& c : cand) optimistic += c.m;
    if (optimistic <= level_) return minus_infinity;
    if (!budget_.expand()) return optimistic;
    bool bound_exact = true;
    const double bound = value + pair_bound(cand, level_ - value, bound_exact);
    if (bound <= level_) return minus_infinity;

    std::size_t pick = 0;
    for (std::size_t i = 1; i < cand.size(); ++i)
      if (cand[i].m > cand[pick].m) pick = i;
    const int r = cand[pick].g;
    std::vector<Candidate> with;
    std::vector<Candidate> without;
    with.reserve(cand.size());
    without.reserve(cand.size());
    // A maximiser T is locally optimal: every member r keeps w_r − P(r, T∖r) ≥ 0 (else dropping r
    // gains). So a candidate j whose pair cost to a chosen member exceeds that member's remaining
    // slack cannot join T.
    for (std::size_t c = 0; c < chosen_.size(); ++c) slack_[c] -= pr_.p(chosen_[c], r);
    chosen_.push_back(r);
    slack_.push_back(cand[pick].m);
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (i == pick) continue;
      without.push_back(cand[i]);
      const int j = cand[i].g;
      if (pr_.conflicts(r, j)) continue;
      const double m = cand[i].m - pr_.p(r, j);
      if (m <= 0.0) continue;
      bool fits = true;
      for (std::size_t c = 0; c < chosen_.size() && fits; ++c) fits = pr_.p(chosen_[c], j) <= slack_[c];
      if (fits) with.push_back({j, m});
    }
    const double u1 = dfs(with, value + cand[pick].m);
    chosen_.pop_back();
    slack_.pop_back();
    for (std::size_t c = 0; c < chosen_.size(); ++c) slack_[c] += pr_.p(chosen_[c], r);
    if (budget_.stopped()) return std::max(u1, bound_exact ? bound : optimistic);
    const double u2 = dfs(without, value);
    return std::max(u1, u2);
  }

  // Bound on the gain of adding any T ⊆ candidates: gain(T) = Σ_{r∈T} (m_r − ½ Σ_{j∈T∖r} P(r, j))
  // ≤ Σ_{r∈T} (m_r − ½ σ_r(|T|−1)), σ_r(q) = the q smallest P(r, ·) over the other candidates; so
  // gain ≤ max over t of the sum of the t largest m_r − ½ σ_r(t−1). The search only needs to know
  // whether the bound exceeds `enough`: it stops there, with `exact` = false when larger t were
  // left out (the value returned is then only a lower value of the bound).
  double pair_bound(const std::vector<Candidate>& cand, double enough, bool& exact) {
    const int c = static_cast<int>(cand.size());
    for (int a = 0; a < c; ++a) mark_[static_cast<std::size_t>(cand[static_cast<std::size_t>(a)].g)] = a;
    const int t_max = addition_limit(c);
    // σ_r(q) is needed for q < t_max only.
    for (int a = 0; a < c; ++a) {
      const int g = cand[static_cast<std::size_t>(a)].g;
      double* sigma = &sigma_[at(a, 0, c)];
      sigma[0] = 0.0;
      int q = 1;
      for (int j : pr_.by_cost[static_cast<std::size_t>(g)]) {
        if (q >= t_max) break;
        if (mark_[static_cast<std::size_t>(j)] < 0) continue;
        sigma[q] = sigma[q - 1] + pr_.p(g, j);
        ++q;
      }
    }
    for (const Candidate& cd : cand) mark_[static_cast<std::size_t>(cd.g)] = -1;
    double best = 0.0;
    for (int t = 1; t <= t_max; ++t) {
      // A member of a locally optimal T also needs P(r, T∖r) ≤ m_r, so σ_r(t−1) > m_r rules r out.
      for (int a = 0; a < c; ++a) {
        const double m = cand[static_cast<std::size_t>(a)].m, sigma = sigma_[at(a, t - 1, c)];
        values_[static_cast<std::size_t>(a)] = sigma > m ? minus_infinity : m - 0.5 * sigma;
      }
      std::nth_element(values_.begin(), values_.begin() + (t - 1), values_.begin() + c, std::greater<>());
      if (values_[static_cast<std::size_t>(t) - 1] <= 0.0) break;  // larger t only loses (see header)
      best = std::max(best, std::accumulate(values_.begin(), values_.begin() + t, 0.0));
      if (best > enough) {
        exact = t == t_max;
        break;
      }
    }
    return best;
  }

  // Every chosen member c must keep P(c, T) ≤ its slack: at most as many additions as the cheapest
  // candidates of c fit in its slack. Reads the candidates' marks in mark_.
  [[nodiscard]] int addition_limit(int c) const {
    int t_max = c;
    for (std::size_t k = 0; k < chosen_.size() && t_max > 0; ++k) {
      double used = 0.0;
      int fit = 0;
      for (int j : pr_.by_cost[static_cast<std::size_t>(chosen_[k])]) {
        if (fit >= t_max) break;
        if (mark_[static_cast<std::size_t>(j)] < 0) continue;
        used += pr_.p(chosen_[k], j);
        if (used > slack_[k]) break;
        ++fit;
      }
      t_max = std::min(t_max, fit);
    }
    return t_max;
  }

  const PricingProblem& pr_;
  double best_;   // largest g found (or the threshold)
  double level_;  // pruning level, ≤ best_
  SetCollector collector_;
  Budget& budget_;
  std::vector<int> chosen_;
  std::vector<double> slack_;  // per chosen member: w − P(member, S ∖ member)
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

PricingResult price_heuristic(const PricingProblem& pr, double threshold, int max_sets,
                              const std::vector<std::vector<int>>& starts) {
  Ascent ascent(pr);
  std::vector<int> set;
  SetCollector collector(max_sets);
  for (const std::vector<int>& start : starts) {
    const double value = ascent.run(start, set);
    if (value > threshold) collector.offer(set, value);
  }
  for (int seed = 0; seed < pr.n; ++seed) {
    if (pr.weight[static_cast<std::size_t>(seed)] <= 0.0 && threshold >= 0.0) continue;
    const double value = ascent.run({seed}, set);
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
