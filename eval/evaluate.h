// Evaluation: rollouts of models on task instances (eval/instances.h) at perturbation levels, the
// paper's tables, robustness curves, shards and merging.
//
// Rollout protocol: reset to the demo's start; perturb the end effector by the level (rollout/
// perturb.h; the same perturbation for every model: it depends only on (seed, task, demo)); run
// the policy closed loop at 30 Hz for `horizon` control steps (default 300 = 10 s: above the
// longest expert demo and about twice the mean, so a policy has time to retry); success = the
// checker at any step; success at the end is recorded too. Seeds: rollout/seeds.h.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eval/instances.h"
#include "eval/models.h"
#include "rollout/episode.h"

namespace pg::eval {

struct EvalOptions {
  uint64_t seed = 0;
  int64_t horizon = 300;
  std::vector<double> levels = {0.0};
  int threads = 2;
  int shard = 0, shards = 1;   // run the jobs with index % shards == shard
  bool stop_on_success = false;
  bool plan_from_demo = false;  // diagnostics: the goal carries the demo's states (rollout::Goal::demo_states)
};

// One rollout's record: everything needed to trace a table entry back to one episode, and to
// re-run it (pg-eval --rerun).
struct RolloutRecord {
  int64_t job = 0;           // index in the full job list (levels x models x instances)
  std::string model;         // model directory as given
  std::string method;
  std::string task;
  std::string demo;
  int demo_index = 0;
  double perturb_m = 0;
  uint64_t seed = 0;         // the rollout seed (SubSeed(seed, task, demo_index))
  bool success = false;      // at any step
  bool success_end = false;
  int64_t first_success = -1;
  int64_t steps = 0;
  uint64_t final_hash = 0;
  double perturb_achieved_m = 0;
  int perturb_redraws = 0;
};

struct Job {
  int level = 0, model = 0, instance = 0;
};
// The full job list, in record order: for each level, for each model, for each instance.
std::vector<Job> MakeJobs(size_t levels, size_t models, size_t instances);

// The episode spec of a job (shared by RunEvaluation, --rerun and the video pass).
rollout::EpisodeSpec MakeSpec(const TaskInstance& inst, const AgentInfo& m, double level, const EvalOptions& o);

// A camera of the given image size for pixel models (render::EnvCamera).
using CameraFactory = std::function<std::unique_ptr<rollout::ImageSource>(int size)>;

// Throws pg::Error naming the option ("horizon: must be at least 1, got 0") for a value out of
// range; RunEvaluation calls it first (the apps check their flags before, naming the flags).
void Validate(const EvalOptions& o);

// Runs this shard's jobs; records in job order, bit-identical for every thread count.
// `camera_size` > 0 gives every Env a camera (pixel models). `progress(done, total)`.
std::vector<RolloutRecord> RunEvaluation(const std::shared_ptr<const scene::Model>& model,
                                         const std::vector<Agent>& models,
                                         const std::vector<TaskInstance>& instances, const EvalOptions& o,
                                         const std::function<void(int64_t, int64_t)>& progress = nullptr,
                                         const CameraFactory& make_camera = nullptr);

// Records as CSV (the shard exchange format: exact round trip) and back.
std::string RecordsCsv(const std::vector<RolloutRecord>& records);
std::vector<RolloutRecord> ParseRecordsCsv(const std::string& text, const std::string& where);

// Aggregates.
struct MethodSummary {
  std::string method, label, labels, input;
  double perturb_m = 0;
  int models = 0;             // training seeds
  int64_t rollouts = 0;
  double mean = 0;            // mean over the 18 tasks of the per-task success rate (0..1)
  double ci95 = 0;            // half-width: t over training seeds if >= 2, else Wilson over rollouts
  std::string ci_kind;        // "seeds" | "rollouts"
  std::map<std::string, double> per_task;     // task -> success rate (pooled over seeds)
  std::map<std::string, int64_t> per_task_n;
  double mean_end = 0;        // same, success at the end
};
std::vector<MethodSummary> Summarize(const std::vector<RolloutRecord>& records, const std::vector<AgentInfo>& models);

// Reports: the paper's table, per-task table, LMP differences (Markdown); summary and per-task
// CSV; everything as JSON.
std::string ReportMarkdown(const std::vector<MethodSummary>& s, const std::string& title);
std::string SummaryCsv(const std::vector<MethodSummary>& s);
std::string ReportJson(const std::vector<MethodSummary>& s, const std::vector<RolloutRecord>& records,
                       const std::string& config_json);
// Robustness plots (OpenCV PNG): mean success against perturbation per method (Fig. 4b), and a
// grid with one panel per task.
std::vector<uint8_t> PlotRobustness(const std::vector<MethodSummary>& s);
std::vector<uint8_t> PlotRobustnessPerTask(const std::vector<MethodSummary>& s);
// The latent plan map: 2-D points, "play" in grey, task names in colour with a legend.
std::vector<uint8_t> PlotLatent(const std::vector<std::array<double, 2>>& xy, const std::vector<std::string>& label);
// Success against minutes of play for play-trained methods, with expert-trained methods as
// horizontal lines (the paper's Fig. 5). points[label] = (minutes, success 0..1); lines[label].
std::vector<uint8_t> PlotAblation(const std::map<std::string, std::vector<std::pair<double, double>>>& points,
                                  const std::map<std::string, double>& lines);

}  // namespace pg::eval
