// pg-collect: expert demonstrations, play and random data as HDF5 datasets (robomimic layout).
//
// Every unit of work (one expert attempt, one play or random slot) has its own seed derived from
// --seed, runs in its own World, and is stored in a fixed order, so the file is bit-identical for
// every --threads.
#include <cstdio>
#include <memory>
#include <mutex>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "render/env_camera.h"
#include "rollout/collect.h"

namespace pg {
namespace {

int CollectMain(int argc, char** argv) {
  CLI::App app{"pg-collect: expert demonstrations, play and random data as HDF5 datasets (robomimic layout).\n"
               "The output is written to a temporary name and renamed when complete; it is bit-identical for\n"
               "every --threads."};
  app.require_subcommand(1);
  rollout::CollectConfig c;
  c.scene = scene::DefaultScenePath();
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
  auto* expert = app.add_subcommand("expert", "Expert demonstrations of the 18 tasks from narrow start states");
  common(expert);
  expert->add_option("--demos", c.demos, "Training demos per task")->capture_default_str()->check(apps::Int(0, 100000));
  expert->add_option("--val", c.val, "Validation demos per task")->capture_default_str()->check(apps::Int(0, 100000));
  expert->add_option("--test", c.test, "Test demos per task")->capture_default_str()->check(apps::Int(0, 100000));
  expert->add_option("--tasks", c.tasks, "Comma-separated task names (default: all 18)");
  expert->add_option("--max-attempts-factor", c.max_attempts_factor, "Give up on a task after this many attempts per needed demo")
      ->capture_default_str()->check(apps::Int(1, 100));
  auto* play = app.add_subcommand("play", "Continuous, unsegmented play by the scripted operator");
  common(play);
  play->add_option("--minutes", c.minutes, "Collection time in minutes")->capture_default_str()->check(apps::Num(0.01, 10000));
  play->add_option("--slot-minutes", c.slot_minutes, "Length of the independently seeded slots the work is split into")
      ->capture_default_str()->check(apps::Num(0.1, 1e6));
  play->add_option("--min-segment-minutes", c.min_segment_minutes, "A lost block ends a segment only after this long")
      ->capture_default_str()->check(apps::Num(0.0, 1e6));
  // How the scripted operator plays (tasks/operator.h, docs/play.md).
  tasks::OperatorOptions& oper = c.oper;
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
  op("--op-rare-boost", &oper.rare_boost, "Weight multiplier of standing the block up, lifting it upright, and putting it "
     "into and taking it out of the drawer (the scene's rarer states)", 0, 100);
  op("--op-expert-share", &oper.expert_share, "Probability that a behaviour is one of the experts' task plans", 0, 1);
  op("--op-rest", &oper.rest_seconds, "After each behaviour the arm rests U(0.3, this) seconds (0 = no rest)", 0, 10);
  op("--op-home", &oper.home_probability, "Probability of returning near the rest pose after a behaviour", 0, 1);
  op("--op-segment-min", &oper.segment_scale_min, "Each path segment's duration is scaled by U(min, max): min", 0.2, 5);
  op("--op-segment-max", &oper.segment_scale_max, "... max", 0.2, 5);
  op("--op-exec-noise", &oper.exec_noise_m,
     "Corrective play (DART): executed position target = the operator's + correlated noise of this std (m); "
     "the unperturbed targets are stored as labels", 0, 0.1);
  op("--op-exec-noise-rad", &oper.exec_noise_rad, "... the same on the orientation target (rad)", 0, 0.5);
  op("--op-exec-noise-steps", &oper.exec_noise_steps, "... the noise's correlation time in control steps", 1, 1000);
  auto* random = app.add_subcommand("random", "Actions drawn uniformly from the action bounds");
  common(random);
  random->add_option("--minutes", c.minutes, "Collection time in minutes")->capture_default_str()->check(apps::Num(0.01, 10000));
  random->add_option("--slot-minutes", c.slot_minutes, "Episode length in minutes")->capture_default_str()->check(apps::Num(0.1, 1e6));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-collect");
  }
  c.kind = *expert ? "expert" : *play ? "play" : "random";
  // Flags the library names by config key: the app names them by flag.
  if (c.kind == "expert" && c.demos + c.val + c.test <= 0) Fail("--demos/--val/--test", "nothing to collect");
  if (c.oper.min_speed > c.oper.max_speed) Fail("--op-min-speed", "must not exceed --op-max-speed");
  if (c.oper.segment_scale_min > c.oper.segment_scale_max) Fail("--op-segment-min", "must not exceed --op-segment-max");
  rollout::CollectHooks hooks;
  hooks.camera = [](const std::shared_ptr<const scene::Model>& model, int size) {
    return std::make_unique<render::EnvCamera>(model, size);
  };
  std::unique_ptr<apps::Progress> bar;
  std::once_flag once;
  hooks.progress = [&](int64_t done, int64_t total) {
    std::call_once(once, [&] { bar = std::make_unique<apps::Progress>("pg-collect " + c.kind, total,
                                                                      c.kind == "expert" ? "demos" : "steps"); });
    bar->Update(done);
  };
  const rollout::CollectSummary s = rollout::Collect(c, hooks);
  if (bar) bar->Finish();
  std::fputs(rollout::SummaryText(s).c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-collect", pg::CollectMain, argc, argv); }
