// The paper's Algorithm 1: uniform-cost (Dijkstra) search over the assignment tree.
//
// Layer t of the tree assigns area t (input order) to a class. The edge cost S(e) of eq. 5 is the
// increase of Σ Γ, i.e. the differences between area t and the members its class already has.
// Symmetry breaking: area 0 opens class 0, a new class is always the next unused index, and a child
// is not generated when fewer areas remain than classes still to open, so every leaf has exactly K
// non-empty classes and every partition appears once. The first leaf popped is optimal.
//
// Nodes are stored compactly in an arena (parent index + class of the last assigned area, 8 bytes);
// the queue holds (cost, node, depth). A node's assignment is rebuilt by walking to the root when it
// is expanded.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <queue>

#include "cluster_internal.hpp"

namespace tipforge::cluster_detail {
namespace {

struct Node {
  std::uint32_t parent;  // arena index of the parent (unused for the root)
  std::uint32_t cls;     // class of area depth−1
};

struct Entry {
  double g;             // Σ Γ / 2 of the partial assignment
  std::uint32_t node;   // arena index
  std::uint32_t depth;  // number of areas assigned
};

// Min-heap on g; among equal costs the deeper node first (it is nearer a leaf).
struct Later {
  bool operator()(const Entry& x, const Entry& y) const {
    if (x.g != y.g) return x.g > y.g;
    return x.depth < y.depth;
  }
};

}  // namespace

SearchOutcome uniform_cost(const Eigen::MatrixXd& s, int k, Budget& budget) {
  const int n = static_cast<int>(s.rows());
  SearchOutcome out;
  std::vector<Node> arena;
  arena.push_back({0, 0});
  std::priority_queue<Entry, std::vector<Entry>, Later> queue;
  queue.push({0.0, 0, 0});
  std::vector<int> assign(static_cast<std::size_t>(n), -1);
  std::vector<double> join(static_cast<std::size_t>(k), 0.0);

  while (!queue.empty()) {
    const Entry e = queue.top();
    const int t = static_cast<int>(e.depth);
    // Rebuild the partial assignment of areas 0 … t−1.
    int used = 0;
    for (std::uint32_t v = e.node, depth = e.depth; depth > 0; --depth) {
      assign[depth - 1] = static_cast<int>(arena[v].cls);
      used = std::max(used, static_cast<int>(arena[v].cls) + 1);
      v = arena[v].parent;
    }
    if (t == n) {  // leaf: optimal
      out.assignment = assign;
      out.half_objective = half_objective(s, out.assignment);
      out.half_lower_bound = out.half_objective;
      out.complete = true;
      return out;
    }
    if (!budget.expand() || !budget.may_store(static_cast<std::int64_t>(arena.size()))) {
      out.half_lower_bound = e.g;  // every leaf costs at least the cheapest open node
      return out;
    }
    queue.pop();
    std::fill(join.begin(), join.end(), 0.0);
    for (int j = 0; j < t; ++j) join[static_cast<std::size_t>(assign[static_cast<std::size_t>(j)])] += s(t, j);
    const int remaining_after = n - t - 1;
    for (int c = 0; c <= used && c < k; ++c) {
      const int used_after = c == used ? used + 1 : used;
      if (k - used_after > remaining_after) continue;
      const double cost = c < used ? join[static_cast<std::size_t>(c)] : 0.0;  // S(e), eq. 5 (halved)
      arena.push_back({e.node, static_cast<std::uint32_t>(c)});
      queue.push({e.g + cost, static_cast<std::uint32_t>(arena.size() - 1), e.depth + 1});
    }
  }
  // Unreachable for 1 ≤ K ≤ N: the tree always has a leaf.
  out.half_lower_bound = 0.0;
  return out;
}

}  // namespace tipforge::cluster_detail
