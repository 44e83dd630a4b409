// The evaluation protocol's task instances (the paper's): a held-out expert demo is one instance.
// The simulator is reset to the demo's stored initial state (keyframe 0, bit-exact); the goal is
// the demo's final state (its last keyframe: the observation, lamps and — for pixel models — the
// image of the state after the last action); success is the task's checker with start = the
// demo's start and goal = its final state.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "physics/state.h"
#include "robot/control.h"
#include "rollout/policy.h"
#include "tasks/tasks.h"

namespace pg::eval {

struct TaskInstance {
  tasks::Task task;
  int index = 0;            // position of the demo in the split's list for its task (0, 1, ...)
  std::string demo;         // "demo_12"
  int64_t demo_steps = 0;   // length of the demonstration
  physics::State start;     // keyframe 0
  physics::State final;     // the state after the demo's last action
  rollout::Observation goal_obs;  // observation of `final` (no image)
  std::vector<robot::Action> demo_actions;  // the demo's actions (the open-loop replay baseline)
  // The demo's learner states before each action, then the goal's (demo_steps + 1 rows).
  std::vector<std::array<double, rollout::kStateDim>> demo_states;
};

// Reads the instances of `split` (train, val or test) of an expert set, task by task in
// tasks::AllTasks() order, demos in mask order. Throws pg::Error naming the file if it is not an
// expert set, lacks the split or a task mask, or a stored state does not fit `c`'s model.
std::vector<TaskInstance> LoadInstances(const std::string& path, const std::string& split, const robot::Controller& c);

}  // namespace pg::eval
