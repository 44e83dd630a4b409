// rollout/: the deterministic pool, Env, RunEpisode(s), the collector's expert protocol,
// recording + exact replay, and the end-effector perturbation.
#include <catch2/catch.hpp>

#include <atomic>
#include <map>
#include <set>
#include <stdexcept>

#include "core/error.h"
#include "physics/world.h"
#include "rollout/agents.h"
#include "rollout/episode.h"
#include "rollout/parallel.h"
#include "rollout/perturb.h"
#include "rollout/record.h"
#include "rollout/seeds.h"
#include "tasks/thresholds.h"
#include "test_util.h"

using namespace pg;
using rollout::EpisodeSpec;

namespace {

const robot::Controller& Ctrl() {
  static robot::Controller c(test::ShippedModel());
  return c;
}

const tasks::Experts& Ex() {
  static tasks::Experts e(Ctrl());
  return e;
}

rollout::FunctionFactory ExpertFactory() {
  return rollout::FunctionFactory([] { return std::make_unique<rollout::ExpertPolicy>(Ex()); });
}

}  // namespace

TEST_CASE("OrderedParallel: input order for every thread count, bounded window, first error in order", "[rollout][parallel]") {
  for (int threads : {1, 2, 4}) {
    std::vector<int64_t> seen;
    std::atomic<int64_t> in_flight_max{0};
    std::atomic<int64_t> consumed{0};
    std::atomic<int64_t> started{0};
    rollout::OrderedParallel(
        200, threads, 3, [] { return 0; },
        [&](int&, int64_t i, const std::atomic<bool>&) {
          // Claimed items never run more than `window` ahead of the consumer.
          const int64_t ahead = started++ - consumed;
          int64_t m = in_flight_max.load();
          while (ahead > m && !in_flight_max.compare_exchange_weak(m, ahead)) {}
          volatile double x = 0;
          for (int k = 0; k < (i % 7) * 2000; ++k) x = x + k;
          return i * i;
        },
        [&](int64_t i, int64_t&& v) {
          CHECK(v == i * i);
          seen.push_back(i);
          ++consumed;
        });
    REQUIRE(seen.size() == 200);
    for (int64_t i = 0; i < 200; ++i) CHECK(seen[i] == i);
    CHECK(in_flight_max.load() <= 3 + threads);
  }
  // Items 7 and 3 fail; whatever the timing, the error of item 3 (first in input order) is rethrown
  // and nothing at or after it is consumed.
  for (int threads : {1, 3}) {
    std::vector<int64_t> seen;
    try {
      rollout::OrderedParallel(
          50, threads, 50, [] { return 0; },
          [](int&, int64_t i, const std::atomic<bool>&) -> int64_t {
            if (i == 7 || i == 3) throw Error("item " + std::to_string(i));
            return i;
          },
          [&](int64_t i, int64_t&&) { seen.push_back(i); });
      FAIL("no exception");
    } catch (const Error& e) {
      CHECK(std::string(e.what()) == "item 3");
    }
    CHECK(seen == std::vector<int64_t>({0, 1, 2}));
  }
}

TEST_CASE("Env: reset from a State and from its bytes agree, and Step is Controller::Step", "[rollout][env]") {
  rollout::Env env(test::ShippedModel());
  physics::World w(test::ShippedModel());
  Rng rng(4);
  const physics::State s = Ctrl().InitialState(0.05, rng);
  const auto o1 = env.Reset(s);
  rollout::Env env2(test::ShippedModel());
  const auto o2 = env2.ResetToBytes(physics::Serialize(s), "bytes");
  CHECK(o1.state == o2.state);
  CHECK(o1.lights == o2.lights);
  CHECK(env.state_hash() == env2.state_hash());
  w.SetState(s);
  rollout::RandomPolicy p;
  p.Reset({}, 9);
  for (int t = 0; t < 60; ++t) {
    const robot::Action a = p.Act(env.Observe());
    env.Step(a);
    Ctrl().Step(&w, a);
    REQUIRE(env.state_hash() == physics::Hash(w.GetState()));
  }
  CHECK(env.steps() == 60);
  CHECK_THROWS_AS(env2.ResetToBytes({1, 2, 3}, "bad bytes"), Error);
}

TEST_CASE("the collector's expert protocol: experts solve their tasks, demos fail the opposite task", "[rollout][experts]") {
  // Exactly what pg-collect expert runs (rollout::MakeExpertSpec + RunEpisode, success at the end).
  rollout::Env env(test::ShippedModel());
  physics::World scratch(test::ShippedModel());
  rollout::ExpertPolicy expert(Ex());
  const std::map<tasks::Task, tasks::Task> opposite = {
      {tasks::Task::kOpenSliding, tasks::Task::kCloseSliding}, {tasks::Task::kCloseSliding, tasks::Task::kOpenSliding},
      {tasks::Task::kOpenDrawer, tasks::Task::kCloseDrawer},   {tasks::Task::kCloseDrawer, tasks::Task::kOpenDrawer},
      {tasks::Task::kRotateLeft, tasks::Task::kRotateRight},   {tasks::Task::kRotateRight, tasks::Task::kRotateLeft},
      {tasks::Task::kSweepLeft, tasks::Task::kSweepRight},     {tasks::Task::kSweepRight, tasks::Task::kSweepLeft},
      {tasks::Task::kPutIntoShelf, tasks::Task::kPullOutOfShelf}, {tasks::Task::kPullOutOfShelf, tasks::Task::kPutIntoShelf}};
  int all_ok = 0, all = 0;
  for (tasks::Task t : tasks::AllTasks()) {
    int ok = 0;
    for (int i = 0; i < 3; ++i) {
      const EpisodeSpec spec = rollout::MakeExpertSpec(Ex(), t, 1, i, &scratch);
      const tasks::Snapshot a = tasks::Snap(Ctrl(), spec.start);
      const rollout::EpisodeResult r = rollout::RunEpisode(&env, &expert, spec);
      const tasks::Snapshot z = env.Snap();
      INFO(tasks::Name(t) << " attempt " << i);
      CHECK(r.steps == spec.horizon + rollout::kExpertSettleSteps);
      ok += r.success_end;
      // The paper's protocol: the demo's final state is the goal.
      if (r.success_end) CHECK(tasks::Success(t, a, z, z));
      auto it = opposite.find(t);
      if (it != opposite.end()) CHECK_FALSE(tasks::Success(it->second, a, z, z));
    }
    INFO(tasks::Name(t));
    CHECK(ok >= 2);
    all_ok += ok;
    all += 3;
  }
  CHECK(all_ok >= all - 2);
}

TEST_CASE("RunEpisodes: identical results for every thread count, and one episode re-run alone gives its hash", "[rollout][determinism]") {
  physics::World scratch(test::ShippedModel());
  std::vector<EpisodeSpec> specs;
  const std::vector<tasks::Task> ts = {tasks::Task::kPushBlue, tasks::Task::kOpenDrawer, tasks::Task::kGraspFlat,
                                       tasks::Task::kSweepRight, tasks::Task::kCloseSliding};
  for (size_t i = 0; i < ts.size(); ++i) specs.push_back(rollout::MakeExpertSpec(Ex(), ts[i], 3, i, &scratch));
  specs[2].perturb_m = 0.1;  // a perturbed one too
  specs[2].perturb_seed = 5;
  const auto factory = ExpertFactory();
  rollout::RunOptions o1, o2;
  o1.threads = 1;
  o2.threads = 3;
  const auto a = rollout::RunEpisodes(test::ShippedModel(), factory, specs, o1);
  const auto b = rollout::RunEpisodes(test::ShippedModel(), factory, specs, o2);
  REQUIRE(a.size() == specs.size());
  REQUIRE(b.size() == specs.size());
  std::set<uint64_t> hashes;
  for (size_t i = 0; i < specs.size(); ++i) {
    INFO(specs[i].name);
    CHECK(a[i].name == specs[i].name);
    CHECK(a[i].final_hash == b[i].final_hash);
    CHECK(a[i].steps == b[i].steps);
    CHECK(a[i].success == b[i].success);
    CHECK(a[i].first_success == b[i].first_success);
    hashes.insert(a[i].final_hash);
  }
  CHECK(hashes.size() == specs.size());
  rollout::Env env(test::ShippedModel());
  rollout::ExpertPolicy p(Ex());
  CHECK(rollout::RunEpisode(&env, &p, specs[2]).final_hash == a[2].final_hash);
  CHECK(a[2].perturb.steps > 0);
}

TEST_CASE("a recorded episode replays bit-exact, images aside", "[rollout][record]") {
  physics::World scratch(test::ShippedModel());
  rollout::Env env(test::ShippedModel());
  rollout::ExpertPolicy p(Ex());
  EpisodeSpec spec = rollout::MakeExpertSpec(Ex(), tasks::Task::kRotateLeft, 8, 0, &scratch);
  spec.record = true;
  spec.keyframe_every = 40;
  const rollout::EpisodeResult r = rollout::RunEpisode(&env, &p, spec);
  REQUIRE(r.episode.num_samples == r.steps);
  CHECK(r.episode.rewards.back() == (r.success_end ? 1.0 : 0.0));
  physics::World w(test::ShippedModel());
  rollout::ReplayOptions opt;
  opt.verify = true;
  const rollout::ReplayResult rr = rollout::ReplayEpisode(Ctrl(), &w, r.episode, "recorded", opt);
  INFO(rr.first_mismatch);
  CHECK(rr.mismatches == 0);
  CHECK(rr.checked_keyframes == static_cast<int64_t>(r.episode.keyframe_steps.size()));
  CHECK(rr.final_hash == r.final_hash);
}

TEST_CASE("perturbation: exact commanded distance from demo starts, never into the desk, the same for every policy", "[rollout][perturb]") {
  // Admissibility on constructed paths.
  const Eigen::Vector3d above(0.0, -0.1, 0.85);
  CHECK(rollout::PerturbPathAdmissible(above, above + Eigen::Vector3d(0.2, 0, 0)));
  CHECK_FALSE(rollout::PerturbPathAdmissible(above, above + Eigen::Vector3d(0, 0, -0.3)));  // into the desk top
  CHECK_FALSE(rollout::PerturbPathAdmissible(above, above + Eigen::Vector3d(0, 0.3, 0)));   // into the cabinet
  CHECK_FALSE(rollout::PerturbPathAdmissible(above, above + Eigen::Vector3d(0, 0, 0.4)));   // above the bounds

  physics::World scratch(test::ShippedModel());
  rollout::Env env(test::ShippedModel());
  int redraws = 0, n = 0;
  for (tasks::Task t : {tasks::Task::kGraspFlat, tasks::Task::kOpenSliding, tasks::Task::kPushRed, tasks::Task::kCloseDrawer}) {
    const EpisodeSpec spec = rollout::MakeExpertSpec(Ex(), t, 2, 0, &scratch);
    for (double d : {0.05, 0.2, 0.4})
      for (uint64_t seed = 0; seed < 3; ++seed) {
        env.Reset(spec.start);
        Rng rng(seed);
        const rollout::PerturbResult r = rollout::PerturbEndEffector(&env, d, rng);
        INFO(tasks::Name(t) << " d=" << d << " seed=" << seed << " achieved=" << r.achieved_m);
        CHECK(r.commanded_m == d);
        CHECK(std::abs(r.direction.norm() - 1) < 1e-12);
        CHECK(std::abs(r.achieved_m - d) < 0.03);
        const robot::Observation o = env.controller().Observe(env.state());
        CHECK(o[2] > tasks::kDeskTopZ + 0.03);  // the tool centre is not in the desk
        redraws += r.redraws;
        ++n;
        // Same seed, same perturbation (it does not depend on the policy, which acts afterwards).
        env.Reset(spec.start);
        Rng again(seed);
        const rollout::PerturbResult r2 = rollout::PerturbEndEffector(&env, d, again);
        CHECK(r2.direction == r.direction);
        CHECK(r2.achieved_m == r.achieved_m);
      }
  }
  CHECK(n == 36);
  CHECK(redraws > 0);  // at 0.4 m some directions hit the desk and were redrawn
  env.Reset(physics::InitialState(env.model()));
  Rng rng(1);
  CHECK_THROWS_AS(rollout::PerturbEndEffector(&env, -0.1, rng), Error);
  CHECK_THROWS_AS(rollout::PerturbEndEffector(&env, std::nan(""), rng), Error);
}

namespace {
// Executes the start's hold action and says it meant one 1 cm further along x.
class LabelledPolicy : public rollout::Policy {
 public:
  explicit LabelledPolicy(const robot::Action& a) : a_(a) {}
  void Reset(const rollout::Goal&, uint64_t) override {}
  robot::Action Act(const rollout::Observation&) override { return a_; }
  std::string name() const override { return "labelled"; }
  bool Label(robot::Action* out) const override {
    *out = a_;
    (*out)[0] += 0.01;
    return true;
  }

 private:
  robot::Action a_;
};
}  // namespace

TEST_CASE("the recorder stores a policy's labels for its own steps and the executed hold for settle steps", "[rollout][record]") {
  rollout::Env env(test::ShippedModel());
  Rng rng(2);
  EpisodeSpec spec;
  spec.start = Ctrl().InitialState(0.02, rng);
  spec.horizon = 8;
  spec.settle_steps = 3;
  spec.record = true;
  const robot::Action hold = Ctrl().HoldAction(spec.start);
  LabelledPolicy p(hold);
  const rollout::EpisodeResult r = rollout::RunEpisode(&env, &p, spec);
  REQUIRE(r.episode.num_samples == 11);
  REQUIRE(r.episode.labels.size() == r.episode.actions.size());
  for (int64_t t = 0; t < 11; ++t) {
    const double* a = &r.episode.actions[t * 8];
    const double* l = &r.episode.labels[t * 8];
    CHECK(l[0] == a[0] + (t < 8 ? 0.01 : 0.0));  // settle steps: the hold as executed
    for (int k = 1; k < 8; ++k) CHECK(l[k] == a[k]);
  }
  // Without labels (the default), none are stored.
  rollout::RandomPolicy q;
  spec.settle_steps = 0;
  CHECK(rollout::RunEpisode(&env, &q, spec).episode.labels.empty());
}
