// Exact t-SNE (van der Maaten & Hinton 2008) for a few thousand points: the 2-D map of the latent
// plan space (the paper's Fig. 6). Deterministic: the initial layout comes from `seed`.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace pg::eval {

struct TsneOptions {
  double perplexity = 30;
  int iterations = 1000;
  double learning_rate = 200;
  int exaggeration_iters = 250;  // early exaggeration (x12) for the first iterations
  uint64_t seed = 0;
};

// points: n rows of `dim` values (row-major). Returns n 2-D positions.
std::vector<std::array<double, 2>> Tsne(const std::vector<double>& points, int dim, const TsneOptions& o = TsneOptions());

}  // namespace pg::eval
