#include "physics/free_body.h"

#include "core/error.h"

namespace pg::physics {
namespace {

int FreeIndexOf(const scene::Model& m, int body) {
  if (body < 0 || body >= static_cast<int>(m.bodies.size()) || m.bodies[body].free_index < 0)
    Fail(m.scene_file, "body " + std::to_string(body) + " is not a free body");
  return m.bodies[body].free_index;
}

}  // namespace

Eigen::Isometry3d FreeBodyPose(const scene::Model& m, const State& s, int body) {
  const Transform& com = s.rigid.at(FreeIndexOf(m, body)).com;
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) x.linear()(i, j) = com.basis[i * 3 + j];
    x.translation()[i] = com.origin[i];
  }
  return x * m.bodies[body].links[0].inertial_origin.inverse();
}

void SetFreeBodyPose(const scene::Model& m, State* s, int body, const Eigen::Isometry3d& X_WL) {
  RigidState& r = s->rigid.at(FreeIndexOf(m, body));
  const Eigen::Isometry3d x = X_WL * m.bodies[body].links[0].inertial_origin;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.com.basis[i * 3 + j] = x.linear()(i, j);
    r.com.origin[i] = x.translation()[i];
  }
  r.interp = r.com;
  r.lin_vel = r.ang_vel = r.interp_lin_vel = r.interp_ang_vel = {0, 0, 0};
}

}  // namespace pg::physics
