// Initial-state samplers and scripted experts for the 18 tasks, built from motion primitives
// that the play operator (tasks/operator.h) reuses.
#pragma once

#include <vector>

#include "physics/world.h"
#include "robot/script.h"
#include "tasks/tasks.h"

namespace pg::tasks {

// Scene edits on a State (no physics: follow with Settle()).
void PlaceBlock(const scene::Model& m, physics::State* s, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot);
void SetOpenAmount(const robot::Controller& c, physics::State* s, int which /*0 door, 1 drawer*/, double fraction);
// Steps `world` from `s` holding the robot still for `steps` control steps; returns the new state.
physics::State Settle(const robot::Controller& c, physics::World* world, const physics::State& s, int steps);

// Motion primitives: waypoints from the current snapshot. `speed` scales every duration
// (1 = nominal, larger = faster); `rng` varies the approach.
namespace prim {
using Path = std::vector<robot::Waypoint>;
constexpr double kSafeZ = 0.78;  // travel height above the desk clutter
// Normalises a grasp yaw into [-pi/2, pi/2] (the gripper is symmetric under a half turn).
double HalfTurn(double a);
// Grasp yaw for the block as it lies (fingers across its width), in [-pi/2, pi/2].
double GraspYaw(const Snapshot& s);
Path GraspBlock(const Snapshot& s, double speed, Rng& rng, double lift_z);
Path PlaceBlock(const Eigen::Vector3d& where, double yaw, double speed, Rng& rng, double travel_z);
Path SlideDoor(const Snapshot& s, double target_fraction, double speed, Rng& rng);
Path MoveDrawer(const Snapshot& s, double target_fraction, double speed, Rng& rng);
Path PressButton(int button, double speed, Rng& rng);
// Push the block along a unit direction in the desk plane by `distance`.
Path PushBlock(const Snapshot& s, const Eigen::Vector2d& dir, double distance, double speed, Rng& rng, double push_z);
Path RotateBlock(const Snapshot& s, double angle, double speed, Rng& rng);
Path Retreat(const Snapshot& s, double speed, Rng& rng);
// Stand a flat block on its end: grasp it across its width `along` metres from its centre, lift,
// roll the gripper about its closing axis by `roll` (|roll| about 1.3 rad: the long axis ends
// within 20 degrees of vertical), set the lower end on the desk at `where` (x, y), let go and back
// off along the approach.
Path StandUp(const Snapshot& s, const Eigen::Vector2d& where, double roll, double speed, Rng& rng);
Path GoHome(const robot::Controller& c, double speed);
}  // namespace prim

// The experts run the primitives this many times faster than their nominal timings.
constexpr double kExpertPace = 1.6;

class Experts {
 public:
  // `lead`: control steps the commanded target runs ahead of the planned path (robot::Interpolate).
  explicit Experts(const robot::Controller& c, int lead = robot::kDefaultLeadSteps) : c_(c), lead_(lead) {}
  const robot::Controller& controller() const { return c_; }
  int lead() const { return lead_; }

  // A settled start state for task t, the robot near its home pose (a narrow distribution).
  physics::State SampleStart(Task t, Rng& rng, physics::World* scratch) const;
  // Waypoints solving t from `start`; `intended` receives the goal snapshot the expert aims at
  // (for tasks with a desired position or distance; otherwise the start with the task's effect).
  prim::Path Plan(Task t, const Snapshot& start, Rng& rng, Snapshot* intended) const;

 private:
  const robot::Controller& c_;
  int lead_ = robot::kDefaultLeadSteps;
};

}  // namespace pg::tasks
