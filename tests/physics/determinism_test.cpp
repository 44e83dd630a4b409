// Bit-reproducibility: fresh worlds, snapshot/restore in place and into fresh worlds, and
// rebuild-and-replay all give identical states.
#include <catch2/catch.hpp>

#include "test_util.h"

using namespace pg;

namespace {

const robot::Controller& Ctrl() {
  static robot::Controller c(test::ShippedModel());
  return c;
}

const std::vector<robot::Action>& Actions3000() {
  static std::vector<robot::Action> a = test::ContactRichActions(Ctrl(), 3000, 11);
  return a;
}

}  // namespace

TEST_CASE("two fresh worlds given the same 3000 control steps agree at every step", "[determinism]") {
  const auto& c = Ctrl();
  const auto& actions = Actions3000();
  physics::World a(c.model_ptr()), b(c.model_ptr());
  size_t with_contacts = 0, mismatches = 0;
  for (size_t t = 0; t < actions.size(); ++t) {
    c.Step(&a, actions[t]);
    c.Step(&b, actions[t]);
    const physics::State sa = a.GetState(), sb = b.GetState();
    if (physics::Hash(sa) != physics::Hash(sb)) {
      ++mismatches;
      INFO("first difference at step " << t << ": " << physics::FirstDifference(sa, sb));
      CHECK(false);
      break;
    }
    with_contacts += sa.manifolds.empty() ? 0 : 1;
  }
  CHECK(mismatches == 0);
  // The sequence must really exercise contacts (grasping, door, drawer, buttons).
  CHECK(with_contacts > actions.size() / 3);
  const physics::State end = a.GetState();
  CHECK(end.presses[0] >= 1);
  CHECK(end.presses[1] >= 1);
  CHECK(end.presses[2] >= 1);
}

TEST_CASE("snapshot/restore at 50 seeded random steps is exact, in place and into fresh worlds", "[determinism][restore]") {
  const auto& c = Ctrl();
  std::vector<robot::Action> actions(Actions3000().begin(), Actions3000().begin() + 1200);
  const int64_t horizon = 40;  // control steps continued after each restore
  Rng rng(2024);
  std::vector<int64_t> points;
  for (int i = 0; i < 50; ++i) points.push_back(static_cast<int64_t>(rng.Below(actions.size() - horizon)));
  std::sort(points.begin(), points.end());

  physics::World w(c.model_ptr());
  int64_t t = 0;
  int with_contacts = 0, mid_grasp = 0;
  for (int64_t k : points) {
    if (k < t) {  // points closer than the horizon: go back to the start and replay
      w.SetState(physics::InitialState(c.model()));
      t = 0;
    }
    for (; t < k; ++t) c.Step(&w, actions[t]);
    const physics::State snap = w.GetState();
    with_contacts += snap.manifolds.empty() ? 0 : 1;
    const robot::Observation o = c.Observe(snap);
    mid_grasp += (o[10] > 0.64 && o[6] < 0.03) ? 1 : 0;  // block lifted, fingers closing
    // Reference: continue straight on.
    for (int64_t i = 0; i < horizon; ++i) c.Step(&w, actions[k + i]);
    const physics::State ref = w.GetState();
    // In place.
    w.SetState(snap);
    CHECK(physics::Hash(w.GetState()) == physics::Hash(snap));
    for (int64_t i = 0; i < horizon; ++i) c.Step(&w, actions[k + i]);
    {
      const physics::State got = w.GetState();
      INFO("in place, snapshot at " << k << ": " << physics::FirstDifference(ref, got));
      CHECK(physics::Equal(ref, got));
    }
    // Into a fresh world (also through serialization).
    physics::World fresh(c.model_ptr());
    fresh.SetState(physics::Deserialize(physics::Serialize(snap), c.model(), "test"));
    for (int64_t i = 0; i < horizon; ++i) c.Step(&fresh, actions[k + i]);
    {
      const physics::State got = fresh.GetState();
      INFO("fresh world, snapshot at " << k << ": " << physics::FirstDifference(ref, got));
      CHECK(physics::Equal(ref, got));
    }
    // Leave w where the straight run was.
    w.SetState(ref);
    t = k + horizon;
  }
  CHECK(with_contacts >= 25);
  CHECK(mid_grasp >= 1);
}

TEST_CASE("restore agrees with rebuild-and-replay from the initial state", "[determinism][restore]") {
  const auto& c = Ctrl();
  const auto& all = Actions3000();
  for (int64_t k : {37, 260, 555, 590, 700}) {
    // Straight run to k + 30.
    physics::World a(c.model_ptr());
    for (int64_t t = 0; t < k; ++t) c.Step(&a, all[t]);
    const physics::State snap = a.GetState();
    // Rebuild a world and replay every action from the start.
    physics::World replay(c.model_ptr());
    for (int64_t t = 0; t < k + 30; ++t) c.Step(&replay, all[t]);
    // Restore into a fresh world and continue.
    physics::World restored(c.model_ptr());
    restored.SetState(snap);
    for (int64_t t = k; t < k + 30; ++t) c.Step(&restored, all[t]);
    INFO("k = " << k << ": " << physics::FirstDifference(replay.GetState(), restored.GetState()));
    CHECK(physics::Equal(replay.GetState(), restored.GetState()));
  }
}
