// Training data for the learner, without torch: episodes as float arrays of the 22-d state
// (rollout::StateVector: 19 observation values, then the 3 lamps), actions, optional images, and
// seeded windows that never cross an episode boundary.
#pragma once

#include <cmath>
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
  int64_t labelled = 0;  // episodes whose labels (corrective play) are the training targets
};

// Reads the train and val splits (masks "train" / "val"; without a "train" mask every episode is
// training data; play without a "val" mask: the last training episode is held out as val) of a dataset for `method`: lmp/gcbc need kind "play", bc/mtbc kind "expert".
// `task` >= 0 keeps only that task's demos. `rgb` reads obs/rgb too (required then). Throws a
// one-line pg::Error naming the file on anything wrong.
TrainData LoadTrainData(const std::string& path, Method method, ObsKind obs, int task = -1);

// Hash of a file's bytes (the dataset hash in config.json).
uint64_t FileHash(const std::string& path);

// The learner's features of one 22-d state (rollout::StateVector layout). With c.rot_features = 0
// they are the state itself; with 1 (28 values): ee position (3), ee rotation matrix columns 0 and 1
// (6), fingers (2), block position (3), block rotation columns 0 and 1 (6), door, drawer, 3 buttons
// (5), 3 lamps (3) - the rotation from the Euler angles as R = Rz(yaw) Ry(pitch) Rx(roll).
int FeatureDim(const CommonConfig& c);
// Where rot_features >= 1 puts the block's position, and rot_features 2 and 3 the block relative
// to the gripper (the gripper's position is at 0).
constexpr int kFeatBlockPos = 11, kFeatRelative = 28;
// Features of the proprioceptive part (the rgb models' extra input): the first ProprioDim values.
int ProprioDim(const CommonConfig& c);
void Featurize(const float* state, const CommonConfig& c, float* out);
// The policy's motion features (CommonConfig::vel_frames = H > 0; VelDim values, else none) from
// the 22-d state now and H steps before: end-effector displacement (x, y, z) in cm per step, the
// yaw change (wrapped) in 0.05 rad per step, the first finger's change in 3 mm per step.
constexpr int kVelDim = 5;
int VelDim(const CommonConfig& c);
void VelFeatures(const float* now, const float* past, int frames, float* out);

// Whether the scene (not the arm) differs between two 22-d states: the block moved by more than
// 2 cm or turned by more than ~0.3 (a rotation-matrix entry), the door or drawer by more than 0.1
// of its travel, or a lamp switched (CommonConfig::static_keep).
bool SceneChanges(const float* a, const float* b);

// For every step t of every episode, the end of the next scene change (CommonConfig::event_goal):
// the first step v >= c where c is the first step within event_max after t whose scene
// SceneChanges from t's, and v's scene does not SceneChange over the next event_stable steps;
// -1 where there is none (within event_max of c, or before the episode ends).
struct EventEnds {
  std::vector<std::vector<int32_t>> end;  // [episode][t]
  int64_t steps = 0;                       // all steps of all episodes
};
EventEnds ComputeEventEnds(const std::vector<EpisodeData>& eps, int stable, int max_steps);

// Per-feature mean and standard deviation over the given episodes' states; a standard deviation
// below 1e-6 (a constant column, e.g. a lamp never lit) is replaced by 1, any other is floored at
// c.std_floor.
struct Normalizer {
  std::vector<float> mean, std;
};
Normalizer ComputeNormalizer(const std::vector<EpisodeData>& eps, const CommonConfig& c);

// Relabels the pose part of every action with the end-effector pose `lead` steps later (see
// CommonConfig::label_lead); lead = 0 leaves the episodes as they are.
void RelabelLead(std::vector<EpisodeData>* eps, int lead);
// An angle wrapped to [-pi, pi).
double WrapAngle(double x);

// Magnifies the pose part of every action's offset from the step's pose by `gain` (see
// CommonConfig::label_gain): position a = s + gain (a - s), orientation likewise on the wrapped
// difference (yaw wrapped again); with near_m > 0 by GainAt(gain, near_m, the step's gripper-block
// distance) instead (CommonConfig::gain_near_m). gain = 1 leaves the episodes as they are.
void RelabelGain(std::vector<EpisodeData>* eps, double gain, double near_m = 0.0);
// The label gain of a step whose gripper is `d` metres from the block: `gain` when near_m <= 0;
// else `gain` within near_m, 1 beyond 2 near_m, linear in between (CommonConfig::gain_near_m).
double GainAt(double gain, double near_m, double d);
// The gripper's distance from the block in a 22-d learner state (or the 19-d observation).
inline double BlockDistance(const float* s) {
  const double dx = double(s[0]) - s[8], dy = double(s[1]) - s[9], dz = double(s[2]) - s[10];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The range the MODL bins cover per action dimension: robot::Bounds(), or with c.data_range the
// training actions' range widened by 10% of its span on each side (at least 1 cm / 0.05 rad /
// 2 mm for fingers) and kept inside the bounds.
struct ActionRange {
  std::vector<double> lo, hi;  // kActionDim each
};
ActionRange ComputeActionRange(const std::vector<EpisodeData>& eps, const CommonConfig& c);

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

// The (episode, step) of flat step r of the episodes laid end to end (r below their total steps).
struct EpisodeStep {
  size_t episode;
  int64_t t;
};
EpisodeStep FlatStep(const std::vector<EpisodeData>& eps, uint64_t r);

// Object swaps (CommonConfig::object_swap). The objects of the 22-d state: the block (values
// 8-13), the door (14), the drawer (15), button i with lamp i (16 + i, 19 + i).
struct ObjectSwapIndex {
  std::vector<std::vector<float>> block_rot;  // [episode][t * 6]: the block's rotation columns
  int64_t steps = 0;                          // all steps of all episodes (the donors)
};
ObjectSwapIndex BuildObjectSwapIndex(const std::vector<EpisodeData>& eps);
// One sample's replacements (state index, value), applied to every frame of the window `w`:
// each object that holds still over [w.start, min(goal + c.object_swap_margin, end)] (the block:
// within 1 cm and 0.1 of a rotation-matrix entry of its start values, and never within
// c.object_swap_near of the end effector; door, drawer: 0.02 of the travel; a button 0.1 and its
// lamp unchanged) is, with probability c.object_swap, given the values of a uniformly drawn step.
// Draws from rng only for the still objects (one uniform each, and a donor step when swapped).
using StateOverrides = std::vector<std::pair<int, float>>;
StateOverrides DrawObjectSwap(const std::vector<EpisodeData>& eps, const ObjectSwapIndex& index, const Window& w,
                              const CommonConfig& c, Rng& rng);

// Mean and standard deviation of the episode lengths in seconds (30 Hz): for choosing kappa.
void LengthStats(const std::vector<EpisodeData>& eps, double* mean_s, double* std_s);

}  // namespace pg::learning
