#include "rollout/policy.h"

namespace pg::rollout {

std::array<double, kStateDim> StateVector(const double* obs19, const uint8_t* lights3) {
  std::array<double, kStateDim> v{};
  for (int i = 0; i < robot::kObsDim; ++i) v[i] = obs19[i];
  for (int i = 0; i < robot::kLampCount; ++i) v[robot::kObsDim + i] = lights3[i] ? 1.0 : 0.0;
  return v;
}

std::array<double, kStateDim> StateVector(const Observation& o) { return StateVector(o.state.data(), o.lights.data()); }

}  // namespace pg::rollout
