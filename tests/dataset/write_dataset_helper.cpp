// pg-test-write-dataset: writes test datasets (a test-only tool).
//   --synthetic OUT EPISODES STEPS [SEED]  random valid episodes, streamed (the kill test)
//   --record OUT STEPS                     two recorded episodes of the real playground: the tour
//                                          script, and a random walk from a perturbed start
//   --foreign OUT                          an HDF5 file holding only a group "foo"
//   --bench OUT STEPS EPISODES             records one episode of STEPS (tour + random walk), then
//                                          times writing EPISODES copies of it and reading them back
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <string>

#include <H5Cpp.h>

#include "apps/common.h"
#include "rollout/record.h"
#include "core/error.h"
#include "synthetic.h"
#include "test_util.h"

namespace {

int Usage() {
  std::fprintf(stderr, "usage: pg-test-write-dataset --synthetic OUT EPISODES STEPS [SEED] | --record OUT STEPS | --foreign OUT\n");
  return 2;
}

int HelperMain(int argc, char** argv) {
  using namespace pg;
  if (argc < 3) return Usage();
  const std::string mode = argv[1], out = argv[2];
  if (mode == "--synthetic" && argc >= 5) {
    const int episodes = std::atoi(argv[3]);
    const int64_t steps = std::atoll(argv[4]);
    const uint64_t seed = argc >= 6 ? std::strtoull(argv[5], nullptr, 10) : 1;
    dataset::DatasetWriter w(out, test::SyntheticInfo("play", seed));
    dataset::Masks masks;
    for (int i = 0; i < episodes; ++i) {
      const std::string name = "demo_" + std::to_string(i);
      w.Add(test::SyntheticEpisode(name, steps, seed * 1000 + i));
      masks[i % 10 == 9 ? "val" : "train"].push_back(name);
    }
    w.Finish(masks);
    return 0;
  }
  if (mode == "--record" && argc >= 4) {
    const int64_t steps = std::atoll(argv[3]);
    auto model = scene::LoadModel(scene::DefaultScenePath());
    robot::Controller c(model);
    dataset::DatasetWriter w(out, rollout::MakeDatasetInfo(*model, "play", 3, "{\"steps\": " + std::to_string(steps) + "}"));
    rollout::EpisodeRecorder rec(c, 50);
    for (int i = 0; i < 2; ++i) {
      Rng rng(100 + i);
      physics::World world(model);
      world.SetState(c.InitialState(i == 0 ? 0.0 : 0.04, rng));
      const auto actions = test::ContactRichActions(c, static_cast<size_t>(steps), 5 + i);
      rec.Begin(world);
      for (const auto& a : actions) rec.Step(&world, a);
      w.Add(rec.Finish("demo_" + std::to_string(i), "", 100 + i, false));
    }
    w.Finish({{"train", {"demo_0"}}, {"val", {"demo_1"}}});
    return 0;
  }
  if (mode == "--bench" && argc >= 5) {
    using Clock = std::chrono::steady_clock;
    auto secs = [](Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); };
    const int64_t steps = std::atoll(argv[3]);
    const int episodes = std::atoi(argv[4]);
    auto model = scene::LoadModel(scene::DefaultScenePath());
    robot::Controller c(model);
    physics::World world(model);
    const auto actions = test::ContactRichActions(c, static_cast<size_t>(steps), 11);
    rollout::EpisodeRecorder rec(c);
    auto t0 = Clock::now();
    rec.Begin(world);
    for (const auto& a : actions) rec.Step(&world, a);
    dataset::Episode e = rec.Finish("demo_0", "", 11, false);
    const double t_rec = secs(t0);
    t0 = Clock::now();
    {
      dataset::DatasetWriter w(out, rollout::MakeDatasetInfo(*model, "play", 11, "{}"));
      for (int i = 0; i < episodes; ++i) {
        e.name = "demo_" + std::to_string(i);
        w.Add(e);
      }
      w.Finish({});
    }
    const double t_write = secs(t0);
    t0 = Clock::now();
    const dataset::Dataset d = dataset::ReadDataset(out);
    const double t_read = secs(t0);
    const dataset::DatasetReader r(out);
    t0 = Clock::now();
    int64_t n = 0;
    for (const auto& name : r.episode_names()) n += r.ReadObservations(name).num_samples;
    const double t_obs = secs(t0);
    const double total = static_cast<double>(steps) * episodes;
    const double mb = std::filesystem::file_size(out) / 1e6;
    size_t state_bytes = 0;
    for (const auto& k : e.keyframe_states) state_bytes += k.size();
    std::printf("recorded %lld steps in %.2f s (%.0f steps/s); %zu keyframes of %.1f KB each\n",
                static_cast<long long>(steps), t_rec, steps / t_rec, e.keyframe_states.size(),
                state_bytes / 1e3 / e.keyframe_states.size());
    std::printf("wrote %.0f samples (%d episodes) in %.2f s: %.0f samples/s, %.1f MB (%.0f bytes/sample)\n", total,
                episodes, t_write, total / t_write, mb, mb * 1e6 / total);
    std::printf("read all back (validated) in %.2f s: %.0f samples/s; observations only in %.2f s (%lld samples)\n",
                t_read, d.total / t_read, t_obs, static_cast<long long>(n));
    return 0;
  }
  if (mode == "--foreign") {
    H5::H5File f(out, H5F_ACC_TRUNC);
    f.createGroup("foo");
    return 0;
  }
  return Usage();
}

}  // namespace

int main(int argc, char** argv) { return pg::apps::Main("pg-test-write-dataset", HelperMain, argc, argv); }
