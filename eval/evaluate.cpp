#include "eval/evaluate.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/hash.h"
#include "core/json.h"
#include "rollout/agents.h"
#include "rollout/episode.h"
#include "rollout/seeds.h"

namespace pg::eval {

std::vector<Job> MakeJobs(size_t levels, size_t models, size_t instances) {
  std::vector<Job> jobs;
  jobs.reserve(levels * models * instances);
  for (size_t l = 0; l < levels; ++l)
    for (size_t m = 0; m < models; ++m)
      for (size_t i = 0; i < instances; ++i) jobs.push_back({static_cast<int>(l), static_cast<int>(m), static_cast<int>(i)});
  return jobs;
}

rollout::EpisodeSpec MakeSpec(const TaskInstance& inst, const AgentInfo& m, double level, const EvalOptions& o) {
  rollout::EpisodeSpec spec;
  const uint64_t s = rollout::SubSeed(o.seed, static_cast<uint64_t>(inst.task), static_cast<uint64_t>(inst.index));
  spec.name = m.dir + " " + tasks::Name(inst.task) + "/" + inst.demo;
  spec.start = inst.start;
  spec.task = static_cast<int>(inst.task);
  spec.goal.task = static_cast<int>(inst.task);
  spec.goal.has_obs = true;
  spec.goal.obs = inst.goal_obs;
  if (o.plan_from_demo) spec.goal.demo_states = inst.demo_states;
  spec.check_goal = rollout::SnapshotOf(inst.goal_obs);
  spec.policy_seed = rollout::SubSeed(s, 1, 0);
  spec.perturb_m = level;
  spec.perturb_seed = rollout::SubSeed(s, 2, 0);  // the same for every model and level
  spec.horizon = o.horizon;
  spec.stop_on_success = o.stop_on_success;
  return spec;
}

void Validate(const EvalOptions& o) {
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    Fail("shard", std::to_string(o.shard) + " of " + std::to_string(o.shards) + " shards: must be K of N with 0 <= K < N");
  if (o.horizon < 1) Fail("horizon", "must be at least 1, got " + std::to_string(o.horizon));
  if (o.threads < 1) Fail("threads", "must be at least 1, got " + std::to_string(o.threads));
  if (o.levels.empty()) Fail("levels", "no perturbation level");
  for (size_t i = 0; i < o.levels.size(); ++i) {
    if (!std::isfinite(o.levels[i]) || o.levels[i] < 0 || o.levels[i] > 1)
      Fail("levels", "each level must be a finite distance in [0, 1] m");
    for (size_t k = 0; k < i; ++k)
      if (o.levels[i] == o.levels[k]) Fail("levels", "a level is given twice (levels must be distinct)");
  }
}

std::vector<RolloutRecord> RunEvaluation(const std::shared_ptr<const scene::Model>& model,
                                         const std::vector<Agent>& models,
                                         const std::vector<TaskInstance>& instances, const EvalOptions& o,
                                         const std::function<void(int64_t, int64_t)>& progress,
                                         const CameraFactory& make_camera) {
  Validate(o);
  const std::vector<Job> all = MakeJobs(o.levels.size(), models.size(), instances.size());
  std::vector<int64_t> mine;
  for (size_t j = 0; j < all.size(); ++j)
    if (static_cast<int>(j % o.shards) == o.shard) mine.push_back(static_cast<int64_t>(j));
  // A bc run directory holds one model per task and may have been trained on some tasks only:
  // every task of the instances is checked before any rollout runs (it failed mid-evaluation).
  for (const auto& m : models) {
    if (!m.factory || m.info.method != "bc") continue;
    const std::unique_ptr<rollout::Policy> p = m.factory->Make();
    std::set<int> seen;
    for (const auto& inst : instances) {
      if (!seen.insert(static_cast<int>(inst.task)).second) continue;
      const rollout::EpisodeSpec spec = MakeSpec(inst, m.info, 0.0, o);
      try {
        p->Reset(spec.goal, spec.policy_seed);
      } catch (const Error&) {
        Fail(m.info.dir, std::string("has no bc model of task ") + tasks::Name(inst.task) +
                             " (trained with --tasks without it?): evaluate it with --only, or train that task");
      }
    }
  }
  // Pixel models need an Env camera; the goal image is rendered from the demo's final state.
  int camera = 0;
  for (const auto& m : models)
    if (m.info.input == "rgb") camera = std::max(camera, m.info.image_size);
  // One loop for everything: rollout::RunEpisodes, a policy per model on every worker (the
  // replay of a demo is made per rollout).
  rollout::PolicySet ps;
  std::vector<int> factory_of(models.size(), -1);
  for (size_t k = 0; k < models.size(); ++k)
    if (models[k].factory) {
      factory_of[k] = static_cast<int>(ps.factories.size());
      ps.factories.push_back(models[k].factory.get());
    }
  for (const int64_t j : mine) ps.of.push_back(factory_of[all[j].model]);
  // Specs are made on the workers: with pixel models each holds a goal image.
  const auto spec_of = [&](int64_t k) {
    const Job& job = all[mine[k]];
    return MakeSpec(instances[job.instance], models[job.model].info, o.levels[job.level], o);
  };
  ps.make = [&](int64_t k) -> std::unique_ptr<rollout::Policy> {
    return std::make_unique<rollout::ReplayPolicy>(instances[all[mine[k]].instance].demo_actions);
  };
  rollout::RunOptions ro;
  ro.threads = o.threads;
  if (camera > 0) {
    if (!make_camera) Fail("evaluation", "pixel models need a camera");
    ro.camera = [&] { return make_camera(camera); };
  }
  if (progress) ro.on_result = [&](int64_t done, const rollout::EpisodeResult&) { progress(done, static_cast<int64_t>(mine.size())); };
  const std::vector<rollout::EpisodeResult> results =
      rollout::RunEpisodes(model, ps, static_cast<int64_t>(mine.size()), spec_of, ro);
  std::vector<RolloutRecord> out;
  out.reserve(mine.size());
  for (size_t k = 0; k < mine.size(); ++k) {
    const int64_t j = mine[k];
    const Job& job = all[j];
    const Agent& m = models[job.model];
    const TaskInstance& inst = instances[job.instance];
    const rollout::EpisodeResult& r = results[k];
    RolloutRecord rec;
    rec.job = j;
    rec.model = m.info.dir;
    rec.method = m.info.method;
    rec.task = tasks::Name(inst.task);
    rec.demo = inst.demo;
    rec.demo_index = inst.index;
    rec.perturb_m = o.levels[job.level];
    rec.seed = rollout::SubSeed(o.seed, static_cast<uint64_t>(inst.task), static_cast<uint64_t>(inst.index));
    rec.success = r.success;
    rec.success_end = r.success_end;
    rec.first_success = r.first_success;
    rec.steps = r.steps;
    rec.final_hash = r.final_hash;
    rec.perturb_achieved_m = r.perturb.achieved_m;
    rec.perturb_redraws = r.perturb.redraws;
    out.push_back(std::move(rec));
  }
  return out;
}

}  // namespace pg::eval
