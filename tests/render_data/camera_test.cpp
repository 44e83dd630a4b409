// Camera placement: the block must be visible (>= 15 block pixels at 128 x 128) in at least 97% of
// expert frames. Block pixels are counted by rendering each frame twice, with the block and with it
// moved far out of view: the pixels that differ are the block's visible pixels (no shadows or
// reflections in the renderer, so nothing else changes). Frames are the expert demos' images as
// pg-collect --obs rgb records them: the state before every action (sampled start, expert plan,
// 10 settle steps).
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <map>

#include "render/renderer.h"
#include "tasks/experts.h"
#include "test_util.h"

using namespace pg;
using namespace pg::tasks;

namespace {

constexpr int kSize = 128;
constexpr int kMinBlockPixels = 15;

// The states shown in the images of `per_task` expert demos of every task (every `stride`-th).
std::vector<std::pair<Task, physics::State>> ExpertFrames(const robot::Controller& c, int per_task, int stride,
                                                          uint64_t seed) {
  Experts ex(c);
  physics::World w(c.model_ptr()), scratch(c.model_ptr());
  std::vector<std::pair<Task, physics::State>> out;
  for (Task t : AllTasks())
    for (int i = 0; i < per_task; ++i) {
      Rng rng(seed + 1000 * static_cast<uint64_t>(t) + i);
      const physics::State s0 = ex.SampleStart(t, rng, &scratch);
      const Snapshot a = Snap(c, s0);
      Snapshot goal;
      auto actions = robot::Interpolate(c.HoldAction(s0), ex.Plan(t, a, rng, &goal), c.model().control_hz);
      for (int h = 0; h < 10; ++h) actions.push_back(actions.back());
      w.SetState(s0);
      for (size_t k = 0; k < actions.size(); ++k) {
        if (k % stride == 0) out.emplace_back(t, w.GetState());
        c.Step(&w, actions[k]);
      }
    }
  return out;
}

int BlockPixels(render::Renderer* r, const physics::State& s, const render::CameraSpec& cam, render::Image* with,
                render::Image* without) {
  physics::State hidden = s;
  PlaceBlock(r->model(), &hidden, Eigen::Vector3d(40, 40, -40), Eigen::Matrix3d::Identity());
  r->RenderInto(s, cam, with);
  r->RenderInto(hidden, cam, without);
  int n = 0;
  for (size_t p = 0; p < with->rgb.size(); p += 3)
    n += with->rgb[p] != without->rgb[p] || with->rgb[p + 1] != without->rgb[p + 1] ||
         with->rgb[p + 2] != without->rgb[p + 2];
  return n;
}

struct Visibility {
  int64_t frames = 0, visible = 0;
  std::map<Task, std::pair<int64_t, int64_t>> per_task;  // frames, visible
  double fraction() const { return frames ? double(visible) / frames : 0; }
};

Visibility Measure(render::Renderer* r, const std::vector<std::pair<Task, physics::State>>& frames,
                   const render::CameraSpec& cam) {
  Visibility v;
  render::Image a, b;
  for (const auto& [t, s] : frames) {
    const bool ok = BlockPixels(r, s, cam, &a, &b) >= kMinBlockPixels;
    ++v.frames;
    v.visible += ok;
    ++v.per_task[t].first;
    v.per_task[t].second += ok;
  }
  return v;
}

}  // namespace

TEST_CASE("block pixels: counted by rendering without the block", "[render][camera]") {
  robot::Controller c(test::ShippedModel());
  render::Renderer r(c.model_ptr(), kSize, kSize);
  const render::CameraSpec cam = render::CameraSpec::FromModel(c.model());
  Rng rng(1);
  physics::World w(c.model_ptr());
  const physics::State s = Settle(c, &w, c.InitialState(0.0, rng), 5);
  render::Image a, b;
  // In the open on the desk: many pixels; moved out of view: none.
  const int on_desk = BlockPixels(&r, s, cam, &a, &b);
  CHECK(on_desk >= 40);
  physics::State gone = s;
  PlaceBlock(c.model(), &gone, Eigen::Vector3d(40, 40, -40), Eigen::Matrix3d::Identity());
  CHECK(BlockPixels(&r, gone, cam, &a, &b) == 0);
  // Under the closed drawer's desk top (inside the housing): hidden.
  physics::State under = s;
  PlaceBlock(c.model(), &under, Eigen::Vector3d(0.26, 0.0, 0.47), Eigen::Matrix3d::Identity());
  CHECK(BlockPixels(&r, under, cam, &a, &b) < kMinBlockPixels);
}

TEST_CASE("camera: the block is visible in >= 97% of expert frames (2 demos per task)", "[render][camera]") {
  robot::Controller c(test::ShippedModel());
  render::Renderer r(c.model_ptr(), kSize, kSize);
  const auto frames = ExpertFrames(c, 2, 2, 41);
  const Visibility v = Measure(&r, frames, render::CameraSpec::FromModel(c.model()));
  for (const auto& [t, ft] : v.per_task) INFO(Name(t) << ": " << ft.second << " / " << ft.first);
  INFO("visible in " << v.visible << " of " << v.frames << " frames");
  CHECK(v.fraction() >= 0.97);
}

// The full figure for docs/play.md: 10 demos per task, every frame (hidden; ~minutes).
//   build/tests/render_data/test_camera "[.camera_full]"
TEST_CASE("camera: full measurement, 10 demos per task", "[.camera_full]") {
  robot::Controller c(test::ShippedModel());
  render::Renderer r(c.model_ptr(), kSize, kSize);
  const auto frames = ExpertFrames(c, 10, 1, 1);
  const Visibility v = Measure(&r, frames, render::CameraSpec::FromModel(c.model()));
  for (const auto& [t, ft] : v.per_task)
    std::printf("%-18s %6lld / %6lld  %.1f%%\n", Name(t), static_cast<long long>(ft.second),
                static_cast<long long>(ft.first), 100.0 * ft.second / ft.first);
  std::printf("all                %6lld / %6lld  %.2f%% of frames show >= %d block pixels at %d x %d\n",
              static_cast<long long>(v.visible), static_cast<long long>(v.frames), 100 * v.fraction(), kMinBlockPixels,
              kSize, kSize);
  CHECK(v.fraction() >= 0.97);
}

// Camera search: candidate eyes (CAMERAS="ex,ey,ez,tx,ty,tz,fov;...") on 1 demo per task.
TEST_CASE("camera: candidates", "[.camera_search]") {
  robot::Controller c(test::ShippedModel());
  render::Renderer r(c.model_ptr(), kSize, kSize);
  const auto frames = ExpertFrames(c, 1, 3, 7);
  const char* env = std::getenv("CAMERAS");
  std::string list = env ? env : "";
  size_t pos = 0;
  while (pos < list.size()) {
    size_t end = list.find(';', pos);
    if (end == std::string::npos) end = list.size();
    double v[7];
    if (std::sscanf(list.substr(pos, end - pos).c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3],
                    &v[4], &v[5], &v[6]) == 7) {
      render::CameraSpec cam;
      cam.eye = Eigen::Vector3d(v[0], v[1], v[2]);
      cam.target = Eigen::Vector3d(v[3], v[4], v[5]);
      cam.fovy_deg = v[6];
      const Visibility vis = Measure(&r, frames, cam);
      std::string worst;
      for (const auto& [t, ft] : vis.per_task)
        if (ft.second < ft.first) worst += std::string(Name(t)) + "=" + std::to_string(ft.first - ft.second) + " ";
      std::printf("%s: %.3f (%lld frames) hidden: %s\n", list.substr(pos, end - pos).c_str(), vis.fraction(),
                  static_cast<long long>(vis.frames), worst.c_str());
      std::fflush(stdout);
    }
    pos = end + 1;
  }
}
