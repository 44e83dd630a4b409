// The renderer as an Env camera (rollout::ImageSource): the model's camera at size x size.
#pragma once

#include <memory>

#include "render/renderer.h"
#include "rollout/env.h"

namespace pg::render {

class EnvCamera : public rollout::ImageSource {
 public:
  EnvCamera(std::shared_ptr<const scene::Model> model, int size);
  void Render(const physics::State& s, rollout::Observation* obs) override;

 private:
  Renderer renderer_;
  CameraSpec camera_;
  Image image_;
};

// A factory for rollout::RunOptions::camera (null when size <= 0).
std::function<std::unique_ptr<rollout::ImageSource>()> EnvCameraFactory(std::shared_ptr<const scene::Model> model, int size);

}  // namespace pg::render
