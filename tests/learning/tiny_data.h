// Tiny, learnable datasets for the learner tests (no physics): the end effector moves smoothly
// towards a goal that changes every 40 steps; the action is a point ahead on that path, so it is a
// function of the current state and the window's goal. Expert files label each demo with a task
// whose goal is fixed, so the task id predicts the action.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/rng.h"
#include "dataset/dataset.h"
#include "learning/data.h"

namespace pg::test {

inline dataset::Episode TinyEpisode(const std::string& name, int64_t n, uint64_t seed, int task, int img) {
  Rng rng(seed);
  dataset::Episode e;
  e.name = name;
  e.num_samples = n;
  e.seed = seed;
  if (task >= 0) e.task = learning::TaskNames()[task];
  double p[3] = {rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.1), rng.Uniform(0.5, 0.8)};
  double g[3];
  auto new_goal = [&] {
    if (task >= 0) {  // one goal per task
      g[0] = -0.35 + 0.05 * task, g[1] = task % 2 ? 0.15 : -0.35, g[2] = 0.45 + 0.02 * task;
    } else {
      g[0] = rng.Uniform(-0.4, 0.3), g[1] = rng.Uniform(-0.4, 0.2), g[2] = rng.Uniform(0.4, 0.9);
    }
  };
  new_goal();
  for (int64_t t = 0; t < n; ++t) {
    if (task < 0 && t % 40 == 39) new_goal();
    double obs[19] = {};
    for (int k = 0; k < 3; ++k) obs[k] = p[k];
    obs[3] = 0.1 * std::sin(t / 5.0);
    obs[6] = obs[7] = (t % 40 < 20) ? 0.04 : 0.01;
    obs[8] = 0.1, obs[9] = -0.1, obs[10] = 0.75;
    obs[14] = 0.5 + 0.4 * std::sin(seed + t / 30.0);
    for (double v : obs) e.obs_state.push_back(v);
    for (int k = 0; k < 3; ++k) e.actions.push_back(p[k] + 0.1 * (g[k] - p[k]));
    e.actions.push_back(0.1 * std::sin((t + 1) / 5.0));
    e.actions.push_back(0.0);
    e.actions.push_back(0.2);
    e.actions.push_back(obs[6]);
    e.actions.push_back(obs[7]);
    for (int k = 0; k < 3; ++k) p[k] += 0.05 * (g[k] - p[k]);
    double nxt[19];
    std::copy(obs, obs + 19, nxt);
    for (int k = 0; k < 3; ++k) nxt[k] = p[k];
    for (double v : nxt) e.next_obs_state.push_back(v);
    for (int k = 0; k < 3; ++k) e.lights.push_back(k == 0 && t > n / 2 ? 1 : 0);
    e.rewards.push_back(0);
    e.dones.push_back(t + 1 == n ? 1 : 0);
    if (img > 0) {  // a bright square where the end effector is, on a grey background
      const int cx = static_cast<int>((obs[0] + 0.5) * img), cy = static_cast<int>((obs[1] + 0.5) * img);
      for (int y = 0; y < img; ++y)
        for (int x = 0; x < img; ++x) {
          const bool on = std::abs(x - cx) < 4 && std::abs(y - cy) < 4;
          for (int c = 0; c < 3; ++c) e.rgb.push_back(on ? 250 : static_cast<uint8_t>(60 + c * 20));
        }
    }
  }
  if (img > 0) e.rgb_height = e.rgb_width = img;
  e.keyframe_steps = {0, n};
  for (int k = 0; k < 2; ++k) {
    std::vector<uint8_t> b(64, static_cast<uint8_t>(k));
    const uint8_t magic[4] = {'P', 'G', 'S', 'T'};
    std::copy(magic, magic + 4, b.begin());
    e.keyframe_states.push_back(b);
  }
  return e;
}

inline dataset::DatasetInfo TinyInfo(const std::string& kind) {
  dataset::DatasetInfo i;
  i.kind = kind;
  i.env_json = "{\"env_name\": \"Playground\", \"type\": \"tiny-test\"}";
  i.config_json = "{}";
  i.control_hz = 30;
  i.physics_hz = 240;
  i.model_hash = 1;
  i.seed = 1;
  i.git = "test";
  for (int k = 0; k < dataset::kObsCols; ++k) i.obs_names.push_back("obs_" + std::to_string(k));
  for (int k = 0; k < dataset::kActionCols; ++k) i.action_names.push_back("act_" + std::to_string(k));
  return i;
}

// play: `episodes` episodes of n steps (the last one is val); expert: `per_task` + 1 demos of each
// of `tasks` tasks (the +1 is val).
inline void WriteTinyPlay(const std::string& path, int episodes = 5, int64_t n = 120, int img = 0) {
  std::vector<dataset::Episode> eps;
  dataset::Masks m;
  for (int i = 0; i < episodes; ++i) {
    eps.push_back(TinyEpisode("demo_" + std::to_string(i), n, 100 + i, -1, img));
    m[i + 1 < episodes ? "train" : "val"].push_back(eps.back().name);
  }
  dataset::WriteDataset(path, TinyInfo("play"), eps, m);
}

inline void WriteTinyExpert(const std::string& path, int tasks = 3, int per_task = 3, int64_t n = 50) {
  std::vector<dataset::Episode> eps;
  dataset::Masks m;
  int id = 0;
  for (int t = 0; t < tasks; ++t)
    for (int i = 0; i <= per_task; ++i) {
      const int k = id++;
      eps.push_back(TinyEpisode("demo_" + std::to_string(k), n, 201 + k, t, 0));
      m[i < per_task ? "train" : "val"].push_back(eps.back().name);
    }
  dataset::WriteDataset(path, TinyInfo("expert"), eps, m);
}

// A tiny model config (seconds to train); `lmp` adds the plan keys.
inline std::string TinyConfigJson(bool lmp) {
  std::string s = R"({"kappa_low": 8, "kappa_high": 16, "batch": 16, "policy_hidden": 32, "policy_layers": 1,
    "mixtures": 3, "lr": 0.003, "log_every": 10, "val_every": 50, "val_batches": 1, "image_embed": 8,
    "cosine": 0, "state_noise": 0.0, "policy_frames": 7)";
  if (lmp) s += R"(, "z_dim": 4, "encoder_hidden": 16, "prior_hidden": 32, "prior_layers": 1)";
  return s + "}";
}

}  // namespace pg::test
