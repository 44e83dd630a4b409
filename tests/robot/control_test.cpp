// Action and observation spaces.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "test_util.h"

using namespace pg;

TEST_CASE("the observation has the paper's 19 named dimensions", "[robot][obs]") {
  robot::Controller c(test::ShippedModel());
  const physics::State s = physics::InitialState(c.model());
  const robot::Observation o = c.Observe(s);
  CHECK(robot::kObsNames.size() == 19);
  CHECK(std::string(robot::kObsNames[8]) == "block_x");
  // The block starts where the scene puts it, lying flat; everything closed, nothing pressed.
  CHECK(o[8] == Approx(-0.15));
  CHECK(o[9] == Approx(-0.05));
  CHECK(o[10] == Approx(0.625));
  for (int i = 11; i < 19; ++i) CHECK(std::abs(o[i]) < 1e-12);
  CHECK(o[6] == Approx(0.04));
}

TEST_CASE("non-finite actions are rejected before they reach the physics", "[robot][bad-input]") {
  robot::Controller c(test::ShippedModel());
  physics::World w(c.model_ptr());
  const uint64_t before = physics::Hash(w.GetState());
  robot::Action a = c.HoldAction(w.GetState());
  a[4] = std::nan("");
  try {
    c.Step(&w, a);
    FAIL("accepted NaN");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("ee_pitch") != std::string::npos);
  }
  a[4] = INFINITY;
  CHECK_THROWS_AS(c.Step(&w, a), Error);
  CHECK(physics::Hash(w.GetState()) == before);  // nothing was applied
}

TEST_CASE("actions outside the bounds are clipped and counted", "[robot][action]") {
  robot::Controller c(test::ShippedModel());
  physics::World w(c.model_ptr());
  robot::Action a = c.HoldAction(w.GetState());
  c.Step(&w, a);
  CHECK(w.GetState().actions_clipped == 0);
  a[2] = 5.0;   // far above the bounds
  a[6] = -1.0;  // finger below 0
  for (int i = 0; i < 10; ++i) c.Step(&w, a);
  const physics::State s = w.GetState();
  CHECK(s.actions_clipped == 10);
  const auto& fm = c.arm().finger_motor();
  CHECK(s.motor_target[fm[0]] == robot::Bounds().lo[6]);
}

TEST_CASE("joint targets move no faster than the rated joint velocities", "[robot][action]") {
  robot::Controller c(test::ShippedModel());
  physics::World w(c.model_ptr());
  robot::Action a = c.HoldAction(w.GetState());
  a[0] += 0.5;  // a far target: IK wants a big jump
  a[5] = 1.5;
  const physics::State before = w.GetState();
  c.Step(&w, a);
  const physics::State after = w.GetState();
  const double dt = 1.0 / c.model().control_hz;
  double biggest = 0;
  for (int j = 0; j < c.arm().dofs(); ++j) {
    const int m = c.arm().motor_index()[j];
    const double moved = std::abs(after.motor_target[m] - before.motor_target[m]);
    CHECK(moved <= c.arm().max_velocity()[j] * dt + 1e-12);
    biggest = std::max(biggest, moved / (c.arm().max_velocity()[j] * dt));
  }
  CHECK(biggest > 0.99);  // at least one joint was limited
}

TEST_CASE("the initial end-effector perturbation moves the gripper by the requested distance", "[robot][perturb]") {
  robot::Controller c(test::ShippedModel());
  const Eigen::Vector3d home = c.arm().Tcp(c.arm().home()).translation();
  for (double m : {0.05, 0.1, 0.2}) {
    for (uint64_t seed : {1, 2, 3}) {
      Rng rng(seed);
      const physics::State s = c.InitialState(m, rng);
      const robot::Observation o = c.Observe(s);
      const double d = (Eigen::Vector3d(o[0], o[1], o[2]) - home).norm();
      INFO("perturbation " << m << " seed " << seed);
      CHECK(d == Approx(m).margin(2e-3));
    }
  }
  Rng a(7), b(7);
  CHECK(physics::Equal(c.InitialState(0.1, a), c.InitialState(0.1, b)));
  Rng z(7);
  CHECK(physics::Equal(c.InitialState(0.0, z), physics::InitialState(c.model())));
}
