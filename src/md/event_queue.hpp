#pragma once
// The engine's global priority structure: a tournament tree (default) or a calendar queue, chosen at
// run time (-md_queue). Both hold one entry per particle and pop in the same order (time, then the
// same tie key), so the choice changes speed only, never a trajectory (docs/md.md: measured choice).
#include <cstdint>

#include "md/calendar_queue.hpp"
#include "md/tournament_tree.hpp"

namespace md {

enum class QueueKind { tournament, calendar };

class EventQueue {
 public:
  explicit EventQueue(QueueKind kind = QueueKind::tournament) : m_kind(kind) {}
  void reset(int n) {
    if (m_kind == QueueKind::tournament)
      m_tree.reset(n);
    else
      m_cal.reset(n);
  }
  void update(int i, double t, std::uint64_t tie) {
    if (m_kind == QueueKind::tournament)
      m_tree.update(i, t, tie);
    else
      m_cal.update(i, t, tie);
  }
  void prefetch(int i) const {
    if (m_kind == QueueKind::tournament) m_tree.prefetch(i);
  }
  int top() { return m_kind == QueueKind::tournament ? m_tree.top() : m_cal.top(); }
  QueueKind kind() const { return m_kind; }
  std::size_t memory_bytes() const {
    return m_kind == QueueKind::tournament ? m_tree.memory_bytes() : m_cal.memory_bytes();
  }

 private:
  QueueKind m_kind;
  TournamentTree m_tree;
  CalendarQueue m_cal;
};

}  // namespace md
