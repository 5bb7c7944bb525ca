#pragma once
/// \file
/// The engine's time-ordered event queue (docs/engine.md): events at model steps, processed in step order,
/// then by kind (faults before control before the plant step before recording), then in the order they were
/// scheduled — a deterministic tie-break.

#include <cstdint>
#include <queue>
#include <vector>

namespace bagflow::co_sim {

enum class EventKind : int {
  kFaultStart = 0,
  kFaultEnd = 1,
  kWindowOpen = 2,
  kWindowClose = 3,
  kControl = 4,
  kPlantStep = 5,
  kRecord = 6,
};

struct Event {
  int step = 0;
  EventKind kind = EventKind::kPlantStep;
  int index = 0;  ///< fault or destination index, where it applies
  std::uint64_t sequence = 0;
};

class EventQueue {
 public:
  void Push(int step, EventKind kind, int index = 0) { queue_.push({step, kind, index, next_++}); }
  bool empty() const { return queue_.empty(); }
  Event Pop() {
    Event e = queue_.top();
    queue_.pop();
    return e;
  }

 private:
  struct Later {
    bool operator()(const Event& a, const Event& b) const {
      if (a.step != b.step) return a.step > b.step;
      if (a.kind != b.kind) return static_cast<int>(a.kind) > static_cast<int>(b.kind);
      return a.sequence > b.sequence;
    }
  };
  std::priority_queue<Event, std::vector<Event>, Later> queue_;
  std::uint64_t next_ = 0;
};

}  // namespace bagflow::co_sim
