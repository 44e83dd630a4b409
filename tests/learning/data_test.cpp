// Windows, configs, task names and dataset checks of the learner (no torch needed).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "learning/config.h"
#include "learning/data.h"
#include "robot/spaces.h"
#include "tasks/tasks.h"
#include "test_util.h"
#include "tiny_data.h"

using namespace pg;
using namespace pg::learning;

TEST_CASE("Windows never cross an episode boundary and cover every start") {
  const std::vector<int64_t> lengths = {40, 7, 100, 33, 64};
  const WindowSampler ws(lengths, 8, 48);
  Rng rng(3);
  std::set<std::pair<int, int64_t>> starts_at_32;
  std::set<int> kappas;
  for (int i = 0; i < 20000; ++i) {
    const int kappa = ws.DrawKappa(rng);
    REQUIRE(kappa >= 8);
    REQUIRE(kappa <= 48);
    kappas.insert(kappa);
    const Window w = ws.Draw(rng, kappa);
    REQUIRE(w.length == kappa);
    REQUIRE(w.start >= 0);
    REQUIRE(w.start + w.length <= lengths[w.episode]);  // inside its episode
    REQUIRE(lengths[w.episode] >= kappa);
  }
  for (int i = 0; i < 3000; ++i) {
    const Window w = ws.Draw(rng, 32);
    REQUIRE(w.start + 32 <= lengths[w.episode]);
    starts_at_32.insert({w.episode, w.start});
  }
  CHECK(kappas.size() == 41);  // every kappa in [8, 48]
  // kappa = 32 fits episodes 0 (9 starts), 2 (69), 3 (2), 4 (33): 113 starts, all seen.
  CHECK(starts_at_32.size() == 113);
  // Seeded: the same seed, the same windows.
  Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const int ka = ws.DrawKappa(a), kb = ws.DrawKappa(b);
    REQUIRE(ka == kb);
    const Window wa = ws.Draw(a, ka), wb = ws.Draw(b, kb);
    REQUIRE((wa.episode == wb.episode && wa.start == wb.start));
  }
  // kappa is capped by the longest episode.
  const WindowSampler small({5, 9}, 20, 30);
  CHECK(small.DrawKappa(rng) == 9);
  CHECK(small.Draw(rng, 9).episode == 1);
}

TEST_CASE("Task names follow tasks::Task") {
  REQUIRE(TaskNames().size() == static_cast<size_t>(tasks::kNumTasks));
  for (int i = 0; i < tasks::kNumTasks; ++i) CHECK(TaskNames()[i] == tasks::Name(static_cast<tasks::Task>(i)));
  CHECK(TaskIndex("push_red") == static_cast<int>(tasks::Task::kPushRed));
  CHECK(TaskIndex("nope") == -1);
}

TEST_CASE("Configs: round trip, unknown keys, ranges and types fail in one line naming file and key") {
  for (Method m : {Method::kLmp, Method::kGcbc, Method::kBc, Method::kMtbc}) {
    const AnyConfig d = DefaultConfig(m);
    const AnyConfig r = ParseConfig(m, ConfigJson(d), "x.json");
    CHECK(ConfigJson(r) == ConfigJson(d));
    ValidateConfig(PaperConfig(m), "paper");
  }
  const AnyConfig c = ParseConfig(Method::kLmp, R"({"beta": 0.05, "kappa_low": 20})", "c.json");
  CHECK(c.lmp.beta == 0.05);
  CHECK(c.lmp.kappa_low == 20);
  CHECK(c.lmp.kappa_high == 96);  // keys left out keep the method's default (lmp: [16, 96])
  CHECK(DefaultConfig(Method::kBc).bc.kappa_high == 2);  // bc: a window is one step and the next
  // The play methods share windows, width, bfloat16 and noise since the seventeenth session (docs/learning.md).
  for (Method m : {Method::kLmp, Method::kGcbc}) {
    CHECK(DefaultConfig(m).common().kappa_low == 16);
    CHECK(DefaultConfig(m).common().kappa_high == 96);
    CHECK(DefaultConfig(m).common().policy_hidden == 1024);
    CHECK(DefaultConfig(m).common().bf16 == 2);
    CHECK(DefaultConfig(m).common().object_noise == 0.0);
    CHECK(PaperConfig(m).common().kappa_low == 64);
  }
  // bc and mtbc keep 256 units.
  CHECK(DefaultConfig(Method::kBc).bc.policy_hidden == 256);
  CHECK(DefaultConfig(Method::kMtbc).mtbc.policy_hidden == 256);
  // bfloat16 products: the play methods and BC (docs/learning.md, "bfloat16 products", "Twice the play").
  CHECK(DefaultConfig(Method::kBc).bc.bf16 == 2);
  CHECK(DefaultConfig(Method::kMtbc).mtbc.bf16 == 0);
  // Every method floors the normaliser's standard deviations at 0.05 (docs/learning.md, "The
  // normaliser's floor"): 0.01 let near-constant columns of one task's demos blow up in closed loop.
  for (Method m : {Method::kLmp, Method::kGcbc, Method::kBc, Method::kMtbc}) CHECK(DefaultConfig(m).common().std_floor == 0.05);
  // The play methods' input noise is on the arm only ("The scene's input noise"); BC and Multitask BC noise the scene too.
  for (Method m : {Method::kBc, Method::kMtbc}) CHECK(DefaultConfig(m).common().object_noise == 1.0);
  auto err = [](Method m, const std::string& text) {
    try {
      ParseConfig(m, text, "bad.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(err(Method::kLmp, R"({"bogus": 1})") == "bad.json: key 'bogus': unknown key for method lmp");
  CHECK(err(Method::kGcbc, R"({"beta": 0.1})") == "bad.json: key 'beta': unknown key for method gcbc");
  CHECK(err(Method::kLmp, R"({"batch": 0})") == "bad.json: key 'batch': 0 is out of range [1, 4096]");
  CHECK(err(Method::kLmp, R"({"lr": -1})").find("bad.json: key 'lr': ") == 0);
  CHECK(err(Method::kLmp, R"({"beta": 1.0})") == "bad.json: key 'beta': must be < 1");
  CHECK(err(Method::kLmp, R"({"batch": 1.5})") == "bad.json: key 'batch': expected an integer");
  CHECK(err(Method::kLmp, R"({"kappa_low": 40, "kappa_high": 30})").find("bad.json: key 'kappa_high'") == 0);
  CHECK(err(Method::kLmp, R"({"batch": )").find("bad.json: not valid JSON") == 0);
  CHECK(err(Method::kLmp, "[1]") == "bad.json: expected a JSON object of config keys");
  for (const std::string& e : {err(Method::kLmp, R"({"batch": )"), err(Method::kLmp, R"({"x": 1})")})
    CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("Training data: splits, clipping, normalisation and the dataset kind") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string(), expert = (dir.path / "expert.h5").string();
  test::WriteTinyPlay(play, 4, 90);
  test::WriteTinyExpert(expert, 2, 3, 40);
  const TrainData p = LoadTrainData(play, Method::kGcbc, ObsKind::kState);
  CHECK(p.kind == "play");
  CHECK(p.train.size() == 3);
  CHECK(p.val.size() == 1);
  CHECK(p.train[0].state.size() == 90u * kStateDim);
  CHECK(p.train[0].state[19] == 0.0f);  // red lamp off at the start, on later
  CHECK(p.train[0].state[89 * kStateDim + 19] == 1.0f);
  CommonConfig euler;
  euler.rot_features = 0;
  const Normalizer z = ComputeNormalizer(p.train, euler);
  REQUIRE(z.std.size() == static_cast<size_t>(kStateDim));
  CHECK(z.std[20] == 1.0f);  // a constant column (green lamp never lit)
  CHECK(z.std[0] > 0.0f);
  CommonConfig rot;  // default: rotation-matrix features, 28 columns, std floored
  const Normalizer zr = ComputeNormalizer(p.train, rot);
  REQUIRE(zr.std.size() == 28u);
  CHECK(zr.std[26] == 1.0f);  // the green lamp again (column 20 + 6)
  for (float v : zr.std) CHECK(v >= static_cast<float>(rot.std_floor));
  const TrainData e = LoadTrainData(expert, Method::kMtbc, ObsKind::kState);
  CHECK(e.train.size() == 6);
  CHECK(e.val.size() == 2);
  CHECK(e.train[0].task == 0);
  CHECK(LoadTrainData(expert, Method::kBc, ObsKind::kState, 1).train.size() == 3);
  CHECK_THROWS_WITH(LoadTrainData(expert, Method::kLmp, ObsKind::kState),
                    play.substr(0, 0) + expert + ": dataset kind is 'expert' but --method lmp needs a play dataset");
  CHECK_THROWS_WITH(LoadTrainData(play, Method::kBc, ObsKind::kState),
                    play + ": dataset kind is 'play' but --method bc needs an expert dataset");
  CHECK_THROWS_WITH(LoadTrainData(play, Method::kGcbc, ObsKind::kRgb), Catch::Contains("obs/rgb: missing"));
  CHECK_THROWS_WITH(LoadTrainData(expert, Method::kBc, ObsKind::kState, 9), Catch::Contains("no training demos"));
}

TEST_CASE("Features: rotation-matrix columns are the rotation, continuous across gimbal lock and the yaw seam") {
  CommonConfig c;  // rot_features = 1
  REQUIRE(FeatureDim(c) == 28);
  auto feats = [&](double r, double p, double y) {
    float s[kStateDim] = {};
    s[0] = 0.1f, s[1] = -0.2f, s[2] = 0.7f, s[6] = 0.03f, s[7] = 0.03f, s[8] = 0.25f;
    s[3] = static_cast<float>(r), s[4] = static_cast<float>(p), s[5] = static_cast<float>(y);
    s[11] = static_cast<float>(r), s[12] = static_cast<float>(p), s[13] = static_cast<float>(y);
    s[19] = 1.0f;
    std::vector<float> f(28);
    Featurize(s, c, f.data());
    return f;
  };
  // R = Rz(y) Ry(p) Rx(r): column 0 of (0, 0, pi/2) is (0, 1, 0), column 1 is (-1, 0, 0).
  const auto f0 = feats(0, 0, M_PI / 2);
  CHECK(f0[3] == Approx(0).margin(1e-6));
  CHECK(f0[4] == Approx(1));
  CHECK(f0[6] == Approx(-1));
  CHECK(f0[9] == Approx(0.03));   // fingers follow the ee rotation
  CHECK(f0[11] == 0.25f);  // block position (state columns 8-10)
  CHECK(f0[25] == Approx(1));    // red lamp (state 19 -> feature 25)
  // Two Euler triples of one rotation (pitch pi/2: roll and yaw trade off) give the same
  // features, though their angles differ by a radian.
  const auto a = feats(0.3, M_PI / 2, 0.5), b = feats(1.3, M_PI / 2, 1.5);
  for (int k : {3, 4, 5, 6, 7, 8, 14, 15, 16, 17, 18, 19}) CHECK(a[k] == Approx(b[k]).margin(1e-6));
  // Yaw just below +pi and just above -pi are neighbours.
  const auto u = feats(0, 0, M_PI - 1e-4), v = feats(0, 0, -M_PI + 1e-4);
  for (int k = 3; k < 9; ++k) CHECK(std::abs(u[k] - v[k]) < 1e-3);
  CommonConfig e;
  e.rot_features = 0;
  REQUIRE(FeatureDim(e) == kStateDim);
}

TEST_CASE("Motion features (vel_frames): displacement per step in fixed units, yaw wrapped across the seam") {
  CommonConfig c;
  CHECK(VelDim(c) == 0);  // off by default
  c.vel_frames = 2;
  CHECK(VelDim(c) == kVelDim);
  float now[kStateDim] = {}, past[kStateDim] = {};
  now[0] = 0.12f, past[0] = 0.10f;    // 2 cm in x over 2 steps: 1 (cm per step)
  now[2] = 0.70f, past[2] = 0.71f;    // 1 cm down: -0.5
  now[5] = 3.1f, past[5] = -3.1f;     // yaw across +-pi: -0.083 rad, not +6.2
  now[6] = 0.034f, past[6] = 0.04f;   // fingers closing 6 mm: -1
  float v[kVelDim];
  VelFeatures(now, past, 2, v);
  CHECK(v[0] == Approx(1.0).epsilon(1e-5));
  CHECK(v[1] == Approx(0.0).margin(1e-7));
  CHECK(v[2] == Approx(-0.5).epsilon(1e-4));
  CHECK(v[3] == Approx((6.2 - 2 * M_PI) / 0.1).epsilon(1e-3));
  CHECK(v[4] == Approx(-1.0).epsilon(1e-4));
  // goal_delta reads the features without the motion part: the two together are refused.
  AnyConfig a = DefaultConfig(Method::kGcbc);
  a.common().vel_frames = 3;
  a.common().goal_delta = 1;
  CHECK_THROWS_WITH(ValidateConfig(a, "c.json"), "c.json: key 'vel_frames': not with goal_delta 1 (set one of them to 0)");
}

TEST_CASE("Features: rot_features 2 appends the block relative to the gripper in the world and the block's frame, 3 in the world frame only") {
  CommonConfig c;
  c.rot_features = 2;
  REQUIRE(FeatureDim(c) == 34);
  REQUIRE(ProprioDim(c) == 11);
  float s[kStateDim] = {};
  s[0] = 0.1f, s[1] = -0.2f, s[2] = 0.7f;          // gripper
  s[8] = 0.3f, s[9] = -0.1f, s[10] = 0.65f;        // block
  s[13] = static_cast<float>(M_PI / 2);            // block yawed a quarter turn
  std::vector<float> f(34), g(28);
  Featurize(s, c, f.data());
  CommonConfig one;
  Featurize(s, one, g.data());
  for (int k = 0; k < 28; ++k) CHECK(f[k] == g[k]);  // the first 28 are rot_features 1's
  CHECK(f[28] == Approx(0.2).epsilon(1e-5));
  CHECK(f[29] == Approx(0.1).epsilon(1e-5));
  CHECK(f[30] == Approx(-0.05).epsilon(1e-4));
  // In the block's frame (x axis = world y after the quarter turn): (0.1, -0.2, -0.05).
  CHECK(f[31] == Approx(0.1).epsilon(1e-4));
  CHECK(f[32] == Approx(-0.2).epsilon(1e-4));
  CHECK(f[33] == Approx(-0.05).epsilon(1e-4));
  // rot_features 3: the same 28, then the world-frame difference only.
  CommonConfig three;
  three.rot_features = 3;
  REQUIRE(FeatureDim(three) == 31);
  REQUIRE(ProprioDim(three) == 11);
  std::vector<float> w(31);
  Featurize(s, three, w.data());
  for (int k = 0; k < 31; ++k) CHECK(w[k] == f[k]);
}

TEST_CASE("Event ends: a start's window ends where the next change of the scene has settled") {
  // One episode: the arm moves, then from step 10 to 19 the drawer opens by 0.3, then nothing.
  EpisodeData e;
  e.n = 60;
  e.state.assign(static_cast<size_t>(e.n) * kStateDim, 0.0f);
  e.actions.assign(static_cast<size_t>(e.n) * kActionDim, 0.0f);
  for (int64_t t = 0; t < e.n; ++t) {
    float* s = &e.state[t * kStateDim];
    s[0] = 0.01f * static_cast<float>(t);
    s[15] = t < 10 ? 0.0f : t < 20 ? 0.03f * static_cast<float>(t - 9) : 0.3f;
  }
  const EventEnds ev = ComputeEventEnds({e}, 5, 100);
  REQUIRE(ev.steps == 60);
  REQUIRE(ev.end.size() == 1);
  // From step 0 the drawer has moved by more than 0.1 (SceneChanges' threshold) at step 13
  // (0.12); from step 16 (0.21) it moves less than 0.1 over the next 5 steps (to 0.3): the end
  // is 16 — "holds still" is measured with SceneChanges' thresholds.
  CHECK(ev.end[0][0] == 16);
  CHECK(ev.end[0][5] == 16);
  CHECK(ev.end[0][14] == 18);  // from 0.15: changed at step 18 (0.27), which then holds (to 0.3)
  // Once the drawer is open there is no further change: no end.
  CHECK(ev.end[0][25] == -1);
  CHECK(ev.end[0][59] == -1);
}

TEST_CASE("Object swaps: only objects that hold still over the window and its margin get a donor's values") {
  // Episode 0 (40 steps): the arm moves along x far from the block; the drawer opens from step 20
  // to 29; the door, the block and the buttons hold still. Episode 1 (donors, 10 steps): every
  // object at other, recognisable values.
  EpisodeData e0, e1;
  e0.n = 40;
  e1.n = 10;
  e0.state.assign(static_cast<size_t>(e0.n) * kStateDim, 0.0f);
  e1.state.assign(static_cast<size_t>(e1.n) * kStateDim, 0.0f);
  for (int64_t t = 0; t < e0.n; ++t) {
    float* s = &e0.state[t * kStateDim];
    s[0] = 0.01f * static_cast<float>(t);
    s[2] = 0.8f;
    s[8] = -0.3f, s[10] = 0.6f;  // the block, 0.33 m or more from the gripper
    s[14] = 0.5f;
    s[15] = t < 20 ? 0.0f : t < 30 ? 0.1f * static_cast<float>(t - 19) : 1.0f;
  }
  for (int64_t t = 0; t < e1.n; ++t) {
    float* s = &e1.state[t * kStateDim];
    for (int k = 8; k < 11; ++k) s[k] = 0.25f;
    s[13] = 1.5f, s[14] = 0.9f, s[15] = 0.7f;
    s[16] = s[17] = s[18] = 0.0f;
    s[19] = s[20] = s[21] = 1.0f;
  }
  const std::vector<EpisodeData> eps = {e0, e1};
  const ObjectSwapIndex index = BuildObjectSwapIndex(eps);
  REQUIRE(index.steps == 50);
  CommonConfig c;
  c.object_swap = 1.0;
  c.object_swap_margin = 5;
  auto keys = [](const StateOverrides& o) {
    std::set<int> k;
    for (const auto& [i, v] : o) k.insert(i);
    return k;
  };
  Rng rng(3);
  // Steps 0-9 (+5): the drawer still holds; the donor is drawn over both episodes.
  const StateOverrides early = DrawObjectSwap(eps, index, Window{0, 0, 10}, c, rng);
  CHECK(keys(early) == std::set<int>{8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21});
  // Steps 10-14: still, but the margin reaches the drawer's opening at step 20: no drawer swap.
  c.object_swap_margin = 6;
  CHECK(keys(DrawObjectSwap(eps, index, Window{0, 10, 5}, c, rng)).count(15) == 0);
  c.object_swap_margin = 5;
  CHECK(keys(DrawObjectSwap(eps, index, Window{0, 10, 5}, c, rng)).count(15) == 1);
  // A window over the opening keeps the drawer and swaps the rest.
  const StateOverrides over = DrawObjectSwap(eps, index, Window{0, 15, 10}, c, rng);
  CHECK(keys(over).count(15) == 0);
  CHECK(keys(over).count(14) == 1);
  // The block within object_swap_near of the gripper is never swapped.
  c.object_swap_near = 0.5;
  CHECK(keys(DrawObjectSwap(eps, index, Window{0, 0, 10}, c, rng)).count(8) == 0);
  c.object_swap_near = 0.08;
  // Donor values are some step's values of that object (here every step of either episode).
  for (int i = 0; i < 20; ++i)
    for (const auto& [k, v] : DrawObjectSwap(eps, index, Window{0, 0, 10}, c, rng)) {
      bool seen = false;
      for (const auto& e : eps)
        for (int64_t t = 0; t < e.n; ++t) seen = seen || e.state[t * kStateDim + k] == v;
      REQUIRE(seen);
    }
  // Probability 0: nothing swapped.
  c.object_swap = 0.0;
  CHECK(DrawObjectSwap(eps, index, Window{0, 0, 10}, c, rng).empty());
}

TEST_CASE("Label gain: the pose label's offset from the pose is magnified, the fingers as recorded - 1 changes nothing") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string();
  test::WriteTinyPlay(play, 2, 30);
  const TrainData p = LoadTrainData(play, Method::kGcbc, ObsKind::kState);
  const std::vector<EpisodeData> orig = p.train;
  std::vector<EpisodeData> eps = orig, same = orig;
  RelabelGain(&eps, 4.0);
  RelabelGain(&same, 1.0);
  CHECK(same[0].actions == orig[0].actions);
  const EpisodeData& e = eps[0];
  bool moved = false;
  for (int64_t t = 0; t < e.n; ++t) {
    for (int k = 0; k < 6; ++k) {
      const double s = e.state[t * kStateDim + k];
      const double want = double(orig[0].actions[t * kActionDim + k]) - s, got = double(e.actions[t * kActionDim + k]) - s;
      if (k < 3) CHECK(got == Approx(4.0 * want).margin(1e-5));
      else CHECK(WrapAngle(got) == Approx(WrapAngle(4.0 * WrapAngle(want))).margin(1e-5));
      moved = moved || std::abs(want) > 1e-4;
    }
    for (int k = 6; k < 8; ++k) CHECK(e.actions[t * kActionDim + k] == orig[0].actions[t * kActionDim + k]);
  }
  CHECK(moved);
}

TEST_CASE("Label lead and the action range: pose labels from H steps later, bins over the data's range") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string();
  test::WriteTinyPlay(play, 2, 30);
  TrainData p = LoadTrainData(play, Method::kGcbc, ObsKind::kState);
  std::vector<EpisodeData> eps = p.train;
  const std::vector<EpisodeData> orig = eps;
  RelabelLead(&eps, 4);
  const EpisodeData& e = eps[0];
  for (int64_t t = 0; t < e.n; ++t) {
    const int64_t u = std::min<int64_t>(e.n - 1, t + 4);
    for (int k = 0; k < 6; ++k) REQUIRE(e.actions[t * kActionDim + k] == e.state[u * kStateDim + k]);
    for (int k = 6; k < 8; ++k) REQUIRE(e.actions[t * kActionDim + k] == orig[0].actions[t * kActionDim + k]);
  }
  std::vector<EpisodeData> same = orig;
  RelabelLead(&same, 0);
  CHECK(same[0].actions == orig[0].actions);
  CommonConfig c;
  const ActionRange r = ComputeActionRange(orig, c);
  const auto& b = robot::Bounds();
  for (int k = 0; k < kActionDim; ++k) {
    CHECK(r.lo[k] >= b.lo[k]);
    CHECK(r.hi[k] <= b.hi[k]);
    CHECK(r.hi[k] > r.lo[k]);
    for (const auto& ep : orig)
      for (int64_t t = 0; t < ep.n; ++t) {
        REQUIRE(ep.actions[t * kActionDim + k] >= r.lo[k]);
        REQUIRE(ep.actions[t * kActionDim + k] <= r.hi[k]);
      }
  }
  c.data_range = 0;
  const ActionRange whole = ComputeActionRange(orig, c);
  for (int k = 0; k < kActionDim; ++k) CHECK((whole.lo[k] == b.lo[k] && whole.hi[k] == b.hi[k]));
}

TEST_CASE("Scene change (static_keep): the block, door, drawer and lamps count, the arm does not") {
  float a[kStateDim] = {};
  a[0] = 0.1f, a[1] = -0.2f, a[2] = 0.7f, a[8] = 0.2f, a[9] = -0.1f, a[10] = 0.62f, a[14] = 0.5f, a[15] = 0.3f;
  a[13] = 0.2f;  // block yaw
  auto changed = [&](int k, float by) {
    float b[kStateDim];
    std::copy(a, a + kStateDim, b);
    b[k] += by;
    return SceneChanges(a, b);
  };
  CHECK_FALSE(SceneChanges(a, a));
  CHECK_FALSE(changed(0, 0.2f));   // the arm moved 20 cm
  CHECK_FALSE(changed(6, 0.03f));  // fingers
  CHECK_FALSE(changed(8, 0.015f));
  CHECK(changed(8, 0.025f));       // the block moved 2.5 cm
  CHECK(changed(10, -0.03f));
  CHECK_FALSE(changed(13, 0.1f));  // turned by 0.1 rad
  CHECK(changed(13, 0.5f));
  CHECK_FALSE(changed(14, 0.05f));
  CHECK(changed(14, 0.2f));        // door
  CHECK(changed(15, -0.2f));       // drawer
  CHECK(changed(20, 1.0f));        // a lamp switched
}

TEST_CASE("FlatStep: a flat step index over episodes laid end to end") {
  std::vector<EpisodeData> eps(3);
  eps[0].n = 4;
  eps[1].n = 0;  // an empty episode is skipped
  eps[2].n = 3;
  const std::vector<std::pair<size_t, int64_t>> want = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {2, 0}, {2, 1}, {2, 2}};
  for (uint64_t r = 0; r < want.size(); ++r) {
    const EpisodeStep s = FlatStep(eps, r);
    CHECK(s.episode == want[r].first);
    CHECK(s.t == want[r].second);
  }
  CHECK_THROWS_WITH(FlatStep(eps, 7), Catch::Contains("beyond"));
}

TEST_CASE("Training data: corrective play's labels are the training targets where a file has them") {
  test::TempDir dir;
  const std::string plain = (dir.path / "plain.h5").string(), labelled = (dir.path / "labelled.h5").string();
  std::vector<dataset::Episode> eps;
  for (int i = 0; i < 3; ++i) eps.push_back(test::TinyEpisode("demo_" + std::to_string(i), 60, 11 + i, -1, 0));
  dataset::WriteDataset(plain, test::TinyInfo("play"), eps, {});
  // Labels: the actions moved by a few millimetres (inside the bounds), the fingers as they are.
  for (auto& e : eps) {
    e.labels = e.actions;
    for (int64_t t = 0; t < e.num_samples; ++t) e.labels[t * kActionDim] -= 0.003;
  }
  dataset::WriteDataset(labelled, test::TinyInfo("play"), eps, {});
  const TrainData a = LoadTrainData(plain, Method::kGcbc, ObsKind::kState);
  const TrainData b = LoadTrainData(labelled, Method::kGcbc, ObsKind::kState);
  CHECK(a.labelled == 0);
  CHECK(b.labelled == 3);
  REQUIRE(a.train.size() == b.train.size());
  int moved = 0;
  for (size_t i = 0; i < a.train.size(); ++i) {
    CHECK(a.train[i].state == b.train[i].state);
    for (int64_t t = 0; t < a.train[i].n; ++t) {
      const float x = a.train[i].actions[t * kActionDim], y = b.train[i].actions[t * kActionDim];
      const float lo = static_cast<float>(robot::Bounds().lo[0]), hi = static_cast<float>(robot::Bounds().hi[0]);
      if (x > lo + 0.01f && x < hi - 0.01f) {  // not clipped either way
        CHECK(std::abs((x - y) - 0.003f) < 1e-5f);
        ++moved;
      }
      for (int k = 1; k < kActionDim; ++k) CHECK(a.train[i].actions[t * kActionDim + k] == b.train[i].actions[t * kActionDim + k]);
    }
  }
  CHECK(moved > 0);
}

TEST_CASE("Label gain near the block (gain_near_m): full within the distance, none beyond twice it, linear between") {
  CHECK(GainAt(3.0, 0.0, 5.0) == 3.0);  // off: everywhere
  CHECK(GainAt(3.0, 0.07, 0.0) == 3.0);
  CHECK(GainAt(3.0, 0.07, 0.07) == 3.0);
  CHECK(GainAt(3.0, 0.07, 0.105) == Approx(2.0));
  CHECK(GainAt(3.0, 0.07, 0.14) == Approx(1.0));
  CHECK(GainAt(3.0, 0.07, 0.5) == 1.0);
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string();
  test::WriteTinyPlay(play, 2, 60);
  const TrainData p = LoadTrainData(play, Method::kGcbc, ObsKind::kState);
  std::vector<EpisodeData> orig = p.train;
  // The block placed per step: at the gripper, at 0.15 m (between r and 2 r) or 1 m away.
  const double r = 0.1;
  std::vector<double> dist;
  for (int64_t t = 0; t < orig[0].n; ++t) {
    float* s = orig[0].state.data() + t * kStateDim;
    const double off = t % 3 == 0 ? 0.0 : t % 3 == 1 ? 0.15 : 1.0;
    s[8] = s[0] + static_cast<float>(off), s[9] = s[1], s[10] = s[2];
    dist.push_back(BlockDistance(s));
  }
  std::vector<EpisodeData> eps = orig;
  RelabelGain(&eps, 4.0, r);
  int near = 0, far = 0;
  for (int64_t t = 0; t < eps[0].n; ++t) {
    const double g = GainAt(4.0, r, dist[static_cast<size_t>(t)]);
    if (g == 4.0) ++near;
    if (g == 1.0) ++far;
    for (int k = 0; k < 3; ++k) {
      const double s = eps[0].state[t * kStateDim + k];
      const double want = double(orig[0].actions[t * kActionDim + k]) - s;
      CHECK(double(eps[0].actions[t * kActionDim + k]) - s == Approx(g * want).margin(1e-5));
      if (g == 1.0) CHECK(eps[0].actions[t * kActionDim + k] == orig[0].actions[t * kActionDim + k]);
    }
  }
  CHECK(near > 0);
  CHECK(far > 0);
  CHECK(near + far < eps[0].n);  // and some in between
}
