// Initial upper bound of the exact search: k-medoids (PAM) with seeded restarts, then local search
// on the min-sum objective. Also the search budget and small shared helpers.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <numeric>
#include <random>

#include "cluster_internal.hpp"

namespace tipforge::cluster_detail {

Budget::Budget(std::int64_t node_limit, double time_limit_s, std::int64_t max_stored_nodes)
    : node_limit_(node_limit),
      time_limit_s_(time_limit_s),
      max_stored_nodes_(max_stored_nodes),
      start_(std::chrono::steady_clock::now()) {}

double Budget::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool Budget::time_left() {
  if (stopped()) return false;
  if (time_limit_s_ > 0.0 && elapsed_s() >= time_limit_s_) stop_reason_ = "time limit";
  return !stopped();
}

bool Budget::expand() {
  if (stopped()) return false;
  if (node_limit_ > 0 && nodes_ >= node_limit_) {
    stop_reason_ = "node limit";
    return false;
  }
  ++nodes_;
  if ((nodes_ & 1023) == 0) return time_left();
  return true;
}

bool Budget::may_store(std::int64_t stored) {
  if (stopped()) return false;
  constexpr std::int64_t max_index = 4'000'000'000;  // arena indices are 32-bit
  if ((max_stored_nodes_ > 0 && stored > max_stored_nodes_) || stored > max_index) stop_reason_ = "memory limit";
  return !stopped();
}

double half_objective(const Eigen::MatrixXd& s, const std::vector<int>& assignment) {
  const auto n = static_cast<Eigen::Index>(assignment.size());
  double total = 0.0;
  for (Eigen::Index k = 1; k < n; ++k)
    for (Eigen::Index j = 0; j < k; ++j)
      if (assignment[static_cast<std::size_t>(j)] == assignment[static_cast<std::size_t>(k)]) total += s(j, k);
  return total;
}

void canonicalize(std::vector<int>& assignment) {
  std::vector<int> label;
  int next = 0;
  for (int& c : assignment) {
    if (c >= static_cast<int>(label.size())) label.resize(static_cast<std::size_t>(c) + 1, -1);
    if (label[static_cast<std::size_t>(c)] < 0) label[static_cast<std::size_t>(c)] = next++;
    c = label[static_cast<std::size_t>(c)];
  }
}

void local_search(const Eigen::MatrixXd& s, int k, std::vector<int>& a) {
  const int n = static_cast<int>(a.size());
  if (k <= 1 || k >= n) return;
  // cost(u, c) = Σ over members j ≠ u of class c of s(u, j).
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n, k);
  std::vector<int> size(static_cast<std::size_t>(k), 0);
  for (int u = 0; u < n; ++u) {
    ++size[static_cast<std::size_t>(a[static_cast<std::size_t>(u)])];
    for (int j = 0; j < n; ++j)
      if (j != u) cost(u, a[static_cast<std::size_t>(j)]) += s(u, j);
  }
  double total = half_objective(s, a);
  const auto move = [&](int u, int to) {
    const int from = a[static_cast<std::size_t>(u)];
    for (int j = 0; j < n; ++j) {
      if (j == u) continue;
      cost(j, from) -= s(j, u);
      cost(j, to) += s(j, u);
    }
    --size[static_cast<std::size_t>(from)];
    ++size[static_cast<std::size_t>(to)];
    a[static_cast<std::size_t>(u)] = to;
  };
  for (int pass = 0; pass < 100000 && total > 0.0; ++pass) {
    const double threshold = -1e-12 * total;
    double best = threshold;
    int bu = -1, bv = -1, bc = -1;  // move bu to class bc, or swap bu and bv
    for (int u = 0; u < n; ++u) {
      const int from = a[static_cast<std::size_t>(u)];
      if (size[static_cast<std::size_t>(from)] <= 1) continue;
      for (int c = 0; c < k; ++c) {
        if (c == from) continue;
        const double delta = cost(u, c) - cost(u, from);
        if (delta < best) best = delta, bu = u, bv = -1, bc = c;
      }
    }
    for (int u = 0; u < n; ++u) {
      const int cu = a[static_cast<std::size_t>(u)];
      for (int v = u + 1; v < n; ++v) {
        const int cv = a[static_cast<std::size_t>(v)];
        if (cu == cv) continue;
        const double delta = cost(u, cv) - cost(u, cu) + cost(v, cu) - cost(v, cv) - 2.0 * s(u, v);
        if (delta < best) best = delta, bu = u, bv = v, bc = -1;
      }
    }
    if (bu < 0) break;
    if (bv < 0) {
      move(bu, bc);
    } else {
      const int cu = a[static_cast<std::size_t>(bu)];
      const int cv = a[static_cast<std::size_t>(bv)];
      move(bu, cv);
      move(bv, cu);
    }
    total += best;
  }
}

namespace {

// Σ_u distance to the nearest medoid, with nearest / second-nearest tables for fast SWAP.
struct MedoidTables {
  std::vector<int> nearest;    // position in `medoids` of the nearest medoid
  std::vector<double> d1, d2;  // distance to the nearest and second-nearest medoid
  double cost = 0.0;
};

MedoidTables medoid_tables(const Eigen::MatrixXd& s, const std::vector<int>& medoids) {
  const auto n = static_cast<int>(s.rows());
  MedoidTables t;
  t.nearest.assign(static_cast<std::size_t>(n), 0);
  t.d1.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  t.d2.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  for (int u = 0; u < n; ++u) {
    for (std::size_t i = 0; i < medoids.size(); ++i) {
      const double d = medoids[i] == u ? -1.0 : s(u, medoids[i]);  // a medoid is nearest to itself
      if (d < t.d1[static_cast<std::size_t>(u)]) {
        t.d2[static_cast<std::size_t>(u)] = t.d1[static_cast<std::size_t>(u)];
        t.d1[static_cast<std::size_t>(u)] = d;
        t.nearest[static_cast<std::size_t>(u)] = static_cast<int>(i);
      } else if (d < t.d2[static_cast<std::size_t>(u)]) {
        t.d2[static_cast<std::size_t>(u)] = d;
      }
    }
    if (t.d1[static_cast<std::size_t>(u)] < 0.0) t.d1[static_cast<std::size_t>(u)] = 0.0;
    t.cost += t.d1[static_cast<std::size_t>(u)];
  }
  return t;
}

// PAM SWAP phase: best-improvement medoid/non-medoid exchanges until none improves.
void pam_swap(const Eigen::MatrixXd& s, std::vector<int>& medoids) {
  const auto n = static_cast<int>(s.rows());
  const auto k = medoids.size();
  for (int iteration = 0; iteration < 1000; ++iteration) {
    const MedoidTables t = medoid_tables(s, medoids);
    std::vector<bool> is_medoid(static_cast<std::size_t>(n), false);
    for (int m : medoids) is_medoid[static_cast<std::size_t>(m)] = true;
    double best = t.cost - 1e-12 * t.cost;
    std::size_t bi = k;
    int bh = -1;
    for (std::size_t i = 0; i < k; ++i) {
      for (int h = 0; h < n; ++h) {
        if (is_medoid[static_cast<std::size_t>(h)]) continue;
        double c = 0.0;
        for (int u = 0; u < n; ++u) {
          const auto uu = static_cast<std::size_t>(u);
          const double keep = t.nearest[uu] == static_cast<int>(i) ? t.d2[uu] : t.d1[uu];
          c += u == h ? 0.0 : std::min(keep, s(u, h));
        }
        if (c < best) best = c, bi = i, bh = h;
      }
    }
    if (bh < 0) return;
    medoids[bi] = bh;
  }
}

// Each area joins its nearest medoid's class; medoid i is class i, so all k classes are non-empty.
std::vector<int> assign_to_medoids(const Eigen::MatrixXd& s, const std::vector<int>& medoids) {
  const MedoidTables t = medoid_tables(s, medoids);
  return t.nearest;
}

}  // namespace

std::vector<int> heuristic_partition(const Eigen::MatrixXd& s, int k, std::uint64_t seed, int restarts) {
  const auto n = static_cast<int>(s.rows());
  std::vector<int> best(static_cast<std::size_t>(n), 0);
  if (k <= 1) return best;
  if (k >= n) {
    std::iota(best.begin(), best.end(), 0);
    return best;
  }
  std::mt19937_64 rng(seed);
  double best_cost = std::numeric_limits<double>::infinity();
  const int runs = std::max(1, restarts);
  for (int run = 0; run < runs; ++run) {
    std::vector<int> medoids;
    if (run == 0) {
      // BUILD: the most central area, then greedily the area that reduces Σ nearest distance most.
      std::vector<double> d(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
      int first = 0;
      double first_sum = std::numeric_limits<double>::infinity();
      for (int u = 0; u < n; ++u) {
        const double sum = s.row(u).sum();
        if (sum < first_sum) first_sum = sum, first = u;
      }
      medoids.push_back(first);
      for (int u = 0; u < n; ++u) d[static_cast<std::size_t>(u)] = s(u, first);
      d[static_cast<std::size_t>(first)] = 0.0;
      std::vector<bool> taken(static_cast<std::size_t>(n), false);
      taken[static_cast<std::size_t>(first)] = true;
      while (static_cast<int>(medoids.size()) < k) {
        int pick = -1;
        double gain_best = -1.0;
        for (int c = 0; c < n; ++c) {
          if (taken[static_cast<std::size_t>(c)]) continue;
          double gain = 0.0;
          for (int u = 0; u < n; ++u) gain += std::max(0.0, d[static_cast<std::size_t>(u)] - (u == c ? 0.0 : s(u, c)));
          if (gain > gain_best) gain_best = gain, pick = c;
        }
        medoids.push_back(pick);
        taken[static_cast<std::size_t>(pick)] = true;
        for (int u = 0; u < n; ++u)
          d[static_cast<std::size_t>(u)] = std::min(d[static_cast<std::size_t>(u)], u == pick ? 0.0 : s(u, pick));
      }
    } else {
      std::vector<int> all(static_cast<std::size_t>(n));
      std::iota(all.begin(), all.end(), 0);
      for (int i = 0; i < k; ++i) {
        std::uniform_int_distribution<int> pick(i, n - 1);
        std::swap(all[static_cast<std::size_t>(i)], all[static_cast<std::size_t>(pick(rng))]);
      }
      medoids.assign(all.begin(), all.begin() + k);
    }
    pam_swap(s, medoids);
    std::vector<int> a = assign_to_medoids(s, medoids);
    local_search(s, k, a);
    canonicalize(a);
    const double c = half_objective(s, a);
    if (c < best_cost) best_cost = c, best = a;
  }
  return best;
}

}  // namespace tipforge::cluster_detail
