#include "tasks/tasks.h"

#include <cmath>

#include "robot/arm.h"
#include "core/error.h"
#include "tasks/thresholds.h"

namespace pg::tasks {
namespace {

struct Info {
  Task task;
  const char* name;
  const char* description;
};

const Info kInfo[kNumTasks] = {
    {Task::kGraspLift, "grasp_lift", "Grasp a block out of an open drawer and place it on the desk surface"},
    {Task::kGraspUpright, "grasp_upright", "Grasp an upright block off the desk surface and lift it to a desired position"},
    {Task::kGraspFlat, "grasp_flat", "Grasp a block lying flat on the desk and lift it to a desired position"},
    {Task::kOpenSliding, "open_sliding", "Open the sliding door from left to right"},
    {Task::kCloseSliding, "close_sliding", "Close the sliding door from right to left"},
    {Task::kOpenDrawer, "open_drawer", "Open the closed desk drawer"},
    {Task::kCloseDrawer, "close_drawer", "Close the open desk drawer"},
    {Task::kSweepObject, "sweep_object", "Sweep the block from the desk into the open drawer"},
    {Task::kKnockObject, "knock_object", "Knock an upright block over"},
    {Task::kPushRed, "push_red", "Push the red button in the shelf"},
    {Task::kPushGreen, "push_green", "Push the green button in the shelf"},
    {Task::kPushBlue, "push_blue", "Push the blue button in the shelf"},
    {Task::kRotateLeft, "rotate_left", "Rotate a flat block 90 degrees counter-clockwise"},
    {Task::kRotateRight, "rotate_right", "Rotate a flat block 90 degrees clockwise"},
    {Task::kSweepLeft, "sweep_left", "Sweep a flat block a specified distance to the left"},
    {Task::kSweepRight, "sweep_right", "Sweep a flat block a specified distance to the right"},
    {Task::kPutIntoShelf, "put_into_shelf", "Place a block lying flat on the desk into the shelf"},
    {Task::kPullOutOfShelf, "pull_out_of_shelf", "Retrieve the block from the shelf and put it on the desk"},
};

bool Opened(double now, double start, const Thresholds& th) {
  return now >= th.opened_at_least && now - start >= th.moved_at_least;
}
bool Closed(double now, double start, const Thresholds& th) {
  return now <= th.closed_at_most && start - now >= th.moved_at_least;
}

}  // namespace

const std::vector<Task>& AllTasks() {
  static const std::vector<Task> all = [] {
    std::vector<Task> v;
    for (const auto& i : kInfo) v.push_back(i.task);
    return v;
  }();
  return all;
}

const char* Name(Task t) { return kInfo[static_cast<int>(t)].name; }
const char* Description(Task t) { return kInfo[static_cast<int>(t)].description; }

Task FromName(const std::string& name) {
  std::string names;
  for (const auto& i : kInfo) {
    if (name == i.name) return i.task;
    names += (names.empty() ? "" : ", ") + std::string(i.name);
  }
  Fail("task", "unknown task '" + name + "' (known: " + names + ")");
}

Snapshot Snap(const robot::Controller& c, const physics::State& s) {
  Snapshot snap;
  snap.obs = c.Observe(s);
  snap.lights = c.Lights(s);  // by button name, not index
  return snap;
}

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

Eigen::Vector3d BlockPos(const Snapshot& s) { return Eigen::Vector3d(s.obs[8], s.obs[9], s.obs[10]); }

Eigen::Matrix3d BlockRot(const Snapshot& s) {
  return robot::MatrixFromEuler(Eigen::Vector3d(s.obs[11], s.obs[12], s.obs[13]));
}

double BlockTiltRad(const Snapshot& s) {
  const double c = std::abs(BlockRot(s).col(0).z());
  return std::acos(std::min(1.0, c));
}

bool BlockUpright(const Snapshot& s) { return BlockTiltRad(s) <= kUprightTiltRad; }
bool BlockFlat(const Snapshot& s) { return BlockTiltRad(s) >= kFlatTiltRad; }

double BlockHeadingRad(const Snapshot& s) {
  const Eigen::Vector3d a = BlockRot(s).col(0);
  return std::atan2(a.y(), a.x());
}

// Height of the block centre above the surface it rests on, for its current pose class.
static double RestHeight(const Snapshot& s) {
  return BlockUpright(s) ? kBlockHalfLong : kBlockHalfShort;
}

bool BlockOnDesk(const Snapshot& s) {
  const Eigen::Vector3d p = BlockPos(s);
  return p.x() > kDeskMinX && p.x() < kDeskMaxX && p.y() > kDeskMinY && p.y() < kDeskMaxY &&
         p.z() > kDeskTopZ && p.z() < kDeskTopZ + RestHeight(s) + kRestSlackM;
}

bool BlockInDrawer(const Snapshot& s) {
  const Eigen::Vector3d p = BlockPos(s);
  const double shift = s.obs[15] * kDrawerTravelM;
  return p.x() > kDrawerMinX && p.x() < kDrawerMaxX && p.y() > kDrawerMinYClosed - shift &&
         p.y() < kDrawerMaxYClosed - shift && p.z() > kDrawerBottomZ && p.z() < kDrawerTopZ;
}

bool BlockInShelf(const Snapshot& s) {
  const Eigen::Vector3d p = BlockPos(s);
  return p.x() > kShelfMinX && p.x() < kShelfMaxX && p.y() > kShelfMinY && p.y() < kShelfMaxY && p.z() > kShelfZ &&
         p.z() < kShelfZ + RestHeight(s) + kRestSlackM;
}

double BlockBottomZ(const Snapshot& s) {
  const Eigen::Matrix3d r = BlockRot(s);
  const double half_z = std::abs(r(2, 0)) * kBlockHalfLong + (std::abs(r(2, 1)) + std::abs(r(2, 2))) * kBlockHalfShort;
  return BlockPos(s).z() - half_z;
}

bool BlockHeld(const Snapshot& s) {
  const double fingers = 0.5 * (s.obs[6] + s.obs[7]);
  if (fingers < kHeldFingerMinM || fingers > kHeldFingerMaxM) return false;
  // Gripper frame relative to the top-down reference: x = closing axis, z = up when top-down.
  const Eigen::Matrix3d g = robot::MatrixFromEuler(Eigen::Vector3d(s.obs[3], s.obs[4], s.obs[5]));
  const Eigen::Vector3d d = g.transpose() * (BlockPos(s) - Eigen::Vector3d(s.obs[0], s.obs[1], s.obs[2]));
  return std::abs(d.x()) <= kHeldMaxCloseOffsetM && std::abs(d.y()) <= kHeldMaxAlongM && std::abs(d.z()) <= kHeldMaxDepthM;
}

bool BlockLifted(const Snapshot& start, const Snapshot& now) {
  return BlockHeld(now) && BlockBottomZ(now) >= BlockBottomZ(start) + kLiftedM && !BlockOnDesk(now) &&
         !BlockInShelf(now) && !BlockInDrawer(now);
}

bool Success(Task t, const Snapshot& start, const Snapshot& goal, const Snapshot& now) {
  return Success(t, start, goal, now, Thresholds());
}

bool Success(Task t, const Snapshot& start, const Snapshot& goal, const Snapshot& now, const Thresholds& th) {
  const robot::Observation& o = now.obs;
  const robot::Observation& o0 = start.obs;
  switch (t) {
    case Task::kGraspLift:
      return BlockInDrawer(start) && BlockOnDesk(now);
    case Task::kGraspUpright:
      return BlockUpright(start) && BlockOnDesk(start) && BlockLifted(start, now) &&
             (BlockPos(now) - BlockPos(goal)).norm() < kGoalPosTolM;
    case Task::kGraspFlat:
      return BlockFlat(start) && BlockOnDesk(start) && BlockLifted(start, now) &&
             (BlockPos(now) - BlockPos(goal)).norm() < kGoalPosTolM;
    case Task::kOpenSliding:
      return Opened(o[14], o0[14], th);
    case Task::kCloseSliding:
      return Closed(o[14], o0[14], th);
    case Task::kOpenDrawer:
      return Opened(o[15], o0[15], th);
    case Task::kCloseDrawer:
      return Closed(o[15], o0[15], th);
    case Task::kSweepObject:
      return !BlockInDrawer(start) && BlockInDrawer(now);
    case Task::kKnockObject:
      return BlockUpright(start) && BlockTiltRad(now) > kKnockedTiltRad && !BlockHeld(now);
    case Task::kPushRed:
      return now.lights[0] != start.lights[0];
    case Task::kPushGreen:
      return now.lights[1] != start.lights[1];
    case Task::kPushBlue:
      return now.lights[2] != start.lights[2];
    case Task::kRotateLeft:
    case Task::kRotateRight: {
      const double turn = WrapAngle(BlockHeadingRad(now) - BlockHeadingRad(start));
      const double want = t == Task::kRotateLeft ? turn : -turn;
      const double travel = (BlockPos(now) - BlockPos(start)).head<2>().norm();
      return BlockFlat(start) && BlockFlat(now) && BlockOnDesk(now) && want >= th.rotate_min_rad && want <= th.rotate_max_rad &&
             travel < kRotateMaxTravelM;
    }
    case Task::kSweepLeft:
    case Task::kSweepRight: {
      const double dx = BlockPos(now).x() - BlockPos(start).x();
      const double moved = t == Task::kSweepLeft ? -dx : dx;
      return BlockFlat(now) && BlockOnDesk(now) && moved >= th.sweep_min_m &&
             std::abs(BlockPos(now).x() - BlockPos(goal).x()) < kSweepGoalTolM &&
             std::abs(BlockPos(now).y() - BlockPos(start).y()) < kSweepMaxLateralM;
    }
    case Task::kPutIntoShelf:
      return !BlockInShelf(start) && BlockInShelf(now);
    case Task::kPullOutOfShelf:
      return BlockInShelf(start) && BlockOnDesk(now);
  }
  return false;
}

}  // namespace pg::tasks
