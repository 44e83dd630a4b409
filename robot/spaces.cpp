#include "robot/spaces.h"

#include <cmath>

namespace pg::robot {

const std::array<const char*, kActionDim> kActionNames = {
    "ee_x", "ee_y", "ee_z", "ee_roll", "ee_pitch", "ee_yaw", "finger_left", "finger_right"};

const std::array<const char*, kObsDim> kObsNames = {
    "ee_x", "ee_y", "ee_z", "ee_roll", "ee_pitch", "ee_yaw", "finger_left", "finger_right",
    "block_x", "block_y", "block_z", "block_roll", "block_pitch", "block_yaw",
    "door", "drawer", "button_red", "button_green", "button_blue"};

const ActionBounds& Bounds() {
  static const ActionBounds b{
      {-0.75, -0.60, 0.25, -M_PI / 2, -M_PI / 2, -M_PI, 0.0, 0.0},
      {0.60, 0.35, 1.10, M_PI / 2, M_PI / 2, M_PI, 0.045, 0.045}};
  return b;
}

}  // namespace pg::robot
