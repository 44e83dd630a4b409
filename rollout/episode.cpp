#include "rollout/episode.h"

#include <algorithm>

#include "core/error.h"
#include "rollout/agents.h"
#include "rollout/parallel.h"
#include "rollout/record.h"

namespace pg::rollout {

EpisodeResult RunEpisode(Env* env, Policy* policy, const EpisodeSpec& spec) {
  const std::string where = spec.name.empty() ? std::string("episode") : spec.name;
  if (spec.horizon <= 0) Fail(where, "horizon must be at least 1 control step, got " + std::to_string(spec.horizon));
  if (spec.settle_steps < 0) Fail(where, "settle_steps must be >= 0");
  if (spec.task >= tasks::kNumTasks) Fail(where, "task index " + std::to_string(spec.task) + " out of range");
  if (spec.task >= 0 && !spec.check_goal && !spec.goal.has_obs)
    Fail(where, "a checked episode needs a goal observation or check_goal");
  EpisodeResult r;
  r.name = spec.name;
  env->Reset(spec.start);
  const tasks::Snapshot check_start = env->Snap();
  const tasks::Snapshot check_goal = spec.check_goal ? *spec.check_goal : SnapshotOf(spec.goal.obs);
  if (spec.perturb_m > 0) {
    Rng prng(spec.perturb_seed);
    r.perturb = PerturbEndEffector(env, spec.perturb_m, prng);
  }
  if (auto* scripted = dynamic_cast<ScriptedPolicy*>(policy)) scripted->Bind(env);
  policy->Reset(spec.goal, spec.policy_seed);

  std::unique_ptr<EpisodeRecorder> rec;
  if (spec.record) {
    rec = std::make_unique<EpisodeRecorder>(env->controller(), spec.keyframe_every);
    rec->Begin(*env->world());
  }
  std::vector<uint8_t> rgb;
  int rgb_h = 0, rgb_w = 0;
  // One observation per step: what the policy acts on, what the recorder's images are, and what
  // the checker sees (the camera renders once per step, never for a discarded observation).
  Observation obs = env->Observe();
  // `acted`: the action is the policy's (not a settle step's hold), so its label is asked for.
  auto step = [&](const robot::Action& a, bool acted) {
    if (rec) {
      if (!obs.rgb.empty()) {
        rgb.insert(rgb.end(), obs.rgb.begin(), obs.rgb.end());
        rgb_h = obs.rgb_height, rgb_w = obs.rgb_width;
      }
      robot::Action label;
      rec->Step(env->world(), a, acted && policy->Label(&label) ? &label : nullptr);
      env->CountStep();
      obs = env->Observe();
    } else {
      obs = env->Step(a);
    }
    ++r.steps;
    if (spec.task >= 0) {
      const bool ok = tasks::Success(static_cast<tasks::Task>(spec.task), check_start, check_goal, SnapshotOf(obs));
      if (ok && r.first_success < 0) r.first_success = r.steps;
      r.success_end = ok;
    }
  };
  try {
    for (int64_t t = 0; t < spec.horizon && !policy->done(); ++t) {
      step(policy->Act(obs), true);
      if (spec.stop_on_success && r.first_success >= 0) break;
      if (spec.terminate && spec.terminate(*env, r.steps)) break;
    }
    if (spec.settle_steps > 0) {
      const robot::Action hold = env->controller().HoldAction(env->state());
      for (int i = 0; i < spec.settle_steps; ++i) step(hold, false);
    }
  } catch (const Error& e) {
    Fail(where, e.what());
  }
  r.success = r.first_success >= 0;
  r.final_hash = env->state_hash();
  if (rec) {
    r.episode = rec->Finish("", "", spec.policy_seed, r.success_end);
    if (!rgb.empty()) {
      r.episode.rgb = std::move(rgb);
      r.episode.rgb_height = rgb_h;
      r.episode.rgb_width = rgb_w;
    }
  }
  return r;
}

std::vector<EpisodeResult> RunEpisodes(std::shared_ptr<const scene::Model> model, const PolicyFactory& factory,
                                       const std::vector<EpisodeSpec>& specs, const RunOptions& opt) {
  PolicySet one;
  one.factories = {&factory};
  one.of.assign(specs.size(), 0);
  return RunEpisodes(std::move(model), one, specs, opt);
}

std::vector<EpisodeResult> RunEpisodes(std::shared_ptr<const scene::Model> model, const PolicySet& policies,
                                       const std::vector<EpisodeSpec>& specs, const RunOptions& opt) {
  return RunEpisodes(std::move(model), policies, static_cast<int64_t>(specs.size()),
                     [&specs](int64_t i) { return specs[static_cast<size_t>(i)]; }, opt);
}

std::vector<EpisodeResult> RunEpisodes(std::shared_ptr<const scene::Model> model, const PolicySet& policies, int64_t n,
                                       const std::function<EpisodeSpec(int64_t i)>& spec_of, const RunOptions& opt) {
  if (static_cast<int64_t>(policies.of.size()) != n) Fail("RunEpisodes", "PolicySet::of needs one entry per episode");
  for (int64_t i = 0; i < n; ++i) {
    const int k = policies.of[static_cast<size_t>(i)];
    if (k >= static_cast<int>(policies.factories.size()) || (k >= 0 && !policies.factories[k]) || (k < 0 && !policies.make))
      Fail("RunEpisodes", "episode " + std::to_string(i) + ": no policy for it (PolicySet)");
  }
  struct Worker {
    std::unique_ptr<Env> env;
    std::vector<std::unique_ptr<Policy>> policies;  // per factory
  };
  std::vector<EpisodeResult> out;
  out.reserve(static_cast<size_t>(std::max<int64_t>(0, n)));
  OrderedParallel(
      n, opt.threads, n,
      [&] {
        Worker w;
        w.env = std::make_unique<Env>(model, opt.camera ? opt.camera() : nullptr);
        for (const PolicyFactory* f : policies.factories) w.policies.push_back(f->Make());
        return w;
      },
      [&](Worker& w, int64_t i, const std::atomic<bool>&) {
        const EpisodeSpec spec = spec_of(i);
        const int k = policies.of[static_cast<size_t>(i)];
        if (k >= 0) return RunEpisode(w.env.get(), w.policies[static_cast<size_t>(k)].get(), spec);
        const std::unique_ptr<Policy> own = policies.make(i);
        return RunEpisode(w.env.get(), own.get(), spec);
      },
      [&](int64_t i, EpisodeResult&& r) {
        out.push_back(std::move(r));
        if (opt.on_result) opt.on_result(i + 1, out.back());
      });
  return out;
}

}  // namespace pg::rollout
