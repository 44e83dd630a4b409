// Physical sanity of the playground: resting contact, joint limits, buttons, grasping.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_util.h"

using namespace pg;

namespace {

constexpr double kRestDriftM = 1e-4;     // block resting on the desk, over 60 s
constexpr double kLimitSlackM = 1e-3;    // door and drawer past their limits
constexpr double kGraspSlipM = 5e-3;     // block relative to the gripper while carried
constexpr double kSpringBackS = 1.0;     // button back up after release

const robot::Controller& Ctrl() {
  static robot::Controller c(test::ShippedModel());
  return c;
}

robot::Action A(double x, double y, double z, double yaw, double fingers) {
  return {x, y, z, 0, 0, yaw, fingers, fingers};
}

// Drives the controller through waypoints, calling f(state) after every control step.
template <class F>
void Drive(physics::World* w, const std::vector<robot::Waypoint>& path, F f) {
  const auto& c = Ctrl();
  const auto actions = robot::Interpolate(c.HoldAction(w->GetState()), path, c.model().control_hz);
  for (const auto& a : actions) {
    c.Step(w, a);
    f(w->GetState());
  }
}

robot::Waypoint P(double x, double y, double z, double yaw, double fingers, double s) {
  return {Eigen::Vector3d(x, y, z), Eigen::Vector3d(0, 0, yaw), fingers, s};
}

int Dof(const char* joint) { return test::ShippedModel()->link(test::ShippedModel()->Resolve(joint)).dof; }

}  // namespace

TEST_CASE("a block resting on the desk drifts less than 0.1 mm in 60 s", "[physics][sanity]") {
  const auto& c = Ctrl();
  physics::World w(c.model_ptr());
  const robot::Action hold = c.HoldAction(w.GetState());
  const int per_s = static_cast<int>(c.model().control_hz);
  for (int t = 0; t < per_s; ++t) c.Step(&w, hold);  // settle for 1 s
  const robot::Observation o0 = c.Observe(w.GetState());
  for (int t = 0; t < 60 * per_s; ++t) c.Step(&w, hold);
  const robot::Observation o1 = c.Observe(w.GetState());
  const double drift = std::sqrt(std::pow(o1[8] - o0[8], 2) + std::pow(o1[9] - o0[9], 2) + std::pow(o1[10] - o0[10], 2));
  INFO("drift " << drift * 1e3 << " mm, rest height " << o0[10]);
  CHECK(drift < kRestDriftM);
  CHECK(std::abs(o0[10] - 0.625) < 1e-3);  // resting on the desk top, not sunk into it
}

TEST_CASE("door and drawer stay within 1 mm of their limits when pushed past them", "[physics][sanity]") {
  const auto& m = *test::ShippedModel();
  const int door = Dof("desk:door_joint"), drawer = Dof("desk:drawer_joint");
  const double door_hi = m.link(m.Resolve("desk:door_joint")).upper;
  const double drawer_hi = m.link(m.Resolve("desk:drawer_joint")).upper;
  physics::World w(Ctrl().model_ptr());
  double door_min = 0, door_max = 0, drawer_min = 0, drawer_max = 0;
  auto track = [&](const physics::State& s) {
    door_min = std::min(door_min, s.q[door]);
    door_max = std::max(door_max, s.q[door]);
    drawer_min = std::min(drawer_min, s.q[drawer]);
    drawer_max = std::max(drawer_max, s.q[drawer]);
  };
  // Door: straddle the knob, push 0.15 m past fully open, then 0.2 m past closed.
  Drive(&w, {P(-0.245, 0.05, 0.92, 0, 0.02, 1.0), P(-0.245, 0.05, 0.76, 0, 0.02, 0.7), P(0.40, 0.05, 0.76, 0, 0.02, 2.5),
             P(0.40, 0.05, 0.76, 0, 0.02, 1.0), P(-0.45, 0.05, 0.76, 0, 0.02, 3.0), P(-0.45, 0.05, 0.76, 0, 0.02, 1.0),
             P(-0.45, 0.05, 0.92, 0, 0.02, 0.7)},
        track);
  // Drawer: hook the handle, pull 0.09 m past fully open, then push 0.1 m past closed.
  Drive(&w, {P(0.26, -0.23, 0.70, 0, 0, 1.2), P(0.26, -0.23, 0.47, 0, 0, 0.8), P(0.26, -0.50, 0.47, 0, 0, 2.0),
             P(0.26, -0.50, 0.47, 0, 0, 1.0), P(0.26, -0.50, 0.62, 0, 0, 0.6), P(0.26, -0.52, 0.52, 0, 0, 0.6),
             P(0.26, -0.10, 0.52, 0, 0, 2.0), P(0.26, -0.10, 0.52, 0, 0, 1.0)},
        track);
  INFO("door [" << door_min << ", " << door_max << "] of [0, " << door_hi << "]; drawer [" << drawer_min << ", "
                << drawer_max << "] of [0, " << drawer_hi << "]");
  // The pushes really reached both limits...
  CHECK(door_max > door_hi - 0.005);
  CHECK(drawer_max > drawer_hi - 0.005);
  // ... and went no further than the slack.
  CHECK(door_max <= door_hi + kLimitSlackM);
  CHECK(door_min >= -kLimitSlackM);
  CHECK(drawer_max <= drawer_hi + kLimitSlackM);
  CHECK(drawer_min >= -kLimitSlackM);
}

TEST_CASE("a pushed button springs back within 1 s and toggles its light once per press", "[physics][sanity]") {
  const auto& c = Ctrl();
  const auto& m = c.model();
  physics::World w(c.model_ptr());
  for (size_t b = 0; b < m.buttons.size(); ++b) {
    const int dof = m.link(m.buttons[b].joint).dof;
    const double travel = m.link(m.buttons[b].joint).upper;
    const double x = m.link(m.buttons[b].joint).joint_origin.translation().x();
    for (int press = 1; press <= 2; ++press) {
      double deepest = 0;
      Drive(&w, {P(x, 0.20, 0.93, 0, 0, 0.8), P(x, 0.20, 0.83, 0, 0, 0.4), P(x, 0.20, 0.83, 0, 0, 0.3)},
            [&](const physics::State& s) { deepest = std::max(deepest, s.q[dof]); });
      CHECK(deepest > 0.9 * travel);  // really pressed
      // Release: lift and time how long the cap takes to come back up.
      int steps_up = -1, n = 0;
      Drive(&w, {P(x, 0.20, 0.95, 0, 0, 0.3), P(x, 0.20, 0.95, 0, 0, 1.2)}, [&](const physics::State& s) {
        ++n;
        if (steps_up < 0 && s.q[dof] < 0.05 * travel) steps_up = n;
      });
      const physics::State s = w.GetState();
      INFO("button " << m.buttons[b].name << " press " << press);
      CHECK(steps_up > 0);
      CHECK(steps_up <= static_cast<int>(kSpringBackS * m.control_hz));
      CHECK(s.presses[b] == press);
      CHECK(s.light_on[b] == (press % 2 == 1 ? 1 : 0));
      for (size_t o = 0; o < m.buttons.size(); ++o)
        if (o != b) CHECK(s.presses[o] == (o < b ? 2 : 0));
    }
  }
}

TEST_CASE("the gripper holds the block while the arm moves at 0.3 m/s", "[physics][sanity]") {
  const auto& c = Ctrl();
  physics::World w(c.model_ptr());
  const double yaw = M_PI / 2;
  Drive(&w, {P(-0.15, -0.05, 0.78, yaw, 0.035, 1.5), P(-0.15, -0.05, 0.628, yaw, 0.035, 1.0),
             P(-0.15, -0.05, 0.628, yaw, 0.0, 0.6), P(-0.15, -0.05, 0.80, yaw, 0.0, 1.0), P(-0.15, -0.05, 0.80, yaw, 0.0, 0.5)},
        [](const physics::State&) {});
  robot::Observation o = c.Observe(w.GetState());
  REQUIRE(o[10] > 0.75);  // lifted
  const Eigen::Vector3d offset0(o[8] - o[0], o[9] - o[1], o[10] - o[2]);
  // 3 s of constant-speed motion at 0.3 m/s: x back and forth over 0.3 m.
  const double v = 0.3, dt = 1.0 / c.model().control_hz;
  double x = -0.15, dir = 1, max_slip = 0, travelled = 0;
  for (int t = 0; t < static_cast<int>(3.0 / dt); ++t) {
    x += dir * v * dt;
    travelled += v * dt;
    if (x > 0.15 || x < -0.15) dir = -dir;
    c.Step(&w, A(x, -0.05, 0.80, yaw, 0.0));
    o = c.Observe(w.GetState());
    const Eigen::Vector3d offset(o[8] - o[0], o[9] - o[1], o[10] - o[2]);
    max_slip = std::max(max_slip, (offset - offset0).norm());
  }
  INFO("max slip " << max_slip * 1e3 << " mm over " << travelled << " m");
  CHECK(max_slip < kGraspSlipM);
  CHECK(o[10] > 0.75);  // still held
}
