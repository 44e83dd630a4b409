// Episodes: one spec type, one RunEpisode, and RunEpisodes for many on the deterministic pool.
// Collection (pg-collect), evaluation (pg-eval, pg-robustness), the tests and bindings all run
// episodes through here, so they share one protocol:
//
//   1. the Env is reset to `start` exactly; the checker's start snapshot is taken;
//   2. optionally the end effector is perturbed (PerturbEndEffector, seeded by perturb_seed;
//      not recorded, not counted in the horizon);
//   3. the policy is Reset(goal, policy_seed) and acts once per control step until it is done(),
//      the horizon is reached, the checker passes (stop_on_success), or terminate() says so;
//   4. settle_steps more steps hold the arm still (Controller::HoldAction), so things come to rest;
//   5. the checker (task >= 0) is evaluated after every step (success at any step) and at the end.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dataset/dataset.h"
#include "rollout/env.h"
#include "rollout/perturb.h"
#include "rollout/policy.h"

namespace pg::rollout {

struct EpisodeSpec {
  std::string name;                          // for messages and records ("grasp_lift/demo_12")
  physics::State start;                      // restored exactly
  Goal goal;                                 // what the policy is given
  int task = -1;                             // checker: tasks::Task as int; -1 = none (play, random)
  std::optional<tasks::Snapshot> check_goal; // the checker's goal; default: goal.obs
  uint64_t policy_seed = 0;
  double perturb_m = 0;                      // end-effector perturbation before the policy starts
  uint64_t perturb_seed = 0;
  int64_t horizon = 0;                       // control steps the policy may take (> 0)
  int settle_steps = 0;                      // hold steps after the policy (checked and recorded)
  bool stop_on_success = false;
  // Called after every control step with the step count so far; true ends the episode.
  std::function<bool(const Env&, int64_t steps)> terminate;
  // Recording (EpisodeRecorder): the episode as a dataset::Episode, images included when the Env
  // has a camera (the image before each action, like obs/rgb).
  bool record = false;
  int64_t keyframe_every = 150;
};

struct EpisodeResult {
  std::string name;
  bool success = false;        // the checker passed at some step
  bool success_end = false;    // ... and at the end
  int64_t first_success = -1;  // control steps taken when it first passed (-1: never)
  int64_t steps = 0;           // control steps taken (policy + settle)
  uint64_t final_hash = 0;     // physics::Hash of the final state
  PerturbResult perturb;       // what the perturbation did (zero when perturb_m = 0)
  dataset::Episode episode;    // when spec.record: name empty, task empty, seed = policy_seed
};

// Runs one episode in `env` with `policy`. Throws pg::Error for an invalid spec or a failure in
// the simulation (naming spec.name).
EpisodeResult RunEpisode(Env* env, Policy* policy, const EpisodeSpec& spec);

struct RunOptions {
  int threads = 1;
  // One camera per worker (null or empty: state observations only).
  std::function<std::unique_ptr<ImageSource>()> camera;
  // Called on the calling thread after each finished episode, in input order.
  std::function<void(int64_t done, const EpisodeResult&)> on_result;
};
// Runs every spec on `opt.threads` workers (each with its own Env and Policy from `factory`);
// results come back in input order and are bit-identical for every thread count.
std::vector<EpisodeResult> RunEpisodes(std::shared_ptr<const scene::Model> model, const PolicyFactory& factory,
                                       const std::vector<EpisodeSpec>& specs, const RunOptions& opt);

// Several policies in one run (an evaluation of several models): every worker makes one policy
// per factory; specs[i] runs with the policy of factories[of[i]], or, where of[i] < 0, with a
// policy made for that episode alone by make(i) (e.g. the replay of its demo).
struct PolicySet {
  std::vector<const PolicyFactory*> factories;
  std::vector<int> of;  // one per spec
  std::function<std::unique_ptr<Policy>(int64_t i)> make;
};
std::vector<EpisodeResult> RunEpisodes(std::shared_ptr<const scene::Model> model, const PolicySet& policies,
                                       const std::vector<EpisodeSpec>& specs, const RunOptions& opt);
// The same for n episodes whose specs are made on the workers by spec_of(i) (an evaluation's
// specs hold goal images: they are not all kept in memory at once).
std::vector<EpisodeResult> RunEpisodes(std::shared_ptr<const scene::Model> model, const PolicySet& policies, int64_t n,
                                       const std::function<EpisodeSpec(int64_t i)>& spec_of, const RunOptions& opt);

}  // namespace pg::rollout
