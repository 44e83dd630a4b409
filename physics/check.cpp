#include "physics/check.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace pg::physics {
namespace {

[[noreturn]] void BlewUp(const World& w, const std::string& what, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  Fail("physics", "at physics step " + std::to_string(w.step()) + ": " + what + " is " + buf +
                      " (the simulation is non-finite or blew up; check the model's masses, forces and sizes)");
}

}  // namespace

void CheckWorld(const World& world) {
  const scene::Model& m = world.model();
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const scene::Body& body = m.bodies[b];
    for (size_t l = 0; l < body.links.size(); ++l) {
      const scene::Link& link = body.links[l];
      if (link.dof < 0) continue;
      const std::string name = "body '" + body.name + "' joint '" + link.joint_name + "'";
      const double q = world.q(link.dof), qd = world.qd(link.dof);
      if (!std::isfinite(q) || std::fabs(q) > kMaxJointTravel) BlewUp(world, name + " position", q);
      if (!std::isfinite(qd) || std::fabs(qd) > kMaxJointSpeed) BlewUp(world, name + " velocity", qd);
    }
    if (body.free_index >= 0) {
      const Eigen::Isometry3d x = world.LinkFrame(scene::LinkRef{static_cast<int>(b), 0});
      const Eigen::Vector3d p = x.translation();
      for (int i = 0; i < 3; ++i)
        if (!std::isfinite(p[i]) || std::fabs(p[i]) > kMaxDistance)
          BlewUp(world, "body '" + body.name + "' position " + "xyz"[i], p[i]);
      if (!x.linear().allFinite()) BlewUp(world, "body '" + body.name + "' orientation", NAN);
    }
  }
}

}  // namespace pg::physics
