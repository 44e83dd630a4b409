// Arm kinematics: FK against Bullet, the Euler convention, IK success rate.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_util.h"

using namespace pg;

namespace {
constexpr double kIkPosTolM = 2e-3;
constexpr double kIkRotTolRad = M_PI / 180;
}  // namespace

TEST_CASE("Euler angles round-trip and follow R = Rz Ry Rx", "[robot][kinematics]") {
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d e(rng.Uniform(-3, 3), rng.Uniform(-1.5, 1.5), rng.Uniform(-3, 3));
    const Eigen::Matrix3d r = robot::MatrixFromEuler(e);
    CHECK((robot::MatrixFromEuler(robot::EulerFromMatrix(r)) - r).norm() < 1e-9);
  }
  const Eigen::Matrix3d yaw90 = robot::MatrixFromEuler(Eigen::Vector3d(0, 0, M_PI / 2));
  CHECK((yaw90 * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);  // counter-clockwise
}

TEST_CASE("at home the gripper points down with zero Euler angles", "[robot][kinematics]") {
  robot::Controller c(test::ShippedModel());
  const Eigen::Isometry3d tcp = c.arm().Tcp(c.arm().home());
  const Eigen::Vector3d e = robot::EulerFromMatrix(tcp.linear() * robot::GripperReference().transpose());
  CHECK(e.norm() < 2e-3);
  CHECK(tcp.translation().z() > 0.7);
}

TEST_CASE("arm forward kinematics agrees with Bullet's link frames", "[robot][kinematics]") {
  robot::Controller c(test::ShippedModel());
  const auto& m = c.model();
  physics::World w(c.model_ptr());
  Rng rng(9);
  for (int i = 0; i < 20; ++i) {
    physics::State s = physics::InitialState(m);
    Eigen::VectorXd q(c.arm().dofs());
    for (int j = 0; j < q.size(); ++j) {
      q[j] = rng.Uniform(c.arm().lower()[j], c.arm().upper()[j]);
      s.q[c.arm().dof_index()[j]] = q[j];
    }
    w.SetState(s);
    // Bullet's frame of the ee link, with the TCP offset applied, against our FK.
    Eigen::Isometry3d ee = w.LinkFrame(m.robot.ee);
    ee.translation() = ee * m.robot.tcp_offset;
    const Eigen::Isometry3d fk = c.arm().Tcp(q);
    CHECK((ee.translation() - fk.translation()).norm() < 1e-9);
    CHECK((ee.linear() - fk.linear()).norm() < 1e-9);
    // And the State-only FK used by the renderer.
    const auto frames = physics::LinkFrames(m, s);
    CHECK((frames[m.robot.ee.body][m.robot.ee.link].matrix() - w.LinkFrame(m.robot.ee).matrix()).norm() < 1e-9);
  }
}

TEST_CASE("IK reaches at least 98% of 200 random reachable targets within 2 mm and 1 degree", "[robot][ik]") {
  robot::Controller c(test::ShippedModel());
  const robot::Arm& arm = c.arm();
  Rng rng(1234);
  int reached = 0;
  double worst_p = 0;
  for (int i = 0; i < 200; ++i) {
    // A reachable target: the TCP pose of a random configuration around the working posture.
    Eigen::VectorXd q = arm.home();
    for (int j = 0; j < q.size(); ++j) q[j] = std::min(arm.upper()[j], std::max(arm.lower()[j], q[j] + rng.Uniform(-0.7, 0.7)));
    const Eigen::Isometry3d target = arm.Tcp(q);
    robot::IkOptions o;
    o.max_iterations = 200;
    const robot::IkResult r = arm.Solve(target, arm.home(), o);
    const bool ok = r.position_error_m < kIkPosTolM && r.rotation_error_rad < kIkRotTolRad;
    reached += ok;
    worst_p = std::max(worst_p, r.position_error_m);
    // Whatever it returns is within the joint limits.
    CHECK((r.q.array() >= arm.lower().array()).all());
    CHECK((r.q.array() <= arm.upper().array()).all());
  }
  INFO("reached " << reached << "/200, worst position error " << worst_p);
  CHECK(reached >= 196);
}
