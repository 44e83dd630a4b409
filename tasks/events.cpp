#include "tasks/events.h"

#include <algorithm>

#include "core/error.h"

namespace pg::tasks {

std::vector<Event> FindEvents(const std::vector<Snapshot>& steps, const EventOptions& o) {
  if (o.max_window_steps < 1 || o.start_stride < 1 || o.merge_gap_steps < 0)
    Fail("event options", "max_window_steps and start_stride must be >= 1, merge_gap_steps >= 0");
  std::vector<Event> out;
  const int64_t n = static_cast<int64_t>(steps.size());
  for (Task t : AllTasks()) {
    bool open = false;
    Event cur{t};
    for (int64_t j = 1; j < n; ++j) {
      // Latest start on the stride grid strictly before j, back to the window limit.
      const int64_t lo = std::max<int64_t>(0, j - o.max_window_steps);
      int64_t i = ((j - 1) / o.start_stride) * o.start_stride;
      int64_t hit_start = -1;
      for (; i >= lo; i -= o.start_stride)
        if (Success(t, steps[i], steps[j], steps[j])) {
          hit_start = i;
          break;
        }
      if (hit_start < 0) continue;
      if (open && j - cur.last_end <= o.merge_gap_steps) {
        cur.last_end = j;
        continue;
      }
      if (open) out.push_back(cur);
      cur = Event{t, j, j, hit_start};
      open = true;
    }
    if (open) out.push_back(cur);
  }
  return out;
}

void EventCounts::Add(const std::vector<Event>& e, int64_t episode_steps) {
  for (const Event& x : e) ++events[static_cast<int>(x.task)];
  steps += episode_steps;
}

}  // namespace pg::tasks
