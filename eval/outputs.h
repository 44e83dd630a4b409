// The files of an evaluation directory and what identifies an evaluation: its resolved config
// (config.json), the models it evaluated (models.json), the reports, and the merging of shard parts
// (pg-eval --shard / --merge). pg-eval, pg-robustness and the Python module write them through here.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "core/files.h"
#include "eval/evaluate.h"
#include "eval/models.h"

namespace pg::eval {

// One evaluation run: everything its records depend on, and how it ran.
struct EvalConfig {
  std::string app = "pg-eval";  // pg-eval | pg-robustness: config.json's "command"
  std::string tasks;            // the expert set of the task instances
  std::string split = "test";
  std::string only;             // comma-separated task names (empty = all 18)
  bool action_mode = false, plan_mean = false;  // learned policies: deterministic actions / plans
  double sample_noise = -1;                      // >= 0: overrides the models' sample_noise
  int finger_mode = -1;                          // >= 0: overrides the models' finger_mode
  double action_smooth = -1;                     // >= 0: overrides the models' action_smooth
  double max_target_m = -1;                      // >= 0: overrides the models' max_target_m
  int chunk_exec = 0;                            // > 0: overrides the models' chunk_exec
  int replan_every = 0;                          // > 0: overrides Play-LMP's replan_every
  double target_gain = -1;                       // >= 0: overrides the models' target_gain (position offset times this)
  int action_samples = 1;                        // > 1: learned policies act with the mean of this many samples
  double noise_level = -1;                       // >= 0: overrides noise_cond models' noise_level
  EvalOptions eval;                              // seed, horizon, levels, stop_on_success, shard, threads
};

// config.json of an evaluation (models by path and by content, the task set by hash).
std::string ConfigJson(const EvalConfig& c, const std::vector<AgentInfo>& ms, const std::string& tasks_hash,
                       size_t instances);
// The keys of config.json that identify an evaluation: --merge refuses parts whose values differ
// (threads, shard K and git may differ).
const std::vector<std::string>& IdentityKeys();
// What a model is, by content (not by path): the hash of its run's config.json and every
// model.json. Built-ins are their name.
std::string ModelIdentity(const std::string& dir);

// models.json: what each evaluated model is (merging needs it without loading the models).
std::string ModelsJson(const std::vector<AgentInfo>& ms);
std::vector<AgentInfo> ParseModelsJson(const std::string& text, const std::string& where);

// The files of an evaluation directory, written as one group (core/files.h FileGroup): nothing
// is renamed into place until every file was written, so a full disk or a failure leaves the
// previous set whole; at the commit, the set's files this run does not write (e.g. an older run's
// robustness plots, or its reports when this run is a shard) are removed, so the directory never
// mixes two runs.
class EvalOutputs {
 public:
  explicit EvalOutputs(std::string out) : out_(std::move(out)) {}
  void Add(const std::string& name, const std::string& bytes);
  void Commit();

 private:
  std::string out_;
  FileGroup group_;
  std::set<std::string> written_;
};

// Adds the reports (results.md, summary.csv, results.json, robustness plots when there is more
// than one level) to `files`; returns results.md's text.
std::string AddReports(EvalOutputs* files, const std::vector<RolloutRecord>& records, const std::vector<AgentInfo>& ms,
                       const std::string& config, bool robustness);

// The parts of one sharded evaluation combined: the same identity (IdentityKeys, the same
// models.json), every job exactly once, every record consistent with the job it claims to be.
// Throws pg::Error naming the part's file and key otherwise.
struct MergedEvaluation {
  std::vector<RolloutRecord> records;  // in job order
  std::vector<AgentInfo> models;
  std::string models_json, config;     // the first part's
};
// `name` is how errors about the set of parts name it (pg-eval: "--merge").
MergedEvaluation MergeParts(const std::vector<std::string>& dirs, const std::string& app,
                            const std::string& name = "merge");

}  // namespace pg::eval
