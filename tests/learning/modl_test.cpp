// The mixture of discretized logistics and the Gaussian KL against direct computations.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "learning/modl.h"

using namespace pg;
using namespace pg::learning;

namespace {

// Random parameters [n, D, K] in double, means over the whole range and a little beyond (edge
// bins), log-scales from very sharp (-7) to broad (1).
Modl RandomModl(Rng& rng, int n, int D, int K) {
  auto t = [&](double lo, double hi) {
    std::vector<double> v(static_cast<size_t>(n * D * K));
    for (auto& x : v) x = rng.Uniform(lo, hi);
    return torch::from_blob(v.data(), {n, D, K}, torch::kFloat64).clone();
  };
  return Modl{t(-3, 3), t(-1.2, 1.2), t(-7.5, 1.0)};
}

double Sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// P(bin i) for one dimension, straight from the definition.
double DirectBinProb(const double* logit, const double* mu, const double* ls, int K, int bins, int i) {
  double mx = -1e300, z = 0;
  for (int k = 0; k < K; ++k) mx = std::max(mx, logit[k]);
  for (int k = 0; k < K; ++k) z += std::exp(logit[k] - mx);
  const double half = 1.0 / (bins - 1), x = -1.0 + 2.0 * i / (bins - 1);
  double p = 0;
  for (int k = 0; k < K; ++k) {
    const double s = std::exp(std::max(ls[k], -7.0));
    const double hi = i == bins - 1 ? 1.0 : Sigmoid((x + half - mu[k]) / s);
    const double lo = i == 0 ? 0.0 : Sigmoid((x - half - mu[k]) / s);
    p += std::exp(logit[k] - mx) / z * (hi - lo);
  }
  return p;
}

}  // namespace

TEST_CASE("MODL bin probabilities sum to 1 within 1e-5, edge bins included") {
  Rng rng(11);
  const int n = 64, D = 8, K = 10, bins = 256;
  const Modl m = RandomModl(rng, n, D, K);
  const torch::Tensor p = ModlBinProbs(m, bins, -7.0);  // [n, D, bins]
  REQUIRE(p.size(2) == bins);
  const torch::Tensor sums = p.sum(-1);
  CHECK((sums - 1.0).abs().max().item<double>() < 1e-5);
  CHECK(p.min().item<double>() >= 0.0);
  // Parameters that put the mass on the edge bins: most of it must land there.
  Modl edge{torch::zeros({1, 2, 1}, torch::kFloat64), torch::tensor({-1.5, 1.5}, torch::kFloat64).view({1, 2, 1}),
            torch::full({1, 2, 1}, -4.0, torch::kFloat64)};
  const torch::Tensor pe = ModlBinProbs(edge, bins, -7.0);
  CHECK(pe[0][0][0].item<double>() > 0.99);
  CHECK(pe[0][1][bins - 1].item<double>() > 0.99);
  CHECK((pe.sum(-1) - 1.0).abs().max().item<double>() < 1e-5);
  // float32, as the networks use it.
  Modl f{m.logits.to(torch::kFloat32), m.means.to(torch::kFloat32), m.log_scales.to(torch::kFloat32)};
  CHECK((ModlBinProbs(f, bins, -7.0).sum(-1) - 1.0).abs().max().item<double>() < 1e-4);
}

TEST_CASE("MODL log-likelihood matches a direct computation") {
  Rng rng(12);
  const int n = 16, D = 8, K = 5, bins = 256;
  const Modl m = RandomModl(rng, n, D, K);
  std::vector<double> xs(n * D);
  std::vector<int> idx(n * D);
  for (int i = 0; i < n * D; ++i) {
    idx[i] = i % 7 == 0 ? 0 : i % 7 == 1 ? bins - 1 : static_cast<int>(rng.Below(bins));
    xs[i] = -1.0 + 2.0 * idx[i] / (bins - 1) + rng.Uniform(-0.3, 0.3) / (bins - 1);  // within the bin
  }
  const torch::Tensor x = torch::from_blob(xs.data(), {n, D}, torch::kFloat64).clone();
  const torch::Tensor lp = ModlLogProb(m, x, bins, -7.0).contiguous();
  const torch::Tensor L = m.logits.contiguous(), M = m.means.contiguous(), S = m.log_scales.contiguous();
  int compared = 0;
  for (int i = 0; i < n * D; ++i) {
    const double p = DirectBinProb(L.data_ptr<double>() + i * K, M.data_ptr<double>() + i * K,
                                   S.data_ptr<double>() + i * K, K, bins, idx[i]);
    if (p < 1e-4) continue;  // tiny masses use the density fallback (checked by the sum test)
    CHECK(lp.data_ptr<double>()[i] == Approx(std::log(p)).margin(1e-6));
    ++compared;
  }
  CHECK(compared > n * D / 3);
}

TEST_CASE("MODL samples follow its probabilities (chi-square, fixed seed)") {
  const int bins = 256, K = 3, D = 2, N = 40000;
  // Two dimensions: one spread over tens of bins, one piled against the lower edge.
  std::vector<float> lg = {0.2f, -0.5f, 1.0f, 0.0f, 0.0f, 0.0f};
  std::vector<float> mu = {-0.3f, 0.1f, 0.05f, -1.05f, -0.98f, -0.9f};
  std::vector<float> ls = {-3.5f, -3.0f, -4.0f, -4.0f, -4.5f, -3.8f};
  Modl m{torch::from_blob(lg.data(), {D, K}).clone(), torch::from_blob(mu.data(), {D, K}).clone(),
         torch::from_blob(ls.data(), {D, K}).clone()};
  const torch::Tensor p = ModlBinProbs(Modl{m.logits.to(torch::kFloat64), m.means.to(torch::kFloat64),
                                            m.log_scales.to(torch::kFloat64)},
                                       bins, -7.0);
  std::vector<std::vector<double>> counts(D, std::vector<double>(bins, 0));
  Rng rng(99);
  double out[D];
  for (int s = 0; s < N; ++s) {
    ModlSample(m, bins, -7.0, rng, false, out);
    for (int d = 0; d < D; ++d) {
      const double f = (out[d] + 1.0) * (bins - 1) / 2.0;
      REQUIRE(std::abs(f - std::round(f)) < 1e-6);  // on a bin centre
      counts[d][static_cast<int>(std::round(f))] += 1;
    }
  }
  for (int d = 0; d < D; ++d) {
    // Pool bins with expected count < 5 into their neighbours.
    double chi2 = 0, e_acc = 0, o_acc = 0;
    int cells = 0;
    for (int i = 0; i < bins; ++i) {
      e_acc += N * p[d][i].item<double>();
      o_acc += counts[d][i];
      if (e_acc >= 5 || i == bins - 1) {
        if (e_acc > 0) chi2 += (o_acc - e_acc) * (o_acc - e_acc) / e_acc, ++cells;
        e_acc = o_acc = 0;
      }
    }
    const int df = cells - 1;
    // Wilson-Hilferty: the 0.999 quantile of chi-square(df).
    const double zq = 3.090, a = 2.0 / (9.0 * df);
    const double crit = df * std::pow(1 - a + zq * std::sqrt(a), 3);
    INFO("dim " << d << ": chi2 " << chi2 << " over " << df << " df, critical " << crit);
    CHECK(df >= 3);
    CHECK(chi2 < crit);
  }
  // The mode is deterministic and lies on a bin.
  double a[D], b[D];
  ModlSample(m, bins, -7.0, rng, true, a);
  ModlSample(m, bins, -7.0, rng, true, b);
  CHECK(a[0] == b[0]);
  CHECK(a[1] == b[1]);
}

TEST_CASE("Gaussian KL matches its closed form and a Monte Carlo estimate") {
  Rng rng(5);
  const int Z = 6;
  std::vector<double> mq(Z), lq(Z), mp(Z), lp(Z);
  for (int i = 0; i < Z; ++i) mq[i] = rng.Uniform(-1, 1), lq[i] = rng.Uniform(-1, 1), mp[i] = rng.Uniform(-1, 1), lp[i] = rng.Uniform(-1, 1);
  auto T = [](std::vector<double>& v) { return torch::from_blob(v.data(), {1, static_cast<int64_t>(v.size())}, torch::kFloat64).clone(); };
  const double kl = GaussianKl(T(mq), T(lq), T(mp), T(lp)).item<double>();
  double closed = 0;
  for (int i = 0; i < Z; ++i) {
    const double sq = std::exp(0.5 * lq[i]), sp = std::exp(0.5 * lp[i]);
    closed += std::log(sp / sq) + (sq * sq + (mq[i] - mp[i]) * (mq[i] - mp[i])) / (2 * sp * sp) - 0.5;
  }
  CHECK(kl == Approx(closed).epsilon(1e-12));
  // E_q[log q - log p] by sampling.
  double mc = 0;
  const int N = 200000;
  for (int s = 0; s < N; ++s)
    for (int i = 0; i < Z; ++i) {
      const double sq = std::exp(0.5 * lq[i]), sp = std::exp(0.5 * lp[i]);
      const double x = mq[i] + sq * rng.Normal();
      mc += (-std::log(sq) - 0.5 * std::pow((x - mq[i]) / sq, 2)) - (-std::log(sp) - 0.5 * std::pow((x - mp[i]) / sp, 2));
    }
  CHECK(mc / N == Approx(closed).margin(0.03));
  // Identical distributions: 0.
  CHECK(GaussianKl(T(mq), T(lq), T(mq), T(lq)).item<double>() == Approx(0.0).margin(1e-12));
}

#include "learning/config.h"
#include "learning/nets.h"
#include "robot/spaces.h"

TEST_CASE("Action frames: absolute and relative targets round-trip through the bins, yaw wraps") {
  Rng rng(11);
  const auto& b = robot::Bounds();
  for (const bool relative : {false, true}) {
    CommonConfig c;
    c.relative_pos = relative ? 0.08 : 0.0;
    c.relative_rot = relative ? 0.5 : 0.0;
    const int n = 200;
    std::vector<float> a(n * kActionDim), s(n * kStateDim, 0.0f);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 8; ++k) {
        // Current pose anywhere in bounds; the target within a few cm / 0.3 rad of it (inside the
        // relative range), yaw across the +-pi seam for some rows.
        const double cur = rng.Uniform(b.lo[k] * 0.9, b.hi[k] * 0.9);
        double tgt = k < 3 ? cur + rng.Uniform(-0.05, 0.05) : k < 6 ? cur + rng.Uniform(-0.3, 0.3) : rng.Uniform(0, 0.045);
        if (k < 6) tgt = std::clamp(tgt, b.lo[k], b.hi[k]);
        s[i * kStateDim + k] = static_cast<float>(cur);
        a[i * kActionDim + k] = static_cast<float>(tgt);
      }
      if (i % 4 == 0) {  // yaw 3.1 -> target -3.1 is a 0.08 rad turn, not 6.2
        s[i * kStateDim + 5] = 3.1f;
        a[i * kActionDim + 5] = -3.1f;
      }
    }
    const torch::Tensor at = torch::from_blob(a.data(), {n, kActionDim}).clone();
    const torch::Tensor st = torch::from_blob(s.data(), {n, kStateDim}).clone();
    const torch::Tensor x = QuantizeToBins(NormalizeActions(at, st, c, ComputeActionRange({}, c)), c.bins).contiguous();
    REQUIRE(x.abs().max().item<float>() <= 1.0f);
    const float* xp = x.data_ptr<float>();
    double worst_pos = 0, worst_rot = 0;
    for (int i = 0; i < n; ++i) {
      double xd[kActionDim], back[kActionDim];
      for (int k = 0; k < kActionDim; ++k) xd[k] = xp[i * kActionDim + k];
      DenormalizeAction(xd, &s[i * kStateDim], c, ComputeActionRange({}, c), back);
      for (int k = 0; k < kActionDim; ++k) {
        REQUIRE(back[k] >= b.lo[k]);
        REQUIRE(back[k] <= b.hi[k]);
        double e = std::abs(back[k] - a[i * kActionDim + k]);
        if (k >= 3 && k < 6) e = std::min(e, 2 * M_PI - e);
        if (k >= 3 && k < 6) worst_rot = std::max(worst_rot, e);
        else worst_pos = std::max(worst_pos, e);
      }
    }
    // Half a bin: relative 0.08 / 255 = 0.31 mm and 0.5 / 255 = 2 mrad; absolute 1.35 m / 255 / 2 =
    // 2.6 mm (x) and 2 pi / 255 / 2 = 12 mrad (yaw).
    if (relative) {
      CHECK(worst_pos < 0.00032 + 1e-6);
      CHECK(worst_rot < 0.0020 + 1e-5);
    } else {
      CHECK(worst_pos < 0.0027);
      CHECK(worst_pos > 0.001);  // the absolute frame really is coarser
      CHECK(worst_rot < 0.0124);
    }
  }
}

TEST_CASE("Joint MODL: one component for every dimension, in the log-likelihood and in sampling") {
  Rng rng(5);
  const int n = 6, D = 4, K = 3, bins = 256;
  const Modl m = RandomModl(rng, n, D, K);
  std::vector<double> xs(n * D);
  for (auto& v : xs) v = rng.Uniform(-0.9, 0.9);
  const torch::Tensor x = torch::from_blob(xs.data(), {n, D}, torch::kFloat64).clone();
  const torch::Tensor lp = ModlJointLogProb(m, x, bins, -7.0).contiguous();
  REQUIRE(lp.sizes() == torch::IntArrayRef({n}));
  // log sum_k w_k prod_d p_d(x_d | k), with w from dimension 0's logits.
  const torch::Tensor comp = ModlComponentLogProb(m, x, bins, -7.0).contiguous();  // [n, D, K]
  const torch::Tensor L = m.logits.contiguous();
  for (int i = 0; i < n; ++i) {
    const double* lg = L.data_ptr<double>() + i * D * K;
    double z = 0;
    for (int k = 0; k < K; ++k) z += std::exp(lg[k]);
    double p = 0;
    for (int k = 0; k < K; ++k) {
      double lk = std::log(std::exp(lg[k]) / z);
      for (int d = 0; d < D; ++d) lk += comp.data_ptr<double>()[(i * D + d) * K + k];
      p += std::exp(lk);
    }
    CHECK(lp.data_ptr<double>()[i] == Approx(std::log(p)).margin(1e-9));
  }
  // Sampling: components far apart and sharp (component k puts every dimension near -0.6 + 0.6k);
  // a joint sample has all dimensions from one component, an independent one mixes them.
  const int D2 = 8;
  std::vector<float> lg(D2 * K, 0.0f), mu(D2 * K), ls(D2 * K, -7.0f);
  for (int d = 0; d < D2; ++d)
    for (int k = 0; k < K; ++k) mu[d * K + k] = static_cast<float>(-0.6 + 0.6 * k);
  const Modl s{torch::from_blob(lg.data(), {D2, K}).clone(), torch::from_blob(mu.data(), {D2, K}).clone(),
               torch::from_blob(ls.data(), {D2, K}).clone()};
  int mixed_joint = 0, mixed_indep = 0;
  for (int r = 0; r < 200; ++r) {
    double a[D2], b[D2];
    ModlSample(s, bins, -7.0, rng, false, a, 1.0, true);
    ModlSample(s, bins, -7.0, rng, false, b, 1.0, false);
    for (int d = 1; d < D2; ++d) {
      if (std::abs(a[d] - a[0]) > 0.3) ++mixed_joint;
      if (std::abs(b[d] - b[0]) > 0.3) ++mixed_indep;
    }
  }
  CHECK(mixed_joint == 0);
  CHECK(mixed_indep > 500);  // about 2/3 of 1400
}
