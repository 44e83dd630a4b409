// Bitwise comparison of two episodes in the tests (everything but the optional images).
#pragma once

#include <cstring>
#include <vector>

#include <catch2/catch.hpp>

#include "dataset/dataset.h"

namespace pg::test {

template <class T>
bool BitEqual(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

inline void CheckSameEpisode(const dataset::Episode& a, const dataset::Episode& b) {
  INFO("episode " << a.name);
  CHECK(a.name == b.name);
  CHECK(a.num_samples == b.num_samples);
  CHECK(BitEqual(a.actions, b.actions));
  CHECK(BitEqual(a.labels, b.labels));
  CHECK(BitEqual(a.obs_state, b.obs_state));
  CHECK(BitEqual(a.next_obs_state, b.next_obs_state));
  CHECK(BitEqual(a.lights, b.lights));
  CHECK(BitEqual(a.rewards, b.rewards));
  CHECK(BitEqual(a.dones, b.dones));
  CHECK(a.keyframe_steps == b.keyframe_steps);
  CHECK(a.keyframe_states == b.keyframe_states);
  CHECK(a.task == b.task);
  CHECK(a.seed == b.seed);
}

}  // namespace pg::test
