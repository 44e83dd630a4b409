// Sane ranges shared by the apps' options and the files they read back (run configs).
#pragma once

#include <algorithm>
#include <cstdint>
#include <thread>

namespace pg {

// Worker / torch threads: at most 4 per hardware thread (more only slows a run down; 100000
// threads used to be started as asked).
inline int MaxThreads() { return 4 * std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

// Training steps (per task for bc): 1 .. 1e9.
constexpr int64_t kMaxTrainSteps = 1000000000;

}  // namespace pg
