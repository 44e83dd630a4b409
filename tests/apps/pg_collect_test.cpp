// pg-collect as a process: thread-count invariance, atomic output, and expert sets that pass
// their own checkers and replay bit-exact.
#include <catch2/catch.hpp>

#include <csignal>
#include <fstream>
#include <sstream>
#include <set>
#include <thread>

#include "dataset/dataset.h"
#include "tasks/tasks.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

std::string Collect(const std::string& args) { return std::string(PG_COLLECT_EXE) + " " + args; }

std::string Bytes(const fs::path& p) { return test::ReadBytes(p.string()); }

tasks::Snapshot SnapAt(const dataset::Episode& e, int64_t t, bool next) {
  tasks::Snapshot s;
  const auto& obs = next ? e.next_obs_state : e.obs_state;
  for (int i = 0; i < 19; ++i) s.obs[i] = obs[t * 19 + i];
  // Lamps after the last action are not stored per step; the next step's "before" is the same.
  const int64_t lt = next ? std::min(t + 1, e.num_samples - 1) : t;
  for (int k = 0; k < 3; ++k) s.lights[k] = e.lights[lt * 3 + k];
  return s;
}

}  // namespace

TEST_CASE("pg-collect output is bit-identical for every thread count", "[apps][pg-collect][determinism]") {
  test::TempDir dir;
  for (const std::string kind : {"play --minutes 0.6 --slot-minutes 0.2", "random --minutes 0.3 --slot-minutes 0.1",
                                 "expert --demos 2 --val 1 --test 0 --tasks push_green,sweep_left,close_drawer"}) {
    const std::string a = (dir.path / "a.h5").string(), b = (dir.path / "b.h5").string();
    const auto ra = test::Run(Collect(kind + " --seed 5 --threads 1 --out " + a));
    const auto rb = test::Run(Collect(kind + " --seed 5 --threads 3 --out " + b));
    INFO(kind << "\n" << ra.err << rb.err);
    REQUIRE(ra.exit_code == 0);
    REQUIRE(rb.exit_code == 0);
    CHECK(Bytes(a) == Bytes(b));
    const auto rc = test::Run(Collect(kind + " --seed 6 --threads 2 --out " + b));
    CHECK(Bytes(a) != Bytes(b));  // and the seed matters
  }
}

TEST_CASE("the first M minutes of a play collection are the collection of M minutes (same seed)", "[apps][pg-collect][ablation]") {
  // What the data ablation relies on: slots are seeded independently, so a shorter collection
  // is a prefix of a longer one.
  test::TempDir dir;
  const std::string a = (dir.path / "a.h5").string(), b = (dir.path / "b.h5").string();
  REQUIRE(test::Run(Collect("play --minutes 0.2 --slot-minutes 0.1 --seed 9 --threads 2 --out " + a)).exit_code == 0);
  REQUIRE(test::Run(Collect("play --minutes 0.4 --slot-minutes 0.1 --seed 9 --threads 2 --out " + b)).exit_code == 0);
  const dataset::Dataset short_set = dataset::ReadDataset(a), long_set = dataset::ReadDataset(b);
  REQUIRE(short_set.episodes.size() >= 2);
  REQUIRE(long_set.episodes.size() > short_set.episodes.size());
  for (size_t i = 0; i < short_set.episodes.size(); ++i) {
    const auto& x = short_set.episodes[i];
    const auto& y = long_set.episodes[i];
    INFO(x.name);
    CHECK(x.actions == y.actions);
    CHECK(x.obs_state == y.obs_state);
    CHECK(x.keyframe_states == y.keyframe_states);
  }
}

TEST_CASE("a pg-collect killed while writing its output leaves no file under the final name", "[apps][pg-collect][atomic]") {
  test::TempDir dir;
  const fs::path out = dir.path / "play.h5";
  // The writer opens its temporary only after collecting: poll for it and kill while it grows.
  const std::string cmd =
      Collect("play --minutes 6 --slot-minutes 1 --threads 2 --out " + out.string()) + " > /dev/null 2>&1 & echo $!";
  const auto r = test::Run(cmd);
  const int pid = std::stoi(r.out);
  const fs::path tmp = out.string() + ".tmp." + std::to_string(pid);
  bool killed_mid_write = false;
  for (int i = 0; i < 60000 && test::Running(pid); ++i) {
    std::error_code ec;
    if (fs::exists(tmp, ec) && fs::file_size(tmp, ec) > 0) {
      killed_mid_write = ::kill(pid, SIGKILL) == 0;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  for (int i = 0; i < 500 && test::Running(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(killed_mid_write);  // the kill landed while the temporary was being written
  CHECK_FALSE(fs::exists(out));
  CHECK(fs::exists(tmp));     // SIGKILL cannot clean up; the temporary has its own name
  // A rerun to the same name completes and is readable.
  const auto again = test::Run(Collect("play --minutes 0.2 --slot-minutes 0.2 --threads 1 --out " + out.string()));
  INFO(again.err);
  REQUIRE(again.exit_code == 0);
  CHECK(dataset::DatasetReader(out.string()).total() == 360);
}

TEST_CASE("a fresh expert set: every demo passes its checker and replays bit-exact", "[apps][pg-collect][experts]") {
  test::TempDir dir;
  const std::string out = (dir.path / "expert.h5").string();
  const auto r = test::Run(Collect("expert --demos 1 --val 0 --test 0 --seed 11 --out " + out));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const dataset::Dataset d = dataset::ReadDataset(out);
  REQUIRE(d.episodes.size() == tasks::AllTasks().size());
  std::set<std::string> seen;
  for (const auto& e : d.episodes) {
    const tasks::Task t = tasks::FromName(e.task);
    seen.insert(e.task);
    const tasks::Snapshot start = SnapAt(e, 0, false), end = SnapAt(e, e.num_samples - 1, true);
    INFO(e.name << " " << e.task);
    // The paper's protocol: the demonstration's final state is the goal.
    CHECK(tasks::Success(t, start, end, end));
    const auto v = test::Run(std::string(PG_SIM_EXE) + " --replay " + out + " --episode " + e.name + " --verify");
    CHECK(v.exit_code == 0);
  }
  CHECK(seen.size() == tasks::AllTasks().size());
}
