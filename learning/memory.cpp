#include "learning/memory.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "learning/data.h"

namespace pg::learning {

namespace {

int64_t Linear(int64_t in, int64_t out) { return in * out + out; }
// torch::nn::GRU: per layer and direction 3 gates of input and hidden weights and two biases.
int64_t Gru(int64_t in, int64_t h, int64_t layers, int64_t directions) {
  int64_t n = 0;
  for (int64_t l = 0; l < layers; ++l) {
    const int64_t x = l == 0 ? in : h * directions;
    n += directions * 3 * (x * h + h * h + 2 * h);
  }
  return n;
}
int64_t ConvOut(int64_t n, int64_t k, int64_t s) { return (n - k) / s + 1; }

}  // namespace

MemoryEstimate EstimateTraining(const AnyConfig& config, ObsKind obs, int img_h, int img_w, int64_t max_episode) {
  const CommonConfig& c = config.common();
  const bool rgb = obs == ObsKind::kRgb;
  const int64_t F = FeatureDim(c), P = ProprioDim(c);
  const int64_t fd = rgb ? c.image_embed + P : F;
  int64_t gd = 0;
  if (UsesPlay(config.method)) gd = rgb ? c.image_embed : (c.goal_proprio ? F : F - P);
  int64_t pin = fd + VelDim(c) + gd;
  if (config.method == Method::kLmp && config.lmp.policy_goal == 0) pin -= gd;
  if (config.method == Method::kLmp && config.lmp.policy_goal == 1 && !rgb) pin -= P;
  if (c.goal_delta && !rgb) pin += gd;
  if (config.method == Method::kLmp) pin += config.lmp.z_dim;
  if (config.method == Method::kMtbc) pin += kNumTasks;
  if (c.noise_cond) pin += 1;
  const int64_t H = c.policy_hidden, L = c.policy_layers, out = c.chunk * kActionDim * 3 * c.mixtures;

  MemoryEstimate m;
  int64_t n = 0;
  if (rgb) n += Linear(3 * 8 * 8, 32) + Linear(32 * 4 * 4, 64) + Linear(64 * 3 * 3, 64) + Linear(128, 256) + Linear(256, c.image_embed);
  if (c.policy_mlp) {
    n += Linear(pin + 2 * c.fourier, H);  // (the Fourier projection is a buffer, not a parameter)
    for (int64_t i = 1; i < L; ++i) n += Linear(H, H);
  } else {
    n += Gru(pin, H, L, 1);
  }
  n += Linear(H, out);
  const int64_t kappa = std::max<int64_t>(2, std::min<int64_t>(c.kappa_high, std::max<int64_t>(max_episode, 2)));
  int64_t recog_rows = 0, recog_width = 0;
  if (config.method == Method::kLmp) {
    const LmpConfig& l = config.lmp;
    const int64_t E = l.encoder_hidden, frames = l.recog_frames > 0 ? l.recog_frames : kappa;
    if (l.encoder_mlp) {
      n += Linear(fd * frames, E) + Linear(E, E) + Linear(E, 2 * l.z_dim);
      recog_rows = 1, recog_width = fd * frames + 2 * E;
    } else {
      n += Gru(fd, E, 1, 2) + Linear(2 * E, 2 * l.z_dim);
      recog_rows = frames, recog_width = fd + 2 * 4 * E;
    }
    int64_t in = fd + gd;
    for (int i = 0; i < l.prior_layers; ++i) {
      n += Linear(in, l.prior_hidden);
      in = l.prior_hidden;
    }
    n += Linear(in, 2 * l.z_dim);
  }
  m.parameters = n;
  m.state_bytes = 4 * n * (4 + (c.ema > 0 ? 1 : 0));

  // Activations: every layer's output is kept for backward, the gradient is as large, and
  // torch's temporaries about as much again: 3 x 4 bytes per value of the forward pass.
  const int64_t B = c.batch;
  const int64_t T = c.policy_frames > 0 ? c.policy_frames : kappa - 1;
  const int64_t policy_width = pin + H * L * (c.policy_mlp ? 2 : 4) + out * 4 + c.chunk * kActionDim * c.mixtures * 12;
  double values = static_cast<double>(B) * T * policy_width;
  values += static_cast<double>(B) * recog_rows * recog_width;
  if (rgb && img_h > 0 && img_w > 0) {
    const int64_t h1 = ConvOut(img_h, 8, 4), w1 = ConvOut(img_w, 8, 4), h2 = ConvOut(h1, 4, 2), w2 = ConvOut(w1, 4, 2);
    const int64_t per_image = 3 * img_h * img_w + 2 * 32 * h1 * w1 + 2 * 64 * h2 * w2 + 4 * 64 * h2 * w2 + 512;
    const int64_t images = T + 2 + (config.method == Method::kLmp ? (config.lmp.recog_frames > 0 ? config.lmp.recog_frames : kappa) : 0);
    values += static_cast<double>(B) * images * per_image;
  }
  // The fixed validation batches (no backward) are a fraction of one batch each.
  values *= 1.0 + 0.25 * (c.val_every > 0 ? c.val_batches : 0) / 3.0;
  const double bytes = values * 4.0 * 3.0;
  m.activation_bytes = bytes > 9e18 ? static_cast<int64_t>(9e18) : static_cast<int64_t>(bytes);
  const double total = static_cast<double>(m.state_bytes) + static_cast<double>(m.activation_bytes) + 400e6;
  m.total_bytes = total > 9e18 ? static_cast<int64_t>(9e18) : static_cast<int64_t>(total);
  return m;
}

int64_t AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream s(line.substr(13));
    int64_t kb = -1;
    if (s >> kb && kb > 0) return kb * 1024;
  }
  return -1;
}

void CheckMemory(const MemoryEstimate& m, const std::string& where) {
  const int64_t avail = AvailableMemoryBytes();
  if (avail <= 0 || static_cast<double>(m.total_bytes) <= 0.9 * static_cast<double>(avail)) return;
  char b[320];
  std::snprintf(b, sizeof b,
                "the config needs about %.1f GiB (%.1f M parameters: %.1f GiB with gradients and Adam; one batch's "
                "activations %.1f GiB), this machine has %.1f GiB available: reduce batch, policy_hidden, "
                "policy_layers or the window",
                m.total_bytes / 1073741824.0, m.parameters / 1e6, m.state_bytes / 1073741824.0,
                m.activation_bytes / 1073741824.0, avail / 1073741824.0);
  Fail(where, b);
}

}  // namespace pg::learning
