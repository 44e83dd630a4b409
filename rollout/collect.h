// The collection protocols (pg-collect's expert, play and random runs) as library calls, so that
// the app, the Python module and the tests run the same protocol. Every unit of work (one expert
// attempt, one play or random slot) has its own seed derived from the config's seed, runs in its
// own Env, and is stored in a fixed order: the file is bit-identical for every thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rollout/env.h"
#include "tasks/operator.h"

namespace pg::rollout {

// One collection run. `threads` cannot change the data and is not stored in the file.
struct CollectConfig {
  std::string kind = "play";  // expert | play | random
  std::string scene;          // scene file (default: scene::DefaultScenePath())
  std::string out;            // the HDF5 file (written to a temporary name, renamed when complete)
  uint64_t seed = 0;
  int threads = 2;
  int64_t keyframe_every = 150;  // control steps between stored simulator states
  std::string obs = "state";     // rgb: also obs/rgb, rendered before every action
  int size = 128;                // image height and width for obs rgb
  int lead = robot::kDefaultLeadSteps;  // expert / play: the commanded target runs this far ahead
  // expert
  int demos = 100, val = 10, test = 10;  // per task
  std::string tasks;                     // comma-separated names; empty = all 18
  int max_attempts_factor = 3;           // give up on a task after this many attempts per needed demo
  // play / random
  double minutes = 10;
  double slot_minutes = 1;          // independently seeded slots (random: the episode length)
  double min_segment_minutes = 2;   // play: a lost block ends a segment only after this long
  tasks::OperatorOptions oper;      // play: how the scripted operator plays
};

// Throws pg::Error naming the config key ("minutes: must be positive") for a value out of range.
void Validate(const CollectConfig& c);

// The resolved config as stored in the dataset's config attribute (the scene by file name, not
// a path of this machine; the git hash of the build; no thread count).
std::string StoredConfigJson(const CollectConfig& c);

// The operator's options as JSON (part of a play file's config).
std::string OperatorJson(const tasks::OperatorOptions& o);

struct CollectHooks {
  // A camera per worker for obs rgb (render/env_camera.h's EnvCamera); required then.
  std::function<std::unique_ptr<ImageSource>(const std::shared_ptr<const scene::Model>&, int size)> camera;
  // Progress: units done of total (demos for expert, control steps for play/random); called
  // from worker threads.
  std::function<void(int64_t done, int64_t total)> progress;
};

struct TaskAttempts {
  std::string task;
  int64_t attempts = 0, failed = 0;
};

struct CollectSummary {
  std::string kind, out;
  int64_t episodes = 0, samples = 0;
  double minutes = 0;
  std::vector<TaskAttempts> tasks;  // expert
  int64_t behaviours = 0, retries = 0, lost_block_segments = 0;  // play
};

// Runs the collection `c.kind` and writes `c.out`. Throws pg::Error (nothing is left at c.out
// then).
CollectSummary Collect(const CollectConfig& c, const CollectHooks& hooks = CollectHooks());

// What pg-collect prints at the end: the per-task attempt table (expert) and the "wrote" line.
std::string SummaryText(const CollectSummary& s);

}  // namespace pg::rollout
