// pg-sim: deterministic replay of an action file or a built-in script.
#include <cstdio>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "rollout/record.h"
#include "dataset/dataset.h"
#include "physics/world.h"
#include "render/video.h"
#include "robot/script.h"
#include "core/error.h"
#include "core/hash.h"

namespace pg {
namespace {

struct Options {
  std::string scene = scene::DefaultScenePath();
  std::string actions;
  std::string script;
  uint64_t seed = 0;
  double perturb_ee = 0;
  int64_t steps = -1;
  int64_t hash_every = 0;
  bool print_obs = false;
  int64_t check_restore = -1;
  std::string video;   // render every control step into this .mp4
  std::string frames;  // ... and/or into this directory of PNGs
  int size = 128;      // rendered image size (square)
  std::string write_actions;
  std::string replay;   // dataset file: re-simulate one of its episodes
  std::string episode;  // ... this one
  bool verify = false;  // ... and compare with what is stored, bitwise
};

void PrintObs(const robot::Controller& c, const physics::State& s, int64_t step) {
  const robot::Observation o = c.Observe(s);
  std::printf("%lld", static_cast<long long>(step));
  for (double v : o) std::printf(",%.9g", v);
  std::printf("\n");
}

// Runs actions[from, to) on `world`; returns the final state hash.
uint64_t Run(const robot::Controller& c, physics::World* world, const std::vector<robot::Action>& actions,
             int64_t from, int64_t to, const Options& opt, bool report, render::Recorder* rec = nullptr) {
  apps::Progress progress("pg-sim", to - from);
  for (int64_t t = from; t < to; ++t) {
    c.Step(world, actions[t]);
    if (rec) rec->Add(world->GetState());
    if (report && opt.print_obs) PrintObs(c, world->GetState(), t + 1);
    if (report && opt.hash_every > 0 && (t + 1) % opt.hash_every == 0)
      std::printf("step %lld state-hash: %s\n", static_cast<long long>(t + 1),
                  HexDigest(physics::Hash(world->GetState())).c_str());
    if (!opt.print_obs && opt.hash_every == 0) progress.Update(t + 1 - from);
  }
  progress.Finish();
  return physics::Hash(world->GetState());
}

// --replay FILE --episode NAME [--verify]: restore the episode's first keyframe into a fresh
// World, re-simulate its stored actions; with --verify exit 1 unless every stored observation,
// lamp state and keyframe state is bit-identical to the re-simulation.
int Replay(const Options& opt) {
  const dataset::DatasetReader reader(opt.replay);
  const std::string where = opt.replay + ": /data/" + opt.episode;
  if (!reader.Has(opt.episode)) {
    const auto& names = reader.episode_names();
    Fail(where, "no such episode (the file has " + std::to_string(names.size()) + ": " +
                    (names.empty() ? std::string("none") : names.front() + " .. " + names.back()) + ")");
  }
  const dataset::Episode ep = reader.Read(opt.episode);
  auto model = scene::LoadModel(opt.scene);
  const dataset::DatasetInfo& info = reader.info();
  if (info.control_hz != model->control_hz || info.physics_hz != model->physics_hz)
    Fail(opt.replay, "/data: recorded at " + std::to_string(info.control_hz) + " Hz control, " +
                         std::to_string(info.physics_hz) + " Hz physics; the scene runs at " +
                         std::to_string(model->control_hz) + " and " + std::to_string(model->physics_hz));
  if (info.model_hash != model->content_hash)
    std::fprintf(stderr, "pg-sim: warning: %s was recorded with model %s, the scene is %s: the replay may diverge\n",
                 opt.replay.c_str(), HexDigest(info.model_hash).c_str(), HexDigest(model->content_hash).c_str());
  robot::Controller controller(model);
  physics::World world(model);
  const physics::State initial = physics::Deserialize(ep.keyframe_states[0], *model, where + "/states/bytes");
  int64_t n = ep.num_samples;
  if (opt.steps >= 0 && opt.steps < n) n = opt.steps;
  std::unique_ptr<render::Recorder> rec;
  if (!opt.video.empty() || !opt.frames.empty()) {
    rec = std::make_unique<render::Recorder>(model, opt.size, opt.video, opt.frames);
    rec->Add(initial);
  }
  if (opt.print_obs) {
    std::printf("# step");
    for (const char* name : robot::kObsNames) std::printf(",%s", name);
    std::printf("\n");
    PrintObs(controller, initial, 0);
  }
  apps::Progress progress("pg-sim", n);
  rollout::ReplayOptions ro;
  ro.verify = opt.verify;
  ro.steps = n;
  ro.on_step = [&](int64_t t, const physics::World& w) {
    if (rec) rec->Add(w.GetState());
    if (opt.print_obs) PrintObs(controller, w.GetState(), t + 1);
    if (opt.hash_every > 0 && (t + 1) % opt.hash_every == 0)
      std::printf("step %lld state-hash: %s\n", static_cast<long long>(t + 1), HexDigest(physics::Hash(w.GetState())).c_str());
    if (!opt.print_obs && opt.hash_every == 0) progress.Update(t + 1);
  };
  const rollout::ReplayResult r = rollout::ReplayEpisode(controller, &world, ep, where, ro);
  progress.Finish();
  if (rec) rec->Close();
  bool ok = true;
  if (opt.verify) {
    ok = r.mismatches == 0;
    if (ok)
      std::printf("verify: bit-identical (%lld steps, %lld values, %lld keyframes)\n", static_cast<long long>(r.steps),
                  static_cast<long long>(r.checked_values), static_cast<long long>(r.checked_keyframes));
    else
      std::printf("verify: MISMATCH at %s (%lld differences in all)\n", r.first_mismatch.c_str(),
                  static_cast<long long>(r.mismatches));
  }
  std::printf("state-hash: %s\n", HexDigest(r.final_hash).c_str());
  return ok ? 0 : 1;
}

int SimMain(int argc, char** argv) {
  Options opt;
  CLI::App app{"pg-sim: deterministic replay of an action file or a built-in script in the Playground.\n"
               "Without --actions or --script it runs the built-in 'tour' script (door, drawer,\n"
               "buttons, grasp and lift). The last line printed is 'state-hash: <16 hex digits>'."};
  app.add_option("--scene", opt.scene, "Scene file")->capture_default_str();
  auto* actions = app.add_option("--actions", opt.actions, "Action CSV: one control step per line, 8 numbers "
                                 "(ee x y z, roll pitch yaw, finger left right); '#' lines ignored");
  auto* script = app.add_option("--script", opt.script, "Built-in script: tour, door, drawer, buttons, grasp");
  actions->excludes(script);
  app.add_option("--seed", opt.seed, "Seed of the initial-state randomness")->capture_default_str()->check(apps::Seed());
  app.add_option("--perturb-ee", opt.perturb_ee, "Move the initial end effector by this many metres in a "
                 "seeded random direction")->capture_default_str()->check(apps::Num(0.0, 1.0));
  app.add_option("--steps", opt.steps, "Run at most this many control steps (default: all)")->check(apps::Int(0, 1e9));
  app.add_option("--hash-every", opt.hash_every, "Also print 'step <n> state-hash: <hex>' every K control steps")
      ->capture_default_str()->check(apps::Int(0, 1e9));
  app.add_flag("--print-obs", opt.print_obs, "Print the 19-d observation after every control step (CSV)");
  app.add_option("--check-restore", opt.check_restore, "Snapshot at control step K, run to the end, restore "
                 "(in place and into a fresh world), run again; exit 1 unless all endings are bit-identical")
      ->check(apps::Int(0, 1e9));
  app.add_option("--video", opt.video, "Render the initial state and every control step into this MP4 file");
  app.add_option("--frames", opt.frames, "Render the initial state and every control step into DIR/frame_NNNNNN.png");
  app.add_option("--size", opt.size, "Rendered image size in pixels (square)")->capture_default_str()
      ->check(apps::Int(1, 4096));
  app.add_option("--write-actions", opt.write_actions, "Also write the action sequence to this CSV file "
                 "(e.g. to edit a built-in script)");
  auto* replay = app.add_option("--replay", opt.replay, "Dataset file (.h5): restore an episode's first keyframe "
                                 "and re-simulate its stored actions (needs --episode)");
  auto* episode = app.add_option("--episode", opt.episode, "Episode of --replay, e.g. demo_0");
  auto* verify = app.add_flag("--verify", opt.verify, "With --replay: exit 1 unless every stored observation, lamp "
                              "state and keyframe state is bit-identical to the re-simulation");
  replay->needs(episode);
  episode->needs(replay);
  verify->needs(replay);
  replay->excludes(actions);
  replay->excludes(script);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-sim");
  }
  if (!opt.replay.empty()) {
    if (opt.check_restore >= 0 || opt.perturb_ee != 0 || opt.seed != 0)
      Fail("--replay", "cannot be combined with --check-restore, --perturb-ee or --seed (the episode has its own start)");
    return Replay(opt);
  }
  if (opt.check_restore >= 0 && (!opt.video.empty() || !opt.frames.empty()))
    Fail("--video/--frames", "cannot be combined with --check-restore");

  auto model = scene::LoadModel(opt.scene);
  robot::Controller controller(model);
  Rng rng(opt.seed);
  const physics::State initial = controller.InitialState(opt.perturb_ee, rng);
  std::vector<robot::Action> seq;
  if (!opt.actions.empty()) {
    seq = apps::ReadActionCsv(opt.actions);
    if (seq.empty()) Fail(opt.actions, "no actions");
  } else {
    seq = robot::Interpolate(controller.HoldAction(initial), robot::Script(opt.script.empty() ? "tour" : opt.script),
                             model->control_hz);
  }
  if (!opt.write_actions.empty()) apps::WriteActionCsv(opt.write_actions, seq);
  int64_t n = static_cast<int64_t>(seq.size());
  if (opt.steps >= 0 && opt.steps < n) n = opt.steps;

  physics::World world(model);
  world.SetState(initial);
  if (opt.print_obs) {
    std::printf("# step");
    for (const char* name : robot::kObsNames) std::printf(",%s", name);
    std::printf("\n");
    PrintObs(controller, initial, 0);
  }

  if (opt.check_restore < 0) {
    std::unique_ptr<render::Recorder> rec;
    if (!opt.video.empty() || !opt.frames.empty()) {
      rec = std::make_unique<render::Recorder>(model, opt.size, opt.video, opt.frames);
      rec->Add(initial);
    }
    const uint64_t h = Run(controller, &world, seq, 0, n, opt, true, rec.get());
    if (rec) rec->Close();
    const physics::State end = world.GetState();
    if (end.actions_clipped > 0)
      std::fprintf(stderr, "pg-sim: %lld of %lld actions were clipped to the action bounds\n",
                   static_cast<long long>(end.actions_clipped), static_cast<long long>(n));
    std::printf("state-hash: %s\n", HexDigest(h).c_str());
    return 0;
  }

  const int64_t k = std::min<int64_t>(opt.check_restore, n);
  Run(controller, &world, seq, 0, k, opt, true);
  const physics::State snap = world.GetState();
  const uint64_t straight = Run(controller, &world, seq, k, n, opt, true);
  world.SetState(snap);
  const uint64_t in_place = Run(controller, &world, seq, k, n, opt, false);
  physics::World fresh(model);
  fresh.SetState(snap);
  const uint64_t into_fresh = Run(controller, &fresh, seq, k, n, opt, false);
  std::printf("check-restore at step %lld: straight %s, restored in place %s, restored into a fresh world %s\n",
              static_cast<long long>(k), HexDigest(straight).c_str(), HexDigest(in_place).c_str(),
              HexDigest(into_fresh).c_str());
  const bool ok = straight == in_place && straight == into_fresh;
  std::printf("%s\n", ok ? "restore: bit-identical" : "restore: MISMATCH");
  std::printf("state-hash: %s\n", HexDigest(straight).c_str());
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-sim", pg::SimMain, argc, argv); }
