#include "eval/tsne.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"

namespace pg::eval {

std::vector<std::array<double, 2>> Tsne(const std::vector<double>& x, int dim, const TsneOptions& o) {
  if (dim <= 0 || x.size() % dim != 0) Fail("t-SNE", "points do not have the given dimension");
  const int n = static_cast<int>(x.size() / dim);
  std::vector<std::array<double, 2>> y(n);
  if (n < 2) return y;
  // Squared distances.
  std::vector<double> d(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int k = 0; k < dim; ++k) {
        const double t = x[i * dim + k] - x[j * dim + k];
        s += t * t;
      }
      d[static_cast<size_t>(i) * n + j] = s;
    }
  // Conditional probabilities with a per-point bandwidth found by bisection on the entropy.
  const double target = std::log(std::min(o.perplexity, (n - 1) / 3.0 + 1e-9));
  std::vector<double> p(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    double beta = 1, lo = 0, hi = std::numeric_limits<double>::infinity();
    for (int it = 0; it < 100; ++it) {
      double sum = 0, hsum = 0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double v = std::exp(-beta * d[static_cast<size_t>(i) * n + j]);
        p[static_cast<size_t>(i) * n + j] = v;
        sum += v;
        hsum += beta * d[static_cast<size_t>(i) * n + j] * v;
      }
      if (sum <= 0) sum = 1e-300;
      const double h = std::log(sum) + hsum / sum;
      for (int j = 0; j < n; ++j) p[static_cast<size_t>(i) * n + j] /= sum;
      if (std::abs(h - target) < 1e-5) break;
      if (h > target) {
        lo = beta;
        beta = std::isinf(hi) ? beta * 2 : (beta + hi) / 2;
      } else {
        hi = beta;
        beta = (beta + lo) / 2;
      }
    }
  }
  // Symmetrize.
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double v = (p[static_cast<size_t>(i) * n + j] + p[static_cast<size_t>(j) * n + i]) / (2.0 * n);
      p[static_cast<size_t>(i) * n + j] = p[static_cast<size_t>(j) * n + i] = std::max(v, 1e-12);
    }
  Rng rng(o.seed);
  for (auto& v : y) v = {1e-4 * rng.Normal(), 1e-4 * rng.Normal()};
  std::vector<std::array<double, 2>> vel(n, {0, 0}), gains(n, {1, 1});
  std::vector<double> q(static_cast<size_t>(n) * n);
  for (int it = 0; it < o.iterations; ++it) {
    const double exag = it < o.exaggeration_iters ? 12.0 : 1.0;
    const double momentum = it < o.exaggeration_iters ? 0.5 : 0.8;
    double qsum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const double dx = y[i][0] - y[j][0], dy = y[i][1] - y[j][1];
        const double v = 1 / (1 + dx * dx + dy * dy);
        q[static_cast<size_t>(i) * n + j] = v;
        qsum += v;
      }
    for (int i = 0; i < n; ++i) {
      double g[2] = {0, 0};
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const double w = q[static_cast<size_t>(i) * n + j];
        const double m = (exag * p[static_cast<size_t>(i) * n + j] - w / qsum) * w;
        g[0] += 4 * m * (y[i][0] - y[j][0]);
        g[1] += 4 * m * (y[i][1] - y[j][1]);
      }
      for (int k = 0; k < 2; ++k) {
        gains[i][k] = (g[k] > 0) != (vel[i][k] > 0) ? gains[i][k] + 0.2 : std::max(0.01, gains[i][k] * 0.8);
        vel[i][k] = momentum * vel[i][k] - o.learning_rate * gains[i][k] * g[k];
      }
    }
    for (int i = 0; i < n; ++i) y[i][0] += vel[i][0], y[i][1] += vel[i][1];
  }
  return y;
}

}  // namespace pg::eval
