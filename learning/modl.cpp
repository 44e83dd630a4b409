#include "learning/modl.h"

#include <algorithm>
#include <cmath>

namespace pg::learning {

namespace F = torch::nn::functional;

double QuantizeToBin(double x, int bins) {
  const double step = 2.0 / (bins - 1);
  return std::round((std::clamp(x, -1.0, 1.0) + 1.0) / step) * step - 1.0;
}

torch::Tensor QuantizeToBins(const torch::Tensor& x, int bins) {
  const double step = 2.0 / (bins - 1);
  return torch::round((x.clamp(-1.0, 1.0) + 1.0) / step) * step - 1.0;
}

torch::Tensor ModlComponentLogProb(const Modl& m, const torch::Tensor& x_in, int bins, double log_scale_min) {
  const torch::Tensor x = QuantizeToBins(x_in, bins).unsqueeze(-1);  // [..., D, 1]
  const double half = 1.0 / (bins - 1);
  const torch::Tensor log_s = m.log_scales.clamp_min(log_scale_min);
  const torch::Tensor inv_s = torch::exp(-log_s);
  const torch::Tensor c = x - m.means;
  const torch::Tensor plus = inv_s * (c + half);
  const torch::Tensor minus = inv_s * (c - half);
  const torch::Tensor cdf_plus = torch::sigmoid(plus);
  const torch::Tensor cdf_minus = torch::sigmoid(minus);
  const torch::Tensor log_cdf_plus = plus - F::softplus(plus);   // log sigma(plus): first bin
  const torch::Tensor log_one_minus = -F::softplus(minus);       // log(1 - sigma(minus)): last bin
  const torch::Tensor diff = cdf_plus - cdf_minus;
  const torch::Tensor mid = inv_s * c;
  // Where the bin's mass is too small for the difference of sigmoids, the density at the centre
  // times the bin width.
  const torch::Tensor log_pdf_mid = mid - log_s - 2.0 * F::softplus(mid) + std::log(2.0 * half);
  const torch::Tensor interior =
      torch::where(diff > 1e-5, torch::log(diff.clamp_min(1e-12)), log_pdf_mid);
  const double lo_edge = -1.0 + 0.5 * half, hi_edge = 1.0 - 0.5 * half;
  const torch::Tensor log_p =
      torch::where(x < lo_edge, log_cdf_plus, torch::where(x > hi_edge, log_one_minus, interior));
  return log_p;
}

torch::Tensor ModlLogProb(const Modl& m, const torch::Tensor& x, int bins, double log_scale_min) {
  return torch::logsumexp(ModlComponentLogProb(m, x, bins, log_scale_min) + torch::log_softmax(m.logits, -1), -1);
}

torch::Tensor ModlJointLogProb(const Modl& m, const torch::Tensor& x, int bins, double log_scale_min) {
  const torch::Tensor lp = ModlComponentLogProb(m, x, bins, log_scale_min).sum(-2);  // [..., K]
  return torch::logsumexp(lp + torch::log_softmax(m.logits.select(-2, 0), -1), -1);
}

torch::Tensor ModlBinProbs(const Modl& m, int bins, double log_scale_min) {
  const auto opts = m.means.options();
  const torch::Tensor centres = torch::linspace(-1.0, 1.0, bins, opts);  // [bins]
  // Broadcast: parameters [..., D, 1, K], values [bins, 1] -> [..., D, bins].
  Modl b{m.logits.unsqueeze(-2), m.means.unsqueeze(-2), m.log_scales.unsqueeze(-2)};
  std::vector<int64_t> shape(m.means.dim() - 1, 1);
  shape.push_back(bins);
  const torch::Tensor xs = centres.view(shape);  // [1.., bins]
  return torch::exp(ModlLogProb(b, xs, bins, log_scale_min));
}

void ModlSample(const Modl& m, int bins, double log_scale_min, Rng& rng, bool mode, double* out, double noise_scale,
                bool joint) {
  const int64_t D = m.means.size(0), K = m.means.size(1);
  const torch::Tensor lg = m.logits.to(torch::kFloat64).contiguous();
  const torch::Tensor mu = m.means.to(torch::kFloat64).contiguous();
  const torch::Tensor ls = m.log_scales.to(torch::kFloat64).contiguous();
  const double* L = lg.data_ptr<double>();
  const double* M = mu.data_ptr<double>();
  const double* S = ls.data_ptr<double>();
  int64_t shared = -1;  // joint: the one component of every dimension
  for (int64_t d = 0; d < D; ++d) {
    int64_t best = 0;
    double best_v = -INFINITY;
    for (int64_t k = 0; k < K && shared < 0; ++k) {
      double v = L[(joint ? 0 : d) * K + k];
      if (!mode) {
        const double u = std::clamp(rng.Uniform(), 1e-12, 1.0 - 1e-12);
        v += -std::log(-std::log(u));  // Gumbel
      }
      if (v > best_v) best_v = v, best = k;
    }
    if (shared >= 0) best = shared;
    else if (joint) shared = best;
    double x = M[d * K + best];
    if (!mode) {
      const double u = rng.Uniform(1e-5, 1.0 - 1e-5);
      x += noise_scale * std::exp(std::max(S[d * K + best], log_scale_min)) * (std::log(u) - std::log(1.0 - u));
    }
    out[d] = QuantizeToBin(x, bins);
  }
}

torch::Tensor GaussianKl(const torch::Tensor& mu_q, const torch::Tensor& logvar_q, const torch::Tensor& mu_p,
                         const torch::Tensor& logvar_p) {
  const torch::Tensor d = mu_q - mu_p;
  return (0.5 * (logvar_p - logvar_q + (torch::exp(logvar_q) + d * d) * torch::exp(-logvar_p) - 1.0)).sum(-1);
}

}  // namespace pg::learning
