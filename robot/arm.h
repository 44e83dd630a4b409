// The arm's kinematics from the Model (Bullet-free): forward kinematics of the tool centre point,
// its geometric Jacobian, and a damped-least-squares inverse kinematics with joint limits.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "scene/model.h"

namespace pg::robot {

// Orientation convention shared by actions and observations: Euler angles (roll, pitch, yaw),
// R = Rz(yaw) * Ry(pitch) * Rx(roll), of the gripper relative to the top-down reference
// orientation kGripperReference (fingers closing along world x, approach along world -z).
Eigen::Matrix3d GripperReference();
Eigen::Vector3d EulerFromMatrix(const Eigen::Matrix3d& r);  // (roll, pitch, yaw)
Eigen::Matrix3d MatrixFromEuler(const Eigen::Vector3d& rpy);

struct IkOptions {
  int max_iterations = 40;
  double damping = 0.02;          // lambda of the damped least squares
  double rotation_weight = 0.35;  // metres per radian in the error norm
  double nullspace_gain = 0.05;   // pull towards the home posture
  double tolerance_m = 1e-4;
  double tolerance_rad = 1e-3;
};

struct IkResult {
  Eigen::VectorXd q;
  double position_error_m = 0;
  double rotation_error_rad = 0;
  int iterations = 0;
  bool converged = false;
};

class Arm {
 public:
  explicit Arm(const scene::Model& model);

  int dofs() const { return static_cast<int>(joints_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& home() const { return home_; }
  const Eigen::VectorXd& max_velocity() const { return max_velocity_; }  // rad/s, from the URDF
  // State::q indices of the arm joints and the two fingers.
  const std::vector<int>& dof_index() const { return dof_index_; }
  const std::array<int, 2>& finger_dof() const { return finger_dof_; }
  // Indices into Model::motors of the arm joints and the fingers.
  const std::vector<int>& motor_index() const { return motor_index_; }
  const std::array<int, 2>& finger_motor() const { return finger_motor_; }

  // Tool centre point frame in world for arm joint positions q (dofs()).
  Eigen::Isometry3d Tcp(const Eigen::VectorXd& q) const;
  // 6 x dofs() geometric Jacobian (linear rows first) of the tool centre point.
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& q) const;
  // Joint positions that put the TCP at `target`, starting from `seed`. Always returns the best
  // joint positions found, within limits; `converged` says whether the tolerances were met.
  IkResult Solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                 const IkOptions& options = IkOptions()) const;

 private:
  void Frames(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* joint_frames, Eigen::Isometry3d* tcp) const;
  // The same into caller-owned storage (dofs() frames, may be null); no allocation.
  void FramesInto(const double* q, Eigen::Isometry3d* joint_frames, Eigen::Isometry3d* tcp) const;
  // The Jacobian from frames already computed: 6 x dofs() values, column-major.
  void JacobianFrom(const Eigen::Isometry3d* frames, const Eigen::Isometry3d& tcp, double* out) const;

  struct Step {  // one link on the root-to-ee path
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    int joint = -1;  // index into the arm's joints, or -1 for a fixed joint
  };
  Eigen::Isometry3d base_;
  std::vector<Step> path_;
  std::vector<int> joints_;
  Eigen::Vector3d tcp_offset_;
  Eigen::VectorXd lower_, upper_, home_, max_velocity_;
  std::vector<int> dof_index_, motor_index_;
  std::array<int, 2> finger_dof_{}, finger_motor_{};
};

}  // namespace pg::robot
