// The seeding rule, written down once. Every random thing in a run is derived from the run's
// --seed by SubSeed, so any single unit of work can be re-run alone from (seed, indices):
//
//   expert attempt i of task t ....... s = SubSeed(seed, t, i)
//       start state:   tasks::Experts::SampleStart with Rng(s)
//       expert policy: Reset(goal, SubSeed(s, 1, 0))
//   play / random slot k, segment g ... s = SubSeed(seed, k, g)
//       start state:   Controller::InitialState(U(0, 0.03) m perturbation) with Rng(s)
//       policy:        Reset(goal, SubSeed(s, 1, 0))
//   evaluation rollout of task t, demo j (pg-eval, pg-robustness) ... s = SubSeed(seed, t, j)
//       perturbation:  PerturbEndEffector with Rng(SubSeed(s, 2, 0)) — the same for every method
//       policy:        Reset(goal, SubSeed(s, 1, 0))
// t is the task's index (tasks::Task as int), j the demo's position in the split's task mask.
#pragma once

#include <cstdint>

#include "core/hash.h"

namespace pg::rollout {

inline uint64_t SubSeed(uint64_t seed, uint64_t a, uint64_t b) {
  Hasher h;
  h.Bytes(&seed, 8);
  h.Bytes(&a, 8);
  h.Bytes(&b, 8);
  return h.Digest();
}

}  // namespace pg::rollout
