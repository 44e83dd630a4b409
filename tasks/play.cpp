#include "tasks/play.h"

namespace pg::tasks {

robot::Action PlayGenerator::Next(const physics::State& s, Rng& rng) {
  if (queue_.empty()) {
    const Snapshot snap = Snap(c_, s);
    const prim::Path path = op_.Next(snap, rng, &behaviour_);
    const auto actions = robot::Interpolate(c_.HoldAction(s), path, c_.model().control_hz);
    queue_.assign(actions.begin(), actions.end());
    ++started_;
  }
  const robot::Action a = queue_.front();
  queue_.pop_front();
  return a;
}

robot::Action RandomAction(Rng& rng) {
  const robot::ActionBounds& b = robot::Bounds();
  robot::Action a{};
  for (int i = 0; i < robot::kActionDim; ++i) a[i] = rng.Uniform(b.lo[i], b.hi[i]);
  return a;
}

}  // namespace pg::tasks
