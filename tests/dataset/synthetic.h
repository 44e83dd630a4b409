// Synthetic datasets for the dataset tests: random but valid episodes, no physics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dataset/dataset.h"
#include "core/rng.h"

namespace pg::test {

inline dataset::DatasetInfo SyntheticInfo(const std::string& kind = "play", uint64_t seed = 7) {
  dataset::DatasetInfo i;
  i.kind = kind;
  i.env_json = "{\"env_name\": \"Playground\", \"type\": \"synthetic\", \"env_kwargs\": {\"note\": \"caf\\u00e9 \\\"quoted\\\"\"}}";
  i.config_json = "{\"episodes\": 3, \"nested\": {\"list\": [1, 2.5e-3, true, null, \"s\"]}}";
  i.control_hz = 30;
  i.physics_hz = 240;
  i.model_hash = 0x0123456789abcdefull;
  i.seed = seed;
  i.git = "0123abc";
  for (int k = 0; k < dataset::kObsCols; ++k) i.obs_names.push_back("obs_" + std::to_string(k));
  for (int k = 0; k < dataset::kActionCols; ++k) i.action_names.push_back("act_" + std::to_string(k));
  i.obs_names[8] = "block_x";
  return i;
}

// n samples of random numbers; keyframes every `every` steps (and at n), each a few hundred
// random bytes.
inline dataset::Episode SyntheticEpisode(const std::string& name, int64_t n, uint64_t seed, int64_t every = 150,
                                          const std::string& task = "") {
  Rng rng(seed);
  dataset::Episode e;
  e.name = name;
  e.num_samples = n;
  e.seed = seed;
  e.task = task;
  for (int64_t t = 0; t < n; ++t) {
    for (int k = 0; k < dataset::kActionCols; ++k) e.actions.push_back(rng.Uniform(-1, 1));
    for (int k = 0; k < dataset::kObsCols; ++k) e.obs_state.push_back(rng.Uniform(-1, 1));
    for (int k = 0; k < dataset::kObsCols; ++k) e.next_obs_state.push_back(rng.Uniform(-1, 1));
    for (int k = 0; k < dataset::kLightCols; ++k) e.lights.push_back(rng.Bernoulli(0.3) ? 1 : 0);
    e.rewards.push_back(t + 1 == n ? 1.0 : 0.0);
    e.dones.push_back(t + 1 == n ? 1 : 0);
  }
  for (int64_t s = 0; s <= n; s += every) e.keyframe_steps.push_back(s);
  if (e.keyframe_steps.back() != n) e.keyframe_steps.push_back(n);
  for (size_t k = 0; k < e.keyframe_steps.size(); ++k) {
    std::vector<uint8_t> b(200 + rng.Below(300));
    for (auto& x : b) x = static_cast<uint8_t>(rng.Below(256));
    const uint8_t magic[4] = {'P', 'G', 'S', 'T'};  // physics::kStateMagic, little-endian
    std::copy(magic, magic + 4, b.begin());
    e.keyframe_states.push_back(b);
  }
  return e;
}

}  // namespace pg::test
