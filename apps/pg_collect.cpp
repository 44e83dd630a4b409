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

#include "apps/cli.h"
#include "apps/common.h"
#include "rollout/record.h"
#include "render/renderer.h"
#include "core/error.h"
#include "core/hash.h"
#include "tasks/experts.h"
#include "tasks/play.h"

namespace pg {
namespace {

uint64_t SubSeed(uint64_t seed, uint64_t a, uint64_t b) {
  Hasher h;
  h.Bytes(&seed, 8);
  h.Bytes(&a, 8);
  h.Bytes(&b, 8);
  return h.Digest();
}

// Runs fn(i) for i in [0, n) on `threads` workers; each worker gets its own context from make().
template <class Ctx, class Make, class Fn>
void ParallelFor(int threads, int64_t n, Make make, Fn fn) {
  std::atomic<int64_t> next{0};
  std::mutex err_mu;
  std::string error;
  auto worker = [&] {
    try {
      Ctx ctx = make();
      for (int64_t i; (i = next++) < n;) fn(ctx, i);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(err_mu);
      if (error.empty()) error = e.what();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!error.empty()) throw Error(error);
}

struct Common {
  std::string scene = scene::DefaultScenePath();
  std::string out;
  uint64_t seed = 0;
  int threads = 2;
  int64_t keyframe_every = 150;
  std::string obs = "state";  // "rgb": also obs/rgb, rendered before every action
  int size = 128;             // image height and width for --obs rgb
};

struct Worker {
  std::unique_ptr<physics::World> world, scratch;
  std::unique_ptr<render::Renderer> renderer;  // --obs rgb only
  render::Image image;
};

// --obs rgb: one Renderer per worker thread (none for --obs state).
std::unique_ptr<render::Renderer> MakeRenderer(const Common& c, const std::shared_ptr<const scene::Model>& model) {
  if (c.obs != "rgb") return nullptr;
  return std::make_unique<render::Renderer>(model, c.size, c.size);
}

// --obs rgb: appends the image of the world as it is now (before the next action), from the model's
// camera, exactly as pg-render renders it from the replay.
void Capture(Worker& w, std::vector<uint8_t>* rgb) {
  if (!w.renderer) return;
  w.renderer->RenderInto(w.world->GetState(), render::CameraSpec::FromModel(w.renderer->model()), &w.image);
  rgb->insert(rgb->end(), w.image.rgb.begin(), w.image.rgb.end());
}

// Moves the captured images into the finished episode.
dataset::Episode WithImages(const Worker& w, std::vector<uint8_t>* rgb, dataset::Episode e) {
  if (w.renderer) {
    e.rgb = std::move(*rgb);
    e.rgb_height = w.renderer->height();
    e.rgb_width = w.renderer->width();
  }
  rgb->clear();
  return e;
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
  for (const auto& [k, v] : extra) s << ", " << apps::JsonString(k) << ": " << v;
  s << ", \"git\": " << apps::JsonString(apps::GitHash()) << "}";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
int Expert(const Common& c, int demos, int val, int test, const std::string& only, int max_factor) {
  auto model = scene::LoadModel(c.scene);
  robot::Controller ctrl(model);
  tasks::Experts experts(ctrl);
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
    ParallelFor<Worker>(c.threads, static_cast<int64_t>(jobs.size()),
        [&] { return Worker{std::make_unique<physics::World>(model), std::make_unique<physics::World>(model), MakeRenderer(c, model), {}}; },
        [&](Worker& w, int64_t j) {
          const auto [k, i] = jobs[j];
          const tasks::Task t = task_list[k];
          const uint64_t seed = SubSeed(c.seed, static_cast<uint64_t>(t), static_cast<uint64_t>(i));
          Rng rng(seed);
          const physics::State start = experts.SampleStart(t, rng, w.scratch.get());
          const tasks::Snapshot s0 = tasks::Snap(ctrl, start);
          tasks::Snapshot goal;
          const auto path = experts.Plan(t, s0, rng, &goal);
          auto actions = robot::Interpolate(ctrl.HoldAction(start), path, model->control_hz);
          for (int h = 0; h < 10; ++h) actions.push_back(actions.back());  // let things come to rest
          w.world->SetState(start);
          rollout::EpisodeRecorder rec(ctrl, c.keyframe_every);
          rec.Begin(*w.world);
          std::vector<uint8_t> rgb;
          for (const auto& a : actions) {
            Capture(w, &rgb);
            rec.Step(w.world.get(), a);
          }
          const bool ok = tasks::Success(t, s0, goal, tasks::Snap(ctrl, w.world->GetState()));
          Attempt& at = attempts[k][i];
          at.success = ok;
          if (ok) at.episode = WithImages(w, &rgb, rec.Finish("", tasks::Name(t), seed, true));
          at.done = true;
          if (ok && task_ok[k]++ < need) progress.Update(++collected);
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
int Continuous(const std::string& kind, const Common& c, double minutes, double slot_minutes, double min_segment_minutes) {
  auto model = scene::LoadModel(c.scene);
  robot::Controller ctrl(model);
  if (!(minutes > 0)) Fail("--minutes", "must be positive");
  const int64_t total_steps = static_cast<int64_t>(std::llround(minutes * 60 * model->control_hz));
  const int64_t slot_steps = std::max<int64_t>(1, static_cast<int64_t>(std::llround(slot_minutes * 60 * model->control_hz)));
  const int64_t min_steps = static_cast<int64_t>(std::llround(min_segment_minutes * 60 * model->control_hz));
  const int64_t slots = (total_steps + slot_steps - 1) / slot_steps;
  std::vector<std::vector<dataset::Episode>> out(slots);
  std::atomic<int64_t> done{0};
  apps::Progress progress("pg-collect " + kind, total_steps);
  std::atomic<int64_t> behaviours{0}, retries{0}, lost{0};
  ParallelFor<Worker>(c.threads, slots, [&] { return Worker{std::make_unique<physics::World>(model), nullptr, MakeRenderer(c, model), {}}; },
      [&](Worker& w, int64_t k) {
        const int64_t steps = std::min(slot_steps, total_steps - k * slot_steps);
        int64_t t = 0;
        for (int seg = 0; t < steps; ++seg) {
          const uint64_t seed = SubSeed(c.seed, static_cast<uint64_t>(k), static_cast<uint64_t>(seg));
          Rng rng(seed);
          // Each segment starts from the scene's initial state with the gripper a little off home.
          w.world->SetState(ctrl.InitialState(rng.Uniform(0.0, 0.03), rng));
          tasks::PlayGenerator play(ctrl);
          rollout::EpisodeRecorder rec(ctrl, c.keyframe_every);
          rec.Begin(*w.world);
          std::vector<uint8_t> rgb;
          int64_t n = 0;
          bool restart = false;
          while (t < steps && !restart) {
            const robot::Action a = kind == "play" ? play.Next(w.world->GetState(), rng) : tasks::RandomAction(rng);
            Capture(w, &rgb);
            rec.Step(w.world.get(), a);
            ++t, ++n;
            if (n % 30 == 0) {
              progress.Update(done += 30);
              // A block out of reach ends the segment once it is long enough.
              if (kind == "play" && n >= min_steps && tasks::Operator::BlockLost(tasks::Snap(ctrl, w.world->GetState()))) {
                restart = true;
                ++lost;
              }
            }
          }
          done += n % 30;
          behaviours += play.behaviours_started();
          retries += play.retries();
          out[k].push_back(WithImages(w, &rgb, rec.Finish("", "", seed, false)));
        }
      });
  progress.Finish();
  dataset::DatasetWriter writer(c.out, rollout::MakeDatasetInfo(*model, kind, c.seed,
      ConfigJson(kind, c, {{"minutes", std::to_string(minutes)}, {"slot_minutes", std::to_string(slot_minutes)},
                           {"min_segment_minutes", std::to_string(min_segment_minutes)}})));
  int64_t n = 0;
  dataset::Masks masks;
  for (auto& slot : out)
    for (auto& e : slot) {
      e.name = "demo_" + std::to_string(n++);
      masks["train"].push_back(e.name);
      writer.Add(e);
      e = dataset::Episode();
    }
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
    sub->add_option("--seed", c.seed, "Seed of everything random")->capture_default_str();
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
  double minutes = 10, slot_minutes = 10, min_segment = 2;
  auto* play = app.add_subcommand("play", "Continuous, unsegmented play by the scripted operator");
  common(play);
  play->add_option("--minutes", minutes, "Collection time in minutes")->capture_default_str()->check(apps::Num(0.01, 10000));
  play->add_option("--slot-minutes", slot_minutes, "Length of the independently seeded slots the work is split into")
      ->capture_default_str()->check(apps::Num(0.1, 1e6));
  play->add_option("--min-segment-minutes", min_segment, "A lost block ends a segment only after this long")
      ->capture_default_str()->check(apps::Num(0.0, 1e6));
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
  if (*play) return Continuous("play", c, minutes, slot_minutes, min_segment);
  return Continuous("random", c, minutes, slot_minutes, 0);
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-collect", pg::CollectMain, argc, argv); }
