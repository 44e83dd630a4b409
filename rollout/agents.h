// The non-learned agents as Policies behind the one episode loop: the scripted experts, the play
// operator (both privileged: they read the simulator through the Env they are bound to), uniform
// random actions and dataset replay (both pure: observations in, actions out).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rollout/episode.h"
#include "tasks/experts.h"
#include "tasks/play.h"

namespace pg::rollout {

// A policy with privileged access: RunEpisode binds it to the Env before Reset(). It may read the
// simulator state (never write it).
class ScriptedPolicy : public Policy {
 public:
  void Bind(const Env* env) { env_ = env; }

 protected:
  const Env& env() const;
  const Env* env_ = nullptr;
};

// The scripted expert of one task: plans its waypoints from the state at Reset() (seeded), plays
// them, and is done.
class ExpertPolicy : public ScriptedPolicy {
 public:
  explicit ExpertPolicy(const tasks::Experts& experts) : experts_(experts) {}
  void Reset(const Goal& goal, uint64_t seed) override;  // goal.task selects the task
  robot::Action Act(const Observation& obs) override;
  std::string name() const override { return "expert"; }
  bool done() const override { return next_ >= actions_.size(); }
  // The goal snapshot the plan aims at (tasks::Experts::Plan).
  const tasks::Snapshot& intended() const { return intended_; }

 private:
  const tasks::Experts& experts_;
  std::vector<robot::Action> actions_;
  size_t next_ = 0;
  tasks::Snapshot intended_;
};

// The collector's expert protocol, in one place (pg-collect expert and the tests use it): attempt
// `index` of task `t` under run seed `seed` (seeding rule in rollout/seeds.h). The start is
// sampled with tasks::Experts::SampleStart (settled, using `scratch`); the checker's goal is the
// snapshot the expert aims at; 10 settle steps follow the script; the horizon is the script's
// length (the expert ends the episode itself).
constexpr int kExpertSettleSteps = 10;
EpisodeSpec MakeExpertSpec(const tasks::Experts& experts, tasks::Task t, uint64_t seed, int64_t index,
                           physics::World* scratch);

// The scripted play operator (tasks/play.h), continuous: never done.
class PlayPolicy : public ScriptedPolicy {
 public:
  explicit PlayPolicy(const robot::Controller& c, tasks::OperatorOptions o = tasks::OperatorOptions()) : c_(c), o_(o) {}
  void Reset(const Goal& goal, uint64_t seed) override;
  robot::Action Act(const Observation& obs) override;
  std::string name() const override { return "play"; }
  bool Label(robot::Action* out) const override;
  // Behaviours started and retries, over every episode since construction.
  int64_t behaviours_started() const { return behaviours_ + (gen_ ? gen_->behaviours_started() : 0); }
  int64_t retries() const { return retries_ + (gen_ ? gen_->retries() : 0); }

 private:
  bool perturbed() const { return o_.exec_noise_m > 0 || o_.exec_noise_rad > 0; }  // corrective play
  const robot::Controller& c_;
  tasks::OperatorOptions o_;
  std::optional<tasks::PlayGenerator> gen_;
  int64_t behaviours_ = 0, retries_ = 0;
  Rng rng_;
  // Corrective play: the perturbation's own stream (the operator's draws are those of unperturbed
  // play), its current value, and the last unperturbed target.
  Rng noise_rng_;
  std::array<double, 6> noise_{};
  robot::Action label_{};
};

// Actions drawn uniformly from robot::Bounds() every step (tasks::RandomAction).
class RandomPolicy : public Policy {
 public:
  void Reset(const Goal&, uint64_t seed) override { rng_ = Rng(seed); }
  robot::Action Act(const Observation&) override { return tasks::RandomAction(rng_); }
  std::string name() const override { return "random"; }

 private:
  Rng rng_;
};

// Plays back a fixed action sequence (e.g. a dataset episode's actions), then is done.
class ReplayPolicy : public Policy {
 public:
  explicit ReplayPolicy(std::vector<robot::Action> actions) : actions_(std::move(actions)) {}
  void Reset(const Goal&, uint64_t) override { next_ = 0; }
  robot::Action Act(const Observation&) override;
  std::string name() const override { return "replay"; }
  bool done() const override { return next_ >= actions_.size(); }

 private:
  std::vector<robot::Action> actions_;
  size_t next_ = 0;
};

// A PolicyFactory from a function.
class FunctionFactory : public PolicyFactory {
 public:
  explicit FunctionFactory(std::function<std::unique_ptr<Policy>()> f) : f_(std::move(f)) {}
  std::unique_ptr<Policy> Make() const override { return f_(); }

 private:
  std::function<std::unique_ptr<Policy>()> f_;
};

}  // namespace pg::rollout
