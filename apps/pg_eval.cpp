// pg-eval and pg-robustness: the paper's evaluation of trained models on the 18 tasks (held-out
// expert demos), optionally under end-effector perturbation; tables, plots, per-rollout records,
// videos; shards and merging. One source, two programs (PG_ROBUSTNESS selects the defaults).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "core/error.h"
#include "core/dir_lock.h"
#include "core/hash.h"
#include "core/json_file.h"
#include "learning/data.h"
#include "eval/evaluate.h"
#include "render/env_camera.h"
#include "render/video.h"
#include "rollout/parallel.h"
#include "rollout/agents.h"
#include "rollout/seeds.h"

#include <nlohmann/json.hpp>

#ifdef PG_WITH_LEARNING
#include "learning/policies.h"
#endif

namespace fs = std::filesystem;

namespace pg {
namespace {

#ifdef PG_ROBUSTNESS
constexpr const char* kApp = "pg-robustness";
#else
constexpr const char* kApp = "pg-eval";
#endif

struct Options {
  std::vector<std::string> models;
  std::string tasks, split = "test", out, scene = scene::DefaultScenePath();
  std::vector<std::string> merge;
  std::string shard;
  std::vector<double> levels;
  double max_perturb = -1, step = 0.05;
  int video = 0, video_size = 128;
  int64_t job = -1;
  bool action_mode = false, plan_mean = false;  // learned policies: deterministic actions / plans
  double sample_noise = -1;                      // >= 0: overrides the models' sample_noise
  int chunk_exec = 0;                            // > 0: overrides the models' chunk_exec
  std::string only;  // comma-separated task names: evaluate only these (tuning); empty = all 18
  eval::EvalOptions eval;
};

// Text files of an evaluation (records.csv): regular files of at most 1 GiB.
std::string ReadText(const std::string& path) { return ReadRegularFile(path, size_t{1} << 30); }

std::string Num(double v) { return ExactNumber(v); }

// models.json: what each evaluated model is (merging needs it without loading the models).
std::string ModelsJson(const std::vector<eval::ModelInfo>& ms) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& m : ms)
    j.push_back({{"dir", m.dir}, {"method", m.method}, {"label", m.label}, {"labels", m.labels}, {"input", m.input},
                 {"image_size", m.image_size}, {"train_seed", m.train_seed}});
  return j.dump(1) + "\n";
}

std::vector<eval::ModelInfo> ParseModelsJson(const std::string& text, const std::string& where) {
  std::vector<eval::ModelInfo> out;
  try {
    const auto j = ParseJsonText(text, where);
    if (!j.is_array()) Fail(where, "not a models.json (expected an array)");
    for (const auto& e : j) {
      eval::ModelInfo m;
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
const char* const kIdentityKeys[] = {"command", "tasks_hash", "split", "seed", "horizon", "stop_on_success",
                                     "action_mode", "plan_mean", "sample_noise", "chunk_exec", "only", "levels", "model_ids",
                                     "instances", "jobs", "shards"};

std::string ConfigJson(const Options& o, const std::vector<eval::ModelInfo>& ms, const std::string& tasks_hash,
                       size_t instances) {
  std::string s = "{\"command\": " + JsonString(kApp) + ", \"tasks\": " + JsonString(o.tasks) + ", \"split\": " +
                  JsonString(o.split) + ", \"seed\": " + std::to_string(o.eval.seed) + ", \"horizon\": " +
                  std::to_string(o.eval.horizon) + ", \"stop_on_success\": " + (o.eval.stop_on_success ? "true" : "false") +
                  ", \"action_mode\": " + (o.action_mode ? "true" : "false") + ", \"plan_mean\": " +
                  (o.plan_mean ? "true" : "false") + ", \"sample_noise\": " +
                  (o.sample_noise >= 0 ? Num(o.sample_noise) : std::string("null")) + ", \"chunk_exec\": " +
                  (o.chunk_exec > 0 ? std::to_string(o.chunk_exec) : std::string("null")) + ", \"only\": " + JsonString(o.only) +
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

// The files of an evaluation directory, written as one group (core/files.h FileGroup): nothing
// is renamed into place until every file was written, so a full disk or a failure leaves the
// previous set whole; at the commit, the set's files this run does not write (e.g. an older run's
// robustness plots, or its reports when this run is a shard) are removed, so the directory never
// mixes two runs.
class EvalOutputs {
 public:
  explicit EvalOutputs(std::string out) : out_(std::move(out)) {}
  void Add(const std::string& name, const std::string& bytes) {
    group_.Add(out_ + "/" + name, bytes);
    written_.insert(name);
  }
  void Commit() {
    static const char* kSet[] = {"models.json", "records.csv", "config.json", "results.md", "summary.csv",
                                 "results.json", "robustness.png", "robustness_per_task.png"};
    for (const char* n : kSet)
      if (!written_.count(n)) std::filesystem::remove(out_ + "/" + n);
    group_.Commit();
  }

 private:
  std::string out_;
  FileGroup group_;
  std::set<std::string> written_;
};

// Adds the reports (results.md, summary.csv, results.json, robustness plots) to `files`; returns
// results.md's text.
std::string AddReports(EvalOutputs* files, const std::vector<eval::RolloutRecord>& records,
                       const std::vector<eval::ModelInfo>& ms, const std::string& config, bool robustness) {
  const auto summary = eval::Summarize(records, ms);
  const std::string title = robustness ? "Robustness to end-effector perturbation" : "18-task evaluation";
  const std::string md = eval::ReportMarkdown(summary, title);
  files->Add("results.md", md);
  files->Add("summary.csv", eval::SummaryCsv(summary));
  files->Add("results.json", eval::ReportJson(summary, records, config));
  std::set<double> levels;
  for (const auto& r : records) levels.insert(r.perturb_m);
  if (levels.size() > 1) {
    const auto a = eval::PlotRobustness(summary), b = eval::PlotRobustnessPerTask(summary);
    files->Add("robustness.png", std::string(a.begin(), a.end()));
    files->Add("robustness_per_task.png", std::string(b.begin(), b.end()));
  }
  return md;
}

// A policy wrapper that keeps the images it was shown (for videos).
class Capturing : public rollout::Policy {
 public:
  explicit Capturing(rollout::Policy* inner) : inner_(inner) {}
  void Reset(const rollout::Goal& g, uint64_t seed) override { inner_->Reset(g, seed); }
  robot::Action Act(const rollout::Observation& o) override {
    render::Image img;
    img.width = o.rgb_width;
    img.height = o.rgb_height;
    img.rgb = o.rgb;
    frames.push_back(std::move(img));
    return inner_->Act(o);
  }
  std::string name() const override { return inner_->name(); }
  bool done() const override { return inner_->done(); }
  std::vector<render::Image> frames;

 private:
  rollout::Policy* inner_;
};

// Side by side: the live view, then the goal.
render::Image Beside(const render::Image& a, const render::Image& b) {
  render::Image o;
  o.height = a.height;
  o.width = a.width + b.width;
  o.rgb.resize(static_cast<size_t>(o.height) * o.width * 3);
  for (int r = 0; r < o.height; ++r) {
    std::copy(a.at(r, 0), a.at(r, 0) + a.width * 3, o.at(r, 0));
    std::copy(b.at(r, 0), b.at(r, 0) + b.width * 3, o.at(r, a.width));
  }
  return o;
}

// The first `k` rollouts per task of every model (at the first level) again, with a camera:
// an MP4 each (live view | goal) and a contact sheet per model. The re-run must reproduce the
// recorded final hash. The rollouts run on --threads workers (each with its own Env, cameras and
// policy; a video is encoded by the worker that ran it); sheets are assembled in input order, so
// every output is the same for any thread count.
int Videos(const Options& o, const std::shared_ptr<const scene::Model>& model, const std::vector<eval::LoadedModel>& ms,
           const std::vector<eval::TaskInstance>& instances, const std::vector<eval::RolloutRecord>& records) {
  fs::create_directories(o.out + "/videos");
  struct Job {
    size_t mi, ii;
    bool first;  // the task's first video of this model: a row of its contact sheet
  };
  std::vector<Job> jobs;
  for (size_t mi = 0; mi < ms.size(); ++mi) {
    std::map<tasks::Task, int> per_task;
    for (size_t ii = 0; ii < instances.size(); ++ii) {
      const int k = per_task[instances[ii].task]++;
      if (k < o.video) jobs.push_back({mi, ii, k == 0});
    }
  }
  struct Ctx {
    std::unique_ptr<rollout::Env> env;
    std::unique_ptr<render::EnvCamera> goal_cam;
  };
  struct Out {
    std::vector<render::Image> row;  // 0, 25, 50, 75 %, last frame, goal (first video of a task)
    std::string mismatch;            // an error line when the re-run differs from its record
  };
  std::vector<std::vector<std::vector<render::Image>>> sheets(ms.size());
  int mismatches = 0;
  apps::Progress progress(std::string(kApp) + " videos", static_cast<int64_t>(jobs.size()), "rollouts");
  const int threads = std::max(1, o.eval.threads);
  rollout::OrderedParallel(
      static_cast<int64_t>(jobs.size()), threads, 2 * static_cast<int64_t>(threads),
      [&] {
        Ctx c;
        c.env = std::make_unique<rollout::Env>(model, std::make_unique<render::EnvCamera>(model, o.video_size));
        c.goal_cam = std::make_unique<render::EnvCamera>(model, o.video_size);
        return c;
      },
      [&](Ctx& c, int64_t k, const std::atomic<bool>&) {
        const Job& job = jobs[static_cast<size_t>(k)];
        const auto& inst = instances[job.ii];
        const eval::LoadedModel& m = ms[job.mi];
        const rollout::EpisodeSpec spec = eval::MakeSpec(inst, m.info, o.eval.levels[0], o.eval);
        std::unique_ptr<rollout::Policy> owned =
            m.factory ? m.factory->Make() : std::make_unique<rollout::ReplayPolicy>(inst.demo_actions);
        Capturing cap(owned.get());
        const rollout::EpisodeResult r = rollout::RunEpisode(c.env.get(), &cap, spec);
        Out out;
        // Videos are made after a whole (unsharded) run, whose records are in job order.
        const eval::RolloutRecord& rec = records.at(job.mi * instances.size() + job.ii);  // level 0
        if (rec.final_hash != r.final_hash)
          out.mismatch = "rollout " + std::to_string(rec.job) + " re-ran to another final state (" +
                         HexDigest(r.final_hash) + " vs " + HexDigest(rec.final_hash) + ")";
        rollout::Observation g = inst.goal_obs;
        c.goal_cam->Render(inst.final, &g);
        render::Image goal;
        goal.width = g.rgb_width, goal.height = g.rgb_height, goal.rgb = g.rgb;
        const std::string name = o.out + "/videos/" + m.info.method + "_" + std::to_string(job.mi) + "_" +
                                 tasks::Name(inst.task) + "_" + inst.demo + (r.success ? "_ok" : "_fail") + ".mp4";
        render::VideoWriter vw(name, 2 * o.video_size, o.video_size, 30);
        for (const auto& f : cap.frames) vw.Write(Beside(f, goal));
        vw.Close();
        if (job.first && !cap.frames.empty()) {
          for (int q = 0; q < 4; ++q) out.row.push_back(cap.frames[cap.frames.size() * q / 4]);
          out.row.push_back(cap.frames.back());
          out.row.push_back(goal);
        }
        return out;
      },
      [&](int64_t k, Out&& out) {
        if (!out.mismatch.empty()) {
          std::fprintf(stderr, "%s: error: %s\n", kApp, out.mismatch.c_str());
          ++mismatches;
        }
        if (!out.row.empty()) sheets[jobs[static_cast<size_t>(k)].mi].push_back(std::move(out.row));
        progress.Update(k + 1);
      });
  progress.Finish();
  // Contact sheet: one row per task: 0, 25, 50, 75 %, last frame, goal.
  for (size_t mi = 0; mi < ms.size(); ++mi) {
    const auto& sheet = sheets[mi];
    if (sheet.empty()) continue;
    render::Image s;
    s.width = 6 * o.video_size;
    s.height = static_cast<int>(sheet.size()) * o.video_size;
    s.rgb.assign(static_cast<size_t>(s.width) * s.height * 3, 255);
    for (size_t rr = 0; rr < sheet.size(); ++rr)
      for (size_t c = 0; c < sheet[rr].size(); ++c)
        for (int y = 0; y < o.video_size; ++y)
          std::copy(sheet[rr][c].at(y, 0), sheet[rr][c].at(y, 0) + o.video_size * 3,
                    s.at(static_cast<int>(rr) * o.video_size + y, static_cast<int>(c) * o.video_size));
    render::WritePng(o.out + "/videos/sheet_" + ms[mi].info.method + "_" + std::to_string(mi) + ".png", s);
  }
  return mismatches ? 1 : 0;
}

#ifdef PG_WITH_LEARNING
// A pg-train run directory: what it is (config.json) and its policies (learning::LoadPolicies).
eval::LoadedModel LoadTrained(const std::string& dir, int threads, bool action_mode, bool plan_mean, double sample_noise,
                              int chunk_exec) {
  const std::string path = dir + "/config.json";
  // Size and depth capped, and sealed by pg-train (content_hash): an edited config.json is refused.
  const nlohmann::ordered_json j = CheckJsonSeal(ReadJsonFile(path), path);
  eval::LoadedModel m;
  m.info.dir = dir;
  try {
    m.info.method = j.at("method").get<std::string>();
    m.info.input = j.at("obs").get<std::string>();
    m.info.train_seed = j.at("seed").get<uint64_t>();
    if (j.contains("image_size")) m.info.image_size = j.at("image_size").get<int>();
  } catch (const nlohmann::json::exception& e) {
    Fail(path, std::string("not a pg-train run (") + e.what() + ")");
  }
  if (m.info.method != "lmp" && m.info.method != "gcbc" && m.info.method != "bc" && m.info.method != "mtbc")
    Fail(path, "key 'method': unknown method '" + m.info.method + "'");
  if (m.info.input == "rgb" && m.info.image_size <= 0) {
    // The image size travels with the model (model.json's img_h / img_w; bc: its task directories'):
    // a 64x64 model used to be refused for "needing a 64x64 camera image" against an assumed 128.
    std::vector<std::string> specs = {dir + "/model.json"};
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory() && fs::exists(e.path() / "model.json")) specs.push_back((e.path() / "model.json").string());
    for (const auto& sp : specs) {
      if (!fs::exists(sp)) continue;
      const auto mj = ReadJsonFile(sp);
      auto size = [&](const char* k) -> int64_t {
        return mj.contains(k) && mj.at(k).is_number_integer() ? mj.at(k).get<int64_t>() : -1;
      };
      const int64_t h = size("img_h"), w = size("img_w");
      if (h != w || h <= 0 || h > 4096) Fail(sp, "keys 'img_h'/'img_w': expected a square image size in [1, 4096]");
      if (m.info.image_size > 0 && m.info.image_size != h) Fail(sp, "key 'img_h': another image size than " + specs[0]);
      m.info.image_size = static_cast<int>(h);
    }
    if (m.info.image_size <= 0) m.info.image_size = 128;
  }
  m.info.label = eval::MethodLabel(m.info.method);
  m.info.labels = (m.info.method == "lmp" || m.info.method == "gcbc") ? "unlabeled" : "labeled";
  m.info.goal_conditioned = m.info.method == "lmp" || m.info.method == "gcbc";
  learning::PolicyOptions po;
  po.threads = threads;
  po.action_mode = action_mode;
  po.sample_noise = sample_noise;
  po.plan_mean = plan_mean;
  po.chunk_exec = chunk_exec;
  m.factory = std::shared_ptr<rollout::PolicyFactory>(learning::LoadPolicies(dir, po));
  return m;
}
#endif

int EvalMain(int argc, char** argv) {
  Options o;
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
  app.add_flag("--action-mode", o.action_mode, "Learned policies act with the mode of their action distribution "
               "instead of a sample");
  app.add_flag("--plan-mean", o.plan_mean, "Play-LMP uses the proposal's mean plan instead of a sample");
  app.add_option("--chunk-exec", o.chunk_exec, "Learned policies with action chunks (config 'chunk'): execute this many "
                 "actions of each chunk before drawing the next (default: the model's chunk_exec)")->check(apps::Int(1, 64));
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
        Fail("--levels", "level " + Num(o.eval.levels[i]) + " is given twice (levels must be distinct)");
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
    // Parts of one evaluation only: the same identity (models by content, task set by hash, split,
    // seed, horizon, policy options, levels, app, number of shards), every job exactly once, every
    // record consistent with the job it claims to be.
    std::vector<eval::RolloutRecord> all;
    std::vector<eval::ModelInfo> ms;
    std::string models_json;
    nlohmann::ordered_json identity;
    std::vector<double> levels;
    int64_t jobs = 0, instances = 0;
    for (const auto& dir : o.merge) {
      const std::string cp = dir + "/config.json";
      const auto cj = ReadJsonFile(cp);
      nlohmann::ordered_json id;
      for (const char* k : kIdentityKeys) {
        if (!cj.contains(k))
          Fail(cp, std::string("key '") + k + "': missing (not a part written by this version of " + kApp + ")");
        id[k] = cj.at(k);
      }
      if (id.at("command") != kApp)
        Fail(cp, "key 'command': a part of " + Cite(id.at("command").dump()) + ", not of " + kApp);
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
        for (const char* k : kIdentityKeys)
          if (id.at(k) != identity.at(k))
            Fail(cp, std::string("key '") + k + "': a part of another evaluation (" + Cite(id.at(k).dump()) + " here, " +
                         Cite(identity.at(k).dump()) + " in " + o.merge[0] + "/config.json)");
        if (mj != models_json) Fail(dir + "/models.json", "a part of another evaluation (other models)");
      }
      const std::string rp = dir + "/records.csv";
      auto part = eval::ParseRecordsCsv(ReadText(rp), rp);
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
      if (all[i].job == all[i - 1].job) Fail("--merge", "job " + std::to_string(all[i].job) + " appears twice in the parts");
    if (static_cast<int64_t>(all.size()) != jobs) {
      int64_t missing = 0;
      for (size_t i = 0; i < all.size() && missing == static_cast<int64_t>(i); ++i)
        if (all[i].job == missing) ++missing;
      Fail("--merge", "the parts hold " + std::to_string(all.size()) + " of the evaluation's " + std::to_string(jobs) +
                          " jobs (job " + std::to_string(missing) + " is missing)");
    }
    const std::string config = ReadJsonText(o.merge[0] + "/config.json");
    EvalOutputs files(o.out);
    files.Add("models.json", models_json);
    files.Add("records.csv", eval::RecordsCsv(all));
    files.Add("config.json", config);
    const std::string md = AddReports(&files, all, ms, config, robustness);
    files.Commit();
    std::fputs(md.c_str(), stdout);
    return 0;
  }

  if (o.models.empty()) Fail("--models", "at least one model directory (or builtin:replay / builtin:random) is needed");
  if (o.tasks.empty()) Fail("--tasks", "the expert set to evaluate on is needed");
  auto model = scene::LoadModel(o.scene);
  robot::Controller ctrl(model);
#ifdef PG_WITH_LEARNING
  // Batch-1 policy steps on every worker thread: one torch thread each (torch's count is global).
  eval::RegisterTrainedModelLoader([&o](const std::string& dir, int) { return LoadTrained(dir, 1, o.action_mode, o.plan_mean, o.sample_noise, o.chunk_exec); });
#endif
  std::vector<eval::LoadedModel> ms;
  std::vector<eval::ModelInfo> infos;
  for (const auto& d : o.models) {
    ms.push_back(eval::LoadModel(d));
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
  const std::string config = ConfigJson(o, infos, HexDigest(learning::FileHash(o.tasks)), instances.size());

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
  EvalOutputs files(o.out);
  files.Add("models.json", ModelsJson(infos));
  files.Add("records.csv", eval::RecordsCsv(records));
  files.Add("config.json", config + "\n");
  if (o.eval.shards > 1) {
    files.Commit();
    std::printf("%s: wrote %lld of %lld rollouts (shard %d/%d) to %s; combine the parts with --merge\n", kApp,
                static_cast<long long>(records.size()), static_cast<long long>(total_jobs), o.eval.shard, o.eval.shards,
                o.out.c_str());
    return 0;
  }
  const std::string md = AddReports(&files, records, infos, config, robustness);
  files.Commit();
  std::fputs(md.c_str(), stdout);
  if (o.video > 0) return Videos(o, model, ms, instances, records);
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
