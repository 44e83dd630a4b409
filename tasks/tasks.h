// The paper's 18 evaluation tasks: names, success checkers and the geometric predicates they use.
//
// A checker is a pure function of (start, goal, now) snapshots — the observation and the lamp
// states — so it can be applied to recorded data, to rollouts and to constructed states alike.
// Every threshold is a named constant in tasks/thresholds.h, documented in docs/tasks.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "physics/state.h"
#include "robot/control.h"

namespace pg::tasks {

enum class Task : int {
  kGraspLift,
  kGraspUpright,
  kGraspFlat,
  kOpenSliding,
  kCloseSliding,
  kOpenDrawer,
  kCloseDrawer,
  kSweepObject,
  kKnockObject,
  kPushRed,
  kPushGreen,
  kPushBlue,
  kRotateLeft,
  kRotateRight,
  kSweepLeft,
  kSweepRight,
  kPutIntoShelf,
  kPullOutOfShelf,
};
constexpr int kNumTasks = 18;

const std::vector<Task>& AllTasks();
const char* Name(Task t);           // "grasp_lift", ...
const char* Description(Task t);    // the paper's one-line description
Task FromName(const std::string& name);  // throws pg::Error listing the names

// What a checker sees.
struct Snapshot {
  robot::Observation obs{};
  std::array<uint8_t, 3> lights{};  // red, green, blue lamps
};
Snapshot Snap(const robot::Controller& c, const physics::State& s);

// Success of task t for a rollout that started at `start`, was given `goal`, and is at `now`.
bool Success(Task t, const Snapshot& start, const Snapshot& goal, const Snapshot& now);
// The same with the opposite-separating thresholds given (tests break them on purpose).
struct Thresholds;
bool Success(Task t, const Snapshot& start, const Snapshot& goal, const Snapshot& now, const Thresholds& th);

// Geometric predicates over one snapshot.
Eigen::Vector3d BlockPos(const Snapshot& s);
Eigen::Matrix3d BlockRot(const Snapshot& s);
double BlockTiltRad(const Snapshot& s);  // angle between the block's long axis and the vertical
bool BlockUpright(const Snapshot& s);
bool BlockFlat(const Snapshot& s);
double BlockHeadingRad(const Snapshot& s);  // direction of the long axis in the desk plane
bool BlockOnDesk(const Snapshot& s);        // resting on the open desk surface
bool BlockInDrawer(const Snapshot& s);
bool BlockInShelf(const Snapshot& s);
// Held by the gripper: the block centre lies between the finger pads (kHeld* offsets in the
// gripper frame) and the fingers are closed on it (opening within [kHeldFingerMinM,
// kHeldFingerMaxM]; neither open nor closed on nothing).
bool BlockHeld(const Snapshot& s);
double BlockBottomZ(const Snapshot& s);     // lowest point of the block (world z)
// Lifted: held at `now`, its lowest point at least kLiftedM above its lowest point at `start`
// (the surface it left). A block resting anywhere, e.g. in the shelf, is never lifted.
bool BlockLifted(const Snapshot& start, const Snapshot& now);
double WrapAngle(double a);                 // into (-pi, pi]

}  // namespace pg::tasks
