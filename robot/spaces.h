// The paper's action and observation spaces as plain arrays: what layers that never see the
// simulator (learning/, bindings) need. robot/control.h maps them onto a physics::World.
//
// Action (8): absolute end-effector command — position (3, m, world), orientation (3, rad, Euler
// angles relative to the top-down reference, see arm.h), finger positions (2, m, 0 = closed).
// Observation (19): end-effector position (3) and orientation (3, same convention), finger
// positions (2), block position (3) and world Euler angles (3, R = Rz Ry Rx), door and drawer open
// amounts and red, green, blue button pressed amounts (5, each in [0, 1]).
#pragma once

#include <array>

namespace pg::robot {

constexpr int kActionDim = 8;
constexpr int kObsDim = 19;
constexpr int kLampCount = 3;  // red, green, blue
using Action = std::array<double, kActionDim>;
using Observation = std::array<double, kObsDim>;

extern const std::array<const char*, kActionDim> kActionNames;
extern const std::array<const char*, kObsDim> kObsNames;

// Documented action bounds: actions outside are clipped (and counted in State::actions_clipped).
struct ActionBounds {
  Action lo, hi;
};
const ActionBounds& Bounds();

}  // namespace pg::robot
