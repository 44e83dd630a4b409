#include "rollout/collect.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/build_info.h"
#include "core/error.h"
#include "core/json.h"
#include "rollout/agents.h"
#include "rollout/episode.h"
#include "rollout/parallel.h"
#include "rollout/record.h"
#include "rollout/seeds.h"
#include "tasks/experts.h"

namespace pg::rollout {
namespace {

// One Env (with a camera for obs rgb) per worker thread, and its policy.
struct Worker {
  std::unique_ptr<Env> env;
  std::unique_ptr<physics::World> scratch;
  std::unique_ptr<Policy> policy;
};

std::unique_ptr<ImageSource> MakeCamera(const CollectConfig& c, const CollectHooks& h,
                                        const std::shared_ptr<const scene::Model>& model) {
  if (c.obs != "rgb") return nullptr;
  return h.camera(model, c.size);
}

using Extra = std::vector<std::pair<std::string, std::string>>;

// The stored config: the keys of every kind, then the kind's own (`extra`), then the git hash.
std::string ConfigText(const CollectConfig& c, const Extra& extra) {
  std::ostringstream s;
  s << "{\"command\": " << JsonString("pg-collect " + c.kind) << ", \"scene\": "
    << JsonString(std::filesystem::path(c.scene).filename().string()) << ", \"seed\": " << c.seed
    << ", \"keyframe_every\": " << c.keyframe_every;
  if (c.kind != "random") s << ", \"lead_steps\": " << c.lead;
  for (const auto& [k, v] : extra) s << ", " << JsonString(k) << ": " << v;
  s << ", \"git\": " << JsonString(GitHash()) << "}";
  return s.str();
}

Extra KindKeys(const CollectConfig& c) {
  if (c.kind == "expert")
    return {{"demos", std::to_string(c.demos)}, {"val", std::to_string(c.val)}, {"test", std::to_string(c.test)},
            {"tasks", JsonString(c.tasks.empty() ? "all" : c.tasks)}};
  // std::to_string: the text these files have always stored (e.g. 60.000000).
  Extra e = {{"minutes", std::to_string(c.minutes)}, {"slot_minutes", std::to_string(c.slot_minutes)},
             {"min_segment_minutes", std::to_string(c.kind == "random" ? 0.0 : c.min_segment_minutes)}};
  if (c.kind == "play") e.push_back({"operator", OperatorJson(c.oper)});
  return e;
}

std::vector<tasks::Task> TaskList(const CollectConfig& c) {
  if (c.tasks.empty()) return tasks::AllTasks();
  std::vector<tasks::Task> out;
  std::stringstream ss(c.tasks);
  for (std::string name; std::getline(ss, name, ',');) out.push_back(tasks::FromName(name));
  return out;
}

void Report(const CollectHooks& h, int64_t done, int64_t total) {
  if (h.progress) h.progress(done, total);
}

// ---------------------------------------------------------------------------------------------
CollectSummary Expert(const CollectConfig& c, const CollectHooks& hooks) {
  auto model = scene::LoadModel(c.scene);
  robot::Controller ctrl(model);
  tasks::Experts experts(ctrl, c.lead);
  const std::vector<tasks::Task> task_list = TaskList(c);
  const int need = c.demos + c.val + c.test;
  struct Attempt {
    bool done = false, success = false;
    dataset::Episode episode;
  };
  // attempts[task][i]
  std::vector<std::vector<Attempt>> attempts(task_list.size());
  std::vector<int> successes(task_list.size(), 0);
  std::vector<int64_t> used(task_list.size(), -1);  // attempts up to the need-th success
  const int64_t total = static_cast<int64_t>(task_list.size()) * need;
  std::atomic<int64_t> collected{0};
  std::vector<std::atomic<int>> task_ok(task_list.size());
  for (auto& a : task_ok) a = 0;
  // Rounds: schedule attempts for every task still short of successes; the schedule depends only
  // on earlier results, never on thread timing.
  for (int round = 0;; ++round) {
    std::vector<std::pair<int, int64_t>> jobs;
    for (size_t k = 0; k < task_list.size(); ++k) {
      if (used[k] >= 0) continue;
      const int64_t have = static_cast<int64_t>(attempts[k].size());
      if (have >= static_cast<int64_t>(need) * c.max_attempts_factor)
        Fail(tasks::Name(task_list[k]), "only " + std::to_string(successes[k]) + " of " + std::to_string(have) +
                                            " expert attempts succeeded (needed " + std::to_string(need) + ")");
      const int64_t more = std::max<int64_t>(4, static_cast<int64_t>((need - successes[k]) * 1.1) + 1);
      attempts[k].resize(have + more);
      for (int64_t i = have; i < have + more; ++i) jobs.emplace_back(static_cast<int>(k), i);
    }
    if (jobs.empty()) break;
    OrderedParallel(static_cast<int64_t>(jobs.size()), c.threads, static_cast<int64_t>(jobs.size()),
        [&] {
          Worker w;
          w.env = std::make_unique<Env>(model, MakeCamera(c, hooks, model));
          w.scratch = std::make_unique<physics::World>(model);
          w.policy = std::make_unique<ExpertPolicy>(experts);
          return w;
        },
        [&](Worker& w, int64_t j, const std::atomic<bool>&) {
          const auto [k, i] = jobs[j];
          const tasks::Task t = task_list[k];
          // The collector's protocol is MakeExpertSpec (the tests run the same one).
          EpisodeSpec spec = MakeExpertSpec(experts, t, c.seed, i, w.scratch.get());
          spec.record = true;
          spec.keyframe_every = c.keyframe_every;
          EpisodeResult r = RunEpisode(w.env.get(), w.policy.get(), spec);
          Attempt at;
          at.done = true;
          at.success = r.success_end;
          if (at.success) {
            at.episode = std::move(r.episode);
            at.episode.task = tasks::Name(t);
            at.episode.seed = SubSeed(c.seed, static_cast<uint64_t>(t), static_cast<uint64_t>(i));
          }
          if (at.success && task_ok[k]++ < need) Report(hooks, ++collected, total);
          return std::make_pair(j, std::move(at));
        },
        [&](int64_t, std::pair<int64_t, Attempt>&& res) {
          const auto [k, i] = jobs[res.first];
          attempts[k][i] = std::move(res.second);
        });
    for (size_t k = 0; k < task_list.size(); ++k) {
      if (used[k] >= 0) continue;
      successes[k] = 0;
      for (size_t i = 0; i < attempts[k].size(); ++i)
        if (attempts[k][i].success && ++successes[k] == need) {
          used[k] = static_cast<int64_t>(i) + 1;
          break;
        }
    }
  }
  // Written round-robin over the tasks (demo_0 is the first demo of the first task, demo_1 the
  // first of the second, ...), so that any prefix of the file holds every task in proportion.
  // Masks: train/val/test, task_<name>.
  dataset::DatasetWriter writer(c.out, MakeDatasetInfo(*model, "expert", c.seed, ConfigText(c, KindKeys(c))));
  dataset::Masks masks;
  std::vector<std::vector<int64_t>> kept(task_list.size());
  for (size_t k = 0; k < task_list.size(); ++k)
    for (int64_t i = 0; i < used[k]; ++i)
      if (attempts[k][i].success) kept[k].push_back(i);
  int64_t n = 0;
  for (int j = 0; j < need; ++j)
    for (size_t k = 0; k < task_list.size(); ++k) {
      Attempt& at = attempts[k][kept[k][j]];
      at.episode.name = "demo_" + std::to_string(n++);
      const char* split = j < c.demos ? "train" : j < c.demos + c.val ? "val" : "test";
      masks[split].push_back(at.episode.name);
      masks[std::string("task_") + tasks::Name(task_list[k])].push_back(at.episode.name);
      writer.Add(at.episode);
      at.episode = dataset::Episode();
    }
  CollectSummary s;
  s.kind = "expert";
  for (size_t k = 0; k < task_list.size(); ++k) s.tasks.push_back({tasks::Name(task_list[k]), used[k], used[k] - need});
  writer.Finish(masks);
  s.out = c.out;
  s.episodes = n;
  s.samples = writer.total();
  s.minutes = static_cast<double>(writer.total()) / model->control_hz / 60;
  return s;
}

// ---------------------------------------------------------------------------------------------
CollectSummary Continuous(const CollectConfig& c, const CollectHooks& hooks) {
  auto model = scene::LoadModel(c.scene);
  robot::Controller ctrl(model);
  const bool play = c.kind == "play";
  const int64_t total_steps = static_cast<int64_t>(std::llround(c.minutes * 60 * model->control_hz));
  const int64_t slot_steps =
      std::max<int64_t>(1, static_cast<int64_t>(std::llround(c.slot_minutes * 60 * model->control_hz)));
  const int64_t min_steps = play ? static_cast<int64_t>(std::llround(c.min_segment_minutes * 60 * model->control_hz)) : 0;
  const int64_t slots = (total_steps + slot_steps - 1) / slot_steps;
  std::atomic<int64_t> done{0};
  std::atomic<int64_t> behaviours{0}, retries{0}, lost{0};
  // The file is written while the workers simulate: each slot's episodes are added on this
  // thread as soon as the slots before it are in (input order, so the bytes do not depend on the
  // thread count); at most 2 x threads finished slots wait in memory.
  dataset::DatasetWriter writer(c.out, MakeDatasetInfo(*model, c.kind, c.seed, ConfigText(c, KindKeys(c))));
  int64_t n = 0;
  dataset::Masks masks;
  OrderedParallel(slots, c.threads, 2 * static_cast<int64_t>(std::max(1, c.threads)),
      [&] {
        Worker w;
        w.env = std::make_unique<Env>(model, MakeCamera(c, hooks, model));
        tasks::OperatorOptions oo = c.oper;
        oo.lead_steps = c.lead;
        if (play) w.policy = std::make_unique<PlayPolicy>(w.env->controller(), oo);
        else w.policy = std::make_unique<RandomPolicy>();
        return w;
      },
      [&](Worker& w, int64_t k, const std::atomic<bool>&) {
        std::vector<dataset::Episode> episodes;
        const int64_t steps = std::min(slot_steps, total_steps - k * slot_steps);
        int64_t t = 0;
        auto* pp = dynamic_cast<PlayPolicy*>(w.policy.get());
        const int64_t b0 = pp ? pp->behaviours_started() : 0, r0 = pp ? pp->retries() : 0;
        for (int seg = 0; t < steps; ++seg) {
          // Seeding rule: rollout/seeds.h.
          const uint64_t seed = SubSeed(c.seed, static_cast<uint64_t>(k), static_cast<uint64_t>(seg));
          Rng rng(seed);
          EpisodeSpec spec;
          spec.name = c.kind + " slot " + std::to_string(k) + " segment " + std::to_string(seg);
          // Each segment starts from the scene's initial state with the gripper a little off home.
          spec.start = ctrl.InitialState(rng.Uniform(0.0, 0.03), rng);
          spec.policy_seed = SubSeed(seed, 1, 0);
          spec.horizon = steps - t;
          spec.record = true;
          spec.keyframe_every = c.keyframe_every;
          bool lost_block = false;
          spec.terminate = [&](const Env& env, int64_t steps_so_far) {
            if (steps_so_far % 30 != 0) return false;
            Report(hooks, done += 30, total_steps);
            // A block out of reach ends the segment once it is long enough.
            lost_block = play && steps_so_far >= min_steps && tasks::Operator::BlockLost(env.Snap());
            return lost_block;
          };
          EpisodeResult r = RunEpisode(w.env.get(), w.policy.get(), spec);
          done += r.steps % 30;
          t += r.steps;
          if (lost_block) ++lost;
          r.episode.seed = seed;
          episodes.push_back(std::move(r.episode));
        }
        if (pp) {
          // Counted up to the last Reset plus the current episode.
          behaviours += pp->behaviours_started() - b0;
          retries += pp->retries() - r0;
        }
        return episodes;
      },
      [&](int64_t, std::vector<dataset::Episode>&& eps) {
        for (auto& e : eps) {
          e.name = "demo_" + std::to_string(n++);
          masks["train"].push_back(e.name);
          writer.Add(e);
          e = dataset::Episode();
        }
      });
  Report(hooks, total_steps, total_steps);
  writer.Finish(masks);
  CollectSummary s;
  s.kind = c.kind;
  s.out = c.out;
  s.episodes = n;
  s.samples = writer.total();
  s.minutes = static_cast<double>(writer.total()) / model->control_hz / 60;
  if (play) {
    s.behaviours = behaviours.load();
    s.retries = retries.load();
    s.lost_block_segments = lost.load();
  }
  return s;
}

}  // namespace

void Validate(const CollectConfig& c) {
  if (c.kind != "expert" && c.kind != "play" && c.kind != "random")
    Fail("kind", "unknown collection '" + Cite(c.kind) + "' (expert, play or random)");
  if (c.out.empty()) Fail("out", "no output file");
  if (c.threads < 1) Fail("threads", "must be at least 1");
  if (c.keyframe_every < 1) Fail("keyframe_every", "must be at least 1");
  if (c.obs != "state" && c.obs != "rgb") Fail("obs", "expected state or rgb, got '" + Cite(c.obs) + "'");
  if (c.obs == "rgb" && (c.size < 1 || c.size > 4096)) Fail("size", "must be in [1, 4096]");
  if (c.lead < 0 || c.lead > 60) Fail("lead", "must be in [0, 60]");
  if (c.kind == "expert") {
    if (c.demos < 0 || c.val < 0 || c.test < 0) Fail("demos/val/test", "must not be negative");
    if (c.demos + c.val + c.test <= 0) Fail("demos/val/test", "nothing to collect");
    if (c.max_attempts_factor < 1) Fail("max_attempts_factor", "must be at least 1");
    TaskList(c);  // unknown names throw, naming them
    return;
  }
  if (!(c.minutes > 0) || !std::isfinite(c.minutes)) Fail("minutes", "must be positive");
  if (!(c.slot_minutes > 0) || !std::isfinite(c.slot_minutes)) Fail("slot_minutes", "must be positive");
  if (c.kind == "play") {
    if (!(c.min_segment_minutes >= 0)) Fail("min_segment_minutes", "must not be negative");
    if (c.oper.min_speed > c.oper.max_speed) Fail("operator.min_speed", "must not exceed operator.max_speed");
    if (c.oper.segment_scale_min > c.oper.segment_scale_max)
      Fail("operator.segment_scale_min", "must not exceed operator.segment_scale_max");
    if (!(c.oper.exec_noise_m >= 0 && c.oper.exec_noise_m <= 0.1)) Fail("operator.exec_noise_m", "must be in [0, 0.1]");
    if (!(c.oper.exec_noise_rad >= 0 && c.oper.exec_noise_rad <= 0.5)) Fail("operator.exec_noise_rad", "must be in [0, 0.5]");
    if (!(c.oper.rare_boost >= 0 && c.oper.rare_boost <= 100)) Fail("operator.rare_boost", "must be in [0, 100]");
    if (!(c.oper.exec_noise_steps >= 1 && c.oper.exec_noise_steps <= 1000))
      Fail("operator.exec_noise_steps", "must be in [1, 1000]");
  }
}

std::string StoredConfigJson(const CollectConfig& c) { return ConfigText(c, KindKeys(c)); }

std::string OperatorJson(const tasks::OperatorOptions& o) {
  // nlohmann writes the shortest text that reads back as the same double.
  const nlohmann::ordered_json j = {{"pace", o.pace}, {"min_speed", o.min_speed}, {"max_speed", o.max_speed},
      {"miss_probability", o.miss_probability}, {"drop_probability", o.drop_probability},
      {"fidget_probability", o.fidget_probability}, {"noise_m", o.noise_m}, {"offgrip_m", o.offgrip_m},
      {"detour_probability", o.detour_probability}, {"pause_probability", o.pause_probability},
      {"home_probability", o.home_probability}, {"expert_share", o.expert_share},
      {"rest_seconds", o.rest_seconds},
      {"segment_scale_min", o.segment_scale_min}, {"segment_scale_max", o.segment_scale_max},
      {"retry_boost", o.retry_boost}, {"rare_boost", o.rare_boost}, {"exec_noise_m", o.exec_noise_m}, {"exec_noise_rad", o.exec_noise_rad},
      {"exec_noise_steps", o.exec_noise_steps}};
  return j.dump();
}

CollectSummary Collect(const CollectConfig& config, const CollectHooks& hooks) {
  CollectConfig c = config;
  if (c.scene.empty()) c.scene = scene::DefaultScenePath();
  Validate(c);
  if (c.obs == "rgb" && !hooks.camera) Fail("obs", "rgb collection needs a camera (CollectHooks::camera)");
  return c.kind == "expert" ? Expert(c, hooks) : Continuous(c, hooks);
}

std::string SummaryText(const CollectSummary& s) {
  std::string out;
  char line[256];
  if (s.kind == "expert") {
    std::snprintf(line, sizeof line, "%-18s %8s %8s %8s\n", "task", "attempts", "failed", "success");
    out += line;
    int64_t all_att = 0, all_fail = 0;
    for (const auto& t : s.tasks) {
      all_att += t.attempts;
      all_fail += t.failed;
      std::snprintf(line, sizeof line, "%-18s %8lld %8lld %7.1f%%\n", t.task.c_str(), static_cast<long long>(t.attempts),
                    static_cast<long long>(t.failed), 100.0 * (t.attempts - t.failed) / t.attempts);
      out += line;
    }
    std::snprintf(line, sizeof line, "%-18s %8lld %8lld %7.1f%%\n", "all", static_cast<long long>(all_att),
                  static_cast<long long>(all_fail), 100.0 * (all_att - all_fail) / all_att);
    out += line;
    std::snprintf(line, sizeof line, "wrote %s: %lld demos, %lld samples (%.1f minutes)\n", s.out.c_str(),
                  static_cast<long long>(s.episodes), static_cast<long long>(s.samples), s.minutes);
    return out + line;
  }
  std::snprintf(line, sizeof line, "wrote %s: %lld episodes, %lld samples (%.1f minutes)", s.out.c_str(),
                static_cast<long long>(s.episodes), static_cast<long long>(s.samples), s.minutes);
  out += line;
  if (s.kind == "play") {
    std::snprintf(line, sizeof line, ", %lld behaviours (%lld retries), %lld segments ended by a lost block",
                  static_cast<long long>(s.behaviours), static_cast<long long>(s.retries),
                  static_cast<long long>(s.lost_block_segments));
    out += line;
  }
  return out + "\n";
}

}  // namespace pg::rollout
