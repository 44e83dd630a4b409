// What a policy sees and does: observations and a goal in, actions out. A Policy never touches
// the simulator (no physics::State, no Bullet): the learner (learning/), scripted agents and
// bindings all implement this one interface, and rollout::RunEpisode drives any of them.
//
// The learner's state input is 22-d: the paper's 19-d observation followed by the three lamp
// states (red, green, blue as 0/1). The buttons spring back, so after a press the 19-d
// observation equals the start; the lamps are what says which button was pushed (a deviation from
// the paper, whose observation has no lamps; see README "The environment").
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "robot/spaces.h"

namespace pg::rollout {

constexpr int kStateDim = robot::kObsDim + robot::kLampCount;  // 22

struct Observation {
  robot::Observation state{};          // the 19-d observation (robot/spaces.h)
  std::array<uint8_t, 3> lights{};     // red, green, blue lamps: 1 = lit
  std::vector<uint8_t> rgb;            // H x W x 3 camera image, row 0 = top; empty unless asked
  int rgb_height = 0, rgb_width = 0;
  int64_t step = 0;                    // control steps since the episode's reset
};

// The learner's 22-d state vector: the 19 observation values, then the lamps as 0.0 / 1.0.
std::array<double, kStateDim> StateVector(const Observation& o);
// Same from raw arrays (a dataset's obs/state row and obs/lights row).
std::array<double, kStateDim> StateVector(const double* obs19, const uint8_t* lights3);

// What an episode asks of the policy. Goal-conditioned policies read `obs` (the demo's final
// observation, image included when the Env renders); task-conditioned ones read `task`
// (tasks::Task as int, 0..17); either may be absent (-1 / has_obs false).
struct Goal {
  bool has_obs = false;
  Observation obs;
  int task = -1;
  // Optional, for diagnostics only (pg-eval --plan-from-demo): the learner states of the
  // demonstration this goal was taken from, its first observation to its final one. Empty in
  // every evaluation of the published protocol.
  std::vector<std::array<double, kStateDim>> demo_states;
};

class Policy {
 public:
  virtual ~Policy() = default;
  // Starts an episode. Everything stochastic in the policy must come from `seed` alone, so an
  // episode is reproducible from (start state, goal, seed).
  virtual void Reset(const Goal& goal, uint64_t seed) = 0;
  // The action for the current observation (called once per 30 Hz control step).
  virtual robot::Action Act(const Observation& obs) = 0;
  // Short name for logs and result files ("lmp", "expert", ...).
  virtual std::string name() const = 0;
  // A scripted policy that has played its whole script says so; the episode then ends (after the
  // spec's settle steps). Learned policies never finish on their own.
  virtual bool done() const { return false; }
  // A policy that executes a perturbed action (corrective play, tasks/operator.h exec_noise_m)
  // writes the action it meant for the last Act() into `out` and returns true; the recorder
  // stores it as that step's label. By default the executed action is the label.
  virtual bool Label(robot::Action* /*out*/) const { return false; }
};

// Makes one independent Policy per worker thread (policies keep per-episode memory).
class PolicyFactory {
 public:
  virtual ~PolicyFactory() = default;
  virtual std::unique_ptr<Policy> Make() const = 0;
};

}  // namespace pg::rollout
