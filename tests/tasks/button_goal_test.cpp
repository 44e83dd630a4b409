// A goal must be able to say which button was pushed: the buttons spring back, so the 19-d
// observation after a press is (for the button) the same as before it. The learner's 22-d state
// (rollout/policy.h StateVector: 19 + the three lamps) carries the toggle. Each push-button expert
// demo, collected as pg-collect collects it (sampled start, expert plan, 10 settle steps), must end
// in a 22-d state that differs from its start exactly in that button's lamp.
#include <catch2/catch.hpp>

#include "rollout/policy.h"
#include "tasks/experts.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;

TEST_CASE("push-button demos: the final 22-d state differs from the start in that lamp", "[tasks][buttons]") {
  robot::Controller c(test::ShippedModel());
  Experts ex(c);
  physics::World w(c.model_ptr()), scratch(c.model_ptr());
  constexpr int kObs = robot::kObsDim;
  for (Task t : {Task::kPushRed, Task::kPushGreen, Task::kPushBlue}) {
    const int k = static_cast<int>(t) - static_cast<int>(Task::kPushRed);
    for (int i = 0; i < 3; ++i) {
      Rng rng(900 + 10 * k + i);
      const physics::State s0 = ex.SampleStart(t, rng, &scratch);
      const Snapshot a = Snap(c, s0);
      Snapshot goal;
      auto actions = robot::Interpolate(c.HoldAction(s0), ex.Plan(t, a, rng, &goal), c.model().control_hz);
      for (int h = 0; h < 10; ++h) actions.push_back(actions.back());
      w.SetState(s0);
      for (const auto& act : actions) c.Step(&w, act);
      const Snapshot z = Snap(c, w.GetState());
      INFO(Name(t) << " demo " << i);
      REQUIRE(Success(t, a, goal, z));
      const auto v0 = rollout::StateVector(a.obs.data(), a.lights.data());
      const auto v1 = rollout::StateVector(z.obs.data(), z.lights.data());
      REQUIRE(v0.size() == 22);
      CHECK(v0 != v1);
      // The lamp part: that button's lamp toggled, the others not.
      for (int j = 0; j < robot::kLampCount; ++j) {
        INFO("lamp " << j);
        CHECK((v0[kObs + j] != v1[kObs + j]) == (j == k));
      }
      // The button itself has sprung back: its pressed amount (obs 16 + k) is as at the start, so
      // without the lamps nothing in the object state would say which button was pushed.
      CHECK(std::abs(z.obs[16 + k] - a.obs[16 + k]) < 0.05);
      for (int d = 8; d < kObs; ++d) CHECK(std::abs(z.obs[d] - a.obs[d]) < 0.02);
    }
  }
}
