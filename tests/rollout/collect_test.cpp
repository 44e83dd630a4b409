// rollout/collect: the collection protocols as a library call (what pg-collect runs).
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "dataset/dataset.h"
#include "physics/world.h"
#include "robot/control.h"
#include "rollout/collect.h"
#include "rollout/record.h"
#include "test_util.h"

using namespace pg;

TEST_CASE("Collect: config errors name the config key, before anything is written") {
  test::TempDir d;
  rollout::CollectConfig c;
  c.out = (d.path / "x.h5").string();
  c.kind = "expert";
  c.demos = c.val = c.test = 0;
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::Contains("demos/val/test") && Catch::Contains("nothing to collect"));
  c.kind = "play";
  c.minutes = 0;
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("minutes:") && Catch::Contains("positive"));
  c.minutes = 0.1;
  c.oper.min_speed = 2;
  c.oper.max_speed = 1;
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("operator.min_speed:"));
  c.kind = "walk";
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("kind:") && Catch::Contains("'walk'"));
  c.kind = "random";
  c.obs = "rgb";  // a camera is needed and none is given
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("obs:") && Catch::Contains("camera"));
  c.kind = "expert";
  c.obs = "state";
  c.demos = 1;
  c.tasks = "grasp_lift,fly";
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::Contains("fly"));
  CHECK_FALSE(std::filesystem::exists(c.out));
}

TEST_CASE("Collect: random and play runs report progress to the end, and store the resolved config without threads") {
  test::TempDir d;
  for (const char* kind : {"random", "play"}) {
    rollout::CollectConfig c;
    c.kind = kind;
    c.out = (d.path / (std::string(kind) + ".h5")).string();
    c.minutes = 0.1;  // 180 steps
    c.slot_minutes = 0.05;
    c.seed = 3;
    c.threads = 2;
    std::atomic<int64_t> last{0}, total{0}, calls{0};
    rollout::CollectHooks h;
    h.progress = [&](int64_t done, int64_t t) {
      ++calls;
      total = t;
      int64_t prev = last.load();
      while (done > prev && !last.compare_exchange_weak(prev, done)) {
      }
    };
    const rollout::CollectSummary s = rollout::Collect(c, h);
    CHECK(s.kind == kind);
    CHECK(s.samples == 180);
    CHECK(s.episodes >= 2);  // two slots at least
    CHECK(calls > 0);
    CHECK(total == 180);
    CHECK(last == 180);
    CHECK(rollout::SummaryText(s).rfind("wrote " + c.out + ": ", 0) == 0);
    dataset::DatasetReader r(c.out);
    CHECK(r.info().kind == kind);
    CHECK(r.total() == 180);
    const auto j = nlohmann::json::parse(r.info().config_json);
    CHECK(j.at("command") == std::string("pg-collect ") + kind);
    CHECK(j.at("seed") == 3);
    CHECK_FALSE(j.contains("threads"));
    CHECK(j.contains("operator") == (std::string(kind) == "play"));
    CHECK(r.info().config_json == rollout::StoredConfigJson([&] {
            rollout::CollectConfig k = c;
            k.scene = scene::DefaultScenePath();
            return k;
          }()));
  }
}

TEST_CASE("Collect: an expert run writes the demos round-robin over its tasks with split and task masks") {
  test::TempDir d;
  rollout::CollectConfig c;
  c.kind = "expert";
  c.out = (d.path / "e.h5").string();
  c.tasks = "push_red,open_drawer";
  c.demos = 2;
  c.val = 1;
  c.test = 0;
  c.seed = 9;
  const rollout::CollectSummary s = rollout::Collect(c);
  REQUIRE(s.tasks.size() == 2);
  CHECK(s.tasks[0].task == "push_red");
  CHECK(s.tasks[0].attempts - s.tasks[0].failed == 3);
  CHECK(s.episodes == 6);
  dataset::DatasetReader r(c.out);
  const auto m = r.masks();
  CHECK(m.at("train").size() == 4);
  CHECK(m.at("val").size() == 2);
  CHECK(m.at("task_push_red") == std::vector<std::string>{"demo_0", "demo_2", "demo_4"});
  CHECK(m.at("task_open_drawer") == std::vector<std::string>{"demo_1", "demo_3", "demo_5"});
  CHECK(rollout::SummaryText(s).find("all ") != std::string::npos);
}

TEST_CASE("Collect: corrective play stores the operator's targets as labels beside the perturbed actions it executed") {
  test::TempDir d;
  rollout::CollectConfig c;
  c.kind = "play";
  c.minutes = 0.1;  // 180 steps
  c.slot_minutes = 0.05;
  c.seed = 5;
  c.threads = 2;
  c.out = (d.path / "plain.h5").string();
  rollout::Collect(c);
  c.oper.exec_noise_m = 0.01;
  c.oper.exec_noise_rad = 0.05;
  c.out = (d.path / "dart.h5").string();
  rollout::Collect(c);
  c.threads = 1;
  c.out = (d.path / "dart1.h5").string();
  rollout::Collect(c);
  const dataset::Dataset plain = dataset::ReadDataset((d.path / "plain.h5").string());
  const dataset::Dataset dart = dataset::ReadDataset((d.path / "dart.h5").string());
  const dataset::Dataset dart1 = dataset::ReadDataset((d.path / "dart1.h5").string());
  REQUIRE(plain.episodes.size() == dart.episodes.size());
  REQUIRE(dart1.episodes.size() == dart.episodes.size());
  const auto j = nlohmann::json::parse(dart.info.config_json);
  CHECK(j.at("operator").at("exec_noise_m") == 0.01);
  CHECK(j.at("operator").at("exec_noise_steps") == 10.0);
  CHECK(j.at("operator").at("rare_boost") == 1.0);
  physics::World w(test::ShippedModel());
  robot::Controller ctrl(test::ShippedModel());
  double max_pos = 0, sum_pos = 0;
  int64_t n = 0;
  for (size_t i = 0; i < dart.episodes.size(); ++i) {
    const dataset::Episode& p = plain.episodes[i];
    const dataset::Episode& e = dart.episodes[i];
    CHECK(p.labels.empty());  // off: no labels (the learner trains on the actions)
    REQUIRE(e.labels.size() == e.actions.size());
    // The same bytes for every thread count.
    CHECK(e.actions == dart1.episodes[i].actions);
    CHECK(e.labels == dart1.episodes[i].labels);
    for (int64_t t = 0; t < e.num_samples; ++t) {
      const double* a = &e.actions[t * 8];
      const double* l = &e.labels[t * 8];
      const double dp = std::sqrt((a[0] - l[0]) * (a[0] - l[0]) + (a[1] - l[1]) * (a[1] - l[1]) + (a[2] - l[2]) * (a[2] - l[2]));
      max_pos = std::max(max_pos, dp);
      sum_pos += dp;
      ++n;
      CHECK(a[6] == l[6]);  // the fingers are never perturbed
      CHECK(a[7] == l[7]);
    }
    // What was executed replays exactly: the stored actions are the perturbed ones.
    rollout::ReplayOptions opt;
    opt.verify = true;
    const rollout::ReplayResult rr = rollout::ReplayEpisode(ctrl, &w, e, e.name, opt);
    INFO(rr.first_mismatch);
    CHECK(rr.mismatches == 0);
  }
  // Stationary std 1 cm per axis: the mean 3-d offset is about 1.6 cm once the noise has built up
  // (it starts at 0 in every segment); bounded well below the clamp of the action bounds.
  CHECK(sum_pos / n > 0.005);
  CHECK(sum_pos / n < 0.03);
  CHECK(max_pos < 0.1);
  // Out-of-range values name their key.
  c.oper.exec_noise_m = -1;
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("operator.exec_noise_m:"));
  c.oper.exec_noise_m = 0.01;
  c.oper.exec_noise_steps = 0.5;
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("operator.exec_noise_steps:"));
  c.oper.exec_noise_steps = 10;
  c.oper.rare_boost = -1;
  CHECK_THROWS_WITH(rollout::Collect(c), Catch::StartsWith("operator.rare_boost:"));
}
