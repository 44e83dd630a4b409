// physics::World: a Bullet multibody world built from a Model, stepped at a fixed dt, whose whole
// state can be taken (GetState) and put back exactly (SetState), in place or into a fresh World.
//
// Bullet types never appear in this header, so layers above physics/ do not include Bullet.
#pragma once

#include <memory>
#include <vector>

#include "physics/state.h"
#include "scene/model.h"

namespace pg::physics {

// The state the playground starts in: bodies at their scene poses, the robot at its home
// configuration with motors holding it, everything at rest, no contacts, lights off.
State InitialState(const scene::Model& model);

// World frames of every link of every body (URDF link frames), computed from a State by forward
// kinematics over the Model alone: frames[body][link].
std::vector<std::vector<Eigen::Isometry3d>> LinkFrames(const scene::Model& model, const State& s);

class World {
 public:
  // Builds the Bullet world and puts it in InitialState(model).
  explicit World(std::shared_ptr<const scene::Model> model);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const scene::Model& model() const { return *model_; }
  const std::shared_ptr<const scene::Model>& model_ptr() const { return model_; }

  // Exact snapshot and restore. SetState(GetState()) leaves the next steps bit-identical.
  State GetState() const;
  void SetState(const State& s);

  // One physics step of Model::dt(): button springs and joint friction, Bullet's step, then the
  // button latches and lights.
  void Step();

  // Position target of motor `i` (index into Model::motors). Throws pg::Error if non-finite.
  void SetMotorTarget(size_t i, double target);
  double motor_target(size_t i) const { return aux_.motor_target[i]; }

  // Cheap reads of the current state.
  int64_t step() const { return aux_.step; }
  double q(int dof) const;
  double qd(int dof) const;
  bool light_on(size_t button) const { return aux_.light_on[button] != 0; }
  int64_t presses(size_t button) const { return aux_.presses[button]; }
  // URDF frame of a link in world.
  Eigen::Isometry3d LinkFrame(scene::LinkRef link) const;

  // Controller bookkeeping stored in the State.
  int64_t& actions_clipped() { return aux_.actions_clipped; }
  Rng& rng() { return aux_.rng; }

  // Number of Bullet collision objects (manifold object ids index these), and the
  // "body:link" an object belongs to.
  int num_collision_objects() const;
  std::string ObjectName(int object) const;

 private:
  struct Impl;
  std::shared_ptr<const scene::Model> model_;
  std::unique_ptr<Impl> impl_;
  State aux_;  // fields that are not Bullet's: step, motor targets, buttons, counters, rng
};

}  // namespace pg::physics
