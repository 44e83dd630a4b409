// Opposite tasks (open/close door and drawer, rotate left/right, sweep left/right, put into / pull
// out of the shelf) never both pass. The old test drew random states and could not fail for
// open/close with any thresholds it used; this one
//  - builds, for every pair, transitions that satisfy each side (threshold-boundary grids,
//    stationary transitions, random ones) and requires that there are positives on both sides and
//    that no transition satisfies both;
//  - runs the same check with thresholds broken on purpose and requires it to report violations
//    (so the check can fail);
//  - runs expert demos of every such task and checks they fail the opposite.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <map>

#include "tasks/experts.h"
#include "tasks/snapshots.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;
using test::Base;
using test::Block;
using test::Door;
using test::Drawer;

namespace {

struct Transition {
  Snapshot start, goal, now;
};

const std::vector<std::pair<Task, Task>> kOpposites = {
    {Task::kOpenSliding, Task::kCloseSliding}, {Task::kOpenDrawer, Task::kCloseDrawer},
    {Task::kRotateLeft, Task::kRotateRight},   {Task::kSweepLeft, Task::kSweepRight},
    {Task::kPutIntoShelf, Task::kPullOutOfShelf}};

// Transitions for every pair: the paper's protocol (goal = the final state) and a separate goal.
std::vector<Transition> Transitions() {
  std::vector<Transition> out;
  auto add = [&](const Snapshot& a, const Snapshot& z) { out.push_back({a, z, z}); };
  const Snapshot b = Base();
  // Articulations: every pair of open amounts on a grid that straddles each threshold, incl. equal
  // (stationary) pairs.
  const std::vector<double> grid = {0.0, 0.1, 0.2, 0.24, 0.25, 0.26, 0.3, 0.4, 0.5, 0.6, 0.7, 0.74, 0.75,
                                    0.76, 0.8, 0.9, 1.0};
  for (double u : grid)
    for (double v : grid) {
      add(Door(b, u), Door(b, v));
      add(Drawer(b, u), Drawer(b, v));
    }
  // Rotations of a flat block on the desk: turns from -180 to 180 degrees in 5-degree steps, in
  // place and moved a little.
  Rng rng(91);
  for (int deg = -180; deg <= 180; deg += 5)
    for (int k = 0; k < 3; ++k) {
      const double h0 = rng.Uniform(-M_PI, M_PI), turn = deg * M_PI / 180;
      const Snapshot a = Block(b, -0.15, -0.05, b.obs[10], 0, 0, h0);
      add(a, Block(b, -0.15 + 0.03 * k, -0.05, b.obs[10], 0, 0, WrapAngle(h0 + turn)));
    }
  // Sweeps: displacements from -25 to 25 cm in 1 cm steps (0 = stationary), goal at the end or
  // at the intended distance.
  for (int cm = -25; cm <= 25; ++cm) {
    const Snapshot a = Block(b, 0.0, -0.05, b.obs[10]);
    const Snapshot z = Block(b, cm / 100.0, -0.05 + rng.Uniform(-0.02, 0.02), b.obs[10]);
    add(a, z);
    out.push_back({a, Block(b, cm / 100.0 + rng.Uniform(-0.03, 0.03), -0.05, b.obs[10]), z});
  }
  // Block regions: every pair of desk, shelf, drawer and held-in-the-air positions.
  const std::vector<Snapshot> places = {
      b, Block(b, 0.2, -0.1, b.obs[10]), Block(b, -0.2, 0.19, kShelfZ + kBlockHalfShort),
      Block(b, 0.3, 0.2, kShelfZ + kBlockHalfShort), Drawer(Block(b, 0.26, -0.28, kDrawerBottomZ + kBlockHalfShort), 1.0),
      Block(b, -0.2, 0.19, 0.95), Block(b, -0.1, 0.0, 0.80)};
  for (const auto& p : places)
    for (const auto& q : places) add(p, q);
  // Random states everywhere (the old test's distribution).
  for (int i = 0; i < 2000; ++i) {
    auto random = [&] {
      Snapshot s = Block(b, rng.Uniform(-0.4, 0.4), rng.Uniform(-0.18, 0.25),
                         rng.Bernoulli(0.5) ? b.obs[10] : kShelfZ + kBlockHalfShort, 0, 0, rng.Uniform(-M_PI, M_PI));
      return Drawer(Door(s, rng.Uniform()), rng.Uniform());
    };
    add(random(), random());
  }
  return out;
}

struct PairResult {
  int first = 0, second = 0, both = 0;  // transitions passing the first, the second, both
};

std::map<Task, PairResult> Check(const std::vector<Transition>& ts, const Thresholds& th) {
  std::map<Task, PairResult> r;
  for (const auto& [p, q] : kOpposites) {
    PairResult& pr = r[p];
    for (const auto& t : ts) {
      const bool a = Success(p, t.start, t.goal, t.now, th), b = Success(q, t.start, t.goal, t.now, th);
      pr.first += a;
      pr.second += b;
      pr.both += a && b;
    }
  }
  return r;
}

}  // namespace

TEST_CASE("opposite tasks: no constructed transition satisfies both", "[tasks][opposite]") {
  const auto ts = Transitions();
  const auto r = Check(ts, Thresholds());
  for (const auto& [p, q] : kOpposites) {
    const PairResult& pr = r.at(p);
    INFO(Name(p) << " / " << Name(q) << ": " << pr.first << " / " << pr.second << " pass, " << pr.both << " both");
    // Not vacuous: each side has positives among the transitions.
    CHECK(pr.first >= 5);
    CHECK(pr.second >= 5);
    CHECK(pr.both == 0);
  }
}

TEST_CASE("opposite tasks: the check reports broken thresholds", "[tasks][opposite]") {
  const auto ts = Transitions();
  SECTION("open/close without the must-have-moved rule and overlapping open/closed bounds") {
    Thresholds th;
    th.moved_at_least = 0.0;
    th.closed_at_most = 0.8;
    const auto r = Check(ts, th);
    CHECK(r.at(Task::kOpenSliding).both > 0);
    CHECK(r.at(Task::kOpenDrawer).both > 0);
  }
  SECTION("open/close with the movement rule ignoring direction and loose bounds") {
    Thresholds th;
    th.moved_at_least = -1.0;  // a sign error: any movement (or none) counts
    th.opened_at_least = 0.2;
    const auto r = Check(ts, th);
    CHECK(r.at(Task::kOpenSliding).both > 0);
    CHECK(r.at(Task::kOpenDrawer).both > 0);
  }
  SECTION("rotation without a minimum turn") {
    Thresholds th;
    th.rotate_min_rad = -M_PI;
    CHECK(Check(ts, th).at(Task::kRotateLeft).both > 0);
  }
  SECTION("sweep without a minimum displacement") {
    Thresholds th;
    th.sweep_min_m = -1.0;
    CHECK(Check(ts, th).at(Task::kSweepLeft).both > 0);
  }
  SECTION("the shipped thresholds pass the same check") {
    const auto r = Check(ts, Thresholds());
    for (const auto& [p, q] : kOpposites) CHECK(r.at(p).both == 0);
  }
}

TEST_CASE("opposite tasks: expert demos of a task fail its opposite", "[tasks][opposite][experts]") {
  robot::Controller c(test::ShippedModel());
  Experts ex(c);
  physics::World w(c.model_ptr()), scratch(c.model_ptr());
  for (const auto& [p, q] : kOpposites)
    for (const auto& [t, opp] : {std::pair<Task, Task>{p, q}, std::pair<Task, Task>{q, p}})
      for (int i = 0; i < 2; ++i) {
        Rng rng(700 + i);
        const physics::State s0 = ex.SampleStart(t, rng, &scratch);
        const Snapshot a = Snap(c, s0);
        Snapshot goal;
        auto actions = robot::Interpolate(c.HoldAction(s0), ex.Plan(t, a, rng, &goal), c.model().control_hz);
        w.SetState(s0);
        for (const auto& act : actions) c.Step(&w, act);
        const Snapshot z = Snap(c, w.GetState());
        INFO(Name(t) << " demo " << i);
        CHECK(Success(t, a, goal, z));
        CHECK(Success(t, a, z, z));  // the demo's final state as the goal
        CHECK_FALSE(Success(opp, a, z, z));
        CHECK_FALSE(Success(opp, a, goal, z));
      }
}
