// pg-train: trains Play-LMP, Play-GCBC, per-task BC or Multitask BC on a dataset (learning/).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "core/error.h"
#include "learning/config.h"
#include "learning/train.h"

namespace pg {
namespace {

int TrainMain(int argc, char** argv) {
  learning::TrainOptions o;
  o.steps = 3000;  // the default LMP config on 180 min of play: ~30 min on this 2-core machine (docs/learning.md)
  std::string method = "lmp", obs = "state", tasks;
  bool print_config = false, paper = false;
  CLI::App app{
      "pg-train: learns a policy from a dataset with LibTorch (CPU).\n"
      "  lmp   Play-LMP (plan recognition + proposal + plan-conditioned policy) on play windows\n"
      "  gcbc  Play-GCBC (goal-conditioned, no plan) on play windows\n"
      "  bc    one policy per task on that task's expert demos (all 18 in one run: DIR/<task>/)\n"
      "  mtbc  one policy with the task id as input on all expert demos\n"
      "DIR gets config.json (resolved, seed, threads, dataset hash, git), model.pt + model.json,\n"
      "metrics.csv, checkpoint.pt (every --checkpoint-every steps, atomic) and curve.png.\n"
      "--config FILE.json sets the method's keys (print them with --print-config)."};
  app.add_option("--method", method, "lmp | gcbc | bc | mtbc")->capture_default_str();
  app.add_option("--data", o.data, "Dataset (.h5): play for lmp/gcbc, expert for bc/mtbc");
  app.add_option("--obs", obs, "state | rgb (images from obs/rgb, see pg-render)")->capture_default_str();
  app.add_option("--steps", o.steps, "Training steps (per task for bc)")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of initialisation, windows and noise")->capture_default_str();
  app.add_option("--threads", o.threads, "Torch intra-op threads (results are reproducible per thread count)")
      ->capture_default_str();
  app.add_option("--out", o.out, "Run directory (must not exist or be empty)");
  app.add_option("--config", o.config_path, "JSON file of the method's config keys");
  app.add_option("--resume", o.resume, "Continue the run in this directory (all settings from its config.json)");
  app.add_option("--checkpoint-every", o.checkpoint_every, "Steps between checkpoints (0 = only at the end)")
      ->capture_default_str();
  app.add_option("--tasks", tasks, "bc: comma-separated task names (default: all 18)");
  app.add_flag("--print-config", print_config, "Print the method's default config JSON and exit");
  app.add_flag("--paper", paper, "With --print-config: the paper-scale config instead");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-train");
  }
  o.method = learning::MethodFromName(method, "--method");
  o.obs = learning::ObsFromName(obs, "--obs");
  if (print_config) {
    const auto c = paper ? learning::PaperConfig(o.method) : learning::DefaultConfig(o.method);
    std::printf("%s\n", learning::ConfigJson(c).c_str());
    return 0;
  }
  std::stringstream ts(tasks);
  for (std::string t; std::getline(ts, t, ',');)
    if (!t.empty()) o.tasks.push_back(t);
  if (o.resume.empty()) {
    if (o.data.empty()) Fail("--data", "a dataset is required");
    if (o.out.empty()) Fail("--out", "a run directory is required");
  }
  learning::Train(o);
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) {
  // OpenMP threads that spin while waiting (libgomp's default) slow torch down ~8x on a shared,
  // oversubscribed machine (measured: 0.25 vs 1.9 steps/s). libgomp reads the policy when it is
  // loaded, before main, so set it and start again once.
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);  // on failure carry on with the default policy
  }
  return pg::apps::Main("pg-train", pg::TrainMain, argc, argv);
}
