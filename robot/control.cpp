#include "robot/control.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "physics/free_body.h"
#include "physics/check.h"

namespace pg::robot {

std::string FormatAction(const Action& a) {
  std::ostringstream s;
  s.precision(6);
  for (int i = 0; i < kActionDim; ++i) s << (i ? "," : "") << a[i];
  return s.str();
}

Controller::Controller(std::shared_ptr<const scene::Model> model) : model_(std::move(model)), arm_(*model_) {
  const scene::Model& m = *model_;
  for (int k = 0; k < 2; ++k) finger_velocity_[k] = m.link(m.robot.fingers[k]).velocity;
  block_ = m.FreeIndex("block");
  block_body_ = m.FindBody("block");
  if (block_ < 0) Fail(m.scene_file, "the observation needs a free body named 'block'");
  const char* obs[2] = {"door", "drawer"};
  for (int k = 0; k < 2; ++k) {
    bool found = false;
    for (const auto& o : m.observed)
      if (o.name == obs[k]) {
        const scene::Link& l = m.link(o.joint);
        observed_dof_[k] = l.dof;
        observed_travel_[k] = l.upper - l.lower;
        found = true;
      }
    if (!found) Fail(m.scene_file, std::string("the observation needs an 'observe ") + obs[k] + "' line");
  }
  const char* colors[3] = {"red", "green", "blue"};
  for (int k = 0; k < 3; ++k) {
    bool found = false;
    for (size_t b = 0; b < m.buttons.size(); ++b)
      if (m.buttons[b].name == colors[k]) {
        const scene::Link& l = m.link(m.buttons[b].joint);
        button_[k] = static_cast<int>(b);
        button_dof_[k] = l.dof;
        button_travel_[k] = l.upper - l.lower;
        found = true;
      }
    if (!found) Fail(m.scene_file, std::string("the observation needs a button named '") + colors[k] + "'");
  }
}

void Controller::Apply(physics::World* world, const Action& action) const {
  const ActionBounds& b = Bounds();
  Action a = action;
  bool clipped = false;
  for (int i = 0; i < kActionDim; ++i) {
    if (!std::isfinite(a[i])) Fail("action", std::string(kActionNames[i]) + " is not finite");
    if (a[i] < b.lo[i]) a[i] = b.lo[i], clipped = true;
    if (a[i] > b.hi[i]) a[i] = b.hi[i], clipped = true;
  }
  if (clipped) ++world->actions_clipped();
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(a[0], a[1], a[2]);
  target.linear() = MatrixFromEuler(Eigen::Vector3d(a[3], a[4], a[5])) * GripperReference();
  Eigen::VectorXd seed(arm_.dofs());
  for (int j = 0; j < arm_.dofs(); ++j) seed[j] = world->motor_target(arm_.motor_index()[j]);
  const IkResult ik = arm_.Solve(target, seed);
  // Joint targets move at most at the joints' rated speeds (URDF <limit velocity>): a far target
  // is approached over several control steps instead of being jumped to.
  const double dt = 1.0 / model_->control_hz;
  for (int j = 0; j < arm_.dofs(); ++j) {
    const double step = arm_.max_velocity()[j] * dt;
    const double q = std::min(seed[j] + step, std::max(seed[j] - step, ik.q[j]));
    world->SetMotorTarget(arm_.motor_index()[j], q);
  }
  for (int k = 0; k < 2; ++k) {
    const double prev = world->motor_target(arm_.finger_motor()[k]);
    const double step = finger_velocity_[k] * dt;
    world->SetMotorTarget(arm_.finger_motor()[k], std::min(prev + step, std::max(prev - step, a[6 + k])));
  }
}

void Controller::Step(physics::World* world, const Action& action) const {
  Apply(world, action);
  for (int i = 0; i < model_->substeps; ++i) world->Step();
  physics::CheckWorld(*world);
}

Observation Controller::Observe(const physics::State& s) const {
  Observation o{};
  Eigen::VectorXd q(arm_.dofs());
  for (int j = 0; j < arm_.dofs(); ++j) q[j] = s.q[arm_.dof_index()[j]];
  const Eigen::Isometry3d tcp = arm_.Tcp(q);
  const Eigen::Vector3d e = EulerFromMatrix(tcp.linear() * GripperReference().transpose());
  for (int i = 0; i < 3; ++i) o[i] = tcp.translation()[i], o[3 + i] = e[i];
  o[6] = s.q[arm_.finger_dof()[0]];
  o[7] = s.q[arm_.finger_dof()[1]];
  const Eigen::Isometry3d x = physics::FreeBodyPose(*model_, s, block_body_);
  const Eigen::Vector3d be = EulerFromMatrix(x.linear());
  for (int i = 0; i < 3; ++i) o[8 + i] = x.translation()[i], o[11 + i] = be[i];
  // Open and pressed amounts, clamped to [0, 1] (contacts can push a joint a fraction of a
  // millimetre past its limit).
  auto unit = [](double v) { return std::min(1.0, std::max(0.0, v)); };
  for (int k = 0; k < 2; ++k) o[14 + k] = unit(s.q[observed_dof_[k]] / observed_travel_[k]);
  for (int k = 0; k < 3; ++k) o[16 + k] = unit(s.q[button_dof_[k]] / button_travel_[k]);
  return o;
}

std::array<uint8_t, kLampCount> Controller::Lights(const physics::State& s) const {
  std::array<uint8_t, kLampCount> l{};
  for (int k = 0; k < kLampCount; ++k) l[k] = s.light_on.at(button_[k]) ? 1 : 0;
  return l;
}

Action Controller::HoldAction(const physics::State& s) const {
  Eigen::VectorXd q(arm_.dofs());
  for (int j = 0; j < arm_.dofs(); ++j) q[j] = s.motor_target[arm_.motor_index()[j]];
  const Eigen::Isometry3d tcp = arm_.Tcp(q);
  const Eigen::Vector3d e = EulerFromMatrix(tcp.linear() * GripperReference().transpose());
  Action a{};
  for (int i = 0; i < 3; ++i) a[i] = tcp.translation()[i], a[3 + i] = e[i];
  a[6] = s.motor_target[arm_.finger_motor()[0]];
  a[7] = s.motor_target[arm_.finger_motor()[1]];
  return a;
}

physics::State Controller::InitialState(double perturb_m, Rng& rng) const {
  if (!std::isfinite(perturb_m) || perturb_m < 0) Fail("perturb-ee", "must be a finite distance >= 0");
  physics::State s = physics::InitialState(*model_);
  if (perturb_m == 0) return s;
  Eigen::Vector3d dir;
  do dir = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
  while (dir.norm() < 1e-9);
  dir.normalize();
  Eigen::Isometry3d target = arm_.Tcp(arm_.home());
  target.translation() += perturb_m * dir;
  IkOptions o;
  o.max_iterations = 400;
  const IkResult ik = arm_.Solve(target, arm_.home(), o);
  for (int j = 0; j < arm_.dofs(); ++j) {
    s.q[arm_.dof_index()[j]] = ik.q[j];
    s.motor_target[arm_.motor_index()[j]] = ik.q[j];
  }
  return s;
}

}  // namespace pg::robot
