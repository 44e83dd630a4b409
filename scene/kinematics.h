// Forward kinematics over the Model's URDF data (no Bullet): link frames from joint positions.
#pragma once

#include <vector>

#include "scene/model.h"

namespace pg::scene {

// The transform a joint adds at position q (rotation about, or translation along, its axis).
Eigen::Isometry3d JointMotion(const Link& link, double q);

// World frames of every link of `body`, given the root link frame in world and the full State::q
// vector (indexed by Link::dof). Appends to `out` (resized to the body's link count).
void BodyLinkFrames(const Body& body, const Eigen::Isometry3d& root_in_world, const double* q,
                    std::vector<Eigen::Isometry3d>* out);

}  // namespace pg::scene
