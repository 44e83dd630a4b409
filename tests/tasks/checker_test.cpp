// Task checkers on constructed states (positive and negative) and the experts' own demonstrations.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "tasks/experts.h"
#include "tasks/thresholds.h"
#include "tasks/snapshots.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;

using test::Base;
using test::Block;
using test::Door;
using test::Drawer;
using test::Ok;
using test::Upright;

TEST_CASE("pose predicates", "[tasks]") {
  const Snapshot flat = Base();
  CHECK(BlockFlat(flat));
  CHECK_FALSE(BlockUpright(flat));
  CHECK(BlockOnDesk(flat));
  CHECK_FALSE(BlockHeld(flat));
  const Snapshot up = Upright(flat);
  CHECK(BlockUpright(up));
  CHECK(BlockOnDesk(up));
  CHECK_FALSE(BlockFlat(up));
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
  // Grasps: tests/tasks/grasp_test.cpp.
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

// Opposite tasks: tests/tasks/opposite_test.cpp.

// The experts are tested under the collector's exact protocol in tests/rollout/rollout_test.cpp.
