// Mixture of discretized logistics (Salimans et al. 2017, PixelCNN++) over `bins` bins per action
// dimension, and the diagonal-Gaussian KL. Internal to learning/ (includes torch): other layers use
// learning/policies.h.
//
// Values live in [-1, 1] (robot::Bounds() mapped linearly); bin i has centre -1 + 2i/(bins-1) and
// half-width 1/(bins-1). Parameters are [..., D, K] tensors: mixture logits, means and log-scales
// (clamped below at log_scale_min).
#pragma once

#include <torch/torch.h>

#include <vector>

#include "core/rng.h"

namespace pg::learning {

struct Modl {
  torch::Tensor logits, means, log_scales;  // [..., D, K]
};

// Rounds x in [-1, 1] (clamped) to the nearest bin centre.
torch::Tensor QuantizeToBins(const torch::Tensor& x, int bins);
double QuantizeToBin(double x, int bins);
// log P(x) per dimension, [..., D]; x [..., D] is quantized first.
torch::Tensor ModlLogProb(const Modl& m, const torch::Tensor& x, int bins, double log_scale_min);
// Each component's log P(x_d | k), [..., D, K] (before mixing).
torch::Tensor ModlComponentLogProb(const Modl& m, const torch::Tensor& x, int bins, double log_scale_min);
// A joint mixture over all D dimensions: one component k ~ softmax(logits[..., 0, :]) for every
// dimension, each dimension a discretized logistic of that component: log P(x), [...].
torch::Tensor ModlJointLogProb(const Modl& m, const torch::Tensor& x, int bins, double log_scale_min);
// Probabilities of every bin, [..., D, bins].
torch::Tensor ModlBinProbs(const Modl& m, int bins, double log_scale_min);
// One sample per dimension for a single input (m.* are [D, K], contiguous float): the component by
// Gumbel-max, then a logistic sample, clamped and quantized; random numbers from `rng`.
// `mode` = true takes the mean of the most probable component instead (no randomness).
// `noise_scale` multiplies the logistic noise added to the drawn component's mean (1 = a sample of
// the distribution, 0 = the drawn component's mean); it does not change which component is drawn.
// `joint` = true samples ModlJointLogProb's distribution: the component is drawn once (from dimension
// 0's logits, one Gumbel draw per component) and used for every dimension.
void ModlSample(const Modl& m, int bins, double log_scale_min, Rng& rng, bool mode, double* out,
                double noise_scale = 1.0, bool joint = false);

// KL(N(mu_q, exp(logvar_q)) || N(mu_p, exp(logvar_p))) summed over the last dimension.
torch::Tensor GaussianKl(const torch::Tensor& mu_q, const torch::Tensor& logvar_q, const torch::Tensor& mu_p,
                         const torch::Tensor& logvar_p);

}  // namespace pg::learning
