#include "scene/kinematics.h"

namespace pg::scene {

Eigen::Isometry3d JointMotion(const Link& link, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (link.joint == JointType::kRevolute) t.linear() = Eigen::AngleAxisd(q, link.axis).toRotationMatrix();
  if (link.joint == JointType::kPrismatic) t.translation() = link.axis * q;
  return t;
}

void BodyLinkFrames(const Body& body, const Eigen::Isometry3d& root_in_world, const double* q,
                    std::vector<Eigen::Isometry3d>* out) {
  out->resize(body.links.size());
  for (size_t i = 0; i < body.links.size(); ++i) {
    const Link& l = body.links[i];
    if (l.parent < 0) {
      (*out)[i] = root_in_world;
      continue;
    }
    const double qi = l.dof >= 0 ? q[l.dof] : 0.0;
    (*out)[i] = (*out)[l.parent] * l.joint_origin * JointMotion(l, qi);
  }
}

}  // namespace pg::scene
