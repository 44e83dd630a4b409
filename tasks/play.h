// Action generators for continuous data collection: the scripted play operator and uniform
// random actions. Both are pure functions of (state, rng): the same seed gives the same data.
#pragma once

#include <deque>

#include "tasks/operator.h"

namespace pg::tasks {

class PlayGenerator {
 public:
  PlayGenerator(const robot::Controller& c, OperatorOptions o = OperatorOptions()) : c_(c), op_(c, o), lead_(o.lead_steps) {}
  // Forget any behaviour in progress (at the start of a segment).
  void Reset() { queue_.clear(); }
  // The next action; plans the next behaviour from `s` when the current one is finished.
  robot::Action Next(const physics::State& s, Rng& rng);
  // The behaviour being executed (empty before the first call).
  const std::string& behaviour() const { return behaviour_; }
  int64_t behaviours_started() const { return started_; }
  // Behaviours planned as retries of one that left the block where it was.
  int64_t retries() const { return retries_; }

 private:
  const robot::Controller& c_;
  Operator op_;
  int lead_ = 0;
  std::deque<robot::Action> queue_;
  std::string behaviour_;
  Eigen::Vector3d block_at_start_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d block_rot_at_start_ = Eigen::Matrix3d::Identity();
  int64_t started_ = 0;
  int64_t retries_ = 0;
};

// Actions drawn uniformly from robot::Bounds(), independently every control step (the paper's
// random-exploration data).
robot::Action RandomAction(Rng& rng);

}  // namespace pg::tasks
