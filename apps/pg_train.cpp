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
#include "core/files.h"
#include "core/json_file.h"
#include "core/limits.h"
#include "learning/config.h"
#include "learning/train.h"
#include "eval/validate.h"
#include "scene/model.h"

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

namespace pg {
namespace {

int TrainMain(int argc, char** argv) {
  learning::TrainOptions o;
  o.steps = 15000;  // the main job's play-method length: LMP ~10 min on one thread here (docs/learning.md)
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
  app.add_option("--steps", o.steps, "Training steps (per task for bc)")->capture_default_str()
      ->check(apps::Int(1, kMaxTrainSteps));
  app.add_option("--seed", o.seed, "Seed of initialisation, windows and noise")->capture_default_str()->check(apps::Seed());
  app.add_option("--threads", o.threads, "Torch intra-op threads (results are reproducible per thread count)")
      ->capture_default_str()->check(apps::Threads());
  app.add_option("--out", o.out, "Run directory (must not exist or be empty)");
  app.add_option("--config", o.config_path, "JSON file of the method's config keys");
  app.add_option("--resume", o.resume, "Continue the run in this directory (all settings from its config.json)");
  app.add_option("--checkpoint-every", o.checkpoint_every, "Steps between checkpoints (0 = only at the end)")
      ->capture_default_str()->check(apps::Int(0, kMaxTrainSteps));
  app.add_option("--tasks", tasks, "bc: comma-separated task names (default: all 18)");
  std::string val_data, val_split = "val";
  int64_t val_every = 0, val_horizon = 300;
  int val_per_task = 0;
  app.add_option("--val-data", val_data,
                 "Expert set for closed-loop validation during training (its --val-split instances, pg-eval's "
                 "protocol); the best-validated weights become DIR/model.pt (last in DIR/last/)");
  app.add_option("--val-split", val_split, "Split of --val-data (never test: tune on val)")->capture_default_str()
      ->check(CLI::IsMember({"val", "train"}));
  app.add_option("--val-every", val_every, "Steps between closed-loop validations (0 = only at the end)")
      ->capture_default_str()->check(apps::Int(0, 100000000));
  app.add_option("--val-per-task", val_per_task, "Instances per task (0 = all of the split)")->capture_default_str()
      ->check(apps::Int(0, 100000));
  double val_stop = 0;
  app.add_option("--val-stop", val_stop,
                 "Stop a model once its validation success reaches this fraction (0 = never; e.g. 1 = all "
                 "instances: the best weights cannot improve)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--val-horizon", val_horizon, "Rollout horizon of validation, control steps")->capture_default_str()
      ->check(apps::Int(1, 100000));
  app.add_flag("--print-config", print_config, "Print the method's default config JSON and exit");
  app.add_flag("--paper", paper, "With --print-config: the paper-scale config instead");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-train");
  }
  // A resumed run keeps every setting of DIR/config.json: an option that would change one is refused,
  // not silently ignored.
  if (!o.resume.empty())
    for (const char* name : {"--method", "--data", "--obs", "--steps", "--seed", "--threads", "--out", "--config",
                             "--checkpoint-every", "--tasks", "--val-data", "--val-split", "--val-every",
                             "--val-per-task", "--val-horizon", "--val-stop", "--print-config", "--paper"})
      if (app.count(name) > 0)
        Fail(name, std::string("cannot be used with --resume (the run continues with the settings in ") + o.resume +
                       "/config.json)");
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
  // Closed-loop validation: the options of a resumed run come from its config.json (a missing one
  // is reported by learning::Train, naming it).
  if (!o.resume.empty() && val_data.empty() && std::filesystem::exists(o.resume + "/config.json")) {
    try {
      const auto j = ReadJsonFile(o.resume + "/config.json");
      if (j.contains("validation") && !j["validation"].is_null()) {
        const auto& v = j["validation"];
        val_data = v.at("data").get<std::string>();
        val_split = v.at("split").get<std::string>();
        val_every = v.at("every").get<int64_t>();
        val_per_task = v.at("per_task").get<int>();
        val_horizon = v.at("horizon").get<int64_t>();
        val_stop = v.contains("stop") ? v.at("stop").get<double>() : 0.0;  // runs made before --val-stop
      }
    } catch (const nlohmann::json::exception& e) {
      Fail(o.resume + "/config.json", std::string("key 'validation': ") + e.what());
    }
  }
  std::unique_ptr<eval::SplitValidator> validator;
  if (!val_data.empty()) {
    eval::EvalOptions eo;
    eo.horizon = val_horizon;
    eo.threads = o.threads;
    eo.stop_on_success = true;
    validator = std::make_unique<eval::SplitValidator>(val_data, val_split, scene::DefaultScenePath(), val_per_task, eo);
    o.validate = [&](const rollout::PolicyFactory& f, const std::string& m, int task) { return validator->Success(f, m, task); };
    o.validate_every = val_every > 0 ? val_every : o.steps;
    o.validate_stop = val_stop;
    o.validation_json = nlohmann::ordered_json{{"data", std::filesystem::absolute(val_data).string()},
                                               {"split", val_split}, {"every", o.validate_every},
                                               {"per_task", val_per_task}, {"horizon", val_horizon}, {"stop", val_stop},
                                               {"instances", validator->instances()}}.dump();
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
