#include "tasks/play.h"

#include <algorithm>
#include <cmath>

namespace pg::tasks {

robot::Action PlayGenerator::Next(const physics::State& s, Rng& rng) {
  if (queue_.empty()) {
    const Snapshot snap = Snap(c_, s);
    // A block behaviour that left the block where it was (a missed grasp or push) is a retry
    // candidate.
    static const char* kBlockBehaviours[] = {"pick_place_desk", "lift_and_hold", "put_in_shelf", "put_in_drawer",
                                             "sweep_into_drawer", "push_block", "rotate_block", "knock_over",
                                             "drop_block", "door_with_block", "pull_from_shelf", "pick_from_drawer",
                                             "grab_anywhere", "stand_up", "lift_upright", "place_by_drawer", "turn_block"};
    std::string retry;
    // Left where it was: moved less than 1 cm and turned less than 0.2 rad (a rotation in place
    // or standing the block up where it lies is not a failure).
    const Eigen::Matrix3d rot = BlockRot(snap);
    const double turned = std::acos(std::clamp(((block_rot_at_start_.transpose() * rot).trace() - 1) / 2, -1.0, 1.0));
    for (const char* b : kBlockBehaviours)
      if (behaviour_ == b && (BlockPos(snap) - block_at_start_).norm() < 0.01 && turned < 0.2) retry = behaviour_;
    block_at_start_ = BlockPos(snap);
    block_rot_at_start_ = rot;
    const prim::Path path = op_.Next(snap, rng, &behaviour_, retry);
    if (!retry.empty() && behaviour_ == retry) ++retries_;
    const auto actions = robot::Interpolate(c_.HoldAction(s), path, c_.model().control_hz, lead_);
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
