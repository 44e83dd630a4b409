// pg-render: adds camera images (obs/rgb) to a recorded dataset.
//
// For every episode it restores the stored keyframe 0, re-simulates the stored actions with
// rollout::ReplayEpisode (verify on: every stored observation, lamp state and keyframe must come out
// bit for bit, else one line naming file, episode and step, exit 1), renders the state before
// every action from the model's camera and writes the dataset again, unchanged but for obs/rgb in
// every episode. Each worker thread has its own World and Renderer; episodes are written in input
// order, so the output bytes do not depend on --threads, and they equal what
// `pg-collect ... --obs rgb --size N` writes directly.
//
// The output is written under a temporary name and renamed into place when complete (in place by
// default: the input is replaced only by a complete file).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "rollout/parallel.h"
#include "rollout/record.h"
#include "dataset/dataset.h"
#include "physics/state.h"
#include "physics/world.h"
#include "render/renderer.h"
#include "robot/control.h"
#include "core/error.h"
#include "core/hash.h"

namespace pg {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct Options {
  std::string in, out, scene = scene::DefaultScenePath();
  int size = 128;
  int threads = 2;
};

// One episode's outcome, filled by a worker, consumed in input order by the writing thread.
struct Slot {
  int code = 0;        // 0 ok, 1 re-simulation mismatch, 2 bad input / other error
  std::string error;   // one line
  dataset::Episode episode;
  double sim_s = 0, render_s = 0, read_s = 0;
};

// Thrown from the replay callback when another episode failed: stops this one quickly.
struct Cancelled {};

int RenderMain(int argc, char** argv) {
  Options opt;
  CLI::App app{"pg-render: adds camera images (obs/rgb, uint8 N x SIZE x SIZE x 3, the image before each action)\n"
               "to every episode of a dataset. Each episode is re-simulated from its stored initial state and\n"
               "verified bit for bit against the stored observations and keyframes (exit 1 on a mismatch).\n"
               "The output is identical to the input plus obs/rgb (existing obs/rgb of the same size is\n"
               "rendered again), and identical for every --threads. Bad input exits 2."};
  app.add_option("file", opt.in, "Dataset (.h5) to render")->required();
  app.add_option("--size", opt.size, "Image height and width in pixels")->capture_default_str()->check(apps::Int(1, 4096));
  app.add_option("--out", opt.out, "Output file (default: replace the input, atomically)");
  app.add_option("--threads", opt.threads, "Worker threads, each with its own World and Renderer (the output does "
                 "not depend on it)")->capture_default_str()->check(apps::Int(1, 256));
  app.add_option("--scene", opt.scene, "Scene file (its model must be the one the dataset was recorded with)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-render");
  }
  const std::string out = opt.out.empty() ? opt.in : opt.out;
  const auto t_start = Clock::now();

  // Everything that can be checked before any work: the file, the model, existing images.
  const dataset::DatasetReader reader(opt.in);
  auto model = scene::LoadModel(opt.scene);
  const dataset::DatasetInfo& info = reader.info();
  if (info.control_hz != model->control_hz || info.physics_hz != model->physics_hz)
    Fail(opt.in, "/data: recorded at " + std::to_string(info.control_hz) + " Hz control, " +
                     std::to_string(info.physics_hz) + " Hz physics; the scene " + opt.scene + " runs at " +
                     std::to_string(model->control_hz) + " and " + std::to_string(model->physics_hz));
  if (info.model_hash != model->content_hash)
    Fail(opt.in, "/data: recorded with model " + HexDigest(info.model_hash) + ", the scene " + opt.scene + " is model " +
                     HexDigest(model->content_hash) + " (images of another model would be mislabelled)");
  const std::vector<std::string>& names = reader.episode_names();
  const int64_t n = static_cast<int64_t>(names.size());
  for (const auto& name : names) {
    int h = 0, w = 0;
    if (reader.HasRgb(name, &h, &w) && (h != opt.size || w != opt.size))
      Fail(opt.in, "/data/" + name + "/obs/rgb: already holds " + std::to_string(h) + " x " + std::to_string(w) +
                       " images; --size " + std::to_string(opt.size) + " would mix image sizes (use --size " +
                       std::to_string(h) + " or a dataset without images)");
  }

  robot::Controller ctrl(model);
  const render::CameraSpec camera = render::CameraSpec::FromModel(*model);
  const size_t frame_bytes = static_cast<size_t>(opt.size) * opt.size * 3;
  const int threads = static_cast<int>(std::min<int64_t>(opt.threads, std::max<int64_t>(1, n)));
  // Finished episodes wait for their turn to be written; at most `window` are claimed beyond the
  // last written one (bounds memory: an episode's images are N x 49 KB at 128 x 128).
  const int64_t window = 2 * static_cast<int64_t>(threads);

  std::mutex h5_mu;  // HDF5 (serial build) is used by one thread at a time
  std::atomic<int64_t> frames_done{0};
  apps::Progress progress("pg-render", reader.total(), "frames");
  struct Worker {
    std::unique_ptr<physics::World> world;
    std::unique_ptr<render::Renderer> renderer;
    render::Image img;
  };
  struct StopWriting {};  // thrown by the writer side at the first failed episode (in input order)

  dataset::DatasetWriter writer(out, info);  // a temporary next to `out`, renamed by Finish()
  int code = 0;
  std::string error;
  double write_s = 0, sim_s = 0, render_s = 0, read_s = 0;
  uint64_t rgb_bytes = 0;
  try {
    rollout::OrderedParallel(n, threads, window,
        [&] {
          Worker w;
          w.world = std::make_unique<physics::World>(model);
          w.renderer = std::make_unique<render::Renderer>(model, opt.size, opt.size);
          return w;
        },
        [&](Worker& w, int64_t i, const std::atomic<bool>& cancel) {
          Slot s;
          const std::string where = opt.in + ": /data/" + names[i];
          try {
            const auto t0 = Clock::now();
            {
              std::lock_guard<std::mutex> lock(h5_mu);
              s.episode = reader.Read(names[i]);
            }
            dataset::Episode& e = s.episode;
            const auto t1 = Clock::now();
            s.read_s = Seconds(t0, t1);
            const int64_t steps = e.num_samples;
            e.rgb.assign(static_cast<size_t>(steps) * frame_bytes, 0);
            e.rgb_height = e.rgb_width = opt.size;
            double rs = 0;
            auto draw = [&](const physics::State& st, int64_t t) {
              const auto r0 = Clock::now();
              w.renderer->RenderInto(st, camera, &w.img);
              std::memcpy(e.rgb.data() + static_cast<size_t>(t) * frame_bytes, w.img.rgb.data(), frame_bytes);
              rs += Seconds(r0, Clock::now());
            };
            // Image 0: the stored initial state, as ReplayEpisode restores it.
            draw(physics::Deserialize(e.keyframe_states.at(0), *model, where + "/states/bytes[keyframe 0]"), 0);
            rollout::ReplayOptions ro;
            ro.verify = true;
            int64_t reported = 0;
            ro.on_step = [&](int64_t t, const physics::World& world) {
              if (cancel) throw Cancelled{};
              if (t + 1 < steps) draw(world.GetState(), t + 1);
              if ((t + 1) % 30 == 0 || t + 1 == steps) {
                progress.Update(frames_done += (t + 1) - reported);
                reported = t + 1;
              }
            };
            const rollout::ReplayResult r = rollout::ReplayEpisode(ctrl, w.world.get(), e, where, ro);
            s.render_s = rs;
            s.sim_s = Seconds(t1, Clock::now()) - rs;
            if (r.mismatches > 0) {
              s.code = 1;
              s.error = r.first_mismatch + " (the re-simulation differs from the stored data: " +
                        std::to_string(r.mismatches) + " differences in this episode)";
            }
          } catch (const Cancelled&) {
            s.code = 2;
            s.error = "cancelled";
          } catch (const std::exception& ex) {
            s.code = 2;
            s.error = ex.what();
          }
          if (s.code != 0) s.episode = dataset::Episode();
          return s;
        },
        [&](int64_t, Slot&& s) {
          if (s.code != 0) {
            code = s.code;
            error = s.error;
            throw StopWriting{};
          }
          sim_s += s.sim_s;
          render_s += s.render_s;
          read_s += s.read_s;
          rgb_bytes += s.episode.rgb.size();
          const auto w0 = Clock::now();
          {
            std::lock_guard<std::mutex> lock(h5_mu);
            writer.Add(s.episode);
          }
          write_s += Seconds(w0, Clock::now());
        });
  } catch (const StopWriting&) {
  }
  progress.Finish();
  if (code == 2) throw Error(error);  // one line, exit 2; the writer removes its temporary
  if (code == 1) {
    std::fprintf(stderr, "pg-render: error: %s\n", error.c_str());
    return 1;
  }
  const auto f0 = Clock::now();
  writer.Finish(reader.masks());
  write_s += Seconds(f0, Clock::now());
  const double wall = Seconds(t_start, Clock::now());
  const double work = sim_s + render_s;
  std::error_code ec;
  const double file_mb = static_cast<double>(std::filesystem::file_size(out, ec)) / 1e6;
  std::printf("wrote %s: %lld episodes, %lld images of %d x %d (%.1f MB raw), file %.1f MB\n", out.c_str(),
              static_cast<long long>(n), static_cast<long long>(reader.total()), opt.size, opt.size, rgb_bytes / 1e6,
              ec ? -1.0 : file_mb);
  std::printf("time %.1f s wall on %d threads; per thread: re-simulation + verify %.1f s, rendering %.1f s "
              "(%.0f%% of the work, %.2f ms per image), reading %.1f s; writing %.1f s\n",
              wall, threads, sim_s, render_s, work > 0 ? 100 * render_s / work : 0.0,
              reader.total() > 0 ? 1e3 * render_s / reader.total() : 0.0, read_s, write_s);
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-render", pg::RenderMain, argc, argv); }
