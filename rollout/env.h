// rollout::Env: one simulated playground an episode runs in — Model, World, Controller, and
// optionally a camera. Reset it to a State (or to serialized keyframe bytes from a dataset), step
// it with actions, read observations (19-d + lamps, + image when it has a camera), the state and
// its hash. Policies never see an Env; RunEpisode (rollout/episode.h) connects the two.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "physics/world.h"
#include "robot/control.h"
#include "rollout/policy.h"
#include "tasks/tasks.h"

namespace pg::rollout {

// A camera for an Env. render/ implements it (render/env_camera.h); rollout/ does not link GL.
class ImageSource {
 public:
  virtual ~ImageSource() = default;
  // Fills obs->rgb (H x W x 3, row 0 = top), obs->rgb_height and obs->rgb_width for state `s`.
  virtual void Render(const physics::State& s, Observation* obs) = 0;
};

class Env {
 public:
  // `camera` may be null (state observations only).
  explicit Env(std::shared_ptr<const scene::Model> model, std::unique_ptr<ImageSource> camera = nullptr);

  // Puts the world in `s` exactly; returns its observation. The step counter restarts at 0.
  Observation Reset(const physics::State& s);
  // Same from physics::Serialize bytes (a dataset keyframe); `where` prefixes errors
  // ("file.h5: /data/demo_3/states/bytes[keyframe 0]").
  Observation ResetToBytes(const std::vector<uint8_t>& bytes, const std::string& where);
  // One 30 Hz control step (Controller::Step: validated, clipped, IK, 8 physics steps).
  Observation Step(const robot::Action& action);

  // Counts a control step taken directly on world() (an EpisodeRecorder stepping it).
  void CountStep() { ++steps_; }
  // The current observation (with an image when the Env has a camera).
  Observation Observe() const;
  // What a task checker sees now.
  tasks::Snapshot Snap() const { return tasks::Snap(controller_, world_.GetState()); }
  physics::State state() const { return world_.GetState(); }
  uint64_t state_hash() const { return physics::Hash(world_.GetState()); }
  int64_t steps() const { return steps_; }
  bool has_camera() const { return camera_ != nullptr; }

  const scene::Model& model() const { return *model_; }
  const std::shared_ptr<const scene::Model>& model_ptr() const { return model_; }
  const robot::Controller& controller() const { return controller_; }
  // Direct access for recording and scripted (privileged) agents.
  physics::World* world() { return &world_; }
  const physics::World& world() const { return world_; }

 private:
  std::shared_ptr<const scene::Model> model_;
  robot::Controller controller_;
  physics::World world_;
  std::unique_ptr<ImageSource> camera_;
  int64_t steps_ = 0;
};

// Observation of a state without an Env (no image).
Observation ObservationOf(const robot::Controller& c, const physics::State& s, int64_t step = 0);
// The checker's view of an Observation (its 19 values and lamps).
tasks::Snapshot SnapshotOf(const Observation& o);

}  // namespace pg::rollout
