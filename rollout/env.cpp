#include "rollout/env.h"

namespace pg::rollout {

Env::Env(std::shared_ptr<const scene::Model> model, std::unique_ptr<ImageSource> camera)
    : model_(model), controller_(model), world_(model), camera_(std::move(camera)) {}

Observation Env::Reset(const physics::State& s) {
  world_.SetState(s);
  steps_ = 0;
  return Observe();
}

Observation Env::ResetToBytes(const std::vector<uint8_t>& bytes, const std::string& where) {
  return Reset(physics::Deserialize(bytes, *model_, where));
}

Observation Env::Step(const robot::Action& action) {
  controller_.Step(&world_, action);
  ++steps_;
  return Observe();
}

Observation Env::Observe() const {
  const physics::State s = world_.GetState();
  Observation o = ObservationOf(controller_, s, steps_);
  if (camera_) camera_->Render(s, &o);
  return o;
}

Observation ObservationOf(const robot::Controller& c, const physics::State& s, int64_t step) {
  Observation o;
  o.state = c.Observe(s);
  o.lights = c.Lights(s);
  o.step = step;
  return o;
}

tasks::Snapshot SnapshotOf(const Observation& o) {
  tasks::Snapshot s;
  s.obs = o.state;
  s.lights = o.lights;
  return s;
}

}  // namespace pg::rollout
