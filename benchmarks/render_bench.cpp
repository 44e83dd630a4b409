// render_bench: milliseconds per rendered frame (clear, draw every visual, read back, flip) of the
// default scene from the model's camera, at 64x64, 128x128 and 299x299.
//
// Each iteration renders a different state (the block nudged by a tiny amount) so no layer can
// cache a previous result. The counter "ms_per_frame" is the figure to read.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "physics/world.h"
#include "render/renderer.h"

namespace {

void BM_Render(benchmark::State& bs) {
  const int size = static_cast<int>(bs.range(0));
  auto model = pg::scene::LoadModel(pg::scene::DefaultScenePath());
  pg::render::Renderer renderer(model, size, size);
  const pg::render::CameraSpec cam = pg::render::CameraSpec::FromModel(*model);
  pg::physics::State state = pg::physics::InitialState(*model);
  const int block = model->FreeIndex("block");
  pg::render::Image img;
  for (int i = 0; i < 5; ++i) renderer.RenderInto(state, cam, &img);  // warm up (shader JIT, buffers)
  int64_t i = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : bs) {
    if (block >= 0) state.rigid[block].com.origin[0] += (i++ & 1) ? 1e-4 : -1e-4;
    renderer.RenderInto(state, cam, &img);
    benchmark::DoNotOptimize(img.rgb.data());
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  bs.counters["ms_per_frame"] = ms / static_cast<double>(bs.iterations());  // wall clock, plain number
  bs.counters["triangles"] = renderer.num_triangles();
  bs.counters["draws"] = renderer.num_draws();
  bs.SetLabel(std::to_string(size) + "x" + std::to_string(size));
}
BENCHMARK(BM_Render)->Arg(64)->Arg(128)->Arg(299)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
