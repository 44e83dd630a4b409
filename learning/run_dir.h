// Reading a pg-train run directory as something to evaluate: what it is (its sealed config.json:
// method, observation kind, image size, training seed) and its policies (LoadPolicies). eval/
// does not link learning/: a program that does hands this reader to eval::LoadAgent as an
// argument (apps/pg_eval.cpp, the Python module).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "learning/policies.h"

namespace pg::learning {

struct TrainedRun {
  std::string dir;
  std::string method;  // lmp | gcbc | bc | mtbc
  std::string obs;     // state | rgb
  int image_size = 0;  // rgb: image height = width (from model.json; 128 when absent)
  uint64_t train_seed = 0;
  std::shared_ptr<rollout::PolicyFactory> factory;
};

// Throws a one-line pg::Error naming the file and key on a missing, edited (the seal) or foreign
// config.json, an unknown method, inconsistent image sizes or damaged weights.
TrainedRun LoadTrainedRun(const std::string& dir, const PolicyOptions& options = {});

}  // namespace pg::learning
