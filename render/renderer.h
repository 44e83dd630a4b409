// render::Renderer: offscreen OpenGL (OSMesa, llvmpipe, GL 3.3 core) images of the playground.
//
// A Renderer uploads every visual of a Model once (boxes, spheres and cylinders tessellated here,
// mesh shapes from Shape::mesh) and then draws any physics::State from any camera:
//   * per visual: world pose = LinkFrames(model, state)[body][link] * visual.origin;
//   * shading: base colour (URDF rgba) x (ambient + a key and a fill directional light), Lambert,
//     evaluated per vertex (exact on flat box faces; no shadows, no specular, no anti-aliasing);
//   * lamps (the visuals of Model::buttons[i].lamp): drawn unlit in a bright colour when
//     state.light_on[i] != 0, with ordinary shading of their dim URDF colour otherwise;
//   * a neutral grey background.
// Rendering is a pure function of (Model, State, camera, size): the same inputs give the same
// bytes, in one process or across processes (llvmpipe only: another Mesa driver gives other
// bytes).
//
// Images are 8-bit RGB, HWC, contiguous, row 0 = TOP of the image (see render/camera.h for the
// pixel convention; OpenGL's bottom-up rows are flipped on read-back).
//
// Process-wide side effects of the first Renderer:
//   * GALLIUM_DRIVER is set to llvmpipe (softpipe, for one, gives other bytes); a context that
//     reports another renderer is refused;
//   * LP_NUM_THREADS is set to 0 (llvmpipe renders in the calling thread: faster and steadier for
//     small images) unless it is already set in the environment;
//   * glibc's malloc trim/mmap thresholds are raised (mallopt) to stop per-frame page faults that
//     made llvmpipe 3-5x slower at random (measured on Mesa 22.3.6: about 300 faults per frame
//     from heap trimming; mallopt(M_MMAP_THRESHOLD, 64 MB) and M_TRIM_THRESHOLD 256 MB remove them). RendererOptions can turn either off.
// A Renderer may be used from one thread at a time; Render() makes its context current.
// Never link libGL / OpenGL::GL next to this library: OSMesa exports the gl* functions itself and
// a libGL earlier on the link line silently turns every call into a no-op.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "physics/state.h"
#include "render/camera.h"
#include "scene/model.h"

namespace pg::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // height * width * 3 bytes, row 0 = top, RGB per pixel

  const uint8_t* at(int row, int col) const { return rgb.data() + (static_cast<size_t>(row) * width + col) * 3; }
  uint8_t* at(int row, int col) { return rgb.data() + (static_cast<size_t>(row) * width + col) * 3; }
};

// 64-bit hash of an image's size and bytes (for determinism checks).
uint64_t HashImage(const Image& img);

struct RendererOptions {
  bool single_thread = true;  // set LP_NUM_THREADS=0 if unset (before the first context)
  bool tune_malloc = true;    // mallopt(M_MMAP_THRESHOLD / M_TRIM_THRESHOLD), once per process
};

// Background colour of every image (RGB bytes), for "is anything drawn here" checks.
constexpr uint8_t kBackground[3] = {200, 203, 208};

class Renderer {
 public:
  // Creates the OSMesa context and uploads the model's geometry. Throws pg::Error if the
  // context cannot be created, GL_VERSION is NULL (e.g. libGL linked in front of OSMesa), a
  // shader fails to compile or the size is not positive.
  Renderer(std::shared_ptr<const scene::Model> model, int width, int height, RendererOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `state` seen from `camera`. Throws pg::Error if the state does not fit the model.
  Image Render(const physics::State& state, const CameraSpec& camera);
  // Same, from the Model's camera.
  Image Render(const physics::State& state);
  // Same, into an existing image (reuses its storage).
  void RenderInto(const physics::State& state, const CameraSpec& camera, Image* out);

  int width() const { return width_; }
  int height() const { return height_; }
  const scene::Model& model() const { return *model_; }
  const std::string& gl_version() const { return gl_version_; }
  const std::string& gl_renderer() const { return gl_renderer_; }
  int num_triangles() const { return num_triangles_; }
  int num_draws() const { return num_draws_; }

 private:
  struct Impl;
  std::shared_ptr<const scene::Model> model_;
  int width_, height_;
  std::string gl_version_, gl_renderer_;
  int num_triangles_ = 0;
  int num_draws_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pg::render
