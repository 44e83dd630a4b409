#include "render/env_camera.h"

namespace pg::render {

EnvCamera::EnvCamera(std::shared_ptr<const scene::Model> model, int size)
    : renderer_(model, size, size), camera_(CameraSpec::FromModel(*model)) {}

void EnvCamera::Render(const physics::State& s, rollout::Observation* obs) {
  renderer_.RenderInto(s, camera_, &image_);
  obs->rgb = image_.rgb;
  obs->rgb_height = image_.height;
  obs->rgb_width = image_.width;
}

std::function<std::unique_ptr<rollout::ImageSource>()> EnvCameraFactory(std::shared_ptr<const scene::Model> model, int size) {
  if (size <= 0) return nullptr;
  return [model, size] { return std::make_unique<EnvCamera>(model, size); };
}

}  // namespace pg::render
