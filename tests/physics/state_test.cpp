// State: serialization round trip, rejection of bad bytes, hash and comparison over every field.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "test_util.h"

using namespace pg;

namespace {

physics::State BusyState() {
  static physics::State s = [] {
    robot::Controller c(test::ShippedModel());
    physics::World w(c.model_ptr());
    const auto actions = test::ContactRichActions(c, 570, 3);  // mid-grasp in the tour
    for (const auto& a : actions) c.Step(&w, a);
    return w.GetState();
  }();
  return s;
}

}  // namespace

TEST_CASE("serialize/deserialize round-trips every field", "[state]") {
  const physics::State s = BusyState();
  REQUIRE(!s.manifolds.empty());
  const auto bytes = physics::Serialize(s);
  const physics::State back = physics::Deserialize(bytes, *test::ShippedModel(), "mem");
  CHECK(physics::Equal(s, back));
  CHECK(physics::Hash(s) == physics::Hash(back));
  CHECK(physics::FirstDifference(s, back).empty());
  CHECK(physics::Serialize(back) == bytes);
}

TEST_CASE("hash, Equal and FirstDifference see a change in any field", "[state]") {
  const physics::State s = BusyState();
  auto changed = [&](const char* what, auto mutate) {
    physics::State t = s;
    mutate(t);
    INFO(what);
    CHECK(physics::Hash(t) != physics::Hash(s));
    CHECK_FALSE(physics::Equal(t, s));
    CHECK_FALSE(physics::FirstDifference(t, s).empty());
  };
  changed("step", [](physics::State& t) { t.step += 1; });
  changed("q", [](physics::State& t) { t.q[3] = std::nextafter(t.q[3], 10.0); });
  changed("qd", [](physics::State& t) { t.qd[0] += 1e-12; });
  changed("rigid com", [](physics::State& t) { t.rigid[0].com.origin[2] += 1e-15; });
  changed("rigid interp", [](physics::State& t) { t.rigid[0].interp_ang_vel[1] += 1e-9; });
  changed("manifold impulse", [](physics::State& t) { t.manifolds[0].points[0].applied_impulse += 1e-12; });
  changed("manifold lateral", [](physics::State& t) { t.manifolds[0].points[0].lateral_dir2[0] += 1e-12; });
  changed("manifold life", [](physics::State& t) { t.manifolds[0].points[0].life_time += 1; });
  changed("manifold dropped", [](physics::State& t) { t.manifolds.pop_back(); });
  changed("motor target", [](physics::State& t) { t.motor_target[8] += 1e-9; });
  changed("light", [](physics::State& t) { t.light_on[1] ^= 1; });
  changed("button latch", [](physics::State& t) { t.button_down[2] ^= 1; });
  changed("presses", [](physics::State& t) { t.presses[0] += 1; });
  changed("clipped", [](physics::State& t) { t.actions_clipped += 1; });
  changed("rng", [](physics::State& t) { t.rng.NextU64(); });
  CHECK(physics::FirstDifference(s, [&] { auto t = s; t.q[5] += 1; return t; }()) == "q[5]");
}

TEST_CASE("deserialize rejects foreign, truncated, padded and non-finite bytes", "[state][bad-input]") {
  const auto& model = *test::ShippedModel();
  const auto good = physics::Serialize(BusyState());
  auto fails_with = [&](std::vector<uint8_t> bytes, const std::string& needle) {
    try {
      physics::Deserialize(bytes, model, "snap.bin");
      FAIL("no error for " << needle);
    } catch (const Error& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.rfind("snap.bin: ", 0) == 0);
      CHECK(what.find(needle) != std::string::npos);
      CHECK(what.find('\n') == std::string::npos);
    }
  };
  auto bad_magic = good;
  bad_magic[0] ^= 0xff;
  fails_with(bad_magic, "bad magic");
  auto bad_version = good;
  bad_version[4] = 99;
  fails_with(bad_version, "version 99");
  fails_with(std::vector<uint8_t>(good.begin(), good.begin() + good.size() / 2), "truncated");
  auto padded = good;
  padded.push_back(0);
  fails_with(padded, "trailing");
  // Overwrite the first q value (after magic, version, step, q's length) with NaN.
  auto nan = good;
  const double v = std::nan("");
  std::memcpy(nan.data() + 4 + 4 + 8 + 4, &v, 8);
  fails_with(nan, "non-finite");
  fails_with({}, "truncated");
}

TEST_CASE("deserialize checks sizes against the model", "[state][bad-input]") {
  physics::State s = BusyState();
  s.q.pop_back();
  try {
    physics::Deserialize(physics::Serialize(s), *test::ShippedModel(), "x");
    FAIL("accepted a state with the wrong number of joints");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("field q has") != std::string::npos);
  }
}

TEST_CASE("World::SetState rejects a state of the wrong shape", "[state][bad-input]") {
  physics::World w(test::ShippedModel());
  physics::State s = w.GetState();
  s.motor_target.push_back(0);
  CHECK_THROWS_AS(w.SetState(s), Error);
  physics::State m = BusyState();
  m.manifolds[0].object1 = 100000;
  CHECK_THROWS_AS(w.SetState(m), Error);
}
