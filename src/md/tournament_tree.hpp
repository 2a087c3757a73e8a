#pragma once
// Global priority structure over particles: a complete binary tournament tree (the 1998 code's "FEL").
//
// Every particle holds exactly one scheduled event (its earliest; Smallenburg's single-event scheme),
// so the tree has one leaf per particle. Each internal node stores the time and the index of the
// earlier of its two children; update(i) replays the matches on the path from leaf i to the root
// (at most log2 N comparisons, fewer when the leaf loses early; no allocation), and top() is the root. Ties in time are
// broken by a 64-bit key that the engine derives from the event's type and the global ids of the particles it names, so
// the order does not depend on local indices (decomposition-independent).
#include <cstdint>
#include <limits>
#include <vector>

namespace md {

class TournamentTree {
 public:
  void reset(int n) {
    m_n = n;
    m_leaves = 1;
    while (m_leaves < n) m_leaves <<= 1;
    m_node.assign(2 * static_cast<std::size_t>(m_leaves), Node{});
    m_tie.assign(m_leaves, std::numeric_limits<std::uint64_t>::max());
    for (int i = 0; i < m_leaves; ++i) m_node[m_leaves + i] = Node{std::numeric_limits<double>::infinity(), i};
    for (int k = m_leaves - 1; k >= 1; --k) m_node[k] = winner(m_node[2 * k], m_node[2 * k + 1]);
  }

  void update(int i, double t, std::uint64_t tie) {
    m_tie[i] = tie;
    int k = m_leaves + i;
    m_node[k].time = t;
    for (k >>= 1; k >= 1; k >>= 1) {
      const Node w = winner(m_node[2 * k], m_node[2 * k + 1]);
      // A node whose winner was another leaf and still is holds the same value as before, and so
      // does every node above it: stop.
      if (m_node[k].index != i && w.index == m_node[k].index) return;
      m_node[k] = w;
    }
  }

  // Hint that update(i) follows soon: fetches the bottom levels of leaf i's path (the levels that do not
  // stay in cache for large N) and its tie key.
  void prefetch(int i) const {
    std::size_t k = static_cast<std::size_t>(m_leaves) + static_cast<std::size_t>(i);
    __builtin_prefetch(&m_tie[i], 1);
    for (int level = 0; level < 4 && k > 1; ++level, k >>= 1) __builtin_prefetch(&m_node[k ^ 1]);
  }

  int top() const { return m_node[1].index; }
  double top_time() const { return m_node[1].time; }
  int size() const { return m_n; }
  std::size_t memory_bytes() const {
    return m_node.capacity() * sizeof(Node) + m_tie.capacity() * sizeof(std::uint64_t);
  }

 private:
  struct Node {
    double time = std::numeric_limits<double>::infinity();
    int index = 0;
  };
  Node winner(const Node& a, const Node& b) const {
    if (a.time < b.time) return a;
    if (b.time < a.time) return b;
    return m_tie[a.index] <= m_tie[b.index] ? a : b;
  }
  int m_n = 0, m_leaves = 1;
  std::vector<Node> m_node;
  std::vector<std::uint64_t> m_tie;
};

}  // namespace md
