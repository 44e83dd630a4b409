// Recording episodes from the simulator into dataset::Episode, and replaying them exactly.
//
// An EpisodeRecorder drives a physics::World through a robot::Controller. Per control step t it
// stores the observation and lamp states before the action, the action *as commanded* (not the
// clipped one the controller applies: like the paper's teleoperation data, the dataset holds what
// the operator asked for; the controller clips deterministically, so replaying the stored action
// reproduces the run), then the observation after it. Keyframes — serialized physics::States
// (physics::Serialize, exactly restorable) — are taken at step 0, every `keyframe_every` control
// steps, and at the end (the state after the last action), so any stretch of an episode can be
// restored and re-simulated without replaying it from the start.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dataset/dataset.h"
#include "physics/world.h"
#include "robot/control.h"

namespace pg::rollout {

class EpisodeRecorder {
 public:
  // keyframe_every: control steps between stored states (default 150 = 5 s at 30 Hz), >= 1.
  explicit EpisodeRecorder(const robot::Controller& controller, int64_t keyframe_every = 150);

  // Starts an episode at the world's current state (stores keyframe 0). Discards anything recorded.
  void Begin(const physics::World& world);
  // Records obs and lights before, the action, Controller::Step, the obs after; keyframes on schedule.
  // `label` (corrective play): the action the policy meant, stored as the step's label; once one
  // step has a label every step has one (the executed action where none is given).
  void Step(physics::World* world, const robot::Action& action, const robot::Action* label = nullptr);
  // The recorded episode: dones = 1 at the last step, rewards = 1 there if `success`, else 0.
  // Adds the final state as a keyframe if it is not one already. Throws pg::Error if no step was
  // recorded. The recorder is then empty until the next Begin().
  dataset::Episode Finish(const std::string& name, const std::string& task, uint64_t seed, bool success);

  int64_t steps() const { return steps_; }
  int64_t keyframe_every() const { return keyframe_every_; }

 private:
  void Keyframe(const physics::World& world);
  const robot::Controller& c_;
  int64_t keyframe_every_;
  bool begun_ = false;
  int64_t steps_ = 0;
  dataset::Episode e_;
  physics::State last_;  // the state after the last recorded action
};

// JSON for the dataset's env_args: environment name, scene file, rates, substeps, model hash,
// observation and action names and the action bounds.
std::string EnvArgsJson(const scene::Model& model);
// The dataset attributes for `model`: rates, model hash, names, env_args, the build's git hash.
dataset::DatasetInfo MakeDatasetInfo(const scene::Model& model, const std::string& kind, uint64_t seed,
                                      const std::string& config_json);

// Exact re-simulation of a stored episode.
struct ReplayOptions {
  bool verify = false;   // compare every stored observation, lamp state and keyframe bitwise
  int64_t steps = -1;    // replay at most this many control steps (-1 = all)
  // Called after every control step t (0-based) with the world after action t.
  std::function<void(int64_t t, const physics::World&)> on_step;
};
struct ReplayResult {
  int64_t steps = 0;           // control steps replayed
  int64_t checked_values = 0;  // observation / lamp values compared
  int64_t checked_keyframes = 0;
  int64_t mismatches = 0;      // differing values and keyframes
  std::string first_mismatch;  // one line: which dataset, step, column, stored vs replayed
  uint64_t final_hash = 0;     // physics::Hash of the final state
  physics::State initial;      // the restored keyframe 0
};
// Restores keyframe 0 of `episode` into `world` (deserialized against the world's model) and
// replays its actions. `where` prefixes messages ("file.h5: /data/demo_0"). Throws pg::Error if a
// stored state cannot be deserialized for this model.
ReplayResult ReplayEpisode(const robot::Controller& controller, physics::World* world,
                           const dataset::Episode& episode, const std::string& where, const ReplayOptions& opt);

}  // namespace pg::rollout
