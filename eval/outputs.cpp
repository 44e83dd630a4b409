#include "eval/outputs.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/hash.h"
#include "core/json.h"
#include "core/json_file.h"
#include "core/build_info.h"

namespace fs = std::filesystem;

namespace pg::eval {
namespace {

// Text files of an evaluation (records.csv): regular files of at most 1 GiB.
std::string ReadText(const std::string& path) { return ReadRegularFile(path, size_t{1} << 30); }

std::string Num(double v) { return ExactNumber(v); }

}  // namespace

// models.json: what each evaluated model is (merging needs it without loading the models).
std::string ModelsJson(const std::vector<AgentInfo>& ms) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& m : ms)
    j.push_back({{"dir", m.dir}, {"method", m.method}, {"label", m.label}, {"labels", m.labels}, {"input", m.input},
                 {"image_size", m.image_size}, {"train_seed", m.train_seed}});
  return j.dump(1) + "\n";
}

std::vector<AgentInfo> ParseModelsJson(const std::string& text, const std::string& where) {
  std::vector<AgentInfo> out;
  try {
    const auto j = ParseJsonText(text, where);
    if (!j.is_array()) Fail(where, "not a models.json (expected an array)");
    for (const auto& e : j) {
      AgentInfo m;
      m.dir = e.at("dir").get<std::string>();
      m.method = e.at("method").get<std::string>();
      m.label = e.at("label").get<std::string>();
      m.labels = e.at("labels").get<std::string>();
      m.input = e.at("input").get<std::string>();
      m.image_size = e.at("image_size").get<int>();
      m.train_seed = e.at("train_seed").get<uint64_t>();
      out.push_back(m);
    }
  } catch (const nlohmann::json::exception& e) {
    Fail(where, std::string("not a models.json (") + e.what() + ")");
  }
  if (out.empty()) Fail(where, "no models");
  return out;
}

// What a model is, by content (not by path): the hash of its run's config.json and every model.json
// (bc: one per task directory; model.json holds the hash of its model.pt). A model retrained at the
// same path gets another identity. Built-ins are their name.
std::string ModelIdentity(const std::string& dir) {
  if (dir.rfind("builtin:", 0) == 0) return dir;
  Hasher h;
  std::vector<std::string> files = {dir + "/config.json", dir + "/model.json"};
  std::vector<std::string> subs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "model.json") && e.path().filename() != "best" &&
        e.path().filename() != "last")
      subs.push_back((e.path() / "model.json").string());
  std::sort(subs.begin(), subs.end());
  files.insert(files.end(), subs.begin(), subs.end());
  for (const auto& f : files) {
    if (!fs::exists(f)) continue;
    h.String(f.substr(dir.size()));
    h.String(ReadRegularFile(f, kMaxJsonBytes));
  }
  return HexDigest(h.Digest());
}

// The identity of an evaluation: every setting a part's records depend on. --merge refuses parts
// whose identities differ (naming the key); threads, shard K and git may differ.
const std::vector<std::string>& IdentityKeys() {
  static const std::vector<std::string> keys = {"command", "tasks_hash", "split", "seed", "horizon", "stop_on_success",
                                     "action_mode", "plan_mean", "sample_noise", "finger_mode", "action_smooth", "max_target_m", "chunk_exec", "replan_every", "action_samples", "target_gain", "noise_level", "plan_from_demo", "only", "levels", "model_ids",
                                     "instances", "jobs", "shards"};
  return keys;
}

std::string ConfigJson(const EvalConfig& o, const std::vector<AgentInfo>& ms, const std::string& tasks_hash,
                       size_t instances) {
  std::string s = "{\"command\": " + JsonString(o.app) + ", \"tasks\": " + JsonString(o.tasks) + ", \"split\": " +
                  JsonString(o.split) + ", \"seed\": " + std::to_string(o.eval.seed) + ", \"horizon\": " +
                  std::to_string(o.eval.horizon) + ", \"stop_on_success\": " + (o.eval.stop_on_success ? "true" : "false") +
                  ", \"action_mode\": " + (o.action_mode ? "true" : "false") + ", \"plan_mean\": " +
                  (o.plan_mean ? "true" : "false") + ", \"sample_noise\": " +
                  (o.sample_noise >= 0 ? Num(o.sample_noise) : std::string("null")) + ", \"finger_mode\": " +
                  (o.finger_mode >= 0 ? std::to_string(o.finger_mode) : std::string("null")) + ", \"action_smooth\": " +
                  (o.action_smooth >= 0 ? Num(o.action_smooth) : std::string("null")) + ", \"max_target_m\": " +
                  (o.max_target_m >= 0 ? Num(o.max_target_m) : std::string("null")) + ", \"chunk_exec\": " +
                  (o.chunk_exec > 0 ? std::to_string(o.chunk_exec) : std::string("null")) + ", \"replan_every\": " +
                  (o.replan_every > 0 ? std::to_string(o.replan_every) : std::string("null")) + ", \"action_samples\": " +
                  std::to_string(o.action_samples) + ", \"target_gain\": " + Num(o.target_gain) +
                  ", \"noise_level\": " + (o.noise_level >= 0 ? Num(o.noise_level) : std::string("null")) +
                  ", \"plan_from_demo\": " + (o.eval.plan_from_demo ? "true" : "false") + ", \"only\": " + JsonString(o.only) +
                  ", \"levels\": [";
  for (size_t i = 0; i < o.eval.levels.size(); ++i) s += (i ? ", " : "") + Num(o.eval.levels[i]);
  s += "], \"models\": [";
  for (size_t i = 0; i < ms.size(); ++i) s += (i ? ", " : "") + JsonString(ms[i].dir);
  s += "], \"model_ids\": [";
  for (size_t i = 0; i < ms.size(); ++i) s += (i ? ", " : "") + JsonString(ModelIdentity(ms[i].dir));
  s += "], \"tasks_hash\": " + JsonString(tasks_hash) + ", \"instances\": " + std::to_string(instances) +
       ", \"jobs\": " + std::to_string(o.eval.levels.size() * ms.size() * instances) +
       ", \"shards\": " + std::to_string(o.eval.shards);
  s += ", \"shard\": " + JsonString(std::to_string(o.eval.shard) + "/" + std::to_string(o.eval.shards)) +
       ", \"threads\": " + std::to_string(o.eval.threads) + ", \"git\": " + JsonString(GitHash()) + "}";
  return s;
}

void EvalOutputs::Add(const std::string& name, const std::string& bytes) {
  group_.Add(out_ + "/" + name, bytes);
  written_.insert(name);
}

void EvalOutputs::Commit() {
    static const char* kSet[] = {"models.json", "records.csv", "config.json", "results.md", "summary.csv",
                                 "results.json", "robustness.png", "robustness_per_task.png"};
    for (const char* n : kSet)
      if (!written_.count(n)) std::filesystem::remove(out_ + "/" + n);
    group_.Commit();
}

std::string AddReports(EvalOutputs* files, const std::vector<RolloutRecord>& records,
                       const std::vector<AgentInfo>& ms, const std::string& config, bool robustness) {
  const auto summary = Summarize(records, ms);
  const std::string title = robustness ? "Robustness to end-effector perturbation" : "18-task evaluation";
  const std::string md = ReportMarkdown(summary, title);
  files->Add("results.md", md);
  files->Add("summary.csv", SummaryCsv(summary));
  files->Add("results.json", ReportJson(summary, records, config));
  std::set<double> levels;
  for (const auto& r : records) levels.insert(r.perturb_m);
  if (levels.size() > 1) {
    const auto a = PlotRobustness(summary), b = PlotRobustnessPerTask(summary);
    files->Add("robustness.png", std::string(a.begin(), a.end()));
    files->Add("robustness_per_task.png", std::string(b.begin(), b.end()));
  }
  return md;
}

MergedEvaluation MergeParts(const std::vector<std::string>& dirs, const std::string& app, const std::string& name) {
  if (dirs.empty()) Fail(name, "no parts");
  // Parts of one evaluation only: the same identity (models by content, task set by hash, split,
  // seed, horizon, policy options, levels, app, number of shards), every job exactly once, every
  // record consistent with the job it claims to be.
  std::vector<RolloutRecord> all;
  std::vector<AgentInfo> ms;
  std::string models_json;
  nlohmann::ordered_json identity;
  std::vector<double> levels;
  int64_t jobs = 0, instances = 0;
  for (const auto& dir : dirs) {
    const std::string cp = dir + "/config.json";
    const auto cj = ReadJsonFile(cp);
    nlohmann::ordered_json id;
    for (const auto& k : IdentityKeys()) {
      if (!cj.contains(k))
        Fail(cp, std::string("key '") + k + "': missing (not a part written by this version of " + app + ")");
      id[k] = cj.at(k);
    }
    if (id.at("command") != app)
      Fail(cp, "key 'command': a part of " + Cite(id.at("command").dump()) + ", not of " + app);
    const std::string mj = ReadJsonText(dir + "/models.json");
    if (identity.is_null()) {
      identity = id;
      models_json = mj;
      ms = ParseModelsJson(mj, dir + "/models.json");
      try {
        levels = id.at("levels").get<std::vector<double>>();
        jobs = id.at("jobs").get<int64_t>();
        instances = id.at("instances").get<int64_t>();
      } catch (const nlohmann::json::exception&) {
        Fail(cp, "keys 'levels', 'jobs', 'instances': malformed");
      }
      if (jobs != static_cast<int64_t>(levels.size() * ms.size()) * instances || jobs <= 0)
        Fail(cp, "key 'jobs': " + std::to_string(jobs) + " is not levels x models x instances");
    } else {
      for (const auto& k : IdentityKeys())
        if (id.at(k) != identity.at(k))
          Fail(cp, std::string("key '") + k + "': a part of another evaluation (" + Cite(id.at(k).dump()) + " here, " +
                       Cite(identity.at(k).dump()) + " in " + dirs[0] + "/config.json)");
      if (mj != models_json) Fail(dir + "/models.json", "a part of another evaluation (other models)");
    }
    const std::string rp = dir + "/records.csv";
    auto part = ParseRecordsCsv(ReadText(rp), rp);
    const int64_t per_model = instances, per_level = static_cast<int64_t>(ms.size()) * instances;
    for (size_t i = 0; i < part.size(); ++i) {
      const auto& r = part[i];
      const std::string at = rp + ": record " + std::to_string(i + 1) + " (job " + std::to_string(r.job) + ")";
      if (r.job < 0 || r.job >= jobs) Fail(at, "job index out of range [0, " + std::to_string(jobs) + ")");
      const size_t level = static_cast<size_t>(r.job / per_level);
      const size_t model = static_cast<size_t>((r.job % per_level) / per_model);
      if (r.model != ms[model].dir || r.method != ms[model].method)
        Fail(at, "model '" + Cite(r.model) + "' (" + Cite(r.method) + ") is not model " + std::to_string(model) +
                     " of models.json ('" + Cite(ms[model].dir) + "', " + ms[model].method + ")");
      if (r.perturb_m != levels[level])
        Fail(at, "perturbation " + Num(r.perturb_m) + " is not the job's level " + Num(levels[level]));
    }
    all.insert(all.end(), part.begin(), part.end());
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.job < b.job; });
  for (size_t i = 1; i < all.size(); ++i)
    if (all[i].job == all[i - 1].job) Fail(name, "job " + std::to_string(all[i].job) + " appears twice in the parts");
  if (static_cast<int64_t>(all.size()) != jobs) {
    int64_t missing = 0;
    for (size_t i = 0; i < all.size() && missing == static_cast<int64_t>(i); ++i)
      if (all[i].job == missing) ++missing;
    Fail(name, "the parts hold " + std::to_string(all.size()) + " of the evaluation's " + std::to_string(jobs) +
                        " jobs (job " + std::to_string(missing) + " is missing)");
  }
  MergedEvaluation out;
  out.records = std::move(all);
  out.models = std::move(ms);
  out.models_json = std::move(models_json);
  out.config = ReadJsonText(dirs[0] + "/config.json");
  return out;
}

}  // namespace pg::eval
