// Task events in continuous data (tasks/events.h): the counting rule on constructed streams, and a
// short play run in which the events of many tasks are found.
#include <catch2/catch.hpp>

#include <set>

#include "tasks/events.h"
#include "tasks/play.h"
#include "tasks/snapshots.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;

namespace {

int64_t Count(const std::vector<Event>& e, Task t) {
  int64_t n = 0;
  for (const auto& x : e) n += x.task == t;
  return n;
}

// Appends `steps` snapshots ramping the door from its last value to `to`.
void RampDoor(std::vector<Snapshot>* s, double to, int steps) {
  const double from = s->back().obs[14];
  for (int i = 1; i <= steps; ++i) s->push_back(test::Door(s->back(), from + (to - from) * i / steps));
}
void Hold(std::vector<Snapshot>* s, int steps) {
  for (int i = 0; i < steps; ++i) s->push_back(s->back());
}

}  // namespace

TEST_CASE("events: one per occurrence, separate occurrences counted apart", "[tasks][events]") {
  std::vector<Snapshot> s = {test::Base()};
  Hold(&s, 30);
  RampDoor(&s, 1.0, 60);  // open
  Hold(&s, 60);
  RampDoor(&s, 0.0, 60);  // close
  Hold(&s, 30);
  RampDoor(&s, 1.0, 45);  // open again
  Hold(&s, 300);
  const auto e = FindEvents(s);
  CHECK(Count(e, Task::kOpenSliding) == 2);
  CHECK(Count(e, Task::kCloseSliding) == 1);
  CHECK(Count(e, Task::kOpenDrawer) == 0);
  CHECK(Count(e, Task::kPushRed) == 0);
  // The first event's first hit end is where the door first counts as open (0.75) and its start
  // is before the door had moved half its travel... i.e. within the first ramp.
  for (const auto& x : e)
    if (x.task == Task::kOpenSliding && x.first_end < 200) {
      CHECK(x.first_end == 31 + 44);  // door = 45/60 = 0.75 at step 30 + 45
      CHECK(x.start < x.first_end);
      CHECK(x.last_end >= x.first_end);
    }
}

TEST_CASE("events: the window length bounds how slow an occurrence may be", "[tasks][events]") {
  // Opening over 600 steps: in 240 steps the door moves 0.4 < the 0.5 the checker asks for.
  std::vector<Snapshot> slow = {test::Base()};
  RampDoor(&slow, 1.0, 600);
  Hold(&slow, 50);
  CHECK(Count(FindEvents(slow), Task::kOpenSliding) == 0);
  // A window long enough sees it.
  EventOptions wide;
  wide.max_window_steps = 700;
  CHECK(Count(FindEvents(slow, wide), Task::kOpenSliding) == 1);
  // Over 300 steps: 240 steps move 0.8, enough.
  std::vector<Snapshot> ok = {test::Base()};
  RampDoor(&ok, 1.0, 300);
  CHECK(Count(FindEvents(ok), Task::kOpenSliding) == 1);
}

TEST_CASE("events: hits close together merge, far apart do not", "[tasks][events]") {
  std::vector<Snapshot> s = {test::Base()};
  Hold(&s, 20);
  Snapshot lit = s.back();
  lit.lights[0] = 1;
  s.push_back(lit);  // red on at step 21
  Hold(&s, 10);
  s.push_back(test::Base());  // off again at step 32: windows starting in between still see a change
  Hold(&s, 400);
  s.push_back(lit);  // on again much later
  Hold(&s, 20);
  const auto e = FindEvents(s);
  CHECK(Count(e, Task::kPushRed) == 2);
  // With no merging and a window of 3 steps, the double press is two events (hits at 21-23 and
  // 32-34 are more than 0 steps apart), the late one a third.
  EventOptions o;
  o.max_window_steps = 3;
  o.start_stride = 1;
  o.merge_gap_steps = 0;
  CHECK(Count(FindEvents(s, o), Task::kPushRed) == 3 * 3);  // every hit step its own event
  o.merge_gap_steps = 1;
  CHECK(Count(FindEvents(s, o), Task::kPushRed) == 3);
  // Bad options are an error, not a crash.
  o.start_stride = 0;
  CHECK_THROWS(FindEvents(s, o));
}

TEST_CASE("events: a short play run contains many of the tasks", "[tasks][events][play]") {
  robot::Controller c(test::ShippedModel());
  physics::World w(c.model_ptr());
  Rng rng(11);
  w.SetState(c.InitialState(0.01, rng));
  PlayGenerator play(c);
  std::vector<Snapshot> s;
  const int steps = 30 * 60 * 4;  // 4 minutes
  for (int t = 0; t < steps; ++t) {
    s.push_back(Snap(c, w.GetState()));
    c.Step(&w, play.Next(w.GetState(), rng));
  }
  const auto e = FindEvents(s);
  std::set<Task> seen;
  for (const auto& x : e) seen.insert(x.task);
  std::string names;
  for (Task t : seen) names += std::string(Name(t)) + " ";
  INFO("tasks seen in 4 minutes of play: " << names);
  CHECK(seen.size() >= 9);
  // Counted on the same snapshots twice: the same events.
  CHECK(FindEvents(s).size() == e.size());
}
