// policy_trace: runs a trained policy closed loop from one expert demo's start (pg-eval's protocol)
// and prints, step by step, its end-effector position and commanded target beside the demo's: where
// a rollout leaves its demonstration. A diagnostic, not a test.
//   policy_trace MODEL_DIR EXPERT.h5 SPLIT TASK [INDEX] [--mode] [--every N]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "eval/instances.h"
#include "learning/policies.h"
#include "rollout/agents.h"
#include "rollout/episode.h"
#include "scene/model.h"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: policy_trace MODEL_DIR EXPERT.h5 SPLIT TASK [INDEX] [--mode] [--every N]\n");
    return 2;
  }
  try {
    using namespace pg;
    int index = 0, every = 1;
    learning::PolicyOptions po;
    po.threads = 1;
    for (int i = 5; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--mode") po.action_mode = po.plan_mean = true;
      else if (a == "--every" && i + 1 < argc) every = std::atoi(argv[++i]);
      else index = std::atoi(argv[i]);
    }
    auto model = scene::LoadModel(scene::DefaultScenePath());
    robot::Controller ctrl(model);
    const tasks::Task task = tasks::FromName(argv[4]);
    const eval::TaskInstance* inst = nullptr;
    const auto all = eval::LoadInstances(argv[2], argv[3], ctrl);
    for (const auto& x : all)
      if (x.task == task && x.index == index) inst = &x;
    if (!inst) Fail(argv[2], "no such instance");
    auto factory = learning::LoadPolicies(argv[1], po);
    auto policy = factory->Make();
    rollout::Env env(model);
    rollout::EpisodeSpec spec;
    spec.start = inst->start;
    spec.task = static_cast<int>(task);
    spec.goal.task = spec.task;
    spec.goal.has_obs = true;
    spec.goal.obs = inst->goal_obs;
    spec.check_goal = rollout::SnapshotOf(inst->goal_obs);
    spec.policy_seed = 1;
    spec.horizon = 2 * inst->demo_steps + 30;
    spec.record = true;
    const rollout::EpisodeResult r = rollout::RunEpisode(&env, policy.get(), spec);
    std::printf("%s %s index %d: demo %lld steps, rollout success %d (first at %lld)\n", argv[4], inst->demo.c_str(),
                index, static_cast<long long>(inst->demo_steps), r.success ? 1 : 0,
                static_cast<long long>(r.first_success));
    // The demo's own observations come from replaying its actions (bit-exact).
    rollout::ReplayPolicy replay(inst->demo_actions);
    rollout::EpisodeSpec ds = spec;
    ds.horizon = inst->demo_steps;
    const rollout::EpisodeResult d = rollout::RunEpisode(&env, &replay, ds);
    std::printf("   t | rollout ee (mm)        target-ee (mm)       fing |  meas  block (mm)          | demo ee (mm)           target-ee (mm)       fing\n");
    for (int64_t t = 0; t < r.episode.num_samples; t += every) {
      const double* o = &r.episode.obs_state[t * 19];
      const double* a = &r.episode.actions[t * 8];
      std::printf("%4lld | %6.1f %6.1f %6.1f   %6.1f %6.1f %6.1f  %5.1f", static_cast<long long>(t), 1e3 * o[0], 1e3 * o[1],
                  1e3 * o[2], 1e3 * (a[0] - o[0]), 1e3 * (a[1] - o[1]), 1e3 * (a[2] - o[2]), 1e3 * a[6]);
      // The measured fingers (the sum of both) and the block's position.
      std::printf(" | %5.1f %6.1f %6.1f %6.1f", 1e3 * (o[6] + o[7]), 1e3 * o[8], 1e3 * o[9], 1e3 * o[10]);
      if (t < d.episode.num_samples) {
        const double* p = &d.episode.obs_state[t * 19];
        const double* b = &d.episode.actions[t * 8];
        std::printf(" | %6.1f %6.1f %6.1f   %6.1f %6.1f %6.1f  %5.1f", 1e3 * p[0], 1e3 * p[1], 1e3 * p[2], 1e3 * (b[0] - p[0]),
                    1e3 * (b[1] - p[1]), 1e3 * (b[2] - p[2]), 1e3 * b[6]);
      }
      std::printf("\n");
    }
    return 0;
  } catch (const pg::Error& e) {
    std::fprintf(stderr, "policy_trace: error: %s\n", e.what());
    return 2;
  }
}
