// What a training run needs in memory, estimated from its config before anything is allocated
// (no torch): pg-train refuses a config that cannot fit instead of being OOM-killed mid-run.
#pragma once

#include <cstdint>
#include <string>

#include "learning/config.h"

namespace pg::learning {

struct MemoryEstimate {
  int64_t parameters = 0;        // trainable values of the network (exact: a test counts the Net's)
  int64_t state_bytes = 0;       // weights, gradients, Adam's two moments (and the ema copy)
  int64_t activation_bytes = 0;  // one training batch's forward and backward (an upper estimate)
  int64_t total_bytes = 0;       // the two above and the runtime's overhead
};

// `max_episode` caps the window length as WindowSampler does; img_h/img_w for --obs rgb.
MemoryEstimate EstimateTraining(const AnyConfig& c, ObsKind obs, int img_h, int img_w, int64_t max_episode);

// MemAvailable of /proc/meminfo in bytes, or -1 when it cannot be read.
int64_t AvailableMemoryBytes();

// Throws a one-line pg::Error naming `where` (the config) when the estimate exceeds 90% of the
// available memory: "needs about X GiB (N M parameters, ...), Y GiB available".
void CheckMemory(const MemoryEstimate& m, const std::string& where);

}  // namespace pg::learning
