// pg-render-frame: renders one state of the Playground to a PNG (or just prints its image hash).
//
// The state is the initial state, optionally after K control steps of a built-in script, with
// optional lamp overrides. With --strip N it renders N states evenly spaced over the script
// (first and last included) and tiles them, --cols per row, into one PNG: a contact sheet of a
// run for people without a video player. The camera is the model's unless --eye/--target/--fovy are given
// (handy for trying a new `camera` line before putting it in the scene file).
#include <algorithm>
#include <cstdio>
#include <sstream>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "physics/world.h"
#include "render/renderer.h"
#include "render/video.h"
#include "robot/script.h"
#include "core/error.h"
#include "core/hash.h"

namespace pg {
namespace {

int RenderFrameMain(int argc, char** argv) {
  std::string scene_path = scene::DefaultScenePath();
  std::string out;
  std::string script;
  int64_t steps = -1;
  int size = 128, width = 0, height = 0;
  std::string lights;
  std::vector<double> eye, target;
  double fovy = 0;
  bool print_hash = false, print_info = false;
  int strip = 0, cols = 4;

  CLI::App app{"pg-render-frame: render one Playground state offscreen (OSMesa) to a PNG.\n"
               "Prints 'image-hash: <16 hex digits>' with --print-hash."};
  app.add_option("--scene", scene_path, "Scene file")->capture_default_str();
  app.add_option("--out,-o", out, "PNG file to write");
  app.add_option("--size", size, "Square image size (pixels)")->capture_default_str()->check(apps::Int(1, 8192));
  app.add_option("--width", width, "Image width (overrides --size)")->check(apps::Int(1, 8192));
  app.add_option("--height", height, "Image height (overrides --size)")->check(apps::Int(1, 8192));
  app.add_option("--script", script, "Run this built-in script first (tour, door, drawer, buttons, grasp)");
  app.add_option("--steps", steps, "Control steps of --script to run (default: all)")->check(apps::Int(0, 1e9));
  app.add_option("--lights", lights, "Override the lamps: one 0/1 per button, e.g. 101");
  app.add_option("--eye", eye, "Camera eye x y z (default: the model's)")->expected(3)->check(apps::Num(-1000, 1000));
  app.add_option("--target", target, "Camera target x y z (default: the model's)")->expected(3)->check(apps::Num(-1000, 1000));
  app.add_option("--fovy", fovy, "Camera vertical field of view, degrees (default: the model's)")->check(apps::Num(1, 170));
  app.add_option("--strip", strip, "Tile N states evenly spaced over --script into one image")
      ->check(apps::Int(2, 64));
  app.add_option("--cols", cols, "Images per row of --strip")->capture_default_str()->check(apps::Int(1, 64));
  app.add_flag("--print-hash", print_hash, "Print the image hash");
  app.add_flag("--info", print_info, "Print GL version, renderer, triangles and draw calls");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-render-frame");
  }
  if (width == 0) width = size;
  if (height == 0) height = size;

  if (strip > 0 && script.empty()) Fail("--strip", "needs --script");
  auto model = scene::LoadModel(scene_path);
  physics::State state = physics::InitialState(*model);
  std::vector<physics::State> strip_states;
  if (!script.empty()) {
    robot::Controller controller(model);
    Rng rng(0);
    const physics::State initial = controller.InitialState(0.0, rng);
    const std::vector<robot::Action> seq =
        robot::Interpolate(controller.HoldAction(initial), robot::Script(script), model->control_hz);
    int64_t n = static_cast<int64_t>(seq.size());
    if (steps >= 0 && steps < n) n = steps;
    physics::World world(model);
    world.SetState(initial);
    std::vector<int64_t> at;  // control steps to capture for --strip
    for (int i = 0; i < strip; ++i) at.push_back(n * i / (strip - 1));
    size_t next = 0;
    for (int64_t t = 0; t <= n; ++t) {
      while (next < at.size() && at[next] == t) {
        strip_states.push_back(world.GetState());
        ++next;
      }
      if (t < n) controller.Step(&world, seq[t]);
    }
    state = world.GetState();
  }
  if (!lights.empty()) {
    if (lights.size() != state.light_on.size() || lights.find_first_not_of("01") != std::string::npos)
      Fail("--lights", "need exactly " + std::to_string(state.light_on.size()) + " digits 0/1, got '" + lights + "'");
    for (size_t i = 0; i < lights.size(); ++i) state.light_on[i] = lights[i] == '1';
  }

  render::CameraSpec cam = render::CameraSpec::FromModel(*model);
  if (!eye.empty()) cam.eye = Eigen::Vector3d(eye[0], eye[1], eye[2]);
  if (!target.empty()) cam.target = Eigen::Vector3d(target[0], target[1], target[2]);
  if (fovy > 0) cam.fovy_deg = fovy;

  render::Renderer renderer(model, width, height);
  render::Image img;
  if (strip_states.empty()) {
    img = renderer.Render(state, cam);
  } else {  // a grid of tiles with a 2-pixel white gutter
    const int n = static_cast<int>(strip_states.size()), c = std::min(cols, n), r = (n + c - 1) / c, gap = 2;
    img.width = c * width + (c - 1) * gap;
    img.height = r * height + (r - 1) * gap;
    img.rgb.assign(static_cast<size_t>(img.width) * img.height * 3, 255);
    for (int i = 0; i < n; ++i) {
      const render::Image tile = renderer.Render(strip_states[i], cam);
      const int x0 = (i % c) * (width + gap), y0 = (i / c) * (height + gap);
      for (int y = 0; y < height; ++y)
        std::copy(tile.at(y, 0), tile.at(y, 0) + width * 3, img.at(y0 + y, x0));
    }
  }
  if (print_info)
    std::printf("gl-version: %s\ngl-renderer: %s\ntriangles: %d\ndraws: %d\n", renderer.gl_version().c_str(),
                renderer.gl_renderer().c_str(), renderer.num_triangles(), renderer.num_draws());
  if (!out.empty()) render::WritePng(out, img);
  if (print_hash) std::printf("image-hash: %s\n", HexDigest(render::HashImage(img)).c_str());
  if (out.empty() && !print_hash && !print_info) std::fprintf(stderr, "pg-render-frame: nothing to do (give --out or --print-hash)\n");
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-render-frame", pg::RenderFrameMain, argc, argv); }
