// The C++ side of python/tests/test_policy.py: a trained policy run over a dataset episode's
// states (open loop), printing one action per line (%.17g, exact). Usage:
//   pg_policy_actions RUN_DIR DATA.h5 EPISODE SEED [--task NAME] [--mode]
// The goal is the episode's last state (22-d); --task gives the task instead (BC, Multitask BC).
// An episode with images (obs/rgb) gives the policy each step's image too (pixel models).
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <string>

#include "core/error.h"
#include "dataset/dataset.h"
#include "learning/policies.h"
#include "rollout/policy.h"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: pg_policy_actions RUN_DIR DATA.h5 EPISODE SEED [--task INDEX] [--mode]\n");
    return 2;
  }
  try {
    using namespace pg;
    learning::PolicyOptions po;
    rollout::Goal goal;
    for (int i = 5; i < argc; ++i) {
      if (!std::strcmp(argv[i], "--mode")) po.action_mode = po.plan_mean = true;
      else if (!std::strcmp(argv[i], "--task") && i + 1 < argc) goal.task = std::atoi(argv[++i]);
    }
    const dataset::DatasetReader reader(argv[2]);
    const dataset::Episode e = reader.Read(argv[3]);
    auto obs_at = [&](int64_t t) {
      rollout::Observation o;
      for (int k = 0; k < robot::kObsDim; ++k) o.state[k] = e.obs_state[t * robot::kObsDim + k];
      for (int k = 0; k < robot::kLampCount; ++k) o.lights[k] = e.lights[t * robot::kLampCount + k];
      if (e.has_rgb()) {
        const size_t n = static_cast<size_t>(e.rgb_height) * e.rgb_width * 3;
        o.rgb_height = e.rgb_height;
        o.rgb_width = e.rgb_width;
        o.rgb.assign(e.rgb.begin() + static_cast<std::ptrdiff_t>(t * n), e.rgb.begin() + static_cast<std::ptrdiff_t>((t + 1) * n));
      }
      return o;
    };
    if (goal.task < 0) {
      goal.has_obs = true;
      goal.obs = obs_at(e.num_samples - 1);
    }
    auto policy = learning::LoadPolicies(argv[1], po)->Make();
    policy->Reset(goal, std::stoull(argv[4]));
    for (int64_t t = 0; t < e.num_samples; ++t) {
      const robot::Action a = policy->Act(obs_at(t));
      for (int k = 0; k < robot::kActionDim; ++k) std::printf(k ? ",%.17g" : "%.17g", a[k]);
      std::printf("\n");
    }
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "pg_policy_actions: %s\n", ex.what());
    return 2;
  }
}
