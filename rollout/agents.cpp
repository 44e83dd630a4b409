#include "rollout/agents.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "robot/script.h"
#include "rollout/seeds.h"

namespace pg::rollout {

const Env& ScriptedPolicy::env() const {
  if (!env_) Fail(name(), "scripted policy used before RunEpisode bound it to an Env");
  return *env_;
}

void ExpertPolicy::Reset(const Goal& goal, uint64_t seed) {
  if (goal.task < 0 || goal.task >= tasks::kNumTasks) Fail("expert", "the goal names no task");
  const tasks::Task t = static_cast<tasks::Task>(goal.task);
  const physics::State s = env().state();
  const robot::Controller& c = env().controller();
  Rng rng(seed);
  const auto path = experts_.Plan(t, tasks::Snap(c, s), rng, &intended_);
  actions_ = robot::Interpolate(c.HoldAction(s), path, c.model().control_hz, experts_.lead());
  next_ = 0;
}

robot::Action ExpertPolicy::Act(const Observation&) {
  if (next_ >= actions_.size()) Fail("expert", "Act() after the script ended");
  return actions_[next_++];
}

EpisodeSpec MakeExpertSpec(const tasks::Experts& experts, tasks::Task t, uint64_t seed, int64_t index,
                           physics::World* scratch) {
  EpisodeSpec spec;
  const uint64_t s = SubSeed(seed, static_cast<uint64_t>(t), static_cast<uint64_t>(index));
  Rng rng(s);
  spec.name = std::string(tasks::Name(t)) + "/attempt_" + std::to_string(index);
  spec.start = experts.SampleStart(t, rng, scratch);
  spec.task = static_cast<int>(t);
  spec.goal.task = static_cast<int>(t);
  spec.policy_seed = SubSeed(s, 1, 0);
  // The checker's goal: what the expert aims at (planned here exactly as ExpertPolicy will).
  Rng prng(spec.policy_seed);
  tasks::Snapshot intended;
  const auto path = experts.Plan(t, tasks::Snap(experts.controller(), spec.start), prng, &intended);
  spec.check_goal = intended;
  spec.goal.has_obs = true;
  spec.goal.obs.state = intended.obs;
  spec.goal.obs.lights = intended.lights;
  spec.horizon = static_cast<int64_t>(robot::Interpolate(experts.controller().HoldAction(spec.start), path,
                                                         experts.controller().model().control_hz).size());
  spec.settle_steps = kExpertSettleSteps;
  return spec;
}

void PlayPolicy::Reset(const Goal&, uint64_t seed) {
  rng_ = Rng(seed);
  noise_rng_ = Rng(SubSeed(seed, 7, 0));
  noise_.fill(0.0);
  if (gen_) behaviours_ += gen_->behaviours_started(), retries_ += gen_->retries();
  gen_.emplace(c_, o_);  // a fresh operator: nothing carried over from the last episode
}

robot::Action PlayPolicy::Act(const Observation&) {
  if (!gen_) Fail("play", "Act() before Reset()");
  label_ = gen_->Next(env().state(), rng_);
  if (!perturbed()) return label_;
  // Ornstein-Uhlenbeck: stationary standard deviation sigma, correlation time exec_noise_steps.
  const double rho = std::exp(-1.0 / o_.exec_noise_steps);
  const double k = std::sqrt(1.0 - rho * rho);
  const robot::ActionBounds& b = robot::Bounds();
  robot::Action a = label_;
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? o_.exec_noise_m : o_.exec_noise_rad;
    noise_[i] = rho * noise_[i] + k * sigma * noise_rng_.Normal();
    a[i] = std::clamp(label_[i] + noise_[i], b.lo[i], b.hi[i]);
  }
  return a;
}

bool PlayPolicy::Label(robot::Action* out) const {
  if (!perturbed()) return false;
  *out = label_;
  return true;
}

robot::Action ReplayPolicy::Act(const Observation&) {
  if (next_ >= actions_.size()) Fail("replay", "Act() after the last stored action");
  return actions_[next_++];
}

}  // namespace pg::rollout
