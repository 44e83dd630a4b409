#include "robot/arm.h"

#include <array>
#include <cmath>

#include "core/error.h"

namespace pg::robot {

Eigen::Matrix3d GripperReference() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(-1, 0, 0);
  r.col(2) = Eigen::Vector3d(0, 0, -1);
  return r;
}

Eigen::Vector3d EulerFromMatrix(const Eigen::Matrix3d& r) {
  const double sp = std::max(-1.0, std::min(1.0, -r(2, 0)));
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::asin(sp), std::atan2(r(1, 0), r(0, 0)));
}

Eigen::Matrix3d MatrixFromEuler(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Arm::Arm(const scene::Model& model) {
  const auto& rs = model.robot;
  const scene::Body& body = model.bodies[rs.body];
  base_ = body.pose;
  tcp_offset_ = rs.tcp_offset;
  // Path from the root to the ee link.
  std::vector<int> chain;
  for (int l = rs.ee.link; l > 0; l = body.links[l].parent) chain.push_back(l);
  std::reverse(chain.begin(), chain.end());
  const int n = static_cast<int>(rs.arm.size());
  lower_.resize(n);
  upper_.resize(n);
  home_.resize(n);
  max_velocity_.resize(n);
  for (int l : chain) {
    Step s;
    s.origin = body.links[l].joint_origin;
    s.axis = body.links[l].axis;
    for (int j = 0; j < n; ++j)
      if (rs.arm[j].link == l) s.joint = j;
    if (s.joint < 0 && body.links[l].joint != scene::JointType::kFixed)
      Fail(model.scene_file, "joint '" + body.links[l].joint_name + "' lies between the robot base and its ee but is not listed in 'robot arm'");
    if (s.joint >= 0 && body.links[l].joint != scene::JointType::kRevolute)
      Fail(model.scene_file, "arm joint '" + body.links[l].joint_name + "' must be revolute");
    path_.push_back(s);
  }
  for (int j = 0; j < n; ++j) {
    bool on_path = false;
    for (const auto& s : path_) on_path |= s.joint == j;
    if (!on_path) Fail(model.scene_file, "arm joint '" + model.link(rs.arm[j]).joint_name + "' is not between the robot base and its ee");
    const scene::Link& l = model.link(rs.arm[j]);
    lower_[j] = l.lower;
    upper_[j] = l.upper;
    home_[j] = rs.home[j];
    max_velocity_[j] = l.velocity > 0 ? l.velocity : 1e9;
    dof_index_.push_back(l.dof);
    joints_.push_back(j);
  }
  auto motor_of = [&](scene::LinkRef ref) {
    for (size_t i = 0; i < model.motors.size(); ++i)
      if (model.motors[i].joint == ref) return static_cast<int>(i);
    Fail(model.scene_file, "robot joint '" + model.link(ref).joint_name + "' has no motor");
  };
  for (int j = 0; j < n; ++j) motor_index_.push_back(motor_of(rs.arm[j]));
  for (int k = 0; k < 2; ++k) {
    finger_dof_[k] = model.link(rs.fingers[k]).dof;
    finger_motor_[k] = motor_of(rs.fingers[k]);
  }
}

void Arm::FramesInto(const double* q, Eigen::Isometry3d* joint_frames, Eigen::Isometry3d* tcp) const {
  Eigen::Isometry3d x = base_;
  for (const Step& s : path_) {
    x = x * s.origin;
    if (s.joint >= 0) {
      if (joint_frames) joint_frames[s.joint] = x;
      x = x * Eigen::AngleAxisd(q[s.joint], s.axis);
    }
  }
  if (tcp) {
    *tcp = x;
    tcp->translation() = x * tcp_offset_;
  }
}

void Arm::Frames(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* joint_frames, Eigen::Isometry3d* tcp) const {
  if (joint_frames) joint_frames->resize(q.size());
  FramesInto(q.data(), joint_frames ? joint_frames->data() : nullptr, tcp);
}

Eigen::Isometry3d Arm::Tcp(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d t;
  Frames(q, nullptr, &t);
  return t;
}

namespace {
// Up to kMaxDofs joints without a heap allocation (the IK runs every control step).
constexpr int kMaxDofs = 16;
using Jac = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDofs>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
}  // namespace

void Arm::JacobianFrom(const Eigen::Isometry3d* frames, const Eigen::Isometry3d& tcp, double* out) const {
  // out: 6 x dofs(), column-major.
  for (const Step& s : path_) {
    if (s.joint < 0) continue;
    const Eigen::Vector3d a = frames[s.joint].linear() * s.axis;
    const Eigen::Vector3d v = a.cross(tcp.translation() - frames[s.joint].translation());
    double* c = out + 6 * s.joint;
    for (int k = 0; k < 3; ++k) c[k] = v[k], c[3 + k] = a[k];
  }
}

Eigen::MatrixXd Arm::Jacobian(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d tcp;
  Frames(q, &frames, &tcp);
  Eigen::MatrixXd j(6, q.size());
  JacobianFrom(frames.data(), tcp, j.data());
  return j;
}

IkResult Arm::Solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, const IkOptions& o) const {
  const int n = dofs();
  if (n > kMaxDofs) Fail("inverse kinematics", "at most " + std::to_string(kMaxDofs) + " arm joints");
  IkResult best;
  Vec q = seed.cwiseMax(lower_).cwiseMin(upper_);
  double best_cost = INFINITY;
  std::array<Eigen::Isometry3d, kMaxDofs> frames;  // on the stack: no allocation per solve
  Jac jac(6, n);
  for (int it = 0; it <= o.max_iterations; ++it) {
    Eigen::Isometry3d tcp;
    FramesInto(q.data(), frames.data(), &tcp);
    const Eigen::Vector3d ep = target.translation() - tcp.translation();
    const Eigen::AngleAxisd aa(target.linear() * tcp.linear().transpose());
    Eigen::Vector3d ew = aa.axis() * aa.angle();
    if (!ew.allFinite()) ew.setZero();
    const double cost = ep.norm() + o.rotation_weight * ew.norm();
    if (cost < best_cost) {
      best_cost = cost;
      best.q = q;
      best.position_error_m = ep.norm();
      best.rotation_error_rad = ew.norm();
      best.iterations = it;
    }
    if (ep.norm() < o.tolerance_m && ew.norm() < o.tolerance_rad) {
      best.converged = true;
      break;
    }
    if (it == o.max_iterations) break;
    if (!q.allFinite()) break;
    JacobianFrom(frames.data(), tcp, jac.data());
    jac.bottomRows(3) *= o.rotation_weight;
    Eigen::Matrix<double, 6, 1> e;
    e << ep, o.rotation_weight * ew;
    // Limit the task-space step so that linearisation stays valid.
    const double en = e.norm();
    if (en > 0.1) e *= 0.1 / en;
    // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e.
    const Eigen::Matrix<double, 6, 6> jjt =
        jac * jac.transpose() + o.damping * o.damping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(jjt);
    Vec dq = jac.transpose() * ldlt.solve(e);
    // Null-space pull towards the home posture: (I - J^T (J J^T + lambda^2 I)^-1 J) v, as vector
    // products (no n x n projector).
    const Vec v = o.nullspace_gain * (home_ - q);
    const Eigen::Matrix<double, 6, 1> jv = jac * v;
    dq += v - jac.transpose() * ldlt.solve(jv);
    q = (q + dq).cwiseMax(lower_).cwiseMin(upper_);
  }
  // No finite pose at all (a non-finite target, or kinematics that overflow): an error, never an
  // empty solution for the caller to index.
  if (best.q.size() != n || !best.q.allFinite())
    Fail("inverse kinematics", "no finite solution (the target or the arm's kinematics are not finite)");
  return best;
}

}  // namespace pg::robot
