// Training data for the learner, without torch: episodes as float arrays of the 22-d state
// (rollout::StateVector: 19 observation values, then the 3 lamps), actions, optional images, and
// seeded windows that never cross an episode boundary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.h"
#include "learning/config.h"
#include "rollout/policy.h"

namespace pg::learning {

constexpr int kStateDim = rollout::kStateDim;  // 22
constexpr int kActionDim = robot::kActionDim;  // 8
constexpr int kProprioDim = 8;                 // end-effector pose and fingers: obs columns 0-7
constexpr int kNumTasks = 18;

// The 18 task names in tasks::Task order (learning/ does not link tasks/; a test checks the order).
const std::vector<std::string>& TaskNames();
// -1 if unknown.
int TaskIndex(const std::string& name);

struct EpisodeData {
  std::string name;
  int64_t n = 0;
  std::vector<float> state;    // n x kStateDim
  std::vector<float> actions;  // n x kActionDim, clipped to robot::Bounds()
  int task = -1;               // expert demos: index into TaskNames()
  std::vector<uint8_t> rgb;    // n x h x w x 3 when loaded with images
  int h = 0, w = 0;
};

struct TrainData {
  std::string path;
  std::string kind;  // play | expert | random
  uint64_t file_hash = 0;
  std::vector<EpisodeData> train, val;
  int h = 0, w = 0;  // image size (rgb) or 0
};

// Reads the train and val splits (masks "train" / "val"; without a "train" mask every episode is
// training data; play without a "val" mask: the last training episode is held out as val) of a dataset for `method`: lmp/gcbc need kind "play", bc/mtbc kind "expert".
// `task` >= 0 keeps only that task's demos. `rgb` reads obs/rgb too (required then). Throws a
// one-line pg::Error naming the file on anything wrong.
TrainData LoadTrainData(const std::string& path, Method method, ObsKind obs, int task = -1);

// Hash of a file's bytes (the dataset hash in config.json).
uint64_t FileHash(const std::string& path);

// Per-column mean and standard deviation of the 22-d state over the given episodes; a standard
// deviation below 1e-6 (a constant column, e.g. a lamp never lit) is replaced by 1.
struct Normalizer {
  std::vector<float> mean, std;
};
Normalizer ComputeNormalizer(const std::vector<EpisodeData>& eps);

struct Window {
  int episode = 0;
  int64_t start = 0;
  int length = 0;  // steps start .. start + length - 1; the last one is the goal
};

// Windows uniformly over every (episode, start) pair that fits: episodes shorter than kappa are
// skipped; kappa is capped at the longest episode.
class WindowSampler {
 public:
  WindowSampler(const std::vector<int64_t>& lengths, int kappa_low, int kappa_high);
  // kappa ~ U[kappa_low, kappa_high] (integers, both included), capped.
  int DrawKappa(Rng& rng) const;
  Window Draw(Rng& rng, int kappa) const;
  int max_length() const { return static_cast<int>(max_len_); }

 private:
  std::vector<int64_t> lengths_;
  int lo_, hi_;
  int64_t max_len_ = 0;
};

// Mean and standard deviation of the episode lengths in seconds (30 Hz): for choosing kappa.
void LengthStats(const std::vector<EpisodeData>& eps, double* mean_s, double* std_s);

}  // namespace pg::learning
