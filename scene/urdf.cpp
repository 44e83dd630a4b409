// URDF bodies (urdfdom): links, joints, limits, inertials, every number checked.
#include "scene/load_internal.h"

namespace pg::scene::internal {

// Converts one URDF into a Body (links in depth-first order from the root).
void LoadUrdf(const fs::path& root, const std::string& rel, Body* body, MeshCache* meshes,
              Hasher* hasher) {
  const std::string full = (root / rel).string();
  const std::string text = ReadFile(full, "URDF");
  hasher->String(text);
  if (XmlDepth(text) > kMaxXmlDepth)
    Fail(full, "invalid URDF: elements nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  CheckNumericAttributes(text, full);
  CaptureLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!u) Fail(full, "invalid URDF: " + (capture.first_error.empty() ? std::string("parse failed") : Cite(capture.first_error, 200)));
  // urdfdom's links own their children: a loop is a shared_ptr cycle that would leak. Whatever
  // happens below, the child lists are cleared when this function returns.
  struct BreakCycles {
    urdf::ModelInterfaceSharedPtr m;
    ~BreakCycles() {
      for (auto& [name, link] : m->links_)
        if (link) link->child_links.clear(), link->child_joints.clear();
    }
  } break_cycles{u};
  if (!u->getRoot()) Fail(full, "invalid URDF: no root link");
  if (u->links_.size() > kMaxLinks) Fail(full, "invalid URDF: more than " + std::to_string(kMaxLinks) + " links");
  // Loops: urdfdom gives every link the last joint naming it as child, so a joint back to an
  // ancestor (or to the link itself) makes the link tree a cycle that a visitor would follow forever.
  for (const auto& [name, j] : u->joints_) {
    if (j->parent_link_name == j->child_link_name)
      Fail(full + ": joint '" + Cite(name) + "'", "link '" + Cite(j->child_link_name) + "' is its own parent");
  }
  std::set<std::string> children;
  for (const auto& [name, j] : u->joints_)
    if (!children.insert(j->child_link_name).second)
      Fail(full + ": joint '" + Cite(name) + "'", "link '" + Cite(j->child_link_name) +
                                                   "' is the child of two joints (a kinematic loop; only trees are supported)");
  std::set<const urdf::Link*> seen;
  const fs::path dir = fs::path(full).parent_path();

  std::function<void(const urdf::LinkConstSharedPtr&, int, int)> visit = [&](const urdf::LinkConstSharedPtr& ul, int parent,
                                                                               int depth) {
    Link l;
    l.name = ul->name;
    l.parent = parent;
    const std::string where = full + ": link '" + Cite(l.name) + "'";
    if (!seen.insert(ul.get()).second) Fail(where, "reached twice: the joints form a loop (only trees are supported)");
    if (depth > kMaxLinkDepth) Fail(where, "more than " + std::to_string(kMaxLinkDepth) + " links deep");
    if (parent >= 0) {
      const urdf::JointConstSharedPtr& j = ul->parent_joint;
      l.joint_name = j->name;
      const std::string jwhere = full + ": joint '" + Cite(j->name) + "'";
      switch (j->type) {
        case urdf::Joint::FIXED: l.joint = JointType::kFixed; break;
        case urdf::Joint::REVOLUTE: l.joint = JointType::kRevolute; break;
        case urdf::Joint::PRISMATIC: l.joint = JointType::kPrismatic; break;
        default: Fail(jwhere, "only fixed, revolute and prismatic joints are supported");
      }
      CheckPose(j->parent_to_joint_origin_transform, jwhere, "origin");
      l.joint_origin = FromUrdf(j->parent_to_joint_origin_transform);
      if (l.joint != JointType::kFixed) {
        for (double v : {j->axis.x, j->axis.y, j->axis.z}) CheckRange(v, -kMaxLength, kMaxLength, jwhere, "axis");
        l.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
        if (!(l.axis.norm() > 1e-9)) Fail(jwhere, "axis must be non-zero");
        l.axis.normalize();
        if (!j->limits) Fail(jwhere, "movable joints need a <limit>");
        l.lower = j->limits->lower;
        l.upper = j->limits->upper;
        l.effort = j->limits->effort;
        l.velocity = j->limits->velocity;
        if (!(l.lower <= l.upper)) Fail(jwhere, "limit lower > upper");
        const double span = l.joint == JointType::kRevolute ? kMaxAngle : kMaxLength;
        CheckRange(l.lower, -span, span, jwhere, "limit lower");
        CheckRange(l.upper, -span, span, jwhere, "limit upper");
        CheckRange(l.effort, 0, kMaxForce, jwhere, "limit effort");
        CheckRange(l.velocity, 0, kMaxVelocity, jwhere, "limit velocity");
      }
    }
    if (ul->inertial) {
      l.mass = ul->inertial->mass;
      CheckPose(ul->inertial->origin, where, "<inertial> origin");
      l.inertial_origin = FromUrdf(ul->inertial->origin);
      const auto& in = *ul->inertial;
      CheckRange(l.mass, 0, kMaxMass, where, "mass");
      for (double v : {in.ixx, in.iyy, in.izz}) CheckRange(v, 0, kMaxInertia, where, "inertia");
      for (double v : {in.ixy, in.ixz, in.iyz}) CheckRange(v, -kMaxInertia, kMaxInertia, where, "inertia");
      const double off = std::abs(in.ixy) + std::abs(in.ixz) + std::abs(in.iyz);
      if (off > 1e-9 * (in.ixx + in.iyy + in.izz))
        Fail(where, "inertia must be diagonal in the inertial frame (rotate <inertial><origin> instead)");
      l.inertia_diag = Eigen::Vector3d(in.ixx, in.iyy, in.izz);
      if (!(l.mass >= 0) || !(l.inertia_diag.array() >= 0).all()) Fail(where, "negative mass or inertia");
    }
    for (const auto& c : ul->collision_array) {
      Collision col;
      CheckPose(c->origin, where + " <collision>", "origin");
      col.origin = FromUrdf(c->origin);
      col.shape = ConvertGeometry(c->geometry, dir, meshes, where + " <collision>");
      l.collisions.push_back(col);
    }
    for (const auto& v : ul->visual_array) {
      Visual vis;
      CheckPose(v->origin, where + " <visual>", "origin");
      vis.origin = FromUrdf(v->origin);
      vis.shape = ConvertGeometry(v->geometry, dir, meshes, where + " <visual>");
      if (v->material) {
        vis.material = v->material->name;
        const auto& c = v->material->color;
        for (double x : {c.r, c.g, c.b, c.a}) CheckRange(x, 0, 1, where + " <visual>", "material colour");
        vis.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        if (!v->material->texture_filename.empty()) Fail(where, "textures are not supported");
      }
      l.visuals.push_back(vis);
    }
    const int self = static_cast<int>(body->links.size());
    body->links.push_back(l);
    for (const auto& child : ul->child_links) visit(child, self, depth + 1);
  };
  visit(u->getRoot(), -1, 0);
  if (seen.size() != u->links_.size())
    Fail(full, "invalid URDF: " + std::to_string(u->links_.size() - seen.size()) +
                   " link(s) not connected to the root (a kinematic loop?)");
}

}  // namespace pg::scene::internal
