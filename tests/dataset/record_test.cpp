// apps/record: EpisodeRecorder, exact replay in process, and pg-sim --replay --verify as a process.
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <regex>

#include "rollout/record.h"
#include "dataset/dataset.h"
#include "core/error.h"
#include "core/hash.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

struct Recorded {
  dataset::Episode episode;
  uint64_t final_hash = 0;
  physics::State initial;
};

// `steps` control steps of the tour script from a start perturbed by `perturb` m (seeded).
Recorded RecordTour(const robot::Controller& c, int64_t steps, double perturb, uint64_t seed, int64_t keyframe_every = 150) {
  Rng rng(seed);
  physics::World world(c.model_ptr());
  Recorded r;
  r.initial = c.InitialState(perturb, rng);
  world.SetState(r.initial);
  std::vector<robot::Action> actions =
      robot::Interpolate(c.HoldAction(r.initial), robot::Script("tour"), c.model().control_hz);
  REQUIRE(static_cast<int64_t>(actions.size()) >= steps);
  actions.resize(steps);
  rollout::EpisodeRecorder rec(c, keyframe_every);
  rec.Begin(world);
  for (const auto& a : actions) rec.Step(&world, a);
  CHECK(rec.steps() == steps);
  r.episode = rec.Finish("demo_0", "", seed, true);
  r.final_hash = physics::Hash(world.GetState());
  return r;
}

std::string Sim(const std::string& args) { return std::string(PG_SIM_EXE) + " " + args; }


}  // namespace

TEST_CASE("EpisodeRecorder records observations, actions, lamps and keyframes", "[dataset][record]") {
  const robot::Controller c(test::ShippedModel());
  const Recorded r = RecordTour(c, 200, 0.0, 1);
  const dataset::Episode& e = r.episode;
  REQUIRE(e.num_samples == 200);
  CHECK(e.actions.size() == 200 * 8);
  CHECK(e.obs_state.size() == 200 * 19);
  CHECK(e.next_obs_state.size() == 200 * 19);
  CHECK(e.lights.size() == 200 * 3);
  CHECK(e.keyframe_steps == std::vector<int64_t>{0, 150, 200});  // 0, every 150, and the end
  REQUIRE(e.keyframe_states.size() == 3);
  CHECK(e.keyframe_states[0] == physics::Serialize(r.initial));
  CHECK(physics::Hash(physics::Deserialize(e.keyframe_states[2], c.model(), "final")) == r.final_hash);
  CHECK(e.dones.back() == 1);
  CHECK(std::count(e.dones.begin(), e.dones.end(), 1) == 1);
  CHECK(e.rewards.back() == 1.0);
  CHECK(e.seed == 1);
  // The observation after step t is the one before step t + 1; the first is Observe(initial).
  const robot::Observation o0 = c.Observe(r.initial);
  CHECK(std::memcmp(o0.data(), e.obs_state.data(), sizeof o0) == 0);
  for (int64_t t = 0; t + 1 < e.num_samples; ++t)
    REQUIRE(std::memcmp(&e.next_obs_state[t * 19], &e.obs_state[(t + 1) * 19], 19 * sizeof(double)) == 0);
  CHECK_NOTHROW(dataset::ValidateEpisode(e, "recorded"));

  // Finish leaves the recorder empty; a new Begin starts afresh; Finish without steps is refused.
  rollout::EpisodeRecorder rec(c, 10);
  physics::World world(c.model_ptr());
  rec.Begin(world);
  CHECK_THROWS_AS(rec.Finish("demo_1", "", 0, false), Error);
  CHECK_THROWS_AS(rollout::EpisodeRecorder(c, 0), Error);
}

TEST_CASE("the recorder stores the commanded action, not the clipped one", "[dataset][record]") {
  const robot::Controller c(test::ShippedModel());
  physics::World world(c.model_ptr());
  rollout::EpisodeRecorder rec(c);
  rec.Begin(world);
  robot::Action a = c.HoldAction(world.GetState());
  a[2] = 5.0;  // far above the workspace: clipped by the controller
  rec.Step(&world, a);
  CHECK(world.GetState().actions_clipped == 1);
  const dataset::Episode e = rec.Finish("demo_0", "", 0, false);
  CHECK(e.actions[2] == 5.0);
  CHECK(e.rewards.back() == 0.0);
  // A non-finite action is refused before anything is recorded.
  rec.Begin(world);
  a[0] = std::nan("");
  CHECK_THROWS_AS(rec.Step(&world, a), Error);
  CHECK(rec.steps() == 0);
}

TEST_CASE("ReplayEpisode reproduces a recorded episode bit for bit", "[dataset][record][determinism]") {
  const robot::Controller c(test::ShippedModel());
  const Recorded r = RecordTour(c, 200, 0.03, 4, 60);
  physics::World world(c.model_ptr());
  rollout::ReplayOptions opt;
  opt.verify = true;
  const rollout::ReplayResult res = rollout::ReplayEpisode(c, &world, r.episode, "demo_0", opt);
  INFO(res.first_mismatch);
  CHECK(res.mismatches == 0);
  CHECK(res.steps == 200);
  CHECK(res.checked_keyframes == 5);  // 0, 60, 120, 180, 200
  CHECK(res.checked_values == 200 * (19 + 3 + 19));
  CHECK(res.final_hash == r.final_hash);
  // A changed value is found and located.
  dataset::Episode bad = r.episode;
  bad.next_obs_state[42 * 19 + 10] += 1e-12;
  physics::World w2(c.model_ptr());
  const rollout::ReplayResult res2 = rollout::ReplayEpisode(c, &w2, bad, "demo_0", opt);
  CHECK(res2.mismatches == 1);
  CHECK(res2.first_mismatch.find("demo_0/next_obs/state: step 42 column 10 (block_z)") == 0);
}

TEST_CASE("pg-sim --replay --verify passes on a recorded dataset and fails on an altered one",
          "[dataset][record][pg-sim]") {
  const robot::Controller c(test::ShippedModel());
  const Recorded r = RecordTour(c, 200, 0.02, 9);
  test::TempDir dir;
  const std::string path = (dir.path / "rec.h5").string();
  const dataset::DatasetInfo info = rollout::MakeDatasetInfo(c.model(), "play", 9, "{}");
  dataset::WriteDataset(path, info, {r.episode}, {{"train", {"demo_0"}}});

  {
    const test::ProcessResult p = test::Run(Sim("--replay " + path + " --episode demo_0 --verify"));
    INFO(p.out << p.err);
    CHECK(p.exit_code == 0);
    CHECK(p.out.find("verify: bit-identical (200 steps") != std::string::npos);
    CHECK(test::LastLine(p.out) == "state-hash: " + HexDigest(r.final_hash));
  }
  {  // Without --verify: the same hash; --steps shortens the replay.
    const test::ProcessResult p = test::Run(Sim("--replay " + path + " --episode demo_0"));
    CHECK(p.exit_code == 0);
    CHECK(test::LastLine(p.out) == "state-hash: " + HexDigest(r.final_hash));
    const test::ProcessResult q = test::Run(Sim("--replay " + path + " --episode demo_0 --steps 150 --verify"));
    CHECK(q.exit_code == 0);
    const physics::State at150 = physics::Deserialize(r.episode.keyframe_states[1], c.model(), "k1");
    CHECK(test::LastLine(q.out) == "state-hash: " + HexDigest(physics::Hash(at150)));
  }

  auto altered = [&](const std::string& name, const std::function<void(dataset::Episode*)>& change) {
    dataset::Episode e = r.episode;
    change(&e);
    const std::string p = (dir.path / name).string();
    dataset::WriteDataset(p, info, {e}, {});
    return test::Run(Sim("--replay " + p + " --episode demo_0 --verify"));
  };
  {
    const test::ProcessResult p = altered("obs.h5", [](dataset::Episode* e) { e->obs_state[17 * 19 + 9] += 1e-9; });
    INFO(p.out << p.err);
    CHECK(p.exit_code == 1);
    CHECK(p.out.find("verify: MISMATCH at ") != std::string::npos);
    CHECK(p.out.find("/data/demo_0/obs/state: step 17 column 9 (block_y)") != std::string::npos);
    CHECK(std::regex_match(test::LastLine(p.out), std::regex("state-hash: [0-9a-f]{16}")));
  }
  {
    const test::ProcessResult p = altered("lights.h5", [](dataset::Episode* e) { e->lights[199 * 3 + 1] ^= 1; });
    CHECK(p.exit_code == 1);
    CHECK(p.out.find("obs/lights: step 199 column 1") != std::string::npos);
  }
  {
    // A keyframe state that still deserializes but differs (the last 8 bytes: part of the rng).
    const test::ProcessResult p = altered("key.h5", [](dataset::Episode* e) { e->keyframe_states[1].back() ^= 0x40; });
    INFO(p.out << p.err);
    CHECK(p.exit_code == 1);
    CHECK(p.out.find("states: keyframe 1 (step 150) differs") != std::string::npos);
  }
}

TEST_CASE("pg-sim --replay: missing episode and bad files are one-line errors", "[dataset][record][pg-sim][bad-input]") {
  const robot::Controller c(test::ShippedModel());
  const Recorded r = RecordTour(c, 20, 0.0, 2);
  test::TempDir dir;
  const std::string path = (dir.path / "rec.h5").string();
  dataset::WriteDataset(path, rollout::MakeDatasetInfo(c.model(), "play", 2, "{}"), {r.episode}, {});
  auto one_line = [](const test::ProcessResult& p) { return std::count(p.err.begin(), p.err.end(), '\n') == 1; };
  {
    const test::ProcessResult p = test::Run(Sim("--replay " + path + " --episode demo_7 --verify"));
    INFO(p.err);
    CHECK(p.exit_code == 2);
    CHECK(one_line(p));
    CHECK(p.err.find(path + ": /data/demo_7: no such episode") != std::string::npos);
  }
  {
    const std::string text = (dir.path / "x.h5").string();
    std::ofstream(text) << "hello\n";
    const test::ProcessResult p = test::Run(Sim("--replay " + text + " --episode demo_0"));
    INFO(p.err);
    CHECK(p.exit_code == 2);
    CHECK(one_line(p));
    CHECK(p.err.find("not a readable HDF5 file") != std::string::npos);
  }
  {  // --episode without --replay, --replay with --script: usage errors.
    CHECK(test::Run(Sim("--episode demo_0")).exit_code != 0);
    CHECK(test::Run(Sim("--replay " + path + " --episode demo_0 --script tour")).exit_code != 0);
  }
}
