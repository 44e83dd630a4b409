// The scripted play operator: a stand-in for the paper's human in VR.
//
// Play as the paper describes it: look at the current state, pick a goal the scene affords,
// choose one of several ways to reach it, execute it imperfectly, and carry on from wherever it
// ended — no resets, no task labels. The repertoire covers the 18 evaluated behaviours and
// interactions that no task evaluates (pushing the block about, dropping it, knocking the door
// with the held block, nudging things, fidgeting between goals).
#pragma once

#include <string>
#include <vector>

#include "tasks/experts.h"

namespace pg::tasks {

struct OperatorOptions {
  double miss_probability = 0.08;     // a grasp or push aimed off by a few centimetres
  double drop_probability = 0.05;     // let go of a carried block mid-way
  double fidget_probability = 0.15;   // idle motion between goals
  double noise_m = 0.008;             // waypoint jitter
  double min_speed = 0.6, max_speed = 1.5;  // of the primitives' nominal timings (experts: 1.36-1.92)
  // pace and expert_share: the defaults (1.6, 0.5) make half the behaviours the experts' own task
  // plans and play the repertoire's at the experts' pace. Chosen on the validation split
  // (docs/learning.md, "Play like the experts'"): Play-GCBC 512 x 20k 56.7 / 51.1% on two seeds
  // against 26.7% on the previous default (1.0, 0): the operator's slow pace and its own plans,
  // not memorising, separated its play from the evaluation's demos.
  double pace = 1.6;                  // multiplies every behaviour's speed (1.6 = the experts' pace)
  double offgrip_m = 0.025;           // a flat block is gripped up to this far from its centre
  double detour_probability = 0.5;    // a via point on the way to a behaviour's first waypoint
  double pause_probability = 0.15;    // a hesitation at a random waypoint
  double expert_share = 0.5;          // a behaviour is one of the experts' task plans (their habits), not the repertoire's
  double rest_seconds = 0.0;          // > 0: after each behaviour the arm rests U(0.3, rest_seconds) s (choosing the next goal)
  double home_probability = 0.0;      // after a behaviour, return near the arm's rest pose (where the experts start)
  double segment_scale_min = 0.8, segment_scale_max = 1.3;  // every segment's duration scaled by U(min, max)
  double retry_boost = 6.0;           // weight multiplier of a behaviour that just failed
  // Weight multiplier of the behaviours that make or use the scene's rarer states: standing the
  // block up and lifting it upright, putting it into the drawer and taking it out (RareBehaviours()).
  // 1 = the default mix (no draw depends on it).
  double rare_boost = 1.0;
  // Corrective play (DART, Laskey et al. 2017): > 0 executes the operator's target plus an
  // Ornstein-Uhlenbeck perturbation of this stationary standard deviation (m on the position,
  // rad on the orientation; the fingers are never perturbed), correlated over exec_noise_steps
  // control steps. The dataset's `actions` are what was executed (so the episode replays), its
  // `labels` the operator's unperturbed targets: the arm visits states off the operator's path,
  // labelled with the target that leads back to it. 0 (default): no perturbation, no labels.
  double exec_noise_m = 0.0;
  double exec_noise_rad = 0.0;
  double exec_noise_steps = 10.0;
  int lead_steps = robot::kDefaultLeadSteps;  // the commanded target runs this far ahead of the path
};

class Operator {
 public:
  Operator(const robot::Controller& c, OperatorOptions o = OperatorOptions()) : c_(c), o_(o) {}

  // The next behaviour from the current snapshot: a name (for logs/tests, never stored in the
  // data) and its waypoints. Always returns at least one waypoint. `retry`, if not empty, names
  // a behaviour that just failed to move the block: it is chosen again more often (retrying).
  prim::Path Next(const Snapshot& now, Rng& rng, std::string* behaviour = nullptr,
                  const std::string& retry = "") const;

  // The block is somewhere the arm cannot reach (fell to the floor, into the bin, ...).
  static bool BlockLost(const Snapshot& s);
  // The tasks whose expert plan (tasks/experts.h) can start from `s` (what expert_share draws from).
  static std::vector<Task> ExpertFeasible(const Snapshot& s);
  // Names of every behaviour Next() can choose.
  static const std::vector<std::string>& Repertoire();
  // The behaviours OperatorOptions::rare_boost weights.
  static const std::vector<std::string>& RareBehaviours();

 private:
  const robot::Controller& c_;
  OperatorOptions o_;
};

}  // namespace pg::tasks
