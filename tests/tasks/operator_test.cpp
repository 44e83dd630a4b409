// The play operator's options (tasks/operator.h): pace changes how fast a behaviour is played,
// not which one; home_probability sends the arm back near its rest pose after a behaviour.
#include <catch2/catch.hpp>

#include <algorithm>

#include "tasks/experts.h"
#include "tasks/operator.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;

namespace {

double Seconds(const prim::Path& p) {
  double s = 0;
  for (const auto& w : p) s += w.seconds;
  return s;
}

}  // namespace

TEST_CASE("operator: pace plays the same behaviours faster", "[tasks][operator]") {
  robot::Controller c(test::ShippedModel());
  Rng start_rng(3);
  const Snapshot s = Snap(c, c.InitialState(0.01, start_rng));
  OperatorOptions slow, fast;  // the repertoire's behaviours (expert plans keep their own pace)
  slow.expert_share = fast.expert_share = 0.0;
  slow.pace = 1.0;
  fast.pace = 1.6;
  const Operator a(c, slow), b(c, fast);
  double ta = 0, tb = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    Rng ra(seed), rb(seed);
    std::string na, nb;
    const prim::Path pa = a.Next(s, ra, &na), pb = b.Next(s, rb, &nb);
    CHECK(na == nb);  // the same choice: pace does not enter the behaviour's weights
    ta += Seconds(pa);
    tb += Seconds(pb);
  }
  INFO("40 behaviours: " << ta << " s at pace 1, " << tb << " s at pace 1.6");
  // Every timing divided by the speed shrinks by 1.6; holds and pauses drawn in seconds do not.
  CHECK(tb < 0.75 * ta);
  CHECK(tb > 0.5 * ta);
}

TEST_CASE("operator: home_probability ends behaviours near the rest pose", "[tasks][operator]") {
  robot::Controller c(test::ShippedModel());
  Rng start_rng(4);
  const Snapshot s = Snap(c, c.InitialState(0.01, start_rng));
  const Eigen::Vector3d home = prim::GoHome(c, 1.0).front().position;
  auto near_home = [&](const prim::Path& p) {
    const Eigen::Vector3d d = p.back().position - home;
    return std::abs(d.x()) <= 0.03 + 1e-12 && std::abs(d.y()) <= 0.03 + 1e-12 && std::abs(d.z()) <= 0.02 + 1e-12;
  };
  OperatorOptions never, always;  // the repertoire's behaviours (an expert plan ends where its task does)
  never.expert_share = always.expert_share = 0.0;
  never.home_probability = 0.0;
  always.home_probability = 1.0;
  int n_never = 0, n_always = 0;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    Rng r0(seed), r1(seed);
    n_never += near_home(Operator(c, never).Next(s, r0));
    n_always += near_home(Operator(c, always).Next(s, r1));
  }
  CHECK(n_always == 30);
  CHECK(n_never < 10);
}

TEST_CASE("operator: expert_share plays the experts' task plans where they can start", "[tasks][operator]") {
  robot::Controller c(test::ShippedModel());
  Rng start_rng(5);
  const Snapshot s = Snap(c, c.InitialState(0.01, start_rng));
  // The initial scene: block flat on the desk, door and drawer closed.
  const std::vector<Task> f = Operator::ExpertFeasible(s);
  auto has = [&](Task t) { return std::find(f.begin(), f.end(), t) != f.end(); };
  CHECK(has(Task::kOpenSliding));
  CHECK(has(Task::kOpenDrawer));
  CHECK(has(Task::kPushRed));
  CHECK_FALSE(has(Task::kCloseSliding));
  CHECK_FALSE(has(Task::kPullOutOfShelf));
  CHECK_FALSE(has(Task::kGraspLift));
  OperatorOptions all, none, half;  // half: the default
  all.expert_share = 1.0;
  none.expert_share = 0.0;
  CHECK(half.expert_share == 0.5);
  int experts = 0, repertoire = 0, mixed = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Rng r0(seed), r1(seed), r2(seed);
    std::string a, b, h;
    Operator(c, all).Next(s, r0, &a);
    Operator(c, none).Next(s, r1, &b);
    Operator(c, half).Next(s, r2, &h);
    experts += a.rfind("expert_", 0) == 0;
    repertoire += b.rfind("expert_", 0) == 0;
    mixed += h.rfind("expert_", 0) == 0;
  }
  CHECK(experts == 20);
  CHECK(repertoire == 0);
  INFO("default share: " << mixed << " of 20 behaviours from the experts' plans");
  CHECK(mixed >= 4);  // Binomial(20, 0.5): outside [4, 16] with probability 0.3%
  CHECK(mixed <= 16);
}

TEST_CASE("operator: rest_seconds ends every behaviour with the arm held still", "[tasks][operator]") {
  robot::Controller c(test::ShippedModel());
  Rng start_rng(6);
  const Snapshot s = Snap(c, c.InitialState(0.01, start_rng));
  for (double share : {0.0, 1.0}) {
    OperatorOptions o;
    o.rest_seconds = 1.0;
    o.expert_share = share;
    for (uint64_t seed = 0; seed < 20; ++seed) {
      Rng r(seed);
      const prim::Path p = Operator(c, o).Next(s, r);
      REQUIRE(p.size() >= 2);
      const robot::Waypoint &a = p[p.size() - 2], &b = p.back();
      CHECK(a.position == b.position);
      CHECK(a.rpy == b.rpy);
      CHECK(a.fingers == b.fingers);
      CHECK(b.seconds >= 0.3);
      CHECK(b.seconds <= 1.0);
    }
  }
}

TEST_CASE("operator: rare_boost chooses the rarer states' behaviours more often - 1 changes nothing", "[tasks][operator]") {
  robot::Controller c(test::ShippedModel());
  Rng start_rng(6);
  // The initial scene: a flat block on the desk, so that stand_up is one of the choices.
  const Snapshot s = Snap(c, c.InitialState(0.01, start_rng));
  OperatorOptions plain, one, boosted;
  plain.expert_share = one.expert_share = boosted.expert_share = 0.0;
  one.rare_boost = 1.0;
  boosted.rare_boost = 20.0;
  CHECK(OperatorOptions().rare_boost == 1.0);
  const auto& rare = Operator::RareBehaviours();
  const auto& all = Operator::Repertoire();
  for (const auto& n : rare) CHECK(std::find(all.begin(), all.end(), n) != all.end());
  int n_plain = 0, n_boosted = 0;
  for (uint64_t seed = 0; seed < 60; ++seed) {
    Rng r0(seed), r1(seed), r2(seed);
    std::string a, b, d;
    const prim::Path pa = Operator(c, plain).Next(s, r0, &a);
    const prim::Path pb = Operator(c, one).Next(s, r1, &b);
    Operator(c, boosted).Next(s, r2, &d);
    CHECK(a == b);  // the same choice and the same draws after it
    CHECK(r0.NextU64() == r1.NextU64());
    n_plain += std::find(rare.begin(), rare.end(), a) != rare.end();
    n_boosted += std::find(rare.begin(), rare.end(), d) != rare.end();
  }
  INFO("rare behaviours in 60: " << n_plain << " plain, " << n_boosted << " boosted 20x");
  CHECK(n_boosted > 2 * n_plain);
  CHECK(n_boosted >= 30);
}
