// The paper's robustness perturbation, from any start state: move the end effector by exactly
// `distance_m` (commanded) in a seeded random direction, through the action interface, before
// the policy starts.
//
// The direction is uniform on the sphere. A direction is redrawn (and counted) when the straight
// path to the target would leave the action bounds, enter the keep-out volume above the desk
// (tool centre below desk top + 6 cm anywhere over the desk and cabinet footprint), enter the
// cabinet and shelf (y > 0.05 m below 1.0 m) or end out of the arm's reach (IK residual > 5 mm).
// The end effector then moves in a straight line at `speed_mps` with its orientation and fingers
// held, and holds still for `settle_steps` control steps.
#pragma once

#include <Eigen/Core>

#include "core/rng.h"

namespace pg::rollout {

class Env;

struct PerturbOptions {
  double speed_mps = 0.3;
  int settle_steps = 15;
  int max_draws = 1000;
};

struct PerturbResult {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit
  double commanded_m = 0;   // the distance of the commanded target (= distance_m)
  double achieved_m = 0;    // measured tool-centre displacement after settling
  int redraws = 0;          // directions refused before this one
  int steps = 0;            // control steps spent
};

// Throws pg::Error if distance_m is not finite or negative, or no direction is admissible within
// max_draws draws.
PerturbResult PerturbEndEffector(Env* env, double distance_m, Rng& rng, const PerturbOptions& o = PerturbOptions());

// Whether the straight tool-centre path from `from` to `to` is admissible (see above), without
// the reach test.
bool PerturbPathAdmissible(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace pg::rollout
