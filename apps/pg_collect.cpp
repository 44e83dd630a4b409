// pg-collect: expert demonstrations, play and random data as HDF5 datasets (robomimic layout).
//
// Every unit of work (one expert attempt, one play or random slot) has its own seed derived from
// --seed, runs in its own World, and is stored in a fixed order, so the file is bit-identical for
// every --threads.
#include <filesystem>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "render/env_camera.h"
#include "rollout/agents.h"
#include "rollout/parallel.h"
#include "rollout/record.h"
#include "rollout/seeds.h"
#include "core/error.h"
#include "core/hash.h"
#include "tasks/experts.h"
#include "tasks/play.h"

namespace pg {
namespace {

struct Common {
  std::string scene = scene::DefaultScenePath();
  std::string out;
  uint64_t seed = 0;
  int threads = 2;
  int64_t keyframe_every = 150;
  std::string obs = "state";  // "rgb": also obs/rgb, rendered before every action
  int size = 128;             // image height and width for --obs rgb
  int lead = robot::kDefaultLeadSteps;  // expert / play: the commanded target runs this far ahead
};

// One Env (with a camera for --obs rgb) per worker thread, and its policy.
struct Worker {
  std::unique_ptr<rollout::Env> env;
  std::unique_ptr<physics::World> scratch;
  std::unique_ptr<rollout::Policy> policy;
};

std::unique_ptr<rollout::ImageSource> MakeCamera(const Common& c, const std::shared_ptr<const scene::Model>& model) {
  if (c.obs != "rgb") return nullptr;
  return std::make_unique<render::EnvCamera>(model, c.size);
}

// The resolved collection config stored in the dataset. --threads is left out on purpose: it
// cannot change the data, and keeping it would make files from different thread counts differ.
std::string ConfigJson(const std::string& kind, const Common& c, const std::vector<std::pair<std::string, std::string>>& extra) {
  std::ostringstream s;
  // The scene relative to the models root (its directory), not a path of this machine; the
  // dataset's model_hash identifies the model.
  s << "{\"command\": " << apps::JsonString("pg-collect " + kind) << ", \"scene\": "
    << apps::JsonString(std::filesystem::path(c.scene).filename().string())
    << ", \"seed\": " << c.seed << ", \"keyframe_every\": " << c.keyframe_every;
  if (kind != "random") s << ", \"lead_steps\": " << c.lead;
  for (const auto& [k, v] : extra) s << ", " << apps::JsonString(k) << ": " << v;
  s << ", \"git\": " << apps::JsonString(apps::GitHash()) << "}";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
int Expert(const Common& c, int demos, int val, int test, const std::string& only, int max_factor) {
  auto model = scene::LoadModel(c.scene);
  robot::Controller ctrl(model);
  tasks::Experts experts(ctrl, c.lead);
  std::vector<tasks::Task> task_list;
  if (only.empty()) {
    task_list = tasks::AllTasks();
  } else {
    std::stringstream ss(only);
    for (std::string name; std::getline(ss, name, ',');) task_list.push_back(tasks::FromName(name));
  }
  const int need = demos + val + test;
  if (need <= 0) Fail("--demos/--val/--test", "nothing to collect");
  struct Attempt {
    bool done = false, success = false;
    dataset::Episode episode;
  };
  // attempts[task][i]
  std::vector<std::vector<Attempt>> attempts(task_list.size());
  std::vector<int> successes(task_list.size(), 0);
  std::vector<int64_t> used(task_list.size(), -1);  // attempts up to the need-th success
  apps::Progress progress("pg-collect expert", static_cast<int64_t>(task_list.size()) * need, "demos");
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
      if (have >= static_cast<int64_t>(need) * max_factor)
        Fail(tasks::Name(task_list[k]), "only " + std::to_string(successes[k]) + " of " + std::to_string(have) +
                                            " expert attempts succeeded (needed " + std::to_string(need) + ")");
      const int64_t more = std::max<int64_t>(4, static_cast<int64_t>((need - successes[k]) * 1.1) + 1);
      attempts[k].resize(have + more);
      for (int64_t i = have; i < have + more; ++i) jobs.emplace_back(static_cast<int>(k), i);
    }
    if (jobs.empty()) break;
    rollout::OrderedParallel(static_cast<int64_t>(jobs.size()), c.threads, static_cast<int64_t>(jobs.size()),
        [&] {
          Worker w;
          w.env = std::make_unique<rollout::Env>(model, MakeCamera(c, model));
          w.scratch = std::make_unique<physics::World>(model);
          w.policy = std::make_unique<rollout::ExpertPolicy>(experts);
          return w;
        },
        [&](Worker& w, int64_t j, const std::atomic<bool>&) {
          const auto [k, i] = jobs[j];
          const tasks::Task t = task_list[k];
          // The collector's protocol is rollout::MakeExpertSpec (the tests run the same one).
          rollout::EpisodeSpec spec = rollout::MakeExpertSpec(experts, t, c.seed, i, w.scratch.get());
          spec.record = true;
          spec.keyframe_every = c.keyframe_every;
          rollout::EpisodeResult r = rollout::RunEpisode(w.env.get(), w.policy.get(), spec);
          Attempt at;
          at.done = true;
          at.success = r.success_end;
          if (at.success) {
            at.episode = std::move(r.episode);
            at.episode.task = tasks::Name(t);
            at.episode.seed = rollout::SubSeed(c.seed, static_cast<uint64_t>(t), static_cast<uint64_t>(i));
          }
          if (at.success && task_ok[k]++ < need) progress.Update(++collected);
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
  progress.Finish();
  // Write round-robin over the tasks (demo_0 is the first demo of the first task, demo_1 the
  // first of the second, ...), so that any prefix of the file — e.g. the first 90 minutes for a
  // coverage comparison — holds every task in proportion. Masks: train/val/test, task_<name>.
  dataset::DatasetWriter writer(c.out, rollout::MakeDatasetInfo(*model, "expert", c.seed,
      ConfigJson("expert", c, {{"demos", std::to_string(demos)}, {"val", std::to_string(val)},
                               {"test", std::to_string(test)}, {"tasks", apps::JsonString(only.empty() ? "all" : only)}})));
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
      const char* split = j < demos ? "train" : j < demos + val ? "val" : "test";
      masks[split].push_back(at.episode.name);
      masks[std::string("task_") + tasks::Name(task_list[k])].push_back(at.episode.name);
      writer.Add(at.episode);
      at.episode = dataset::Episode();
    }
  std::printf("%-18s %8s %8s %8s\n", "task", "attempts", "failed", "success");
  int64_t all_att = 0, all_fail = 0;
  for (size_t k = 0; k < task_list.size(); ++k) {
    const int64_t failed = used[k] - need;
    all_att += used[k];
    all_fail += failed;
    std::printf("%-18s %8lld %8lld %7.1f%%\n", tasks::Name(task_list[k]), static_cast<long long>(used[k]),
                static_cast<long long>(failed), 100.0 * need / used[k]);
  }
  writer.Finish(masks);
  std::printf("%-18s %8lld %8lld %7.1f%%\n", "all", static_cast<long long>(all_att), static_cast<long long>(all_fail),
              100.0 * (all_att - all_fail) / all_att);
  std::printf("wrote %s: %lld demos, %lld samples (%.1f minutes)\n", c.out.c_str(), static_cast<long long>(n),
              static_cast<long long>(writer.total()), writer.total() / model->control_hz / 60);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// The operator's options as JSON (stored in the play dataset's config).
std::string OperatorJson(const tasks::OperatorOptions& o) {
  // nlohmann writes the shortest text that reads back as the same double.
  const nlohmann::ordered_json j = {{"pace", o.pace}, {"min_speed", o.min_speed}, {"max_speed", o.max_speed},
      {"miss_probability", o.miss_probability}, {"drop_probability", o.drop_probability},
      {"fidget_probability", o.fidget_probability}, {"noise_m", o.noise_m}, {"offgrip_m", o.offgrip_m},
      {"detour_probability", o.detour_probability}, {"pause_probability", o.pause_probability},
      {"home_probability", o.home_probability}, {"expert_share", o.expert_share},
      {"rest_seconds", o.rest_seconds},
      {"segment_scale_min", o.segment_scale_min}, {"segment_scale_max", o.segment_scale_max},
      {"retry_boost", o.retry_boost}};
  return j.dump();
}

int Continuous(const std::string& kind, const Common& c, double minutes, double slot_minutes, double min_segment_minutes,
               tasks::OperatorOptions oper = tasks::OperatorOptions()) {
  auto model = scene::LoadModel(c.scene);
  robot::Controller ctrl(model);
  if (!(minutes > 0)) Fail("--minutes", "must be positive");
  if (oper.min_speed > oper.max_speed) Fail("--op-min-speed", "must not exceed --op-max-speed");
  if (oper.segment_scale_min > oper.segment_scale_max) Fail("--op-segment-min", "must not exceed --op-segment-max");
  const int64_t total_steps = static_cast<int64_t>(std::llround(minutes * 60 * model->control_hz));
  const int64_t slot_steps = std::max<int64_t>(1, static_cast<int64_t>(std::llround(slot_minutes * 60 * model->control_hz)));
  const int64_t min_steps = static_cast<int64_t>(std::llround(min_segment_minutes * 60 * model->control_hz));
  const int64_t slots = (total_steps + slot_steps - 1) / slot_steps;
  std::atomic<int64_t> done{0};
  apps::Progress progress("pg-collect " + kind, total_steps);
  std::atomic<int64_t> behaviours{0}, retries{0}, lost{0};
  // The file is written while the workers simulate: each slot's episodes are added on this
  // thread as soon as the slots before it are in (input order, so the bytes do not depend on the
  // thread count); at most 2 x threads finished slots wait in memory.
  std::vector<std::pair<std::string, std::string>> extra = {{"minutes", std::to_string(minutes)},
      {"slot_minutes", std::to_string(slot_minutes)}, {"min_segment_minutes", std::to_string(min_segment_minutes)}};
  if (kind == "play") extra.push_back({"operator", OperatorJson(oper)});
  dataset::DatasetWriter writer(c.out, rollout::MakeDatasetInfo(*model, kind, c.seed, ConfigJson(kind, c, extra)));
  int64_t n = 0;
  dataset::Masks masks;
  rollout::OrderedParallel(slots, c.threads, 2 * static_cast<int64_t>(std::max(1, c.threads)),
      [&] {
        Worker w;
        w.env = std::make_unique<rollout::Env>(model, MakeCamera(c, model));
        tasks::OperatorOptions oo = oper;
        oo.lead_steps = c.lead;
        if (kind == "play") w.policy = std::make_unique<rollout::PlayPolicy>(w.env->controller(), oo);
        else w.policy = std::make_unique<rollout::RandomPolicy>();
        return w;
      },
      [&](Worker& w, int64_t k, const std::atomic<bool>&) {
        std::vector<dataset::Episode> episodes;
        const int64_t steps = std::min(slot_steps, total_steps - k * slot_steps);
        int64_t t = 0;
        auto* play = dynamic_cast<rollout::PlayPolicy*>(w.policy.get());
        const int64_t b0 = play ? play->behaviours_started() : 0, r0 = play ? play->retries() : 0;
        for (int seg = 0; t < steps; ++seg) {
          // Seeding rule: rollout/seeds.h.
          const uint64_t seed = rollout::SubSeed(c.seed, static_cast<uint64_t>(k), static_cast<uint64_t>(seg));
          Rng rng(seed);
          rollout::EpisodeSpec spec;
          spec.name = kind + " slot " + std::to_string(k) + " segment " + std::to_string(seg);
          // Each segment starts from the scene's initial state with the gripper a little off home.
          spec.start = ctrl.InitialState(rng.Uniform(0.0, 0.03), rng);
          spec.policy_seed = rollout::SubSeed(seed, 1, 0);
          spec.horizon = steps - t;
          spec.record = true;
          spec.keyframe_every = c.keyframe_every;
          bool lost_block = false;
          spec.terminate = [&](const rollout::Env& env, int64_t n) {
            if (n % 30 != 0) return false;
            progress.Update(done += 30);
            // A block out of reach ends the segment once it is long enough.
            lost_block = kind == "play" && n >= min_steps && tasks::Operator::BlockLost(env.Snap());
            return lost_block;
          };
          rollout::EpisodeResult r = rollout::RunEpisode(w.env.get(), w.policy.get(), spec);
          done += r.steps % 30;
          t += r.steps;
          if (lost_block) ++lost;
          r.episode.seed = seed;
          episodes.push_back(std::move(r.episode));
        }
        if (play) {
          // Counted up to the last Reset plus the current episode.
          behaviours += play->behaviours_started() - b0;
          retries += play->retries() - r0;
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
  progress.Finish();
  writer.Finish(masks);
  std::printf("wrote %s: %lld episodes, %lld samples (%.1f minutes)", c.out.c_str(), static_cast<long long>(n),
              static_cast<long long>(writer.total()), writer.total() / model->control_hz / 60);
  if (kind == "play")
    std::printf(", %lld behaviours (%lld retries), %lld segments ended by a lost block",
                static_cast<long long>(behaviours.load()), static_cast<long long>(retries.load()),
                static_cast<long long>(lost.load()));
  std::printf("\n");
  return 0;
}

int CollectMain(int argc, char** argv) {
  CLI::App app{"pg-collect: expert demonstrations, play and random data as HDF5 datasets (robomimic layout).\n"
               "The output is written to a temporary name and renamed when complete; it is bit-identical for\n"
               "every --threads."};
  app.require_subcommand(1);
  Common c;
  auto common = [&](CLI::App* sub) {
    sub->add_option("--out", c.out, "Output HDF5 file")->required();
    sub->add_option("--seed", c.seed, "Seed of everything random")->capture_default_str()->check(apps::Seed());
    sub->add_option("--threads", c.threads, "Worker threads (the output does not depend on it)")
        ->capture_default_str()->check(apps::Int(1, 256));
    sub->add_option("--scene", c.scene, "Scene file")->capture_default_str();
    sub->add_option("--keyframe-every", c.keyframe_every, "Control steps between stored simulator states")
        ->capture_default_str()->check(apps::Int(1, 1000000));
    sub->add_option("--obs", c.obs, "Observations: state, or rgb = state plus obs/rgb camera images (the same bytes as "
                    "pg-render on a state file; images stay in memory until the file is written, 49 KB per step at 128)")
        ->capture_default_str()->check(CLI::IsMember({"state", "rgb"}));
    sub->add_option("--size", c.size, "Image height and width for --obs rgb")->capture_default_str()
        ->check(apps::Int(1, 4096));
    if (sub->get_name() != "random")
      sub->add_option("--lead", c.lead, "Control steps the commanded target runs ahead of the scripted path (0 = on it)")
          ->capture_default_str()->check(apps::Int(0, 60));
  };
  int demos = 100, val = 10, test = 10, max_factor = 3;
  std::string only;
  auto* expert = app.add_subcommand("expert", "Expert demonstrations of the 18 tasks from narrow start states");
  common(expert);
  expert->add_option("--demos", demos, "Training demos per task")->capture_default_str()->check(apps::Int(0, 100000));
  expert->add_option("--val", val, "Validation demos per task")->capture_default_str()->check(apps::Int(0, 100000));
  expert->add_option("--test", test, "Test demos per task")->capture_default_str()->check(apps::Int(0, 100000));
  expert->add_option("--tasks", only, "Comma-separated task names (default: all 18)");
  expert->add_option("--max-attempts-factor", max_factor, "Give up on a task after this many attempts per needed demo")
      ->capture_default_str()->check(apps::Int(1, 100));
  double minutes = 10, slot_minutes = 1, min_segment = 2;
  auto* play = app.add_subcommand("play", "Continuous, unsegmented play by the scripted operator");
  common(play);
  play->add_option("--minutes", minutes, "Collection time in minutes")->capture_default_str()->check(apps::Num(0.01, 10000));
  play->add_option("--slot-minutes", slot_minutes, "Length of the independently seeded slots the work is split into")
      ->capture_default_str()->check(apps::Num(0.1, 1e6));
  play->add_option("--min-segment-minutes", min_segment, "A lost block ends a segment only after this long")
      ->capture_default_str()->check(apps::Num(0.0, 1e6));
  // How the scripted operator plays (tasks/operator.h, docs/play.md).
  tasks::OperatorOptions oper;
  auto op = [&](const char* flag, double* v, const char* what, double lo, double hi) {
    play->add_option(flag, *v, what)->capture_default_str()->check(apps::Num(lo, hi))->group("Operator");
  };
  op("--op-pace", &oper.pace, "Multiplies every behaviour's speed (1.6: the experts' pace)", 0.1, 10);
  op("--op-min-speed", &oper.min_speed, "Slowest behaviour speed, of the primitives' nominal timings", 0.1, 10);
  op("--op-max-speed", &oper.max_speed, "Fastest behaviour speed", 0.1, 10);
  op("--op-miss", &oper.miss_probability, "Probability that a grasp or push is aimed 2-3.5 cm off", 0, 1);
  op("--op-drop", &oper.drop_probability, "Probability that a carried block is let go mid-way", 0, 1);
  op("--op-fidget", &oper.fidget_probability, "Weight of idle motion between goals (x7)", 0, 10);
  op("--op-noise", &oper.noise_m, "Waypoint jitter in metres", 0, 0.05);
  op("--op-offgrip", &oper.offgrip_m, "A flat block is gripped up to this far from its centre (m)", 0, 0.04);
  op("--op-detour", &oper.detour_probability, "Probability of a via point before a behaviour's first waypoint", 0, 1);
  op("--op-pause", &oper.pause_probability, "Probability of a hesitation at a random waypoint", 0, 1);
  op("--op-expert-share", &oper.expert_share, "Probability that a behaviour is one of the experts' task plans", 0, 1);
  op("--op-rest", &oper.rest_seconds, "After each behaviour the arm rests U(0.3, this) seconds (0 = no rest)", 0, 10);
  op("--op-home", &oper.home_probability, "Probability of returning near the rest pose after a behaviour", 0, 1);
  op("--op-segment-min", &oper.segment_scale_min, "Each path segment's duration is scaled by U(min, max): min", 0.2, 5);
  op("--op-segment-max", &oper.segment_scale_max, "... max", 0.2, 5);
  auto* random = app.add_subcommand("random", "Actions drawn uniformly from the action bounds");
  common(random);
  random->add_option("--minutes", minutes, "Collection time in minutes")->capture_default_str()->check(apps::Num(0.01, 10000));
  random->add_option("--slot-minutes", slot_minutes, "Episode length in minutes")->capture_default_str()->check(apps::Num(0.1, 1e6));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-collect");
  }
  if (*expert) return Expert(c, demos, val, test, only, max_factor);
  if (*play) return Continuous("play", c, minutes, slot_minutes, min_segment, oper);
  return Continuous("random", c, minutes, slot_minutes, 0);
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-collect", pg::CollectMain, argc, argv); }
