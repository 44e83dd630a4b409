// The paper's action and observation spaces (robot/spaces.h) over a physics::World.
#pragma once

#include <array>
#include <string>

#include "physics/world.h"
#include "robot/arm.h"
#include "robot/spaces.h"

namespace pg::robot {

class Controller {
 public:
  // Throws pg::Error if the Model lacks what the spaces need (a free body "block", three buttons
  // named red, green, blue, observed "door" and "drawer").
  explicit Controller(std::shared_ptr<const scene::Model> model);

  const Arm& arm() const { return arm_; }
  const scene::Model& model() const { return *model_; }
  const std::shared_ptr<const scene::Model>& model_ptr() const { return model_; }

  // Validates the action (throws pg::Error naming the first non-finite element), clips it to
  // Bounds(), solves IK from the previous arm targets and sets the motor targets, each moved from
  // its previous value by at most the joint's rated velocity (URDF) times the control period.
  void Apply(physics::World* world, const Action& action) const;
  // Apply, then Model::substeps physics steps.
  void Step(physics::World* world, const Action& action) const;

  // Observation as a pure function of the state (forward kinematics over the Model).
  Observation Observe(const physics::State& s) const;
  // Lamp states (red, green, blue: 1 = lit) of a state. The buttons are found by name in the
  // Model once (constructor), so a reordered scene file cannot swap colours.
  std::array<uint8_t, kLampCount> Lights(const physics::State& s) const;
  // Index into Model::buttons of the red, green, blue button.
  int button_index(int colour) const { return button_[colour]; }
  // The action that holds the current motor targets (end-effector pose of the arm targets).
  Action HoldAction(const physics::State& s) const;

  // InitialState with the end effector moved by `perturb_m` metres in a uniformly random
  // direction drawn from `rng` (the paper's robustness perturbation). perturb_m = 0 leaves it.
  physics::State InitialState(double perturb_m, Rng& rng) const;

 private:
  std::shared_ptr<const scene::Model> model_;
  Arm arm_;
  int block_ = -1;                     // free index of the block
  int block_body_ = -1;
  std::array<int, 2> observed_dof_{};  // door, drawer
  std::array<double, 2> observed_travel_{};
  std::array<int, 3> button_{};        // Model::buttons index of red, green, blue
  std::array<int, 3> button_dof_{};
  std::array<double, 3> button_travel_{};
  std::array<double, 2> finger_velocity_{};
};

// "x,y,z" helpers for messages.
std::string FormatAction(const Action& a);

}  // namespace pg::robot
