// grasp_upright / grasp_flat: each checks its starting pose, and "lifted" means held between the
// closed fingers above the surface the block left. Constructed positive and negative cases,
// including a block released in the shelf, and the experts' own demos.
#include <catch2/catch.hpp>

#include <cmath>

#include "tasks/experts.h"
#include "tasks/snapshots.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;
using test::Base;
using test::Block;
using test::Gripper;
using test::Upright;

namespace {

// A flat block (long axis along x) held across its width at height z: fingers along y, i.e. the
// gripper's closing axis (its x) turned to world y (yaw pi/2), fingers on the 5 cm faces.
Snapshot HeldFlat(const Snapshot& s, double x, double y, double z) {
  return Gripper(Block(s, x, y, z), x, y, z + 0.003, M_PI / 2, 0.025);
}
// An upright block held near its top (the tool centre 2.5 cm above the block centre).
Snapshot HeldUpright(const Snapshot& s, double x, double y, double z) {
  return Gripper(Block(s, x, y, z, 0, M_PI / 2, 0), x, y, z + 0.025, 0, 0.025);
}

}  // namespace

TEST_CASE("held: between the pads with the fingers closed on the block", "[tasks][grasp]") {
  const Snapshot b = Base();
  CHECK(BlockHeld(HeldFlat(b, -0.15, -0.05, 0.80)));
  CHECK(BlockHeld(HeldUpright(b, -0.15, -0.05, 0.80)));
  // Held at the desk (just closed on it) is held, not lifted.
  const Snapshot gripped = HeldFlat(b, -0.15, -0.05, kDeskTopZ + kBlockHalfShort);
  CHECK(BlockHeld(gripped));
  CHECK_FALSE(BlockLifted(b, gripped));
  Snapshot s = HeldFlat(b, -0.15, -0.05, 0.80);
  s.obs[6] = s.obs[7] = 0.040;  // fingers open
  CHECK_FALSE(BlockHeld(s));
  s.obs[6] = s.obs[7] = 0.0;    // closed on nothing
  CHECK_FALSE(BlockHeld(s));
  s.obs[6] = s.obs[7] = 0.025;
  s.obs[0] += 0.03;  // the gripper's tool centre 3 cm to one side along its closing axis (world x at yaw 0)
  s.obs[5] = 0;
  CHECK_FALSE(BlockHeld(s));
  s = HeldFlat(b, -0.15, -0.05, 0.80);
  s.obs[2] += 0.10;  // the block 10 cm below the fingers
  CHECK_FALSE(BlockHeld(s));
}

TEST_CASE("grasp_flat and grasp_upright on constructed states", "[tasks][grasp]") {
  const Snapshot flat = Base();  // flat on the desk at (-0.15, -0.05)
  const Snapshot up = Upright(flat);
  const Snapshot held_flat = HeldFlat(flat, -0.14, -0.05, 0.82);
  const Snapshot held_up = HeldUpright(flat, -0.14, -0.05, 0.82);
  // Positive: the right start pose, held, lifted, at the goal.
  CHECK(Success(Task::kGraspFlat, flat, held_flat, held_flat));
  CHECK(Success(Task::kGraspUpright, up, held_up, held_up));
  // Each checks its start pose.
  CHECK_FALSE(Success(Task::kGraspUpright, flat, held_flat, held_flat));
  CHECK_FALSE(Success(Task::kGraspFlat, up, held_up, held_up));
  // Goal position: 12 cm short of it.
  CHECK_FALSE(Success(Task::kGraspFlat, flat, held_flat, HeldFlat(flat, -0.14, -0.05, 0.70)));
  // Not lifted enough: 3 cm above where it lay.
  const Snapshot low = HeldFlat(flat, -0.15, -0.05, kDeskTopZ + kBlockHalfShort + 0.03);
  CHECK_FALSE(Success(Task::kGraspFlat, flat, low, low));
  // ... 6 cm is enough.
  const Snapshot high = HeldFlat(flat, -0.15, -0.05, kDeskTopZ + kBlockHalfShort + 0.06);
  CHECK(Success(Task::kGraspFlat, flat, high, high));
  // Up in the air but not held (the fingers open: falling, or tossed).
  Snapshot loose = held_flat;
  loose.obs[6] = loose.obs[7] = 0.04;
  CHECK_FALSE(Success(Task::kGraspFlat, flat, loose, loose));
  // Start not on the desk: a block that started in the shelf, now held above it.
  const Snapshot shelf = Block(flat, -0.2, 0.19, kShelfZ + kBlockHalfShort);
  const Snapshot above_shelf = HeldFlat(flat, -0.2, 0.19, 0.95);
  CHECK_FALSE(Success(Task::kGraspFlat, shelf, above_shelf, above_shelf));
}

TEST_CASE("a block placed in the shelf and released is not a grasp", "[tasks][grasp]") {
  const Snapshot flat = Base();
  const Snapshot up = Upright(flat);
  // Released in the shelf, the open gripper just above it (how put_into_shelf ends).
  const Snapshot in_shelf = Gripper(Block(flat, -0.2, 0.19, kShelfZ + kBlockHalfShort), -0.2, 0.19, 0.84, M_PI / 2, 0.038);
  REQUIRE(BlockInShelf(in_shelf));
  CHECK_FALSE(BlockHeld(in_shelf));
  CHECK_FALSE(Success(Task::kGraspFlat, flat, in_shelf, in_shelf));
  CHECK_FALSE(Success(Task::kGraspUpright, up, in_shelf, in_shelf));
  // Released and the gripper gone.
  const Snapshot gone = Gripper(in_shelf, 0.0, -0.03, 0.75, 0, 0.04);
  CHECK_FALSE(Success(Task::kGraspFlat, flat, gone, gone));
  // Still gripped but resting on the shelf board: not lifted either (it rests on a surface).
  const Snapshot resting = HeldFlat(flat, -0.2, 0.19, kShelfZ + kBlockHalfShort);
  REQUIRE(BlockHeld(resting));
  CHECK_FALSE(Success(Task::kGraspFlat, flat, resting, resting));
  // Knocking over needs the block free: one held tilted is not knocked.
  const Snapshot held_tilted = HeldFlat(flat, -0.15, -0.05, 0.70);
  CHECK_FALSE(Success(Task::kKnockObject, up, held_tilted, held_tilted));
  CHECK(Success(Task::kKnockObject, up, flat, flat));
}

TEST_CASE("expert grasp demos pass their own checker and not the other's", "[tasks][grasp][experts]") {
  robot::Controller c(test::ShippedModel());
  Experts ex(c);
  physics::World w(c.model_ptr()), scratch(c.model_ptr());
  for (Task t : {Task::kGraspFlat, Task::kGraspUpright, Task::kPutIntoShelf}) {
    for (int i = 0; i < 2; ++i) {
      Rng rng(300 + i);
      const physics::State s0 = ex.SampleStart(t, rng, &scratch);
      const Snapshot a = Snap(c, s0);
      Snapshot goal;
      const auto actions = robot::Interpolate(c.HoldAction(s0), ex.Plan(t, a, rng, &goal), c.model().control_hz);
      w.SetState(s0);
      for (const auto& act : actions) c.Step(&w, act);
      const Snapshot z = Snap(c, w.GetState());
      INFO(Name(t) << " demo " << i);
      if (t == Task::kGraspFlat) {
        CHECK(Success(Task::kGraspFlat, a, goal, z));
        CHECK_FALSE(Success(Task::kGraspUpright, a, z, z));
      } else if (t == Task::kGraspUpright) {
        CHECK(Success(Task::kGraspUpright, a, goal, z));
        CHECK_FALSE(Success(Task::kGraspFlat, a, z, z));
      } else {
        // The case: a block put into the shelf and released passes neither grasp.
        CHECK(Success(Task::kPutIntoShelf, a, goal, z));
        CHECK_FALSE(Success(Task::kGraspFlat, a, z, z));
        CHECK_FALSE(Success(Task::kGraspUpright, a, z, z));
      }
    }
  }
}
