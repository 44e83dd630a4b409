// t-SNE keeps well-separated clusters apart and is deterministic.
#include <catch2/catch.hpp>

#include "core/rng.h"
#include "eval/tsne.h"

TEST_CASE("t-SNE separates three clusters and is reproducible", "[eval][tsne]") {
  pg::Rng rng(3);
  const int per = 30, dim = 8;
  std::vector<double> x;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < per; ++i)
      for (int k = 0; k < dim; ++k) x.push_back((k == c ? 10.0 : 0.0) + rng.Normal());
  pg::eval::TsneOptions o;
  o.perplexity = 10;
  o.iterations = 400;
  const auto y = pg::eval::Tsne(x, dim, o);
  REQUIRE(y.size() == 90);
  // Every point's nearest neighbour in the map belongs to its own cluster.
  int wrong = 0;
  for (int i = 0; i < 90; ++i) {
    int best = -1;
    double bd = 1e300;
    for (int j = 0; j < 90; ++j) {
      if (j == i) continue;
      const double d = (y[i][0] - y[j][0]) * (y[i][0] - y[j][0]) + (y[i][1] - y[j][1]) * (y[i][1] - y[j][1]);
      if (d < bd) bd = d, best = j;
    }
    wrong += best / per != i / per;
  }
  CHECK(wrong == 0);
  const auto y2 = pg::eval::Tsne(x, dim, o);
  CHECK(y2 == y);
}
