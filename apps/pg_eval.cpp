// pg-eval and pg-robustness: the paper's evaluation of trained models on the 18 tasks (held-out
// expert demos), optionally under end-effector perturbation; tables, plots, per-rollout records,
// videos; shards and merging. One source, two programs (PG_ROBUSTNESS selects the defaults).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "core/error.h"
#include "core/dir_lock.h"
#include "core/hash.h"
#include "learning/data.h"
#include "eval/evaluate.h"
#include "eval/outputs.h"
#include "eval/videos.h"
#include "learning/run_dir.h"
#include "render/env_camera.h"

namespace fs = std::filesystem;

namespace pg {
namespace {

#ifdef PG_ROBUSTNESS
constexpr const char* kApp = "pg-robustness";
#else
constexpr const char* kApp = "pg-eval";
#endif

// The flags: the evaluation's config (eval/outputs.h) plus where and how to write it.
struct Options : eval::EvalConfig {
  std::vector<std::string> models;
  std::string out, scene = scene::DefaultScenePath();
  std::vector<std::string> merge;
  std::string shard;
  std::vector<double> levels;
  double max_perturb = -1, step = 0.05;
  int video = 0, video_size = 128;
  int64_t job = -1;
};

int EvalMain(int argc, char** argv) {
  Options o;
  o.app = kApp;
#ifdef PG_ROBUSTNESS
  const bool robustness = true;
  CLI::App app{"pg-robustness: the paper's robustness sweep (Fig. 4b). Before each rollout the end effector is moved\n"
               "from the demo's start by the level (m) in a seeded random direction — the same for every model —\n"
               "then the model runs closed loop. Writes results.md / summary.csv / results.json / records.csv and\n"
               "robustness.png (mean success against perturbation) and robustness_per_task.png."};
  o.max_perturb = 0.4;
#else
  const bool robustness = false;
  CLI::App app{"pg-eval: the paper's 18-task evaluation. Each held-out expert demo of --split is one task instance:\n"
               "reset to its stored start, give its final state as the goal (or the task to BC models), run closed\n"
               "loop at 30 Hz for --horizon steps; success = the task's checker at any step. Writes results.md (the\n"
               "paper's table, per-task table, LMP differences), summary.csv, results.json, records.csv (one line\n"
               "per rollout) and config.json to --out. Results are identical for every --threads."};
#endif
  app.add_option("--models", o.models, "Model directories (pg-train --out) or builtin:replay, builtin:random");
  app.add_option("--only", o.only, "Comma-separated task names: evaluate only these (tuning; the published tables use all 18)");
  app.add_option("--tasks", o.tasks, "Expert set whose held-out demos are the task instances (pg-collect expert)");
  app.add_option("--split", o.split, "Split of the expert set: test (report) or val (tune)")->capture_default_str();
  app.add_option("--out", o.out, "Output directory")->required();
  app.add_option("--threads", o.eval.threads, "Worker threads (results do not depend on it)")->capture_default_str()
      ->check(apps::Threads());
  app.add_option("--seed", o.eval.seed, "Evaluation seed (perturbations, stochastic policies)")->capture_default_str()
      ->check(apps::Seed());
  app.add_option("--horizon", o.eval.horizon, "Control steps per rollout (30 Hz)")->capture_default_str()
      ->check(apps::Int(1, 100000));
  app.add_option("--levels", o.levels, "Perturbation levels in m (default: 0 for pg-eval; 0 to --max-perturb in "
                 "steps of --step for pg-robustness)")->check(apps::Num(0.0, 1.0));
  app.add_option("--max-perturb", o.max_perturb, "Largest perturbation level (m)")->capture_default_str()
      ->check(apps::Num(0.0, 1.0));
  app.add_option("--step", o.step, "Level spacing with --max-perturb (m)")->capture_default_str()->check(apps::Num(0.001, 1.0));
  app.add_option("--shard", o.shard, "K/N: run only jobs with index % N == K and write their records (merge with "
                 "--merge)");
  app.add_option("--merge", o.merge, "Combine the records of shard directories into one result (no rollouts run)");
  app.add_option("--video", o.video, "Record the first K rollouts per task and model as MP4 (live view | goal) plus "
                 "a contact sheet per model, in OUT/videos")->capture_default_str()->check(apps::Int(0, 1000));
  app.add_option("--video-size", o.video_size, "Video image size")->capture_default_str()->check(apps::Int(16, 1024));
  app.add_option("--job", o.job, "Re-run one rollout (its job index in records.csv) and print its record")
      ->check(apps::Int(0, 1e15));
  app.add_flag("--stop-on-success", o.eval.stop_on_success, "End a rollout at its first success (faster; success at "
               "the end is then not measured)");
  app.add_option("--sample-noise", o.sample_noise, "Learned policies: scale of the logistic noise of a sampled action "
                 "(0 = the drawn component's mean; default: the model's sample_noise)")->check(apps::Num(0.0, 10.0));
  app.add_option("--finger-mode", o.finger_mode, "Learned policies: 1 = the finger target is the most probable "
                 "component's mean, the pose still sampled; 0 = sampled (default: the model's finger_mode)")
      ->check(apps::Int(0, 1));
  app.add_option("--action-smooth", o.action_smooth, "Learned policies: execute a moving average of the drawn "
                 "position and finger targets with this weight on the previous one (0 = as drawn; default: the model's action_smooth)")
      ->check(apps::Num(0.0, 0.99));
  app.add_option("--max-target", o.max_target_m, "Learned policies: a position target further than this from the "
                 "end effector is pulled in to it, metres (0 = never; default: the model's max_target_m, 0.1)")
      ->check(apps::Num(0.0, 10.0));
  app.add_flag("--action-mode", o.action_mode, "Learned policies act with the mode of their action distribution "
               "instead of a sample");
  app.add_flag("--plan-mean", o.plan_mean, "Play-LMP uses the proposal's mean plan instead of a sample");
  app.add_option("--chunk-exec", o.chunk_exec, "Learned policies with action chunks (config 'chunk'): execute this many "
                 "actions of each chunk before drawing the next (default: the model's chunk_exec)")->check(apps::Int(1, 64));
  app.add_option("--action-samples", o.action_samples, "Learned policies: execute the mean of this many independent "
                 "samples of the action distribution, per dimension (1 = one sample)")->capture_default_str()->check(apps::Int(1, 1000));
  app.add_option("--noise-level", o.noise_level, "Learned policies trained with noise_cond 1: the input noise level the "
                 "policy is told its state has (0 = clean, 1 = the training's full noise; default: the model's noise_level)")
      ->check(apps::Num(0.0, 1.0));
  app.add_option("--target-gain", o.target_gain, "Learned policies: scale the drawn position target's offset from the "
                 "end effector by this (before --max-target; kept inside the action bounds; default: the model's target_gain, 1 "
                 "unless it was trained with leading or magnified labels)")->check(apps::Num(0.0, 10.0));
  app.add_flag("--plan-from-demo", o.eval.plan_from_demo, "Play-LMP, diagnostics: the plan is one sample of plan "
               "recognition over the instance's demo (with --plan-mean its mean), kept for the whole episode; "
               "the proposal is not used. Not the paper's protocol (the demo is not known at test time)");
  app.add_option("--replan-every", o.replan_every, "Play-LMP: draw a new plan from the proposal every this many steps "
                 "(default: the model's replan_every)")->check(apps::Int(1, 100000));
  app.add_option("--scene", o.scene, "Scene file")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, kApp);
  }
  if (!o.levels.empty()) {
    o.eval.levels = o.levels;
  } else if (robustness || o.max_perturb > 0) {
    o.eval.levels.clear();
    const int n = static_cast<int>(std::floor(o.max_perturb / o.step + 1e-9));
    for (int i = 0; i <= n; ++i) o.eval.levels.push_back(std::round(i * o.step * 1e6) / 1e6);
  }
  for (double l : o.eval.levels)
    if (!std::isfinite(l) || l < 0 || l > 1) Fail("--levels", "each level must be a finite distance in [0, 1] m");
  // The same level twice would count its rollouts twice (and narrow the interval).
  for (size_t i = 0; i < o.eval.levels.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (o.eval.levels[i] == o.eval.levels[k])
        Fail("--levels", "level " + ExactNumber(o.eval.levels[i]) + " is given twice (levels must be distinct)");
  if (o.eval.levels.empty()) Fail("--levels", "no perturbation level");
  if (!o.shard.empty()) {
    // K/N in decimal, nothing else ("1/2/3", "1.5/2", "0x1/2" and "1/2abc" are refused).
    const size_t slash = o.shard.find('/');
    const std::string k = slash == std::string::npos ? "" : o.shard.substr(0, slash);
    const std::string n = slash == std::string::npos ? "" : o.shard.substr(slash + 1);
    if (!apps::IsDecimalInteger(k, false) || !apps::IsDecimalInteger(n, false) || k.size() > 6 || n.size() > 6)
      Fail("--shard", "expected K/N (decimal, 0 <= K < N <= 999999), got '" + Cite(o.shard) + "'");
    o.eval.shard = std::stoi(k);
    o.eval.shards = std::stoi(n);
    if (o.eval.shards < 1 || o.eval.shard < 0 || o.eval.shard >= o.eval.shards)
      Fail("--shard", "expected K/N with 0 <= K < N, got '" + Cite(o.shard) + "'");
  }
  // --out must not be, or lie inside, an input: evaluating D into D replaced its training
  // config.json; merging p0 p1 into p0 overwrote a part.
  {
    const fs::path out = fs::weakly_canonical(fs::absolute(o.out));
    std::vector<std::string> inputs = o.merge;
    for (const auto& m : o.models)
      if (m.rfind("builtin:", 0) != 0) inputs.push_back(m);
    for (const auto& in : inputs) {
      std::error_code ec;
      const fs::path p = fs::weakly_canonical(fs::absolute(in), ec);
      if (ec) continue;
      const auto mis = std::mismatch(p.begin(), p.end(), out.begin(), out.end());
      if (mis.first == p.end())
        Fail("--out", "'" + Cite(o.out) + "' is " + (mis.second == out.end() ? "" : "inside ") + "the input '" + Cite(in) +
                          "': write the results elsewhere");
    }
  }

  // One writer per output directory, locked before anything is read (--job writes nothing).
  fs::create_directories(o.out);
  std::unique_ptr<DirLock> lock;
  if (o.job < 0) lock = std::make_unique<DirLock>(o.out);

  if (!o.merge.empty()) {
    const eval::MergedEvaluation m = eval::MergeParts(o.merge, kApp, "--merge");
    eval::EvalOutputs files(o.out);
    files.Add("models.json", m.models_json);
    files.Add("records.csv", eval::RecordsCsv(m.records));
    files.Add("config.json", m.config);
    const std::string md = eval::AddReports(&files, m.records, m.models, m.config, robustness);
    files.Commit();
    std::fputs(md.c_str(), stdout);
    return 0;
  }

  if (o.models.empty()) Fail("--models", "at least one model directory (or builtin:replay / builtin:random) is needed");
  if (o.tasks.empty()) Fail("--tasks", "the expert set to evaluate on is needed");
  auto model = scene::LoadModel(o.scene);
  robot::Controller ctrl(model);
  learning::PolicyOptions po;
  po.threads = 1;  // batch-1 policy steps on every worker thread: one torch thread each (the count is global)
  po.action_mode = o.action_mode;
  po.plan_mean = o.plan_mean;
  po.sample_noise = o.sample_noise;
  po.finger_mode = o.finger_mode;
  po.action_smooth = o.action_smooth;
  po.max_target_m = o.max_target_m;
  po.chunk_exec = o.chunk_exec;
  po.replan_every = o.replan_every;
  po.action_samples = o.action_samples;
  po.target_gain = o.target_gain;
  po.noise_level = o.noise_level;
  po.plan_from_demo = o.eval.plan_from_demo;
  const eval::AgentLoader trained = [po](const std::string& dir) {
    learning::TrainedRun r = learning::LoadTrainedRun(dir, po);
    return eval::TrainedAgent(dir, r.method, r.obs, r.image_size, r.train_seed, std::move(r.factory));
  };
  std::vector<eval::Agent> ms;
  std::vector<eval::AgentInfo> infos;
  for (const auto& d : o.models) {
    ms.push_back(eval::LoadAgent(d, trained));
    infos.push_back(ms.back().info);
  }
  std::vector<eval::TaskInstance> instances = eval::LoadInstances(o.tasks, o.split, ctrl);
  if (!o.only.empty()) {
    std::set<int> keep;
    std::stringstream ss(o.only);
    for (std::string name; std::getline(ss, name, ',');) keep.insert(static_cast<int>(tasks::FromName(name)));
    std::vector<eval::TaskInstance> kept;
    for (auto& inst : instances)
      if (keep.count(static_cast<int>(inst.task))) kept.push_back(std::move(inst));
    instances = std::move(kept);
  }
  // Pixel models: goal images of the demos' final states.
  int image = 0;
  for (const auto& m : infos)
    if (m.input == "rgb") image = std::max(image, m.image_size);
  if (image > 0) {
    render::EnvCamera cam(model, image);
    for (auto& inst : instances) cam.Render(inst.final, &inst.goal_obs);
  }
  const eval::CameraFactory camera = [model](int size) { return std::make_unique<render::EnvCamera>(model, size); };
  const std::string config = eval::ConfigJson(o, infos, HexDigest(learning::FileHash(o.tasks)), instances.size());

  if (o.job >= 0) {
    const auto jobs = eval::MakeJobs(o.eval.levels.size(), ms.size(), instances.size());
    if (o.job >= static_cast<int64_t>(jobs.size()))
      Fail("--job", "there are " + std::to_string(jobs.size()) + " jobs (0.." + std::to_string(jobs.size() - 1) + ")");
    eval::EvalOptions one = o.eval;
    one.shards = static_cast<int>(jobs.size());
    one.shard = static_cast<int>(o.job);
    one.threads = 1;
    const auto recs = eval::RunEvaluation(model, ms, instances, one, nullptr, camera);
    std::fputs(eval::RecordsCsv(recs).c_str(), stdout);
    return 0;
  }

  const int64_t total_jobs = static_cast<int64_t>(o.eval.levels.size() * ms.size() * instances.size());
  apps::Progress progress(kApp, (total_jobs + o.eval.shards - 1 - o.eval.shard) / o.eval.shards, "rollouts");
  const auto records = eval::RunEvaluation(model, ms, instances, o.eval,
                                           [&](int64_t done, int64_t) { progress.Update(done); }, camera);
  progress.Finish();
  eval::EvalOutputs files(o.out);
  files.Add("models.json", eval::ModelsJson(infos));
  files.Add("records.csv", eval::RecordsCsv(records));
  files.Add("config.json", config + "\n");
  if (o.eval.shards > 1) {
    files.Commit();
    std::printf("%s: wrote %lld of %lld rollouts (shard %d/%d) to %s; combine the parts with --merge\n", kApp,
                static_cast<long long>(records.size()), static_cast<long long>(total_jobs), o.eval.shard, o.eval.shards,
                o.out.c_str());
    return 0;
  }
  const std::string md = eval::AddReports(&files, records, infos, config, robustness);
  files.Commit();
  std::fputs(md.c_str(), stdout);
  if (o.video > 0) {
    eval::VideoOptions v;
    v.dir = o.out + "/videos";
    v.per_task = o.video;
    v.size = o.video_size;
    std::unique_ptr<apps::Progress> bar;
    const auto errors = eval::WriteVideos(model, ms, instances, records, o.eval, v, [&](int64_t done, int64_t total) {
      if (!bar) bar = std::make_unique<apps::Progress>(std::string(kApp) + " videos", total, "rollouts");
      bar->Update(done);
    });
    if (bar) bar->Finish();
    for (const auto& e : errors) std::fprintf(stderr, "%s: error: %s\n", kApp, e.c_str());
    return errors.empty() ? 0 : 1;
  }
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) {
#ifdef PG_ROBUSTNESS
  return pg::apps::Main("pg-robustness", pg::EvalMain, argc, argv);
#else
  return pg::apps::Main("pg-eval", pg::EvalMain, argc, argv);
#endif
}
