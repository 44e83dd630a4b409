// Finger range: the fingers stay within their joint limits ([0, 0.045] m) under any action,
// including 10 minutes of uniformly random actions (the arm slammed into the desk, the door,
// the block, fingers commanded apart while the coupling holds them together).
#include <catch2/catch.hpp>

#include <sstream>

#include "tasks/play.h"
#include "test_util.h"

using namespace pg;

TEST_CASE("fingers stay within 1 mm of their limits in 10 minutes of random actions", "[physics][sanity][fingers]") {
  constexpr double kSlackM = 1e-3;
  const auto model = test::ShippedModel();
  const robot::Controller c(model);
  const auto& m = *model;
  const int dof[2] = {m.link(m.robot.fingers[0]).dof, m.link(m.robot.fingers[1]).dof};
  const double lo = m.link(m.robot.fingers[0]).lower, hi = m.link(m.robot.fingers[0]).upper;
  REQUIRE(lo == 0.0);
  REQUIRE(hi == Approx(0.045));
  physics::World w(model);
  Rng rng(20240607);
  const int steps = static_cast<int>(10 * 60 * m.control_hz);
  double q_min = 1e9, q_max = -1e9;
  int outside = 0, with_contacts = 0;
  std::string first;
  for (int t = 0; t < steps; ++t) {
    c.Step(&w, tasks::RandomAction(rng));
    bool bad = false;
    for (int k = 0; k < 2; ++k) {
      const double q = w.q(dof[k]);
      q_min = std::min(q_min, q);
      q_max = std::max(q_max, q);
      bad |= q < lo - kSlackM || q > hi + kSlackM;
    }
    const physics::State s = w.GetState();
    with_contacts += s.manifolds.empty() ? 0 : 1;
    if (bad && outside++ == 0) {
      std::ostringstream o;
      o << "step " << t << ": fingers " << w.q(dof[0]) << ", " << w.q(dof[1]) << "; contacts:";
      for (const auto& mf : s.manifolds) o << " " << w.ObjectName(mf.object0) << "/" << w.ObjectName(mf.object1) << "(" << mf.points.size() << ")";
      first = o.str();
    }
  }
  INFO("finger range [" << q_min << ", " << q_max << "], " << outside << " of " << steps << " control steps outside; first: " << first);
  CHECK(outside == 0);
  CHECK(q_min >= lo - kSlackM);
  CHECK(q_max <= hi + kSlackM);
  // The random actions really drive the fingers across their range and into contacts.
  CHECK(q_min < lo + 0.005);
  CHECK(q_max > hi - 0.005);
  CHECK(with_contacts > steps / 4);
}
