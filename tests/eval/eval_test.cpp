// pg-eval / pg-robustness as processes: the protocol on ground truth, thread-count invariance,
// shards merged = one run, one rollout re-run from its job, bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <sstream>

#include "core/error.h"
#include "hardening/disk.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

std::string Eval(const std::string& args) { return std::string(PG_EVAL_EXE) + " " + args; }

// One test demo per task (the instances), collected once.
const std::string& Experts() {
  static test::TempDir dir;
  static const std::string path = [] {
    const std::string p = (dir.path / "expert.h5").string();
    const auto r = test::Run(std::string(PG_COLLECT_EXE) + " expert --demos 0 --val 0 --test 1 --seed 4 --threads 2 --out " + p);
    if (r.exit_code != 0) throw Error("pg-collect failed: " + r.err);
    return p;
  }();
  return path;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("pg-eval: the demo's own actions replayed from its stored start pass every checker", "[eval][protocol]") {
  test::TempDir dir;
  const auto r = test::Run(Eval("--models builtin:replay --tasks " + Experts() + " --threads 2 --out " + dir.path.string()));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto recs = Lines(test::ReadBytes((dir.path / "records.csv").string()));
  REQUIRE(recs.size() == 1 + 18);
  for (size_t i = 1; i < recs.size(); ++i) {
    INFO(recs[i]);
    CHECK(recs[i].find(",1,1,") != std::string::npos);  // success, success at the end
  }
  CHECK(r.out.find("| Demo replay | labeled | state | **100.0** |") != std::string::npos);
  for (const char* f : {"results.md", "summary.csv", "results.json", "config.json", "models.json"})
    CHECK(fs::exists(dir.path / f));
}

TEST_CASE("pg-eval: identical records for every thread count, shards merged equal one run, a job re-runs exactly",
          "[eval][determinism]") {
  test::TempDir dir;
  const std::string common = "--models builtin:random builtin:replay --tasks " + Experts() + " --horizon 40 --levels 0 0.1";
  const fs::path a = dir.path / "a", b = dir.path / "b", s0 = dir.path / "s0", s1 = dir.path / "s1", m = dir.path / "m";
  for (const auto& [out, extra] : std::vector<std::pair<fs::path, std::string>>{
           {a, "--threads 1"}, {b, "--threads 2"}, {s0, "--threads 2 --shard 0/2"}, {s1, "--threads 1 --shard 1/2"}}) {
    const auto r = test::Run(Eval(common + " " + extra + " --out " + out.string()));
    INFO(extra << ": " << r.err);
    REQUIRE(r.exit_code == 0);
  }
  const std::string ra = test::ReadBytes((a / "records.csv").string());
  CHECK(Lines(ra).size() == 1 + 2 * 2 * 18);
  CHECK(ra == test::ReadBytes((b / "records.csv").string()));
  CHECK(test::ReadBytes((a / "results.md").string()) == test::ReadBytes((b / "results.md").string()));
  // Parts hold half the rollouts each; merged they are the one run.
  CHECK(Lines(test::ReadBytes((s0 / "records.csv").string())).size() == 1 + 36);
  const auto mr = test::Run(Eval("--merge " + s0.string() + " " + s1.string() + " --out " + m.string()));
  INFO(mr.err);
  REQUIRE(mr.exit_code == 0);
  CHECK(test::ReadBytes((m / "records.csv").string()) == ra);
  CHECK(test::ReadBytes((m / "results.md").string()) == test::ReadBytes((a / "results.md").string()));
  // A part missing: refused.
  const auto bad = test::Run(Eval("--merge " + s0.string() + " --out " + (dir.path / "m2").string()));
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("missing") != std::string::npos);
  // One rollout, re-run alone from its job index, gives the same record (final state hash included).
  const auto lines = Lines(ra);
  for (int job : {5, 40, 71}) {
    const auto j = test::Run(Eval(common + " --job " + std::to_string(job) + " --out " + (dir.path / "job").string()));
    INFO(j.err);
    REQUIRE(j.exit_code == 0);
    const auto jl = Lines(j.out);
    REQUIRE(jl.size() == 2);
    CHECK(jl[1] == lines[job + 1]);
  }
}

TEST_CASE("pg-eval --video: the same videos and contact sheets for every thread count", "[eval][video][determinism]") {
  test::TempDir dir;
  const std::string common = "--models builtin:replay builtin:random --tasks " + Experts() +
                             " --only push_red,open_drawer --horizon 30 --video 1 --video-size 32";
  const fs::path a = dir.path / "a", b = dir.path / "b";
  for (const auto& [out, extra] : std::vector<std::pair<fs::path, std::string>>{{a, "--threads 1"}, {b, "--threads 2"}}) {
    const auto r = test::Run(Eval(common + " " + extra + " --out " + out.string()));
    INFO(extra << ": " << r.err);
    REQUIRE(r.exit_code == 0);
  }
  auto listing = [](const fs::path& d) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d / "videos")) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const auto names = listing(a);
  CHECK(names == listing(b));
  // 2 models x 2 tasks x 1 video, and a sheet per model.
  CHECK(std::count_if(names.begin(), names.end(), [](const std::string& n) { return n.size() > 4 && n.substr(n.size() - 4) == ".mp4"; }) == 4);
  for (const auto& n : names) {
    INFO(n);
    CHECK(test::ReadBytes((a / "videos" / n).string()) == test::ReadBytes((b / "videos" / n).string()));
  }
  CHECK(fs::exists(a / "videos" / "sheet_replay_0.png"));
}

TEST_CASE("pg-robustness: levels 0 to --max-perturb, the plots, and the same perturbation for every model", "[eval][robustness]") {
  test::TempDir dir;
  const auto r = test::Run(std::string(PG_ROBUSTNESS_EXE) + " --models builtin:replay builtin:random --tasks " + Experts() +
                           " --horizon 30 --max-perturb 0.2 --step 0.1 --threads 2 --out " + dir.path.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::file_size(dir.path / "robustness.png") > 1000);
  CHECK(fs::file_size(dir.path / "robustness_per_task.png") > 1000);
  CHECK(r.out.find("| 0 m | 0.1 m | 0.2 m |") != std::string::npos);
  // Records: achieved perturbation (column 14) is identical for the two models at each (level, demo).
  const auto lines = Lines(test::ReadBytes((dir.path / "records.csv").string()));
  REQUIRE(lines.size() == 1 + 3 * 2 * 18);
  auto col = [](const std::string& l, int c) {
    std::stringstream ss(l);
    std::string x;
    for (int i = 0; i <= c; ++i) std::getline(ss, x, ',');
    return x;
  };
  for (int level = 0; level < 3; ++level)
    for (int i = 0; i < 18; ++i) {
      const std::string& a = lines[1 + level * 36 + i];
      const std::string& b = lines[1 + level * 36 + 18 + i];
      CHECK(col(a, 13) == col(b, 13));
      if (level > 0) CHECK(std::stod(col(a, 13)) > 0.05);
    }
}

TEST_CASE("pg-eval: bad input gives one line and exit 2", "[eval][bad-input]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string();
  REQUIRE(test::Run(std::string(PG_COLLECT_EXE) + " play --minutes 0.1 --slot-minutes 0.1 --threads 1 --out " + play).exit_code == 0);
  const std::string out = " --out " + (dir.path / "o").string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--models builtin:replay --tasks " + play, "must be an expert set"},
      {"--models builtin:replay --tasks " + Experts() + " --split val", "/mask/val: no such split"},
      {"--models builtin:nothing --tasks " + Experts(), "unknown built-in model"},
      {"--models " + (dir.path / "nope").string() + " --tasks " + Experts(), "not a model directory"},
      {"--models builtin:replay --tasks " + (dir.path / "missing.h5").string(), "missing.h5"},
      {"--models builtin:replay --tasks " + Experts() + " --shard 2/2", "--shard"},
      {"--models builtin:replay --tasks " + Experts() + " --levels 0 -0.1", "--levels"},
      {"--models builtin:replay --tasks " + Experts() + " --horizon 0", "horizon"},
  };
  for (const auto& c : cases) {
    const auto r = test::Run(Eval(c.args + out));
    INFO(c.args << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

#include "eval/evaluate.h"

TEST_CASE("records.csv: model paths with commas, quotes and line breaks survive a round trip", "[eval][records]") {
  std::vector<eval::RolloutRecord> rs(3);
  const std::vector<std::string> names = {"runs/a,b/lmp_s1", "runs/\"quoted\"/gcbc", "runs/two\nlines"};
  for (size_t i = 0; i < rs.size(); ++i) {
    rs[i].job = static_cast<int64_t>(i);
    rs[i].model = names[i];
    rs[i].method = "lmp";
    rs[i].task = "push_red";
    rs[i].demo = "demo_" + std::to_string(i);
    rs[i].demo_index = static_cast<int>(i);
    rs[i].perturb_m = 0.05 * static_cast<double>(i);
    rs[i].seed = 12345678901234567ull + i;
    rs[i].success = i % 2 == 0;
    rs[i].first_success = rs[i].success ? 17 : -1;
    rs[i].steps = 300;
    rs[i].final_hash = 0xabcdef0123456789ull - i;
  }
  const std::string csv = eval::RecordsCsv(rs);
  const auto back = eval::ParseRecordsCsv(csv, "r.csv");
  REQUIRE(back.size() == rs.size());
  for (size_t i = 0; i < rs.size(); ++i) {
    CHECK(back[i].model == rs[i].model);
    CHECK(back[i].job == rs[i].job);
    CHECK(back[i].perturb_m == rs[i].perturb_m);
    CHECK(back[i].seed == rs[i].seed);
    CHECK(back[i].success == rs[i].success);
    CHECK(back[i].final_hash == rs[i].final_hash);
  }
  // A damaged file still fails in one line naming the file and the line.
  try {
    eval::ParseRecordsCsv(csv.substr(0, csv.size() - 20) + "\"unterminated\n", "r.csv");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).rfind("r.csv:", 0) == 0);
  }
}

namespace {
// Every file of an evaluation directory and its bytes.
std::map<std::string, std::string> DirFiles(const fs::path& d) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(d))
    if (e.is_regular_file()) m[e.path().filename().string()] = test::ReadBytes(e.path().string());
  return m;
}
}  // namespace

TEST_CASE("pg-eval writes its directory as one set: a shard run leaves no older reports beside its records",
          "[eval][hardening16]") {
  test::TempDir dir;
  const std::string args = "--models builtin:replay --tasks " + Experts() + " --horizon 40 --threads 1 --out " + dir.path.string();
  REQUIRE(test::Run(Eval(args)).exit_code == 0);
  REQUIRE(fs::exists(dir.path / "results.json"));
  const auto r = test::Run(Eval(args + " --shard 0/2"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // The shard's records and config; the first run's reports would describe other records.
  CHECK(fs::exists(dir.path / "records.csv"));
  CHECK(fs::exists(dir.path / "config.json"));
  for (const char* f : {"results.md", "summary.csv", "results.json"}) CHECK_FALSE(fs::exists(dir.path / f));
  CHECK(test::ReadBytes((dir.path / "config.json").string()).find("\"shard\": \"0/2\"") != std::string::npos);
}

TEST_CASE("pg-eval on a full disk: exit 2, and the directory still holds the previous run, whole", "[eval][hardening16]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  const fs::path out = disk.dir / "ev";
  const std::string args = "--models builtin:replay --tasks " + Experts() + " --horizon 40 --threads 1 --out " + out.string();
  REQUIRE(test::Run(Eval(args)).exit_code == 0);
  const auto before = DirFiles(out);
  REQUIRE(before.count("results.json"));
  disk.Fill(6 << 10);  // room for some of the new files, not all
  const auto r = test::Run(Eval(args + " --seed 5"));
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("No space left on device") != std::string::npos);
  fs::remove(disk.dir / "filler");
  CHECK(DirFiles(out) == before);
}

#include "eval/models.h"
#include "rollout/agents.h"

TEST_CASE("eval::LoadAgent reads a model directory only through the loader it is given", "[eval][models]") {
  test::TempDir d;
  // Built-ins need no loader.
  CHECK(eval::LoadAgent("builtin:random").info.method == "random");
  CHECK(eval::LoadAgent("builtin:replay").factory == nullptr);
  CHECK_THROWS_WITH(eval::LoadAgent("builtin:walk"), Catch::Contains("unknown built-in"));
  // A directory without a loader is refused, naming it.
  CHECK_THROWS_WITH(eval::LoadAgent(d.path.string()), Catch::StartsWith(d.path.string()) && Catch::Contains("cannot load trained"));
  CHECK_THROWS_WITH(eval::LoadAgent((d.path / "missing").string()), Catch::Contains("not a model directory"));
  // With one, the loader's model is what is evaluated; TrainedModel derives the labels.
  int calls = 0;
  const eval::AgentLoader loader = [&](const std::string& dir) {
    ++calls;
    return eval::TrainedAgent(dir, "gcbc", "state", 0, 7,
                              std::make_shared<rollout::FunctionFactory>([] { return std::make_unique<rollout::RandomPolicy>(); }));
  };
  const eval::Agent m = eval::LoadAgent(d.path.string(), loader);
  CHECK(calls == 1);
  CHECK(m.info.dir == d.path.string());
  CHECK(m.info.label == "Play-GCBC");
  CHECK(m.info.labels == "unlabeled");
  CHECK(m.info.goal_conditioned);
  CHECK(m.info.train_seed == 7);
  CHECK(m.factory != nullptr);
  CHECK(eval::TrainedAgent("x", "mtbc", "state", 0, 0, nullptr).info.labels == "labeled");
}

TEST_CASE("eval::Validate names the option that is out of range", "[eval][options]") {
  eval::EvalOptions o;
  CHECK_NOTHROW(eval::Validate(o));
  auto bad = [](auto change) {
    eval::EvalOptions x;
    change(x);
    return x;
  };
  CHECK_THROWS_WITH(eval::Validate(bad([](auto& x) { x.horizon = 0; })), Catch::StartsWith("horizon:"));
  CHECK_THROWS_WITH(eval::Validate(bad([](auto& x) { x.threads = 0; })), Catch::StartsWith("threads:"));
  CHECK_THROWS_WITH(eval::Validate(bad([](auto& x) { x.shard = 2, x.shards = 2; })), Catch::StartsWith("shard:"));
  CHECK_THROWS_WITH(eval::Validate(bad([](auto& x) { x.levels = {}; })), Catch::StartsWith("levels:"));
  CHECK_THROWS_WITH(eval::Validate(bad([](auto& x) { x.levels = {0.1, 0.1}; })), Catch::Contains("twice"));
  CHECK_THROWS_WITH(eval::Validate(bad([](auto& x) { x.levels = {std::nan("")}; })), Catch::Contains("finite"));
  // RunEvaluation refuses them before any rollout (no model, no instance needed to get there).
  CHECK_THROWS_WITH(eval::RunEvaluation(nullptr, {}, {}, bad([](auto& x) { x.horizon = 0; })), Catch::StartsWith("horizon:"));
}

#include "eval/instances.h"
#include "rollout/env.h"

TEST_CASE("eval: an instance holds its demo's learner states - the goal carries them only with plan_from_demo", "[eval][protocol]") {
  const robot::Controller c(test::ShippedModel());
  const std::vector<eval::TaskInstance> insts = eval::LoadInstances(Experts(), "test", c);
  REQUIRE(insts.size() == 18);
  for (const auto& inst : insts) {
    INFO(inst.demo);
    REQUIRE(inst.demo_states.size() == static_cast<size_t>(inst.demo_steps) + 1);
    // First: the stored start's observation; last: the goal's.
    const auto first = rollout::StateVector(rollout::ObservationOf(c, inst.start, 0));
    CHECK(static_cast<bool>(inst.demo_states.front() == first));
    CHECK(static_cast<bool>(inst.demo_states.back() == rollout::StateVector(inst.goal_obs)));
    CHECK(static_cast<bool>(inst.demo_states.front() != inst.demo_states.back()));
  }
  eval::AgentInfo info;
  eval::EvalOptions o;
  CHECK(eval::MakeSpec(insts[0], info, 0.0, o).goal.demo_states.empty());
  o.plan_from_demo = true;
  CHECK(eval::MakeSpec(insts[0], info, 0.0, o).goal.demo_states == insts[0].demo_states);
}
