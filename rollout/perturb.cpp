#include "rollout/perturb.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "robot/arm.h"
#include "rollout/env.h"
#include "tasks/thresholds.h"

namespace pg::rollout {
namespace {

constexpr double kDeskClearanceM = 0.06;      // tool centre at least this far above the desk top
constexpr double kFootprintMinX = -0.58, kFootprintMaxX = 0.58;  // desk and cabinet, with margin
constexpr double kFootprintMinY = -0.30;
constexpr double kCabinetMinY = 0.05, kCabinetTopZ = 1.0;
constexpr double kBoundsMarginM = 0.01;
constexpr double kReachTolM = 0.005;
constexpr double kPathStepM = 0.005;

bool PointAdmissible(const Eigen::Vector3d& p) {
  const robot::ActionBounds& b = robot::Bounds();
  for (int i = 0; i < 3; ++i)
    if (p[i] < b.lo[i] + kBoundsMarginM || p[i] > b.hi[i] - kBoundsMarginM) return false;
  const bool over_desk = p.x() > kFootprintMinX && p.x() < kFootprintMaxX && p.y() > kFootprintMinY;
  if (over_desk && p.z() < tasks::kDeskTopZ + kDeskClearanceM) return false;
  if (over_desk && p.y() > kCabinetMinY && p.z() < kCabinetTopZ) return false;
  return true;
}

}  // namespace

bool PerturbPathAdmissible(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double len = (to - from).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / kPathStepM)));
  for (int i = 0; i <= n; ++i)
    if (!PointAdmissible(from + (to - from) * (static_cast<double>(i) / n))) return false;
  return true;
}

PerturbResult PerturbEndEffector(Env* env, double distance_m, Rng& rng, const PerturbOptions& o) {
  if (!std::isfinite(distance_m) || distance_m < 0)
    Fail("perturbation", "distance must be a finite number >= 0 m, got " + std::to_string(distance_m));
  PerturbResult r;
  r.commanded_m = distance_m;
  if (distance_m == 0) return r;
  const robot::Controller& c = env->controller();
  const robot::Arm& arm = c.arm();
  const physics::State s0 = env->state();
  const robot::Action hold = c.HoldAction(s0);
  const Eigen::Vector3d from(hold[0], hold[1], hold[2]);
  const robot::Observation o0 = c.Observe(s0);
  const Eigen::Vector3d tcp0(o0[0], o0[1], o0[2]);
  Eigen::VectorXd q_seed(arm.dofs());
  for (int j = 0; j < arm.dofs(); ++j) q_seed[j] = s0.motor_target[arm.motor_index()[j]];
  const Eigen::Matrix3d rot = robot::MatrixFromEuler(Eigen::Vector3d(hold[3], hold[4], hold[5])) * robot::GripperReference();
  Eigen::Vector3d to;
  for (int draw = 0;; ++draw) {
    if (draw >= o.max_draws)
      Fail("perturbation", "no admissible direction for " + std::to_string(distance_m) + " m in " +
                               std::to_string(o.max_draws) + " draws");
    Eigen::Vector3d dir;
    do dir = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    while (dir.norm() < 1e-9);
    dir.normalize();
    to = from + distance_m * dir;
    bool ok = PerturbPathAdmissible(from, to);
    if (ok) {
      Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
      target.linear() = rot;
      target.translation() = to;
      robot::IkOptions io;
      io.max_iterations = 400;
      ok = arm.Solve(target, q_seed, io).position_error_m <= kReachTolM;
    }
    if (ok) {
      r.direction = dir;
      break;
    }
    ++r.redraws;
  }
  // Straight line at the given speed, orientation and fingers held, then settle.
  const double step_m = o.speed_mps / env->model().control_hz;
  const int n = std::max(1, static_cast<int>(std::ceil(distance_m / step_m)));
  robot::Action a = hold;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(i) / n);
    for (int k = 0; k < 3; ++k) a[k] = p[k];
    env->Step(a);
  }
  for (int i = 0; i < o.settle_steps; ++i) env->Step(a);
  r.steps = n + o.settle_steps;
  const robot::Observation now = c.Observe(env->state());
  r.achieved_m = (Eigen::Vector3d(now[0], now[1], now[2]) - tcp0).norm();
  return r;
}

}  // namespace pg::rollout
