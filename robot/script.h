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

// How many control steps the scripted agents' (experts', play operator's) commanded target runs
// ahead of the path they follow, by default: 0, on the path. A target further along the path was
// tried to make the action label lead the pose (docs/learning.md): it does not, since the arm's
// position servo follows any target with the same lag (median |target - pose| 8.8 mm at lead 0,
// 8.3 mm at lead 5), and from lead 5 on a button press starts to fail (push_blue 94.6%). The
// learner relabels instead (learning/config.h, label_lead).
constexpr int kDefaultLeadSteps = 0;

// One action per control step, moving through the waypoints with smooth (cosine) blending,
// starting from `start` (an action, e.g. Controller::HoldAction of the initial state). With
// `lead` > 0 action t is the path point of step t + lead (the last point once past the end): the
// same number of actions, each commanding where the path will be `lead` steps later.
std::vector<Action> Interpolate(const Action& start, const std::vector<Waypoint>& path, double control_hz,
                                int lead = 0);

// Built-in scripts: "tour" (door, drawer, the three buttons, grasp and lift the block), and its
// parts "door", "drawer", "buttons", "grasp". Throws pg::Error for an unknown name.
std::vector<Waypoint> Script(const std::string& name);
std::vector<std::string> ScriptNames();

}  // namespace pg::robot
