// Stand-in for render/video.h in the light pg-sim build (apps/CMakeLists.txt): the same
// render::Recorder interface without the renderer, so that pg-sim does not load OSMesa, LLVM,
// OpenCV and their dependencies at start-up. A run that asks for --video or --frames never gets
// here: forward.cpp hands it to pg-sim-render (the same program linked with the renderer)
// before main() starts.
#pragma once

#include <memory>
#include <string>

#include "physics/state.h"
#include "scene/model.h"

namespace pg::render {

class Recorder {
 public:
  Recorder(std::shared_ptr<const scene::Model> model, int size, const std::string& video_path, const std::string& frames_dir);
  void Add(const physics::State& state);
  void Close();
  int frames() const { return 0; }
};

}  // namespace pg::render
