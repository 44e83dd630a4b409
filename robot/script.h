// Scripted end-effector motions: piecewise-linear waypoint sequences turned into actions.
#pragma once

#include <string>
#include <vector>

#include "robot/control.h"

namespace pg::robot {

struct Waypoint {
  Eigen::Vector3d position;  // TCP, world frame
  Eigen::Vector3d rpy;       // relative to the gripper reference (see arm.h)
  double fingers;            // both finger targets, m
  double seconds;            // time to move here from the previous waypoint
};

// One action per control step, moving through the waypoints with smooth (cosine) blending,
// starting from `start` (an action, e.g. Controller::HoldAction of the initial state).
std::vector<Action> Interpolate(const Action& start, const std::vector<Waypoint>& path, double control_hz);

// Built-in scripts: "tour" (door, drawer, the three buttons, grasp and lift the block), and its
// parts "door", "drawer", "buttons", "grasp". Throws pg::Error for an unknown name.
std::vector<Waypoint> Script(const std::string& name);
std::vector<std::string> ScriptNames();

}  // namespace pg::robot
