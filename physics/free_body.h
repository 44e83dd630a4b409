// Pose of a free body (a Bullet rigid body, e.g. the block) read from and written into a State,
// in the body's URDF link frame — the one place that converts between it and the centre-of-mass
// frame Bullet stores.
#pragma once

#include <Eigen/Geometry>

#include "physics/state.h"
#include "scene/model.h"

namespace pg::physics {

// X_WL: the world pose of link 0 of free body `body` (index into Model::bodies).
Eigen::Isometry3d FreeBodyPose(const scene::Model& m, const State& s, int body);
// Puts free body `body` at X_WL at rest (velocities zero, interpolation state = the new pose).
// A scene edit: the contacts are not updated (step or settle afterwards). Throws pg::Error if
// `body` is not a free body.
void SetFreeBodyPose(const scene::Model& m, State* s, int body, const Eigen::Isometry3d& X_WL);

}  // namespace pg::physics
