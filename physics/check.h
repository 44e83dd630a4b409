// A sanity check of a World after a control step: every joint position and velocity finite and
// within bounds, every free body finite and near the scene. A blown-up or NaN simulation stops
// with an error naming the body instead of filling observations and files with nonsense.
#pragma once

#include <cstdint>

#include "physics/world.h"

namespace pg::physics {

// Bounds beyond which the simulation has blown up (a table-top scene never gets near them).
constexpr double kMaxJointSpeed = 1e3;  // rad/s or m/s
constexpr double kMaxJointTravel = 1e3;  // rad or m from zero
constexpr double kMaxDistance = 1e3;    // m from the world origin, any free body

// Throws pg::Error "physics: after control step N: body 'B' ... is X (the simulation blew up)"
// on the first joint or free body that is non-finite or out of bounds.
void CheckWorld(const World& world);

}  // namespace pg::physics
