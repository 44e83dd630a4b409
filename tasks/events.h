// Task events in continuous data (play): where, in a recorded stream of snapshots, each of the 18
// checkers fires. This is what "play contains every task" is measured with (pg-coverage --tasks).
//
// Windows: a window is a pair of steps (i, j) of one episode with 1 <= j - i <= max_window_steps,
// i on a grid of start_stride steps; it is a hit of task t when Success(t, s_i, s_j, s_j) — the
// end state is the goal, as in the paper's relabelling of play. An end step j is a hit when some
// window ending at j is.
// Events: the hit end steps of a task are merged into events — consecutive hits, or hits at most
// merge_gap_steps apart, are one event. One door opening is one event, although every window that
// starts before and ends after it is a hit; two openings are two events (the door has to be
// closed in between, which breaks the run of hits).
// Windows never span two episodes (segments of play start from a reset).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tasks/tasks.h"

namespace pg::tasks {

struct EventOptions {
  int max_window_steps = 240;  // 8 s at 30 Hz: the slowest play behaviours (speed 0.6) fit
  int start_stride = 3;        // window starts every 0.1 s
  int merge_gap_steps = 15;    // hits at most 0.5 s apart belong to one event
};

struct Event {
  Task task;
  int64_t first_end = 0, last_end = 0;  // first and last hit end step of the event
  int64_t start = 0;                    // the latest window start that makes first_end a hit
};

// Events of every task in one episode's snapshots (step order), sorted by task then time.
std::vector<Event> FindEvents(const std::vector<Snapshot>& steps, const EventOptions& o = EventOptions());

// Events per task over many episodes.
struct EventCounts {
  std::array<int64_t, kNumTasks> events{};
  int64_t steps = 0;
  void Add(const std::vector<Event>& e, int64_t episode_steps);
};

}  // namespace pg::tasks
