// The paper's Algorithm 1: uniform-cost (Dijkstra) search over the assignment tree.
//
// Layer t of the tree assigns area t (input order) to a class. The edge cost S(e) of eq. 5 is the
// increase of Σ Γ, i.e. the differences between area t and the members its class already has.
// Symmetry breaking: area 0 opens class 0, a new class is always the next unused index, and a child
// is not generated when fewer areas remain than classes still to open, so every leaf has exactly K
// non-empty classes and every partition appears once. The first leaf popped is optimal.
//
// Nodes are stored compactly: the classes of the assigned areas packed into ⌈log2 K⌉ bits each
// (one 64-bit word for N = 30, K = 4) in a flat arena; the queue holds (cost, node, depth).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <queue>

#include "cluster_internal.hpp"

namespace tipforge::cluster_detail {
namespace {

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

// Fixed-width packed class codes.
class PackedArena {
 public:
  PackedArena(int n, int k) {
    while ((1LL << bits_) < k) ++bits_;
    stride_ = (static_cast<std::size_t>(n) * static_cast<std::size_t>(bits_) + 63) / 64;
    mask_ = (std::uint64_t{1} << bits_) - 1;
  }
  [[nodiscard]] std::size_t size() const { return words_.size() / stride_; }
  // Appends a copy of node `from` (or an all-zero code when `from` is the size) and sets area i to c.
  std::uint32_t push_child(std::uint32_t from, int i, int c) {
    const std::size_t at = words_.size();
    words_.resize(at + stride_);
    std::copy_n(words_.begin() + static_cast<std::ptrdiff_t>(from * stride_), stride_,
                words_.begin() + static_cast<std::ptrdiff_t>(at));
    set(at, i, c);
    return static_cast<std::uint32_t>(at / stride_);
  }
  void push_root() { words_.assign(stride_, 0); }
  [[nodiscard]] int get(std::uint32_t node, int i) const {
    const std::size_t bit = static_cast<std::size_t>(i) * static_cast<std::size_t>(bits_);
    const std::size_t word = node * stride_ + bit / 64;
    const unsigned shift = bit % 64;
    std::uint64_t v = words_[word] >> shift;
    if (shift + static_cast<unsigned>(bits_) > 64) v |= words_[word + 1] << (64 - shift);
    return static_cast<int>(v & mask_);
  }

 private:
  void set(std::size_t base, int i, int c) {
    const std::size_t bit = static_cast<std::size_t>(i) * static_cast<std::size_t>(bits_);
    const std::size_t word = base + bit / 64;
    const unsigned shift = bit % 64;
    const auto v = static_cast<std::uint64_t>(c);
    words_[word] = (words_[word] & ~(mask_ << shift)) | (v << shift);
    if (shift + static_cast<unsigned>(bits_) > 64) {
      const unsigned spill = 64 - shift;
      words_[word + 1] = (words_[word + 1] & ~(mask_ >> spill)) | (v >> spill);
    }
  }

  int bits_ = 1;
  std::size_t stride_ = 1;
  std::uint64_t mask_ = 1;
  std::vector<std::uint64_t> words_;
};

}  // namespace

SearchOutcome uniform_cost(const Eigen::MatrixXd& s, int k, Budget& budget) {
  const int n = static_cast<int>(s.rows());
  SearchOutcome out;
  PackedArena arena(n, k);
  arena.push_root();
  std::priority_queue<Entry, std::vector<Entry>, Later> queue;
  queue.push({0.0, 0, 0});
  std::vector<int> assign(static_cast<std::size_t>(n), -1);
  std::vector<double> join(static_cast<std::size_t>(k), 0.0);

  while (!queue.empty()) {
    const Entry e = queue.top();
    const int t = static_cast<int>(e.depth);
    int used = 0;
    for (int j = 0; j < t; ++j) {
      assign[static_cast<std::size_t>(j)] = arena.get(e.node, j);
      used = std::max(used, assign[static_cast<std::size_t>(j)] + 1);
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
      queue.push({e.g + cost, arena.push_child(e.node, t, c), e.depth + 1});
    }
  }
  // Unreachable for 1 ≤ K ≤ N: the tree always has a leaf.
  out.half_lower_bound = 0.0;
  return out;
}

}  // namespace tipforge::cluster_detail
