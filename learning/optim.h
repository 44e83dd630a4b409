// Adam and gradient clipping for the learner (internal: includes torch).
#pragma once

#include <torch/torch.h>

#include <cmath>
#include <string>
#include <vector>

#include "learning/config.h"
#include "learning/nets.h"

namespace pg::learning {

// Adam written out (same update as torch.optim.Adam) so that its state is plain tensors we save.
struct Adam {
  std::vector<std::string> names;
  std::vector<torch::Tensor> params, m, v;
  // With an EMA decay d > 0: the exponential moving average of the weights after every step
  // (ema = d * ema + (1 - d) * params), started from the initial weights.
  std::vector<torch::Tensor> ema;
  int64_t t = 0;
  double lr, b1, b2, eps, ema_decay, weight_decay;

  Adam(Net& net, const CommonConfig& c)
      : lr(c.lr), b1(c.adam_beta1), b2(c.adam_beta2), eps(c.adam_eps), ema_decay(c.ema), weight_decay(c.weight_decay) {
    for (auto& kv : net->named_parameters(true)) {
      names.push_back(kv.key());
      params.push_back(kv.value());
      m.push_back(torch::zeros_like(kv.value()));
      v.push_back(torch::zeros_like(kv.value()));
      if (ema_decay > 0) ema.push_back(kv.value().detach().clone());
    }
  }
  // Exchanges the weights with their EMA (no-op without one); twice restores them exactly.
  void SwapEma() {
    torch::NoGradGuard ng;
    for (size_t i = 0; i < ema.size(); ++i) {
      const torch::Tensor w = params[i].detach().clone();
      params[i].copy_(ema[i]);
      ema[i].copy_(w);
    }
  }
  void Step() {
    torch::NoGradGuard ng;
    ++t;
    const double bc1 = 1.0 - std::pow(b1, static_cast<double>(t));
    const double bc2 = 1.0 - std::pow(b2, static_cast<double>(t));
    for (size_t i = 0; i < params.size(); ++i) {
      const torch::Tensor& g = params[i].grad();
      if (!g.defined()) continue;
      // Decoupled weight decay (AdamW) on the weight matrices, not the biases; 0 = plain Adam.
      if (weight_decay > 0 && params[i].dim() >= 2) params[i].mul_(1.0 - lr * weight_decay);
      m[i].mul_(b1).add_(g, 1.0 - b1);
      v[i].mul_(b2).addcmul_(g, g, 1.0 - b2);
      const torch::Tensor denom = (v[i].sqrt() / std::sqrt(bc2)).add_(eps);
      params[i].addcdiv_(m[i], denom, -lr / bc1);
    }
    for (size_t i = 0; i < ema.size(); ++i) ema[i].mul_(ema_decay).add_(params[i].detach(), 1.0 - ema_decay);
  }
};

inline double ClipGradNorm(Adam& opt, double max_norm) {
  torch::NoGradGuard ng;
  double sq = 0;
  for (auto& p : opt.params)
    if (p.grad().defined()) sq += p.grad().pow(2).sum().item<double>();
  const double norm = std::sqrt(sq);
  if (max_norm > 0 && norm > max_norm) {
    const double s = max_norm / (norm + 1e-6);
    for (auto& p : opt.params)
      if (p.grad().defined()) p.grad().mul_(s);
  }
  return norm;
}

// One optimisation step on a batch: loss, backward, clip, Adam. Returns the losses.
inline Losses TrainStep(Net& net, Adam& opt, const Batch& b, const torch::Tensor& eps, double grad_clip) {
  Losses L = net->Loss(b, eps);
  for (auto& p : opt.params) p.mutable_grad() = torch::Tensor();
  L.total.backward();
  ClipGradNorm(opt, grad_clip);
  opt.Step();
  return L;
}

}  // namespace pg::learning
