// Trained models as rollout::Policy objects (no torch in this header).
//   lmp   Reset(goal, seed): the goal observation is encoded once; every replan_every steps
//         (default 32, the paper's kappa) the recurrent state is cleared and a plan z is drawn
//         from the proposal p(z | s_t, s_g) (or its mean with plan_mean).
//   gcbc  the same without z.  bc: the model of goal.task (a bc run directory holds all 18).
//   mtbc  the task id as input.
// With action chunks (config chunk k > 1) a chunk of k steps is predicted every chunk_exec steps
// (and at every replan) and its first chunk_exec actions are executed one per Act call.
// Actions are drawn from the mixture of discretized logistics (or its mode with action_mode), then
// mapped from the bin back to robot::Bounds(). All randomness comes from Reset's seed.
// Torch's intra-op thread count is global: LoadPolicies sets it when `threads` > 0. A policy's
// Reset and Act run on one OpenMP thread whatever the calling thread's setting (restored after).
#pragma once

#include <memory>
#include <string>

#include "rollout/policy.h"

namespace pg::learning {

struct PolicyOptions {
  bool plan_mean = false;    // lmp: the proposal's mean instead of a sample
  bool action_mode = false;  // the most probable component's mean instead of a sample
  int replan_every = 0;      // 0 = the model's config (32 by default)
  int threads = 0;           // > 0: torch::set_num_threads
  double sample_noise = -1;  // >= 0: overrides the model's sample_noise (learning/config.h)
  int chunk_exec = 0;        // > 0: overrides the model's chunk_exec (at most its chunk)
  int finger_mode = -1;      // >= 0: overrides the model's finger_mode (learning/config.h)
  double action_smooth = -1; // >= 0: overrides the model's action_smooth
  double max_target_m = -1;  // >= 0: overrides the model's max_target_m (0 = no clamp)
  double target_gain = -1;   // >= 0: overrides the model's target_gain (the position target's offset
                             // from the end effector times this, before the clamp; then kept inside
                             // robot::Bounds()); 1 = as drawn
  int action_samples = 1;    // > 1: the executed action is the mean of this many independent samples
                             // (per dimension, rounded to a bin): less jitter, the same expected target
  double noise_level = -1;   // >= 0: overrides the model's noise_level (noise_cond models: the input
                             // noise level the policy is told its state has, 0 = clean)
  bool plan_from_demo = false;  // lmp diagnostics: the plan is one sample of plan recognition over the
                                // goal's demo_states (rollout::Goal), kept for the whole episode (the
                                // proposal is not used); a goal without demo_states is an error
};

// `dir` is a run directory of pg-train (or a bc task's subdirectory). Throws a one-line pg::Error
// on missing or damaged files.
std::unique_ptr<rollout::PolicyFactory> LoadPolicies(const std::string& dir, const PolicyOptions& options = {});
// The OpenMP thread count (omp_get_max_threads) the last policy step on the calling thread ran
// with: 1 after any Reset or Act; 0 before the first.
int PolicyStepOmpThreads();

}  // namespace pg::learning
