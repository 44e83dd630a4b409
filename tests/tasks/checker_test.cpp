// Task checkers on constructed states (positive and negative), opposites against each other, and
// the experts' own demonstrations.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "tasks/experts.h"
#include "tasks/thresholds.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;

namespace {

Snapshot Base() {
  Snapshot s;
  s.obs.fill(0);
  s.obs[0] = 0, s.obs[1] = -0.03, s.obs[2] = 0.75;
  s.obs[6] = s.obs[7] = 0.04;
  s.obs[8] = -0.15, s.obs[9] = -0.05, s.obs[10] = kDeskTopZ + kBlockHalfShort;  // flat on the desk
  return s;
}
Snapshot Block(Snapshot s, double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  s.obs[8] = x, s.obs[9] = y, s.obs[10] = z, s.obs[11] = roll, s.obs[12] = pitch, s.obs[13] = yaw;
  return s;
}
Snapshot Upright(Snapshot s) { return Block(s, s.obs[8], s.obs[9], kDeskTopZ + kBlockHalfLong, 0, M_PI / 2, 0); }
Snapshot Door(Snapshot s, double v) { s.obs[14] = v; return s; }
Snapshot Drawer(Snapshot s, double v) { s.obs[15] = v; return s; }
bool Ok(Task t, const Snapshot& a, const Snapshot& b) { return Success(t, a, b, b); }

}  // namespace

TEST_CASE("pose predicates", "[tasks]") {
  const Snapshot flat = Base();
  CHECK(BlockFlat(flat));
  CHECK_FALSE(BlockUpright(flat));
  CHECK(BlockOnDesk(flat));
  CHECK_FALSE(BlockLifted(flat));
  const Snapshot up = Upright(flat);
  CHECK(BlockUpright(up));
  CHECK(BlockOnDesk(up));
  CHECK_FALSE(BlockFlat(up));
  CHECK(BlockLifted(Block(flat, -0.15, -0.05, 0.80)));
  CHECK_FALSE(BlockOnDesk(Block(flat, -0.15, -0.05, 0.80)));  // held in the air is not "on"
  CHECK(BlockInShelf(Block(flat, -0.2, 0.19, kShelfZ + kBlockHalfShort)));
  // Drawer interior moves with the drawer.
  const Snapshot in_drawer = Drawer(Block(flat, 0.26, -0.28, kDrawerBottomZ + kBlockHalfShort), 1.0);
  CHECK(BlockInDrawer(in_drawer));
  CHECK_FALSE(BlockInDrawer(Drawer(in_drawer, 0.0)));
  CHECK(WrapAngle(3 * M_PI) == Approx(M_PI));
  CHECK(WrapAngle(-M_PI / 2 - 2 * M_PI) == Approx(-M_PI / 2));
}

TEST_CASE("articulation tasks on constructed states", "[tasks]") {
  const Snapshot b = Base();
  CHECK(Ok(Task::kOpenSliding, b, Door(b, 0.9)));
  CHECK_FALSE(Ok(Task::kOpenSliding, b, Door(b, 0.6)));           // not open enough
  CHECK_FALSE(Ok(Task::kOpenSliding, Door(b, 0.8), Door(b, 0.9)));  // was open already
  CHECK(Ok(Task::kCloseSliding, Door(b, 1.0), Door(b, 0.1)));
  CHECK_FALSE(Ok(Task::kCloseSliding, Door(b, 1.0), Door(b, 0.4)));
  CHECK(Ok(Task::kOpenDrawer, b, Drawer(b, 0.8)));
  CHECK_FALSE(Ok(Task::kOpenDrawer, b, Drawer(b, 0.5)));
  CHECK(Ok(Task::kCloseDrawer, Drawer(b, 0.95), Drawer(b, 0.05)));
  CHECK_FALSE(Ok(Task::kCloseDrawer, Drawer(b, 0.95), b.obs[15] == 0 ? Drawer(b, 0.3) : b));
  Snapshot lit = b;
  lit.lights = {1, 0, 0};
  CHECK(Ok(Task::kPushRed, b, lit));
  CHECK_FALSE(Ok(Task::kPushGreen, b, lit));
  CHECK_FALSE(Ok(Task::kPushBlue, b, lit));
  CHECK(Ok(Task::kPushRed, lit, b));  // toggling off counts too
}

TEST_CASE("block tasks on constructed states", "[tasks]") {
  const Snapshot b = Base();
  // Grasps compare with the goal's block position.
  const Snapshot held = Block(b, -0.14, -0.05, 0.82);
  CHECK(Success(Task::kGraspFlat, b, held, held));
  CHECK_FALSE(Success(Task::kGraspFlat, b, held, Block(b, -0.14, -0.05, 0.70)));  // 12 cm short
  CHECK_FALSE(Success(Task::kGraspFlat, b, b, b));                                 // not lifted
  CHECK(Success(Task::kGraspUpright, Upright(b), held, held));
  // Grasp lift: from the drawer onto the desk.
  const Snapshot in_drawer = Drawer(Block(b, 0.26, -0.28, kDrawerBottomZ + kBlockHalfShort), 1.0);
  CHECK(Ok(Task::kGraspLift, in_drawer, Drawer(b, 1.0)));
  CHECK_FALSE(Ok(Task::kGraspLift, in_drawer, Drawer(Block(b, 0.26, -0.28, 0.8), 1.0)));
  CHECK_FALSE(Ok(Task::kGraspLift, b, b));
  // Sweep into the drawer.
  CHECK(Ok(Task::kSweepObject, Drawer(b, 1.0), in_drawer));
  CHECK_FALSE(Ok(Task::kSweepObject, in_drawer, in_drawer));
  // Knock over.
  CHECK(Ok(Task::kKnockObject, Upright(b), b));
  CHECK_FALSE(Ok(Task::kKnockObject, Upright(b), Upright(b)));
  CHECK_FALSE(Ok(Task::kKnockObject, b, b));  // was not upright
  // Rotation: heading of the long axis, signed.
  const Snapshot left = Block(b, -0.15, -0.05, b.obs[10], 0, 0, M_PI / 2);
  const Snapshot right = Block(b, -0.15, -0.05, b.obs[10], 0, 0, -M_PI / 2);
  CHECK(Ok(Task::kRotateLeft, b, left));
  CHECK(Ok(Task::kRotateRight, b, right));
  CHECK_FALSE(Ok(Task::kRotateLeft, b, Block(b, -0.15, -0.05, b.obs[10], 0, 0, M_PI / 6)));  // only 30 deg
  CHECK_FALSE(Ok(Task::kRotateLeft, b, Block(b, 0.05, -0.05, b.obs[10], 0, 0, M_PI / 2)));  // carried away
  // Sweeps: direction, distance and the goal's x.
  const Snapshot swept_left = Block(b, -0.30, -0.05, b.obs[10]);
  CHECK(Ok(Task::kSweepLeft, b, swept_left));
  CHECK_FALSE(Ok(Task::kSweepLeft, b, Block(b, -0.17, -0.05, b.obs[10])));  // 2 cm only
  CHECK_FALSE(Success(Task::kSweepLeft, b, swept_left, Block(b, -0.22, -0.05, b.obs[10])));  // 8 cm from goal
  CHECK(Ok(Task::kSweepRight, b, Block(b, 0.0, -0.05, b.obs[10])));
  // Shelf.
  const Snapshot shelf = Block(b, -0.2, 0.19, kShelfZ + kBlockHalfShort);
  CHECK(Ok(Task::kPutIntoShelf, b, shelf));
  CHECK(Ok(Task::kPullOutOfShelf, shelf, b));
  CHECK_FALSE(Ok(Task::kPutIntoShelf, b, Block(b, -0.2, 0.19, 0.95)));  // hovering above it
}

TEST_CASE("opposite tasks never both pass", "[tasks]") {
  const std::vector<std::pair<Task, Task>> opposites = {
      {Task::kOpenSliding, Task::kCloseSliding}, {Task::kOpenDrawer, Task::kCloseDrawer},
      {Task::kRotateLeft, Task::kRotateRight}, {Task::kSweepLeft, Task::kSweepRight},
      {Task::kPutIntoShelf, Task::kPullOutOfShelf}};
  // Random constructed (start, end) pairs.
  Rng rng(77);
  for (int i = 0; i < 2000; ++i) {
    Snapshot a = Base(), z = Base();
    a = Block(a, rng.Uniform(-0.4, 0.4), rng.Uniform(-0.18, 0.25), rng.Bernoulli(0.5) ? a.obs[10] : kShelfZ + kBlockHalfShort,
              0, 0, rng.Uniform(-M_PI, M_PI));
    z = Block(z, rng.Uniform(-0.4, 0.4), rng.Uniform(-0.18, 0.25), rng.Bernoulli(0.5) ? z.obs[10] : kShelfZ + kBlockHalfShort,
              0, 0, rng.Uniform(-M_PI, M_PI));
    a = Drawer(Door(a, rng.Uniform()), rng.Uniform());
    z = Drawer(Door(z, rng.Uniform()), rng.Uniform());
    for (const auto& [p, q] : opposites) CHECK_FALSE((Success(p, a, z, z) && Success(q, a, z, z)));
  }
}

// The experts are tested under the collector's exact protocol in tests/rollout/rollout_test.cpp.
