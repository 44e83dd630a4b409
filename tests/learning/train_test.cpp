// Training, saving/loading, inference policies and the Python reading of a model (tiny models and
// datasets: every case takes seconds).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <omp.h>
#include <thread>

#include "core/error.h"
#include "learning/curve.h"
#include "learning/memory.h"
#include "learning/model_io.h"
#include "learning/nets.h"
#include "learning/policies.h"
#include "learning/train.h"
#include "test_util.h"
#include "tiny_data.h"

using namespace pg;
using namespace pg::learning;
namespace fs = std::filesystem;

namespace {

std::string TinyConfig(Method m) { return test::TinyConfigJson(m == Method::kLmp); }

struct Run {
  std::string dir;
  std::vector<CurvePoint> metrics;
};

Run TrainTiny(const fs::path& root, const std::string& name, Method m, const std::string& data, int64_t steps,
              uint64_t seed = 1, ObsKind obs = ObsKind::kState, std::vector<std::string> tasks = {},
              const std::string& extra_keys = "") {
  const std::string cfg = (root / (name + ".json")).string();
  std::string text = TinyConfig(m);
  if (!extra_keys.empty()) text = text.substr(0, text.size() - 1) + ", " + extra_keys + "}";
  test::WriteBytes(cfg, text);
  TrainOptions o;
  o.method = m;
  o.obs = obs;
  o.data = data;
  o.steps = steps;
  o.seed = seed;
  o.threads = 1;
  o.out = (root / name).string();
  o.config_path = cfg;
  o.checkpoint_every = 0;
  o.tasks = tasks;
  o.quiet = true;
  Train(o);
  Run r{o.out, {}};
  const std::string mdir = m == Method::kBc ? o.out + "/" + tasks.at(0) : o.out;
  r.metrics = ReadMetricsCsv(test::ReadBytes(mdir + "/metrics.csv"));
  return r;
}

struct Data {
  test::TempDir dir;
  std::string play, expert;
  Data() {
    play = (dir.path / "play.h5").string();
    expert = (dir.path / "expert.h5").string();
    test::WriteTinyPlay(play, 5, 120);
    test::WriteTinyExpert(expert, 3, 3, 50);
  }
};
Data& Shared() {
  static Data d;
  return d;
}

rollout::Observation TinyObs(int64_t step, double x) {
  rollout::Observation o;
  o.state[0] = x, o.state[1] = -0.1, o.state[2] = 0.6, o.state[6] = o.state[7] = 0.04;
  o.state[10] = 0.75;
  o.step = step;
  return o;
}

// A goal observation (x = 0.2 m) with the given task id (-1 = none).
rollout::Goal TinyGoal(int task = -1) {
  rollout::Goal g;
  g.has_obs = true;
  g.obs = TinyObs(0, 0.2);
  g.task = task;
  return g;
}

}  // namespace

TEST_CASE("Each method overfits a tiny dataset: the action NLL falls at least 2x in 600 steps") {
  Data& d = Shared();
  for (Method m : {Method::kLmp, Method::kGcbc, Method::kBc, Method::kMtbc}) {
    const bool play = UsesPlay(m);
    std::vector<std::string> tasks;
    if (m == Method::kBc) tasks = {TaskNames()[1]};
    const Run r = TrainTiny(d.dir.path, std::string("fit_") + MethodName(m), m, play ? d.play : d.expert, 600, 1,
                            ObsKind::kState, tasks);
    REQUIRE(r.metrics.size() >= 10);
    const double first = r.metrics.front().nll, last = r.metrics.back().nll;
    INFO(MethodName(m) << ": NLL " << first << " -> " << last);
    CHECK(last < first / 2.0);
    CHECK(std::isfinite(r.metrics.back().val));
    if (m == Method::kLmp) CHECK(r.metrics.back().kl > 0.0);
    const std::string mdir = m == Method::kBc ? r.dir + "/" + tasks[0] : r.dir;
    for (const char* f : {"model.pt", "model.json", "metrics.csv", "checkpoint.pt", "curve.png"})
      CHECK(fs::exists(mdir + "/" + f));
    CHECK(fs::exists(r.dir + "/config.json"));
  }
}

TEST_CASE("Same seed -> identical weights, another seed -> different, and save -> load gives identical outputs") {
  Data& d = Shared();
  const Run a = TrainTiny(d.dir.path, "det_a", Method::kLmp, d.play, 30, 5);
  const Run b = TrainTiny(d.dir.path, "det_b", Method::kLmp, d.play, 30, 5);
  const Run c = TrainTiny(d.dir.path, "det_c", Method::kLmp, d.play, 30, 6);
  CHECK(test::ReadBytes(a.dir + "/model.pt") == test::ReadBytes(b.dir + "/model.pt"));
  CHECK(test::ReadBytes(a.dir + "/model.pt") != test::ReadBytes(c.dir + "/model.pt"));

  // A model in memory, saved and loaded: the same tensors and the same outputs, bit for bit.
  NetSpec spec;
  spec.config = ParseConfig(Method::kLmp, TinyConfig(Method::kLmp), "tiny");
  const TrainData td = LoadTrainData(d.play, Method::kLmp, ObsKind::kState);
  spec.norm = ComputeNormalizer(td.train, spec.config.common());
  spec.range = ComputeActionRange(td.train, spec.config.common());
  Net net(spec);
  Rng init(3);
  net->Init(init);
  test::TempDir out;
  SaveNet(out.path.string(), net, -1);
  Net back = LoadNet(out.path.string());
  const WindowSampler ws({120}, 12, 12);
  Rng r(4);
  std::vector<Window> w = {ws.Draw(r, 12), ws.Draw(r, 12)};
  const Batch batch = MakeBatch(td.train, w, {{0, 3}, {5, 1}}, RecogOffsets(spec, 12), false, spec);
  const torch::Tensor eps = torch::randn({2, 4}, torch::TensorOptions().dtype(torch::kFloat32));
  torch::NoGradGuard ng;
  const Losses l1 = net->Loss(batch, eps), l2 = back->Loss(batch, eps);
  CHECK(l1.total.item<float>() == l2.total.item<float>());
  CHECK(l1.kl.item<float>() == l2.kl.item<float>());
}

// Trains a tiny model with the tiny config plus `extra` (JSON members) into DIR/name (seed 2, one
// thread); bc trains the first task only. Returns the model's directory (bc: the task's).
static std::string TrainExtra(Data& d, const std::string& name, Method m, const std::string& extra, int64_t steps) {
  const std::string cfg = (d.dir.path / (name + ".json")).string();
  std::string j = TinyConfig(m);
  j.insert(j.rfind('}'), extra);
  test::WriteBytes(cfg, j);
  TrainOptions o;
  o.method = m;
  o.data = m == Method::kBc || m == Method::kMtbc ? d.expert : d.play;
  o.steps = steps;
  o.seed = 2;
  o.threads = 1;
  o.out = (d.dir.path / name).string();
  o.config_path = cfg;
  o.checkpoint_every = 0;
  o.quiet = true;
  if (m == Method::kBc) o.tasks = {TaskNames()[0]};
  Train(o);
  return m == Method::kBc ? o.out + "/" + TaskNames()[0] : o.out;
}

// The bytes of model.pt of a TrainExtra run of 30 steps on the shared data.
static std::string ModelBytes(const std::string& name, Method m, const std::string& extra) {
  const std::string bytes = test::ReadBytes(TrainExtra(Shared(), name, m, extra, 30) + "/model.pt");
  REQUIRE(bytes.size() > 1000);  // a model was written where it is read
  return bytes;
}

TEST_CASE("ema: training is unchanged, the saved weights are the average") {
  Data& d = Shared();
  const std::string plain = TrainExtra(d, "ema_off", Method::kGcbc, "", 60);
  const std::string avg = TrainExtra(d, "ema_on", Method::kGcbc, ", \"ema\": 0.9", 60);
  // The metrics (losses of the trained weights, validation loss included) are identical ...
  auto losses = [](const std::string& dir) {
    std::vector<double> v;
    for (const auto& p : ReadMetricsCsv(test::ReadBytes(dir + "/metrics.csv"))) {
      v.push_back(p.loss);
      v.push_back(std::isfinite(p.val) ? p.val : -1.0);
    }
    return v;
  };
  CHECK(losses(plain) == losses(avg));
  // ... the saved model is not, and it acts.
  CHECK(test::ReadBytes(plain + "/model.pt") != test::ReadBytes(avg + "/model.pt"));
  CHECK_NOTHROW(LoadNet(avg));
}

TEST_CASE("rest_goal_keep: redraws play windows whose goal finds the arm moving - BC is untouched") {
  const std::string off = ModelBytes("rest_off", Method::kGcbc, "");
  CHECK(off != ModelBytes("rest_on", Method::kGcbc, ", \"rest_goal_keep\": 0.1"));
  CHECK(off == ModelBytes("rest_one", Method::kGcbc, ", \"rest_goal_keep\": 1.0"));
  CHECK(ModelBytes("rest_bc_off", Method::kBc, "") == ModelBytes("rest_bc_on", Method::kBc, ", \"rest_goal_keep\": 0.1"));
}

TEST_CASE("approach_keep: 1 is the default's bytes, below 1 other weights - a band with approach_hi below approach_lo is refused") {
  const std::string off = ModelBytes("approach_off", Method::kGcbc, "");
  CHECK(off == ModelBytes("approach_one", Method::kGcbc, ", \"approach_keep\": 1.0"));
  CHECK(off != ModelBytes("approach_on", Method::kGcbc, ", \"approach_keep\": 0.2"));
  AnyConfig c = DefaultConfig(Method::kGcbc);
  c.common().approach_lo = 0.2;
  c.common().approach_hi = 0.1;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::StartsWith("my.json: key 'approach_hi'"));
}

TEST_CASE("plan_span: LMP's policy steps from the window's first N - N >= kappa_high - 1 is the default's bytes") {
  // The tiny config's windows are kappa in [8, 16]: a span of 15 or more caps nothing.
  const std::string off = ModelBytes("span_off", Method::kLmp, "");
  CHECK(off == ModelBytes("span_wide", Method::kLmp, ", \"plan_span\": 15"));
  CHECK(off != ModelBytes("span_3", Method::kLmp, ", \"plan_span\": 3"));
  CHECK_THROWS_WITH(ParseConfig(Method::kLmp, R"({"plan_span": 32, "policy_mlp": 0, "policy_frames": 0, "bf16": 0})", "c.json"),
                    Catch::StartsWith("c.json: key 'plan_span'"));
  // A key of the plan: the other methods do not have it.
  CHECK_THROWS_WITH(ParseConfig(Method::kGcbc, R"({"plan_span": 32})", "c.json"), Catch::Contains("plan_span"));
}

TEST_CASE("prior_share: a share of LMP's samples acts on the proposal's plan, and its loss trains the proposal") {
  // The proposal's weights after 30 updates with the KL weight 0: without the share nothing trains it.
  auto proposal = [](const std::string& name, const std::string& extra) {
    Net net = LoadNet(TrainExtra(Shared(), name, Method::kLmp, ", \"beta\": 0.0" + extra, 30));
    std::vector<torch::Tensor> w;
    for (const auto& [key, t] : net->NamedTensors())
      if (key.rfind("prior.", 0) == 0) w.push_back(t.clone());
    REQUIRE(!w.empty());
    return w;
  };
  auto same = [](const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!torch::equal(a[i], b[i])) return false;
    return true;
  };
  const auto off = proposal("share_off", "");
  CHECK(same(off, proposal("share_off_span", ", \"plan_span\": 3")));  // other draws, still untrained
  CHECK(!same(off, proposal("share_half", ", \"prior_share\": 0.5")));
  // 0 is the default's bytes; a share changes the model.
  const std::string bytes = ModelBytes("share_default", Method::kLmp, "");
  CHECK(bytes == ModelBytes("share_zero", Method::kLmp, ", \"prior_share\": 0.0"));
  CHECK(bytes != ModelBytes("share_quarter", Method::kLmp, ", \"prior_share\": 0.25"));
  CHECK_THROWS_WITH(ParseConfig(Method::kLmp, R"({"prior_share": 1.5})", "c.json"), Catch::StartsWith("c.json: key 'prior_share'"));
  CHECK_THROWS_WITH(ParseConfig(Method::kGcbc, R"({"prior_share": 0.5})", "c.json"), Catch::Contains("prior_share"));
}

TEST_CASE("relative_observed: relative labels are offsets from the noised pose the policy reads - off, from the recorded one") {
  const TrainData td = LoadTrainData(Shared().play, Method::kGcbc, ObsKind::kState);
  auto spec_with = [&](int observed) {
    NetSpec spec;
    spec.config = ParseConfig(Method::kGcbc, TinyConfig(Method::kGcbc), "tiny");
    spec.obs = ObsKind::kState;
    CommonConfig& c = spec.config.common();
    c.relative_pos = 0.12;
    c.relative_observed = observed;
    c.state_noise = 0.1;
    spec.norm = ComputeNormalizer(td.train, c);
    spec.range = ComputeActionRange(td.train, c);
    return spec;
  };
  const NetSpec rec = spec_with(0), obs = spec_with(1);
  const WindowSampler ws({120}, 12, 12);
  Rng r(4);
  const std::vector<Window> w = {ws.Draw(r, 12), ws.Draw(r, 12), ws.Draw(r, 12)};
  const std::vector<std::vector<int>> po = {{0, 3}, {5, 1}, {2, 7}};
  Rng nr(8);
  const torch::Tensor noise = InputNoise(obs, 3, 2, nr);
  REQUIRE(noise.defined());
  const Batch clean = MakeBatch(td.train, w, po, {}, false, rec);
  const Batch rec_noised = MakeBatch(td.train, w, po, {}, false, rec, nullptr, &noise);
  const Batch obs_noised = MakeBatch(td.train, w, po, {}, false, obs, nullptr, &noise);
  const Batch obs_clean = MakeBatch(td.train, w, po, {}, false, obs);
  CHECK(torch::equal(clean.actions, rec_noised.actions));  // off: the noise does not move the labels
  CHECK(torch::equal(clean.actions, obs_clean.actions));   // no noise: the same reference
  const auto a = clean.actions.accessor<float, 3>(), b = obs_noised.actions.accessor<float, 3>();
  const auto n = noise.accessor<float, 3>();
  int shifted = 0;
  for (int64_t i = 0; i < 3; ++i)
    for (int64_t j = 0; j < 2; ++j)
      for (int k = 0; k < kActionDim; ++k) {
        if (k < 3) {
          // (a - (ee + n sd)) / r = the recorded pose's label minus n sd / r (inside [-1, 1]).
          const double want = std::clamp(double(a[i][j][k]) - double(n[i][j][k]) * obs.norm.std[k] / 0.12, -1.0, 1.0);
          CHECK(b[i][j][k] == Approx(want).margin(1e-5));
          shifted += std::abs(b[i][j][k] - a[i][j][k]) > 1e-4 ? 1 : 0;
        } else {
          CHECK(b[i][j][k] == a[i][j][k]);  // orientation (rotation-matrix input) and fingers: absolute
        }
      }
  CHECK(shifted > 6);
  // Refused: without relative targets, and with relative orientation on rotation-matrix features.
  AnyConfig c = DefaultConfig(Method::kGcbc);
  c.common().relative_observed = 1;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::StartsWith("my.json: key 'relative_observed': needs"));
  c.common().relative_pos = 0.1;
  ValidateConfig(c, "my.json");
  c.common().relative_rot = 0.5;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::Contains("rot_features 0"));
  // Training: the default's bytes are unchanged by the key's existence; on, other weights.
  const std::string rel = ModelBytes("relobs_off", Method::kGcbc, ", \"relative_pos\": 0.12, \"state_noise\": 0.1");
  CHECK(rel != ModelBytes("relobs_on", Method::kGcbc,
                          ", \"relative_pos\": 0.12, \"state_noise\": 0.1, \"relative_observed\": 1"));
}

TEST_CASE("prior_noise (lmp): the proposal's noised state changes the weights - 0 changes nothing") {
  const std::string noise = ", \"state_noise\": 0.1";  // the tiny config has none
  const std::string off = ModelBytes("prior_noise_off", Method::kLmp, noise);
  CHECK(off == ModelBytes("prior_noise_zero", Method::kLmp, noise + ", \"prior_noise\": 0.0"));
  CHECK(off != ModelBytes("prior_noise_on", Method::kLmp, noise + ", \"prior_noise\": 1.0"));
}

TEST_CASE("noise_prob 1 is the default's bytes - noise_prob 0.5 and rot_features 3 train other weights") {
  const std::string noise = ", \"state_noise\": 0.1";
  const std::string off = ModelBytes("np_off", Method::kGcbc, noise);
  CHECK(off == ModelBytes("np_one", Method::kGcbc, noise + ", \"noise_prob\": 1.0"));
  CHECK(off != ModelBytes("np_half", Method::kGcbc, noise + ", \"noise_prob\": 0.5"));
  CHECK(off != ModelBytes("rf3", Method::kGcbc, noise + ", \"rot_features\": 3"));
}

TEST_CASE("object_swap changes what play trains on (gcbc, lmp) - 0 changes nothing - BC is untouched") {
  const std::string off = ModelBytes("swap_off", Method::kGcbc, "");
  CHECK(off != ModelBytes("swap_on", Method::kGcbc, ", \"object_swap\": 1.0"));
  CHECK(off == ModelBytes("swap_zero", Method::kGcbc, ", \"object_swap\": 0.0"));
  CHECK(ModelBytes("swap_lmp_off", Method::kLmp, "") != ModelBytes("swap_lmp_on", Method::kLmp, ", \"object_swap\": 1.0"));
  CHECK(ModelBytes("swap_bc_off", Method::kBc, "") == ModelBytes("swap_bc_on", Method::kBc, ", \"object_swap\": 1.0"));
}

TEST_CASE("weight_decay changes the weights of every method - 0 changes nothing") {
  Data& d = Shared();
  const std::string off = ModelBytes("wd_off", Method::kGcbc, "");
  CHECK(off != ModelBytes("wd_on", Method::kGcbc, ", \"weight_decay\": 0.5"));
  // The decay shrinks the weight matrices.
  auto matrix_norm = [&](const std::string& name) {
    Net n = LoadNet((d.dir.path / name).string());
    double sq = 0;
    for (auto& [k, v] : n->NamedTensors())
      if (v.dim() >= 2) sq += v.pow(2).sum().item<double>();
    return sq;
  };
  CHECK(matrix_norm("wd_on") < matrix_norm("wd_off"));
  CHECK(off == ModelBytes("wd_zero", Method::kGcbc, ", \"weight_decay\": 0.0"));
  CHECK(ModelBytes("wd_bc_off", Method::kBc, "") != ModelBytes("wd_bc_on", Method::kBc, ", \"weight_decay\": 0.5"));
}

TEST_CASE("glue_episodes and event_goal change what play trains on, off they change nothing, LMP refuses event_goal") {
  const std::string off = ModelBytes("diag_off", Method::kGcbc, "");
  CHECK(off != ModelBytes("glue_on", Method::kGcbc, ", \"glue_episodes\": 1"));
  CHECK(off == ModelBytes("glue_off", Method::kGcbc, ", \"glue_episodes\": 0"));
  CHECK(off != ModelBytes("event_on", Method::kGcbc, ", \"event_goal\": 1.0, \"event_stable\": 2"));
  CHECK(off == ModelBytes("event_zero", Method::kGcbc, ", \"event_goal\": 0.0"));
  CHECK_THROWS_WITH(TrainExtra(Shared(), "event_lmp", Method::kLmp, ", \"event_goal\": 0.5", 30),
                    Catch::Contains("event_goal") && Catch::Contains("gcbc only"));
}

TEST_CASE("Trained models act as rollout::Policy objects: seeded, bounded, replanning") {
  Data& d = Shared();
  const Run lmp = TrainTiny(d.dir.path, "pol_lmp", Method::kLmp, d.play, 20);
  const Run bc = TrainTiny(d.dir.path, "pol_bc", Method::kBc, d.expert, 10, 1, ObsKind::kState, {TaskNames()[0], TaskNames()[2]});
  const Run mt = TrainTiny(d.dir.path, "pol_mtbc", Method::kMtbc, d.expert, 10);
  const rollout::Goal goal = TinyGoal(2);
  const auto& bounds = robot::Bounds();
  for (const std::string& dir : {lmp.dir, bc.dir, mt.dir}) {
    auto factory = LoadPolicies(dir);
    auto p1 = factory->Make(), p2 = factory->Make();
    std::vector<robot::Action> a1, a2, a3;
    p1->Reset(goal, 42);
    p2->Reset(goal, 42);
    for (int t = 0; t < 70; ++t) {
      a1.push_back(p1->Act(TinyObs(t, 0.001 * t)));
      // Position targets stay within max_target_m (0.1 m by default) of the observed end effector.
      const double dx = a1.back()[0] - 0.001 * t, dy = a1.back()[1] + 0.1, dz = a1.back()[2] - 0.6;
      REQUIRE(std::sqrt(dx * dx + dy * dy + dz * dz) <= 0.1 + 1e-9);
    }
    for (int t = 0; t < 70; ++t) a2.push_back(p2->Act(TinyObs(t, 0.001 * t)));
    p1->Reset(goal, 43);
    for (int t = 0; t < 70; ++t) a3.push_back(p1->Act(TinyObs(t, 0.001 * t)));
    CHECK(static_cast<bool>(a1 == a2));
    CHECK(static_cast<bool>(a1 != a3));
    for (const auto& a : a1)
      for (int k = 0; k < robot::kActionDim; ++k) {
        REQUIRE(a[k] >= bounds.lo[k] - 1e-12);
        REQUIRE(a[k] <= bounds.hi[k] + 1e-12);
      }
  }
  // Mean plan and mode actions: no randomness left.
  PolicyOptions det;
  det.plan_mean = det.action_mode = true;
  auto f = LoadPolicies(lmp.dir, det);
  auto p = f->Make();
  p->Reset(goal, 1);
  const robot::Action x = p->Act(TinyObs(0, 0.0));
  p->Reset(goal, 2);
  CHECK(static_cast<bool>(p->Act(TinyObs(0, 0.0)) == x));
  // A bc run directory without the goal's task, or a goal-less goal-conditioned policy: one-line errors.
  auto bcp = LoadPolicies(bc.dir)->Make();
  rollout::Goal g5;
  g5.task = 5;
  CHECK_THROWS_WITH(bcp->Reset(g5, 1), "policy bc: no model for task 5");
  CHECK_THROWS_AS(LoadPolicies(lmp.dir)->Make()->Reset(rollout::Goal(), 1), Error);
}

TEST_CASE("vel_frames: the policy reads how the arm moved over the last steps - without it only the state counts") {
  Data& d = Shared();
  PolicyOptions det;
  det.plan_mean = det.action_mode = true;
  det.replan_every = 1;  // LMP's plan from the current observation, not the first
  const rollout::Goal goal = TinyGoal();
  // The same last observation (x = 0) reached at rest or moving at 2 cm per step.
  auto third = [&](const std::string& dir, double speed) {
    auto p = LoadPolicies(dir, det)->Make();
    p->Reset(goal, 1);
    p->Act(TinyObs(0, 2 * speed));
    p->Act(TinyObs(1, speed));
    return p->Act(TinyObs(2, 0.0));
  };
  for (Method m : {Method::kGcbc, Method::kLmp}) {
    const Run vel = TrainTiny(d.dir.path, std::string("vel_") + MethodName(m), m, d.play, 30, 1, ObsKind::kState, {},
                              "\"vel_frames\": 2");
    const Run plain = TrainTiny(d.dir.path, std::string("novel_") + MethodName(m), m, d.play, 30);
    INFO(MethodName(m));
    CHECK(static_cast<bool>(third(vel.dir, 0.0) != third(vel.dir, 0.02)));
    CHECK(static_cast<bool>(third(plain.dir, 0.0) == third(plain.dir, 0.02)));
    // A reset forgets the history: the same sequence gives the same actions.
    auto p = LoadPolicies(vel.dir, det)->Make();
    std::vector<robot::Action> a, b;
    for (auto* out : {&a, &b}) {
      p->Reset(goal, 1);
      for (int t = 0; t < 6; ++t) out->push_back(p->Act(TinyObs(t, 0.01 * t)));
    }
    CHECK(static_cast<bool>(a == b));
  }
}

TEST_CASE("plan_from_demo: Play-LMP's plan is recognised from the goal's demo states and kept - off, they are ignored") {
  Data& d = Shared();
  const Run lmp = TrainTiny(d.dir.path, "demo_plan_lmp", Method::kLmp, d.play, 30);
  const rollout::Goal goal = TinyGoal();
  // Two demos that reach the same goal along different paths.
  rollout::Goal slow = goal, fast = goal;
  for (int t = 0; t < 40; ++t) {
    slow.demo_states.push_back(rollout::StateVector(TinyObs(t, 0.005 * t)));
    fast.demo_states.push_back(rollout::StateVector(TinyObs(t, t < 20 ? 0.2 : -0.1)));
  }
  auto acts = [&](const PolicyOptions& o, const rollout::Goal& g) {
    auto p = LoadPolicies(lmp.dir, o)->Make();
    p->Reset(g, 5);
    std::vector<robot::Action> a;
    for (int t = 0; t < 6; ++t) a.push_back(p->Act(TinyObs(t, 0.01 * t)));
    return a;
  };
  PolicyOptions det;
  det.plan_mean = det.action_mode = true;
  PolicyOptions demo = det, demo_replan = det;
  demo.plan_from_demo = demo_replan.plan_from_demo = true;
  demo_replan.replan_every = 1;
  // Off: the demo states change nothing.
  CHECK(static_cast<bool>(acts(det, slow) == acts(det, fast)));
  // On: another demo, another plan; the same demo, the same actions; the plan is kept whatever
  // replan_every says (the proposal is not asked).
  CHECK(static_cast<bool>(acts(demo, slow) != acts(demo, fast)));
  CHECK(static_cast<bool>(acts(demo, slow) == acts(demo, slow)));
  CHECK(static_cast<bool>(acts(demo, slow) == acts(demo_replan, slow)));
  CHECK(static_cast<bool>(acts(demo, slow) != acts(det, slow)));
  // On without demo states: a one-line error.
  CHECK_THROWS_WITH(LoadPolicies(lmp.dir, demo)->Make()->Reset(goal, 5),
                    "policy lmp: plan_from_demo needs the goal's demo states (at least 2)");
}

TEST_CASE("action_smooth, finger_mode, max_target_m, target_gain and action_samples: inference options act on the drawn targets as documented") {
  Data& d = Shared();
  const Run g = TrainTiny(d.dir.path, "smooth_gcbc", Method::kGcbc, d.play, 20);
  const rollout::Goal goal = TinyGoal();
  auto run = [&](const PolicyOptions& o) {
    auto p = LoadPolicies(g.dir, o)->Make();
    p->Reset(goal, 7);
    std::vector<robot::Action> a;
    for (int t = 0; t < 12; ++t) a.push_back(p->Act(TinyObs(t, 0.005 * t)));
    return a;
  };
  PolicyOptions raw_o, smooth_o, finger_o;
  smooth_o.action_smooth = 0.5;
  finger_o.finger_mode = 1;
  const auto raw = run(raw_o), sm = run(smooth_o), fm = run(finger_o);
  CHECK(sm[0][7] == raw[0][7]);
  bool differs = false;
  for (size_t t = 1; t < raw.size(); ++t) {
    // The fingers (never clamped) are the average of the previous executed and the drawn target;
    // the orientation is as drawn (the same RNG stream).
    CHECK(sm[t][7] == Approx(0.5 * sm[t - 1][7] + 0.5 * raw[t][7]).margin(1e-12));
    for (int k = 3; k < 6; ++k) CHECK(sm[t][k] == raw[t][k]);
    differs = differs || fm[t][7] != raw[t][7];
    for (int k = 0; k < 7; ++k) CHECK(fm[t][k] == raw[t][k]);  // only the fingers change
  }
  CHECK(differs);
  // max_target_m: the position target is pulled in to that distance from the observed end
  // effector along the same direction; 0 = never clamped; the rest of the action as drawn.
  PolicyOptions tight_o, free_o;
  tight_o.max_target_m = 0.002;
  free_o.max_target_m = 0.0;
  const auto tight = run(tight_o), loose = run(free_o);
  bool clamped = false;
  for (size_t t = 0; t < raw.size(); ++t) {
    const auto o = TinyObs(static_cast<int64_t>(t), 0.005 * t).state;
    double n = 0, nl = 0, dot = 0;
    for (int k = 0; k < 3; ++k) {
      n += (tight[t][k] - o[k]) * (tight[t][k] - o[k]);
      nl += (loose[t][k] - o[k]) * (loose[t][k] - o[k]);
      dot += (tight[t][k] - o[k]) * (loose[t][k] - o[k]);
    }
    n = std::sqrt(n);
    nl = std::sqrt(nl);
    CHECK(n <= 0.002 + 1e-12);
    if (nl > 0.002) {
      clamped = true;
      CHECK(n == Approx(0.002).margin(1e-12));
      CHECK(dot == Approx(n * nl).epsilon(1e-9));  // the same direction
    }
    for (int k = 3; k < kActionDim; ++k) CHECK(tight[t][k] == loose[t][k]);
  }
  CHECK(clamped);
  // target_gain: the position target's offset from the observed end effector is scaled (inside
  // robot::Bounds()); the same draws, so everything else is as drawn.
  PolicyOptions gain_o;
  gain_o.target_gain = 2.0;
  gain_o.max_target_m = 0.0;
  const auto gained = run(gain_o);
  const robot::ActionBounds& b = robot::Bounds();
  for (size_t t = 0; t < raw.size(); ++t) {
    const auto o = TinyObs(static_cast<int64_t>(t), 0.005 * t).state;
    for (int k = 0; k < 3; ++k)
      CHECK(gained[t][k] == Approx(std::clamp(o[k] + 2.0 * (loose[t][k] - o[k]), b.lo[k], b.hi[k])).margin(1e-12));
    for (int k = 3; k < kActionDim; ++k) CHECK(gained[t][k] == loose[t][k]);
  }
  // action_samples: the mean of n draws is repeatable per seed and spreads less across seeds than
  // one draw.
  auto first = [&](int n, uint64_t seed) {
    PolicyOptions o;
    o.action_samples = n;
    o.max_target_m = 0.0;
    auto p = LoadPolicies(g.dir, o)->Make();
    p->Reset(goal, seed);
    return p->Act(TinyObs(0, 0.0));
  };
  CHECK(static_cast<bool>(first(8, 3) == first(8, 3)));
  auto spread = [&](int n) {
    double sum = 0, sq = 0;
    const int seeds = 40;
    for (int s = 0; s < seeds; ++s) {
      const double x = first(n, 100 + s)[0];
      sum += x;
      sq += x * x;
    }
    return sq / seeds - (sum / seeds) * (sum / seeds);
  };
  const double one = spread(1), many = spread(16);
  INFO("variance of x over seeds: 1 sample " << one << ", mean of 16 " << many);
  CHECK(one > 0.0);
  CHECK(many < one / 4);
}

TEST_CASE("target_gain and target_gain_rot in a model's config scale its drawn pose targets - pg-eval's option overrides the position's") {
  Data& d = Shared();
  const std::string keys = "\"max_target_m\": 0.0";
  const Run plain = TrainTiny(d.dir.path, "gain_plain", Method::kGcbc, d.play, 20, 1, ObsKind::kState, {}, keys);
  const Run gained = TrainTiny(d.dir.path, "gain_model", Method::kGcbc, d.play, 20, 1, ObsKind::kState, {},
                               keys + ", \"target_gain\": 0.25, \"target_gain_rot\": 0.5");
  // The inference keys do not change training: the same weights.
  CHECK(test::ReadBytes(plain.dir + "/model.pt") == test::ReadBytes(gained.dir + "/model.pt"));
  auto run = [&](const std::string& dir, const PolicyOptions& o) {
    auto p = LoadPolicies(dir, o)->Make();
    p->Reset(TinyGoal(), 7);
    std::vector<robot::Action> a;
    for (int t = 0; t < 12; ++t) a.push_back(p->Act(TinyObs(t, 0.005 * t)));
    return a;
  };
  PolicyOptions def, one;
  one.target_gain = 1.0;
  const auto raw = run(plain.dir, def), g = run(gained.dir, def), g_pos1 = run(gained.dir, one);
  const robot::ActionBounds& b = robot::Bounds();
  bool rot_moved = false;
  int rot_checked = 0;  // orientation values whose halved offset stays inside the bounds
  for (size_t t = 0; t < raw.size(); ++t) {
    const auto o = TinyObs(static_cast<int64_t>(t), 0.005 * t).state;
    for (int k = 0; k < 3; ++k) {
      CHECK(g[t][k] == Approx(std::clamp(o[k] + 0.25 * (raw[t][k] - o[k]), b.lo[k], b.hi[k])).margin(1e-12));
      CHECK(g_pos1[t][k] == raw[t][k]);  // the option overrides the model's position gain
    }
    for (int k = 3; k < 6; ++k) {
      const double dr = WrapAngle(raw[t][k] - o[k]), dg = WrapAngle(g[t][k] - o[k]);
      if (std::clamp(o[k] + 0.5 * dr, b.lo[k], b.hi[k]) == o[k] + 0.5 * dr) {
        CHECK(dg == Approx(0.5 * dr).margin(1e-9));
        ++rot_checked;
      }
      CHECK(g_pos1[t][k] == g[t][k]);  // the orientation's gain stays the model's
      rot_moved = rot_moved || std::abs(dr) > 1e-6;
    }
    CHECK(g[t][kActionDim - 1] == raw[t][kActionDim - 1]);  // the fingers as drawn
  }
  CHECK(rot_moved);
  CHECK(rot_checked > 0);
}

TEST_CASE("Action chunks: k steps' labels are learned, a chunk is executed open loop for chunk_exec steps") {
  Data& d = Shared();
  const std::string keys = R"("chunk": 4, "chunk_exec": 3, "max_target_m": 0.0)";
  for (Method m : {Method::kGcbc, Method::kBc}) {
    std::vector<std::string> tasks;
    if (m == Method::kBc) tasks = {TaskNames()[1]};
    const Run r = TrainTiny(d.dir.path, std::string("chunk_") + MethodName(m), m, UsesPlay(m) ? d.play : d.expert, 600,
                            1, ObsKind::kState, tasks, keys);
    REQUIRE(r.metrics.size() >= 10);
    INFO(MethodName(m) << ": NLL " << r.metrics.front().nll << " -> " << r.metrics.back().nll);
    CHECK(r.metrics.back().nll < r.metrics.front().nll / 2.0);
    // Two policies with the same seed see the same observation at steps 0 and 3, different ones
    // at 1, 2, 4, 5: steps 1 and 2 execute the chunk drawn at step 0 (equal actions), step 3 draws
    // the next chunk (equal again), step 4 and 5 execute it.
    auto factory = LoadPolicies(r.dir);
    auto p1 = factory->Make(), p2 = factory->Make();
    const rollout::Goal goal = TinyGoal(1);
    p1->Reset(goal, 7);
    p2->Reset(goal, 7);
    std::vector<robot::Action> a1, a2;
    for (int t = 0; t < 9; ++t) {
      const bool same = t % 3 == 0;
      a1.push_back(p1->Act(TinyObs(t, 0.01)));
      a2.push_back(p2->Act(TinyObs(t, same ? 0.01 : 0.3)));
    }
    CHECK(static_cast<bool>(a1 == a2));
    // A chunk holds different actions (not one action repeated), and an observation change at a
    // chunk boundary changes the next chunk.
    CHECK(static_cast<bool>(a1[0] != a1[1]));
    auto p3 = factory->Make();
    p3->Reset(goal, 7);
    for (int t = 0; t < 3; ++t) p3->Act(TinyObs(t, 0.01));
    CHECK(static_cast<bool>(p3->Act(TinyObs(3, 0.3)) != a1[3]));
    // PolicyOptions::chunk_exec (pg-eval --chunk-exec) overrides the model's: with 1 every step
    // draws a new chunk from its own observation, so step 1 follows its observation; above the
    // model's chunk it is refused.
    PolicyOptions one;
    one.chunk_exec = 1;
    auto q1 = LoadPolicies(r.dir, one)->Make(), q2 = LoadPolicies(r.dir, one)->Make();
    q1->Reset(goal, 7);
    q2->Reset(goal, 7);
    CHECK(static_cast<bool>(q1->Act(TinyObs(0, 0.01)) == q2->Act(TinyObs(0, 0.01))));
    CHECK(static_cast<bool>(q1->Act(TinyObs(1, 0.01)) != q2->Act(TinyObs(1, 0.3))));
    PolicyOptions too_many;
    too_many.chunk_exec = 5;
    CHECK_THROWS_WITH(LoadPolicies(r.dir, too_many)->Make()->Reset(goal, 1),
                      Catch::Contains("chunk_exec 5 is more than the model's chunk of 4 actions"));
  }
  // chunk_exec above chunk, or chunks on a recurrent policy: refused naming the key.
  CHECK_THROWS_WITH(ParseConfig(Method::kGcbc, R"({"chunk": 2, "chunk_exec": 3})", "c.json"),
                    "c.json: key 'chunk_exec': 3 is more than the chunk of 2 actions");
  CHECK_THROWS_WITH(ParseConfig(Method::kGcbc, R"({"chunk": 2, "policy_mlp": 0, "policy_frames": 0, "bf16": 0})", "c.json"),
                    "c.json: key 'chunk': action chunks need the MLP policy (policy_mlp 1)");
}

TEST_CASE("Python (Debian python3-torch) computes the same action distribution as C++") {
  Data& d = Shared();
  // The default layout, the policy with random Fourier input features (fourier > 0), and with its
  // hidden and output products in bfloat16 (bf16 2).
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"py_lmp", ""}, {"py_lmp_fourier", "\"fourier\": 16, \"fourier_scale\": 2.0"}, {"py_lmp_bf16", "\"bf16\": 2, \"policy_layers\": 3"}};
  for (const auto& [name, extra] : variants) {
    INFO("extra keys: " << extra);
    const Run r = TrainTiny(d.dir.path, name, Method::kLmp, d.play, 20, 1, ObsKind::kState, {}, extra);
    Net net = LoadNet(r.dir);
    torch::NoGradGuard ng;
    std::vector<float> s(kStateDim, 0.1f), g(kStateDim, -0.2f);
    s[0] = 0.05f, g[0] = 0.3f, s[19] = 1.0f;
    const torch::Tensor st = torch::from_blob(s.data(), {1, 1, kStateDim}).clone();
    const torch::Tensor gt = torch::from_blob(g.data(), {1, 1, kStateDim}).clone();
    const CommonConfig& cc = net->spec().config.common();
    torch::Tensor sf = torch::empty({1, 1, FeatureDim(cc)}), gf = torch::empty({1, 1, FeatureDim(cc)});
    Featurize(s.data(), cc, sf.data_ptr<float>());
    Featurize(g.data(), cc, gf.data_ptr<float>());
    const torch::Tensor f = net->Features(sf, torch::Tensor());
    const torch::Tensor goal = net->Goal(net->Features(gf, torch::Tensor()).select(1, 0));
    torch::Tensor mu, lv;
    net->Propose(f.select(1, 0), goal, &mu, &lv);
    const Modl m = net->Policy(net->PolicyInput(f, goal, mu, torch::Tensor()), torch::Tensor(), nullptr);
    const torch::Tensor probs = ModlBinProbs(m, 256, -7.0).reshape({kActionDim, 256});
    const std::string io = r.dir + "/python_check.pt";
    const std::vector<char> bytes = PickleTensors({{"state", st.view({kStateDim})}, {"goal", gt.view({kStateDim})},
                                                   {"z", mu.view({-1})}, {"probs", probs}});
    test::WriteBytes(io, std::string(bytes.begin(), bytes.end()));
    const auto res = test::Run("/usr/bin/python3 " PG_SOURCE_DIR "/benchmarks/pg_models.py check " + r.dir + " " + io);
    INFO(res.out << res.err);
    CHECK(res.exit_code == 0);
    CHECK(res.out.find("same action distribution") != std::string::npos);
  }
}

TEST_CASE("fourier: the policy reads 2F sin/cos features of a fixed N(0, scale^2) projection - off, the default's bytes") {
  const std::string off = ModelBytes("ff_off", Method::kGcbc, "");
  CHECK(off == ModelBytes("ff_zero", Method::kGcbc, ", \"fourier\": 0, \"fourier_scale\": 5.0"));
  CHECK(off != ModelBytes("ff_on", Method::kGcbc, ", \"fourier\": 32"));
  Data& d = Shared();
  const Run r = TrainTiny(d.dir.path, "ff_lmp", Method::kLmp, d.play, 20, 1, ObsKind::kState, {},
                          "\"fourier\": 64, \"fourier_scale\": 3.0");
  Net net = LoadNet(r.dir);
  torch::Tensor proj, first;
  for (auto& [name, t] : net->NamedTensors()) {
    if (name == "fourier_proj") proj = t;
    if (name == "policy_mlp.0.weight") first = t;
  }
  REQUIRE(proj.defined());
  CHECK(proj.size(0) == net->spec().policy_in());
  CHECK(proj.size(1) == 64);
  CHECK(first.size(1) == net->spec().policy_in() + 2 * 64);
  // Drawn N(0, 3^2), and not trained (a buffer): the saved values are the drawn ones, whose
  // standard deviation over the matrix's entries is near 3.
  CHECK(proj.std().item<double>() == Approx(3.0).epsilon(0.05));
  CHECK(std::abs(proj.mean().item<double>()) < 0.1);
  // The features reach the output: with the projection zeroed, the same weights give another
  // distribution (sin 0 = 0, cos 0 = 1 for every feature).
  torch::NoGradGuard ng;
  const torch::Tensor in = torch::full({1, 1, net->spec().policy_in()}, 0.3f);
  const torch::Tensor a = net->Policy(in, torch::Tensor(), nullptr).means.clone();
  proj.zero_();
  const torch::Tensor b = net->Policy(in, torch::Tensor(), nullptr).means;
  CHECK(!torch::allclose(a, b));
  // Only for the MLP policy.
  AnyConfig c = DefaultConfig(Method::kGcbc);
  c.common().fourier = 8;
  c.common().bf16 = 0;
  c.common().policy_mlp = 0;
  c.common().policy_frames = 0;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::Contains("'fourier'"));
}

TEST_CASE("bf16: the policy's hidden (1) and output (2) products in bfloat16 - lmp's, gcbc's and bc's default 2 - same seed, same bytes") {
  // LMP's default is level 2 (since the seventeenth session): an explicit 2 gives its bytes,
  // float32 others, the same on a rerun.
  const std::string def = ModelBytes("bf_def", Method::kLmp, "");
  const std::string on = ModelBytes("bf_on", Method::kLmp, ", \"bf16\": 2");
  CHECK(def == on);
  const std::string off = ModelBytes("bf_zero", Method::kLmp, ", \"bf16\": 0");
  CHECK(on != off);
  CHECK(off == ModelBytes("bf_zero_again", Method::kLmp, ", \"bf16\": 0"));
  CHECK(on == ModelBytes("bf_on_again", Method::kLmp, ", \"bf16\": 2"));
  // GCBC's default is level 2.
  const std::string gcbc = ModelBytes("bf_gcbc", Method::kGcbc, "");
  CHECK(gcbc == ModelBytes("bf_gcbc_2", Method::kGcbc, ", \"bf16\": 2"));
  CHECK(gcbc != ModelBytes("bf_gcbc_0", Method::kGcbc, ", \"bf16\": 0"));
  // BC's default is level 2 as well (since the fourteenth session); Multitask BC's is 0.
  const std::string bc = ModelBytes("bf_bc", Method::kBc, "");
  CHECK(bc == ModelBytes("bf_bc_2", Method::kBc, ", \"bf16\": 2"));
  CHECK(bc != ModelBytes("bf_bc_0", Method::kBc, ", \"bf16\": 0"));
  const std::string mtbc = ModelBytes("bf_mtbc", Method::kMtbc, "");
  CHECK(mtbc == ModelBytes("bf_mtbc_0", Method::kMtbc, ", \"bf16\": 0"));
  CHECK(mtbc != ModelBytes("bf_mtbc_2", Method::kMtbc, ", \"bf16\": 2"));
  // The same weights at each level: level 2 is the trained model itself; each level rounds more
  // products, so the three distributions differ, and only by bfloat16's rounding.
  Data& d = Shared();
  const Run r = TrainTiny(d.dir.path, "bf_lmp", Method::kLmp, d.play, 20, 1, ObsKind::kState, {},
                          "\"bf16\": 2, \"policy_layers\": 3");
  Net net = LoadNet(r.dir);
  torch::NoGradGuard ng;
  const int P = net->spec().policy_in();
  const torch::Tensor in = torch::linspace(-2.0, 2.0, P).view({1, 1, P});
  auto means = [&](int level) {
    NetSpec spec = net->spec();
    spec.config.common().bf16 = level;
    Net n(spec);
    auto src = net->NamedTensors(), dst = n->NamedTensors();
    REQUIRE(src.size() == dst.size());
    for (size_t i = 0; i < src.size(); ++i) dst[i].second.copy_(src[i].second);
    return n->Policy(in, torch::Tensor(), nullptr).means.clone();
  };
  const torch::Tensor m0 = means(0), m1 = means(1), m2 = means(2);
  CHECK(torch::equal(m2, net->Policy(in, torch::Tensor(), nullptr).means));
  // Inference's bfloat16 copies of the weights (made once per policy factory) give the same
  // distribution, bit for bit; they are refused with gradients on, and absent in float32.
  {
    const auto frozen = net->MakeBf16Weights();
    REQUIRE(frozen != nullptr);
    const Modl a = net->Policy(in, torch::Tensor(), nullptr), b = net->Policy(in, torch::Tensor(), nullptr, frozen.get());
    CHECK(torch::equal(a.means, b.means));
    CHECK(torch::equal(a.log_scales, b.log_scales));
    CHECK(torch::equal(a.logits, b.logits));
    // Stale copies are visible: after a weight changes, the frozen output differs from the live one.
    auto named = net->NamedTensors();
    torch::Tensor w;
    for (auto& [k, v] : named)
      if (k.find("policy_out") != std::string::npos && k.find("weight") != std::string::npos) w = v;
    REQUIRE(w.defined());
    const torch::Tensor keep = w.clone();
    w.mul_(2.0);
    CHECK(!torch::equal(net->Policy(in, torch::Tensor(), nullptr).means, net->Policy(in, torch::Tensor(), nullptr, frozen.get()).means));
    w.copy_(keep);
    NetSpec s0 = net->spec();
    s0.config.common().bf16 = 0;
    CHECK(Net(s0)->MakeBf16Weights() == nullptr);
  }
  {
    torch::AutoGradMode on(true);
    CHECK_THROWS_WITH(net->MakeBf16Weights(), Catch::Contains("no-grad"));
  }
  CHECK(!torch::equal(m0, m1));
  CHECK(!torch::equal(m1, m2));
  CHECK(torch::allclose(m0, m2, 0.0, 0.05));
  CHECK(m2.scalar_type() == torch::kFloat32);
  // Only for the MLP policy.
  CHECK_THROWS_WITH(ParseConfig(Method::kGcbc, R"({"bf16": 1, "policy_mlp": 0, "policy_frames": 0})", "c.json"),
                    "c.json: key 'bf16': bfloat16 products need the MLP policy (policy_mlp 1); set bf16 0 for a "
                    "recurrent policy (gcbc's default is 2)");
  CHECK_THROWS_WITH(ParseConfig(Method::kGcbc, R"({"bf16": 3})", "c.json"), Catch::Contains("'bf16'"));
}

TEST_CASE("plan_bf16 (lmp): plan recognition and the proposal in bfloat16 after their input layers (1) or throughout (2) - 0 is the default's bytes") {
  const std::string off = ModelBytes("pb_off", Method::kLmp, "");
  CHECK(off == ModelBytes("pb_zero", Method::kLmp, ", \"plan_bf16\": 0"));
  const std::string on = ModelBytes("pb_on", Method::kLmp, ", \"plan_bf16\": 1");
  CHECK(on != off);
  CHECK(on == ModelBytes("pb_on_again", Method::kLmp, ", \"plan_bf16\": 1"));
  // The same weights at each level: the plan's mean and log-variance leave in float32, differ
  // between levels only by bfloat16's rounding, and the policy itself is not touched.
  Data& d = Shared();
  const Run r = TrainTiny(d.dir.path, "pb_lmp", Method::kLmp, d.play, 20, 1, ObsKind::kState, {}, "\"plan_bf16\": 1");
  Net net = LoadNet(r.dir);
  CHECK(net->spec().config.lmp.plan_bf16 == 1);
  torch::NoGradGuard ng;
  const int fd = net->spec().feat_dim(), gd = net->spec().goal_dim(), R = net->spec().config.lmp.recog_frames;
  const torch::Tensor frames = torch::linspace(-2.0, 2.0, R * fd).view({1, R, fd});
  const torch::Tensor s0 = torch::linspace(-1.0, 1.0, fd).view({1, fd}), g = torch::linspace(1.5, -1.5, gd).view({1, gd});
  const int P = net->spec().policy_in();
  const torch::Tensor in = torch::linspace(-2.0, 2.0, P).view({1, 1, P});
  struct Out { torch::Tensor rm, rl, pm, pl, pol; };
  auto outputs = [&](int level) {
    NetSpec spec = net->spec();
    spec.config.lmp.plan_bf16 = level;
    Net n(spec);
    auto src = net->NamedTensors(), dst = n->NamedTensors();
    REQUIRE(src.size() == dst.size());
    for (size_t i = 0; i < src.size(); ++i) dst[i].second.copy_(src[i].second);
    Out o;
    n->Recognize(frames, &o.rm, &o.rl);
    n->Propose(s0, g, &o.pm, &o.pl);
    o.pol = n->Policy(in, torch::Tensor(), nullptr).means.clone();
    return o;
  };
  const Out a = outputs(0), b = outputs(1), c = outputs(2);
  for (const Out* o : {&a, &b, &c})
    for (const torch::Tensor* t : {&o->rm, &o->rl, &o->pm, &o->pl}) CHECK(t->scalar_type() == torch::kFloat32);
  CHECK(!torch::equal(a.rm, b.rm));
  CHECK(!torch::equal(b.rm, c.rm));
  CHECK(!torch::equal(a.pm, b.pm));
  CHECK(!(torch::equal(b.pm, c.pm) && torch::equal(b.pl, c.pl)));
  CHECK(torch::allclose(a.rm, c.rm, 0.0, 0.05));
  CHECK(torch::allclose(a.pm, c.pm, 0.0, 0.05));
  CHECK(torch::equal(a.pol, c.pol));
  // Level 1 is the trained model's own arithmetic.
  torch::Tensor mu, lv;
  net->Propose(s0, g, &mu, &lv);
  CHECK(torch::equal(mu, b.pm));
  // Only for the MLP encoder.
  CHECK_THROWS_WITH(ParseConfig(Method::kLmp, R"({"plan_bf16": 1, "encoder_mlp": 0})", "c.json"),
                    "c.json: key 'plan_bf16': bfloat16 plan nets need the MLP encoder (encoder_mlp 1); set plan_bf16 0 "
                    "for the GRU encoder");
  CHECK_THROWS_WITH(ParseConfig(Method::kLmp, R"({"plan_bf16": 3})", "c.json"), Catch::Contains("'plan_bf16'"));
}

TEST_CASE("policy_goal (lmp): the policy reads the whole goal (2), the goal without the arm (1) or none (0) - the proposal always the whole goal") {
  torch::NoGradGuard ng;
  std::vector<float> s(kStateDim, 0.1f), g(kStateDim, -0.2f);
  s[19] = 1.0f;
  for (int pg : {2, 1, 0}) {
    NetSpec spec;
    spec.config = DefaultConfig(Method::kLmp);
    spec.config.lmp.policy_goal = pg;
    spec.obs = ObsKind::kState;
    const CommonConfig& cc = spec.config.common();
    const int F = FeatureDim(cc), Pd = ProprioDim(cc);
    spec.norm.mean.assign(F, 0.0f);
    spec.norm.std.assign(F, 1.0f);
    spec.range.lo.assign(kActionDim, -1.0);
    spec.range.hi.assign(kActionDim, 1.0);
    Net net(spec);
    Rng rng(5);
    net->Init(rng);
    CHECK(net->spec().policy_in() == F + (pg == 2 ? F : pg == 1 ? F - Pd : 0) + spec.config.lmp.z_dim);
    torch::Tensor sf = torch::empty({1, 1, F}), gf = torch::empty({1, 1, F});
    Featurize(s.data(), cc, sf.data_ptr<float>());
    Featurize(g.data(), cc, gf.data_ptr<float>());
    const torch::Tensor f = net->Features(sf, torch::Tensor());
    const torch::Tensor goal = net->Goal(net->Features(gf, torch::Tensor()).select(1, 0));
    // The same goal with another arm pose, and with another scene.
    torch::Tensor arm = goal.clone(), scene = goal.clone();
    arm.narrow(-1, 0, Pd).add_(0.7);
    scene.narrow(-1, Pd, F - Pd).add_(0.7);
    const torch::Tensor z = torch::full({1, spec.config.lmp.z_dim}, 0.3f);
    auto probs = [&](const torch::Tensor& gl) {
      return ModlBinProbs(net->Policy(net->PolicyInput(f, gl, z, torch::Tensor()), torch::Tensor(), nullptr), 256, -7.0);
    };
    auto prop = [&](const torch::Tensor& gl) {
      torch::Tensor mu, lv;
      net->Propose(f.select(1, 0), gl, &mu, &lv);
      return mu;
    };
    INFO("policy_goal " << pg);
    const torch::Tensor p0 = probs(goal);
    CHECK(torch::equal(p0, probs(arm)) == (pg < 2));
    CHECK(torch::equal(p0, probs(scene)) == (pg == 0));
    // The proposal reads the whole goal whatever the policy reads.
    CHECK(!torch::equal(prop(goal), prop(arm)));
    CHECK(!torch::equal(prop(goal), prop(scene)));
  }
  AnyConfig c = DefaultConfig(Method::kLmp);
  c.lmp.policy_goal = 1;
  c.common().goal_delta = 1;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::Contains("policy_goal"));
  c.common().goal_delta = 0;
  c.common().goal_proprio = 0;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::Contains("policy_goal"));
}

TEST_CASE("Pixels: the conv encoder path trains and acts on images") {
  test::TempDir dir;
  const std::string play = (dir.path / "rgb.h5").string();
  test::WriteTinyPlay(play, 3, 60, 40);
  // This test is about the conv path and keeps the floor it was written with: at the default 0.05
  // the synthetic fingers (0.01 or 0.04 m, std 0.015) are standardised to a third of their range
  // and this 100-update run's NLL fell from 47.4 to 32.7 only, short of the 1.5x checked here.
  const Run r = TrainTiny(dir.path, "rgb_gcbc", Method::kGcbc, play, 100, 1, ObsKind::kRgb, {}, "\"std_floor\": 0.01");
  CHECK(r.metrics.back().nll < r.metrics.front().nll / 1.5);
  auto p = LoadPolicies(r.dir)->Make();
  rollout::Goal goal;
  goal.has_obs = true;
  goal.obs = TinyObs(0, 0.1);
  CHECK_THROWS_WITH(p->Reset(goal, 1), Catch::Contains("needs a 40x40 camera image"));
  auto with_image = [](rollout::Observation o) {
    o.rgb.assign(40 * 40 * 3, 80);
    o.rgb_height = o.rgb_width = 40;
    return o;
  };
  goal.obs = with_image(goal.obs);
  p->Reset(goal, 1);
  const robot::Action a = p->Act(with_image(TinyObs(0, 0.0)));
  for (double v : a) CHECK(std::isfinite(v));
}

TEST_CASE("Closed-loop validation during training keeps the best-validated weights as the model") {
  Data& d = Shared();
  const std::string cfg = (d.dir.path / "valbest.json").string();
  test::WriteBytes(cfg, TinyConfig(Method::kGcbc));
  TrainOptions o;
  o.method = Method::kGcbc;
  o.data = d.play;
  o.steps = 30;
  o.threads = 1;
  o.out = (d.dir.path / "valbest").string();
  o.config_path = cfg;
  o.checkpoint_every = 0;
  o.quiet = true;
  const std::vector<double> scores = {0.2, 0.9, 0.5};
  int calls = 0;
  o.validate_every = 10;
  o.validate = [&](const rollout::PolicyFactory& f, const std::string& method, int task) {
    CHECK(method == "gcbc");
    CHECK(task == -1);
    // The factory gives working policies over the current weights.
    auto p = f.Make();
    rollout::Goal g;
    g.has_obs = true;
    g.obs = TinyObs(0, 0.2);
    p->Reset(g, 1);
    for (double v : p->Act(TinyObs(0, 0.0))) CHECK(std::isfinite(v));
    return scores.at(static_cast<size_t>(calls++));
  };
  Train(o);
  CHECK(calls == 3);
  CHECK(test::ReadBytes(o.out + "/model.pt") == test::ReadBytes(o.out + "/best/model.pt"));
  CHECK(test::ReadBytes(o.out + "/model.pt") != test::ReadBytes(o.out + "/last/model.pt"));
  CHECK(test::ReadBytes(o.out + "/best/score.json").find("\"step\": 20") != std::string::npos);
  const auto m = ReadMetricsCsv(test::ReadBytes(o.out + "/metrics.csv"));
  std::vector<double> seen;
  for (const auto& p : m)
    if (std::isfinite(p.success)) seen.push_back(p.success);
  CHECK(seen == scores);
  LoadPolicies(o.out);  // the selected model loads
}

TEST_CASE("validate_stop: training stops at the first validation that reaches it, with the full schedule's model") {
  Data& d = Shared();
  const std::string cfg = (d.dir.path / "valstop.json").string();
  test::WriteBytes(cfg, TinyConfig(Method::kGcbc));
  auto options = [&](const std::string& name, double stop, int* calls) {
    TrainOptions o;
    o.method = Method::kGcbc;
    o.data = d.play;
    o.steps = 40;
    o.threads = 1;
    o.out = (d.dir.path / name).string();
    o.config_path = cfg;
    o.checkpoint_every = 0;
    o.quiet = true;
    o.validate_every = 10;
    o.validate_stop = stop;
    // 0.5, 1.0, 1.0, 0.7: the full schedule keeps step 20 (the earliest of the ties).
    o.validate = [calls](const rollout::PolicyFactory&, const std::string&, int) {
      const double s[] = {0.5, 1.0, 1.0, 0.7};
      return s[(*calls)++];
    };
    return o;
  };
  int full_calls = 0, stop_calls = 0;
  const TrainOptions full = options("valstop_full", 0.0, &full_calls);
  const TrainOptions stop = options("valstop_stop", 1.0, &stop_calls);
  Train(full);
  Train(stop);
  CHECK(full_calls == 4);
  CHECK(stop_calls == 2);  // stopped at step 20
  CHECK(test::ReadBytes(stop.out + "/model.pt") == test::ReadBytes(full.out + "/model.pt"));
  CHECK(test::ReadBytes(stop.out + "/best/score.json") == test::ReadBytes(full.out + "/best/score.json"));
  const auto m = ReadMetricsCsv(test::ReadBytes(stop.out + "/metrics.csv"));
  REQUIRE(!m.empty());
  CHECK(m.back().step == 20);
  // Training again into the stopped run (as --resume does) finds the model finished: no more validations.
  TrainOptions again = options("", 1.0, &stop_calls);
  again.resume = stop.out;
  Train(again);
  CHECK(stop_calls == 2);
  // A stop that is never reached changes nothing.
  int never_calls = 0;
  TrainOptions never = options("valstop_never", 1.0, &never_calls);
  never.validate = [&never_calls](const rollout::PolicyFactory&, const std::string&, int) {
    const double s[] = {0.5, 0.9, 0.9, 0.7};
    return s[never_calls++];
  };
  Train(never);
  CHECK(never_calls == 4);
}

TEST_CASE("Memory estimate: the parameter count is the network's, the default configs fit in a few hundred MB") {
  for (Method m : {Method::kLmp, Method::kGcbc, Method::kBc, Method::kMtbc}) {
    for (ObsKind obs : {ObsKind::kState, ObsKind::kRgb}) {
      for (int variant = 0; variant < 9; ++variant) {
        NetSpec spec;
        spec.config = variant == 1 ? PaperConfig(m) : DefaultConfig(m);
        if (variant == 1 || variant == 3) spec.config.common().goal_proprio = 0;
        if (variant == 2 || variant == 3) spec.config.common().goal_delta = 1;
        if (variant == 4) spec.config.common().vel_frames = 3;
        if (variant == 3) spec.config.common().chunk = 5;
        if (variant == 5) spec.config.lmp.policy_goal = 0;
        if (variant == 6) spec.config.lmp.policy_goal = 1;
        if (variant == 7) spec.config.common().noise_cond = 1;
        if (variant == 8) spec.config.common().fourier = 16;  // the projection is a buffer: not counted
        spec.obs = obs;
        spec.img_h = spec.img_w = obs == ObsKind::kRgb ? 64 : 0;
        const int F = FeatureDim(spec.config.common());
        spec.norm.mean.assign(F, 0.0f);
        spec.norm.std.assign(F, 1.0f);
        spec.range.lo.assign(kActionDim, -1.0);
        spec.range.hi.assign(kActionDim, 1.0);
        Net net(spec);
        int64_t n = 0;
        for (const auto& p : net->parameters()) n += p.numel();
        const MemoryEstimate e = EstimateTraining(spec.config, obs, spec.img_h, spec.img_w, 600);
        INFO(MethodName(m) << " obs " << static_cast<int>(obs) << " variant " << variant);
        CHECK(e.parameters == n);
        CHECK(e.state_bytes >= 16 * n);
        if (variant == 0 && obs == ObsKind::kState) CHECK(e.total_bytes < 1'000'000'000);
      }
    }
  }
}

// The input noise of a 16 x 2 batch (rows: samples x steps) of method m's state model with one
// config change, drawn from Rng(seed); *next = the stream's next word after it.
static torch::Tensor NoiseWith(Method m, const std::function<void(CommonConfig&)>& change, uint64_t seed, uint64_t* next) {
  NetSpec spec;
  spec.config = DefaultConfig(m);
  spec.obs = ObsKind::kState;
  change(spec.config.common());
  Rng rng(seed);
  const torch::Tensor n = InputNoise(spec, 16, 2, rng).reshape({-1, FeatureDim(spec.config.common())});
  *next = rng.NextU64();
  return n;
}

TEST_CASE("object_noise scales the input noise of the scene's features only, on the same random stream") {
  const CommonConfig& k = DefaultConfig(Method::kGcbc).common();
  const int F = FeatureDim(k), arm = ProprioDim(k);
  REQUIRE(F == 28);
  REQUIRE(arm == 11);
  auto draw = [&](double object_noise, uint64_t* next) {
    return NoiseWith(Method::kGcbc, [&](CommonConfig& c) { c.object_noise = object_noise; }, 5, next);
  };
  uint64_t n1 = 0, n0 = 0, nh = 0;
  const torch::Tensor full = draw(1.0, &n1), none = draw(0.0, &n0), half = draw(0.5, &nh);
  CHECK(n1 == n0);
  CHECK(n1 == nh);
  const auto a = full.accessor<float, 2>(), b = none.accessor<float, 2>(), h = half.accessor<float, 2>();
  bool scene_noisy = false;
  for (int64_t i = 0; i < full.size(0); ++i)
    for (int k = 0; k < F; ++k) {
      const bool discrete = k >= F - 6;  // buttons and lamps: never noised
      if (discrete) {
        CHECK(a[i][k] == 0.0f);
        CHECK(b[i][k] == 0.0f);
      } else if (k < arm) {
        CHECK(b[i][k] == a[i][k]);  // the arm's noise is unchanged
        CHECK(h[i][k] == a[i][k]);
      } else {
        scene_noisy = scene_noisy || a[i][k] != 0.0f;
        CHECK(b[i][k] == 0.0f);
        CHECK(h[i][k] == Approx(0.5 * a[i][k]).margin(1e-6));
      }
    }
  CHECK(scene_noisy);
}

TEST_CASE("block_pos_noise scales the block position's input noise only (-1 = object_noise), on the same random stream") {
  const CommonConfig& k = DefaultConfig(Method::kLmp).common();
  const int F = FeatureDim(k), arm = ProprioDim(k);
  auto draw = [&](double block_pos_noise, uint64_t* next) {
    return NoiseWith(Method::kLmp, [&](CommonConfig& c) { c.object_noise = 1.0, c.block_pos_noise = block_pos_noise; }, 9, next);
  };
  uint64_t nd = 0, n0 = 0, n2 = 0;
  const torch::Tensor def = draw(-1.0, &nd), zero = draw(0.0, &n0), twice = draw(2.0, &n2);
  CHECK(nd == n0);
  CHECK(nd == n2);
  const auto a = def.accessor<float, 2>(), b = zero.accessor<float, 2>(), c = twice.accessor<float, 2>();
  bool block_noisy = false;
  for (int64_t i = 0; i < def.size(0); ++i)
    for (int k = 0; k < F; ++k) {
      if (k >= arm && k < arm + 3) {  // the block's position (object_noise 1 here)
        block_noisy = block_noisy || a[i][k] != 0.0f;
        CHECK(b[i][k] == 0.0f);
        CHECK(c[i][k] == Approx(2.0 * a[i][k]).margin(1e-6));
      } else {
        CHECK(b[i][k] == a[i][k]);
        CHECK(c[i][k] == a[i][k]);
      }
    }
  CHECK(block_noisy);
}

TEST_CASE("rot_features 3: the relative features' input noise is the block's minus the gripper's, in metres") {
  for (double object_noise : {0.0, 1.0}) {
    NetSpec spec;
    spec.config = DefaultConfig(Method::kLmp);
    spec.config.common().rot_features = 3;
    spec.config.common().object_noise = object_noise;
    spec.obs = ObsKind::kState;
    const int F = FeatureDim(spec.config.common());
    REQUIRE(F == 31);
    spec.norm.mean.assign(F, 0.0f);
    spec.norm.std.resize(F);
    for (int k = 0; k < F; ++k) spec.norm.std[k] = 0.05f + 0.01f * k;  // distinct per feature
    Rng rng(9);
    const torch::Tensor n = InputNoise(spec, 32, 1, rng).reshape({-1, F});
    const auto a = n.accessor<float, 2>();
    const auto& sd = spec.norm.std;
    bool rel_noisy = false;
    for (int64_t i = 0; i < n.size(0); ++i)
      for (int d = 0; d < 3; ++d) {
        const double metres = double(a[i][11 + d]) * sd[11 + d] - double(a[i][d]) * sd[d];
        CHECK(double(a[i][28 + d]) * sd[28 + d] == Approx(metres).margin(1e-6));
        if (object_noise == 0.0) CHECK(a[i][11 + d] == 0.0f);  // then it is minus the gripper's alone
        rel_noisy = rel_noisy || a[i][28 + d] != 0.0f;
      }
    CHECK(rel_noisy);
  }
}

TEST_CASE("noise_prob: a share of the samples gets the input noise, the rest stay clean") {
  NetSpec spec;
  spec.config = DefaultConfig(Method::kLmp);
  spec.config.common().object_noise = 1.0;  // every continuous feature noised (the play default is the arm only)
  spec.obs = ObsKind::kState;
  const int F = FeatureDim(spec.config.common());
  auto rows = [&](double p) {
    spec.config.common().noise_prob = p;
    Rng rng(3);
    const torch::Tensor n = InputNoise(spec, 200, 2, rng).reshape({-1, F});
    int clean = 0;
    for (int64_t i = 0; i < n.size(0); ++i) {
      const int nonzero = n[i].ne(0).sum().item<int>();
      CHECK((nonzero == 0 || nonzero == F - 6));  // a sample is noised on every continuous feature or on none
      clean += nonzero == 0;
    }
    return clean;
  };
  CHECK(rows(1.0) == 0);
  const int half = rows(0.5);
  CHECK(half > 150);  // of 400: about 200
  CHECK(half < 250);
  CHECK(rows(0.0) == 400);
}

TEST_CASE("noise_along: the gripper position's noise along its recorded motion is scaled, across it and elsewhere kept") {
  NetSpec spec;
  spec.config = DefaultConfig(Method::kGcbc);
  spec.obs = ObsKind::kState;
  const int F = FeatureDim(spec.config.common());
  spec.norm.mean.assign(F, 0.0f);
  spec.norm.std.resize(F);
  for (int k = 0; k < F; ++k) spec.norm.std[k] = 0.1f + 0.02f * k;  // distinct per feature
  // One episode: the gripper moves 4 mm per step along (3, 4, 0) / 5 for 10 steps, then rests.
  EpisodeData e;
  e.n = 20;
  e.state.assign(static_cast<size_t>(e.n) * kStateDim, 0.0f);
  for (int64_t t = 0; t < e.n; ++t) {
    const double s = 0.004 * static_cast<double>(std::min<int64_t>(t, 10));
    e.state[t * kStateDim + 0] = static_cast<float>(0.1 + 0.6 * s);
    e.state[t * kStateDim + 1] = static_cast<float>(-0.1 + 0.8 * s);
    e.state[t * kStateDim + 2] = 0.7f;
  }
  const std::vector<EpisodeData> eps{e};
  const int B = 6;
  std::vector<Window> w(B, Window{0, 0, 20});
  std::vector<std::vector<int>> po = {{0, 3}, {5, 9}, {12, 15}, {18, 19}, {1, 11}, {2, 7}};
  auto draw = [&](double along, uint64_t* next) {
    spec.config.common().noise_along = along;
    Rng rng(4);
    torch::Tensor n = InputNoise(spec, B, 2, rng);
    ScaleNoiseAlongMotion(spec, eps, w, po, &n);
    *next = rng.NextU64();
    return n;
  };
  uint64_t n1 = 0, n0 = 0, nh = 0;
  const torch::Tensor full = draw(1.0, &n1), none = draw(0.0, &n0), half = draw(0.5, &nh);
  CHECK(n1 == n0);  // draws nothing: the same stream
  CHECK(n1 == nh);
  const auto a = full.accessor<float, 3>(), z = none.accessor<float, 3>(), h = half.accessor<float, 3>();
  const auto& sd = spec.norm.std;
  const double dir[3] = {0.6, 0.8, 0.0};
  int moving = 0, resting = 0;
  for (int i = 0; i < B; ++i)
    for (int j = 0; j < 2; ++j) {
      const int t = po[i][j];
      for (int k = 3; k < F; ++k) CHECK(z[i][j][k] == a[i][j][k]);  // only the position changes
      double along_full = 0, along_none = 0, along_half = 0, across_full[3], across_none[3];
      for (int k = 0; k < 3; ++k) {
        along_full += double(a[i][j][k]) * sd[k] * dir[k];
        along_none += double(z[i][j][k]) * sd[k] * dir[k];
        along_half += double(h[i][j][k]) * sd[k] * dir[k];
      }
      for (int k = 0; k < 3; ++k) {
        across_full[k] = double(a[i][j][k]) * sd[k] - along_full * dir[k];
        across_none[k] = double(z[i][j][k]) * sd[k] - along_none * dir[k];
      }
      if (t < 10) {  // moving (step t to t + 1 is 4 mm)
        ++moving;
        CHECK(std::abs(along_full) > 1e-4);
        CHECK(along_none == Approx(0.0).margin(1e-6));
        CHECK(along_half == Approx(0.5 * along_full).margin(1e-6));
        for (int k = 0; k < 3; ++k) CHECK(across_none[k] == Approx(across_full[k]).margin(1e-6));
      } else {  // at rest (the last step looks back one): untouched
        ++resting;
        for (int k = 0; k < 3; ++k) CHECK(z[i][j][k] == a[i][j][k]);
      }
    }
  CHECK(moving >= 4);
  CHECK(resting >= 4);
}

TEST_CASE("gain_near_m: a model whose labels were magnified near the block executes its pose offsets at 1 / the gain of the observed distance") {
  Data& d = Shared();
  const Run near = TrainTiny(d.dir.path, "gain_near", Method::kGcbc, d.play, 20, 1, ObsKind::kState, {},
                             "\"max_target_m\": 0.0, \"label_gain\": 4.0, \"gain_near_m\": 0.1");
  auto run = [&](const PolicyOptions& o) {
    auto p = LoadPolicies(near.dir, o)->Make();
    p->Reset(TinyGoal(), 7);
    std::vector<robot::Action> a;
    for (int t = 0; t < 12; ++t) a.push_back(p->Act(TinyObs(t, 0.005 * t)));
    return a;
  };
  PolicyOptions def, raw_pos;
  raw_pos.target_gain = 1.0;  // pg-eval's override: the position as drawn
  const auto g = run(def), raw = run(raw_pos);
  const robot::ActionBounds& b = robot::Bounds();
  int partial = 0;
  for (size_t t = 0; t < g.size(); ++t) {
    const auto o = TinyObs(static_cast<int64_t>(t), 0.005 * t).state;
    // The gripper is 0.18-0.2 m from the block (at 0, 0, 0.75): between 1 and 2 x 0.1 m.
    const double dist = std::sqrt(o[0] * o[0] + 0.1 * 0.1 + 0.15 * 0.15);
    const double gain = GainAt(4.0, 0.1, dist);
    if (gain > 1.0 && gain < 4.0) ++partial;
    for (int k = 0; k < 3; ++k)
      CHECK(g[t][k] == Approx(std::clamp(o[k] + (raw[t][k] - o[k]) / gain, b.lo[k], b.hi[k])).margin(1e-6));
    for (int k = 3; k < kActionDim; ++k) CHECK(g[t][k] == raw[t][k]);  // the override is the position's only
  }
  CHECK(partial == static_cast<int>(g.size()));
}

TEST_CASE("noise_cond: the level scales each sample's input noise and is the policy's input - off, the default's bytes") {
  Data& d = Shared();
  const std::string noise = ", \"state_noise\": 0.1";
  const std::string off = ModelBytes("nc_off", Method::kGcbc, noise);
  CHECK(off == ModelBytes("nc_zero", Method::kGcbc, noise + ", \"noise_cond\": 0, \"noise_level\": 0.5"));
  CHECK(off != ModelBytes("nc_on", Method::kGcbc, noise + ", \"noise_cond\": 1"));
  // The policy reads one more input: the level it is told its state has.
  const Run r = TrainTiny(d.dir.path, "nc_policy", Method::kLmp, d.play, 20, 1, ObsKind::kState, {},
                          "\"state_noise\": 0.1, \"noise_cond\": 1");
  Net net = LoadNet(r.dir);
  NetSpec plain_spec = net->spec();
  plain_spec.config.common().noise_cond = 0;
  CHECK(net->spec().policy_in() == plain_spec.policy_in() + 1);
  auto run = [&](double level) {
    PolicyOptions o;
    o.noise_level = level;
    auto p = LoadPolicies(r.dir, o)->Make();
    p->Reset(TinyGoal(), 7);
    std::vector<robot::Action> a;
    for (int t = 0; t < 8; ++t) a.push_back(p->Act(TinyObs(t, 0.005 * t)));
    return a;
  };
  const auto clean = run(0.0), same = run(0.0), noised = run(1.0);
  bool differs = false;
  for (size_t t = 0; t < clean.size(); ++t) {
    for (int k = 0; k < kActionDim; ++k) CHECK(clean[t][k] == same[t][k]);
    for (int k = 0; k < kActionDim; ++k) differs = differs || clean[t][k] != noised[t][k];
  }
  CHECK(differs);
  // Without input noise there is no level to condition on.
  AnyConfig c = DefaultConfig(Method::kGcbc);
  c.common().noise_cond = 1;
  c.common().state_noise = 0.0;
  CHECK_THROWS_WITH(ValidateConfig(c, "my.json"), Catch::Contains("noise_cond"));
}

TEST_CASE("A policy acts on one OpenMP thread and leaves the calling thread's setting as it found it") {
  // OpenBLAS (OpenMP build) threads a product by the calling thread's omp_get_max_threads(): on a
  // rollout worker that is the core count unless set. The step's actions must not depend on it,
  // and the caller's setting (pg-train trains on the thread it validates on) must survive a step.
  Data& d = Shared();
  const Run r = TrainTiny(d.dir.path, "omp_policy", Method::kLmp, d.play, 10);
  auto act = [&](int omp_threads) {
    std::vector<robot::Action> a;
    int after_reset = 0, after_act = 0, inside = 0;
    std::thread t([&] {
      omp_set_num_threads(omp_threads);
      auto p = LoadPolicies(r.dir, PolicyOptions())->Make();
      p->Reset(TinyGoal(), 5);
      after_reset = omp_get_max_threads();
      for (int k = 0; k < 6; ++k) a.push_back(p->Act(TinyObs(k, 0.005 * k)));
      after_act = omp_get_max_threads();
      inside = PolicyStepOmpThreads();
    });
    t.join();
    CHECK(after_reset == omp_threads);
    CHECK(after_act == omp_threads);
    CHECK(inside == 1);  // the step itself ran on one OpenMP thread
    return a;
  };
  const auto one = act(1), three = act(3);
  for (size_t k = 0; k < one.size(); ++k)
    for (int i = 0; i < kActionDim; ++i) CHECK(one[k][i] == three[k][i]);
}
