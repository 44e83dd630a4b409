// What pg-eval and pg-robustness evaluate: trained model directories (pg-train run directories)
// and two built-in reference policies that need no training:
//   builtin:replay  the demo's own actions, open loop (at 0 m perturbation every rollout must
//                   succeed: a bit-exact restore and a checker that accepts its ground truth)
//   builtin:random  uniform random actions (the floor)
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rollout/policy.h"

namespace pg::eval {

struct ModelInfo {
  std::string dir;          // as given on the command line
  std::string method;       // lmp | gcbc | bc | mtbc | replay | random
  std::string label;        // the paper's name: Play-LMP, Play-GCBC, BC, Multitask BC, ...
  std::string labels;       // training labels: unlabeled | labeled | none
  std::string input;        // state | rgb
  int image_size = 0;       // rgb models: image height = width
  uint64_t train_seed = 0;
  bool goal_conditioned = false;  // reads Goal::obs (else Goal::task)
};

struct LoadedModel {
  ModelInfo info;
  std::shared_ptr<rollout::PolicyFactory> factory;  // null for builtin:replay (made per rollout)
};

// A model directory or builtin name. Throws pg::Error naming the directory and what is wrong
// (missing config.json, unknown method, unreadable or corrupted weights).
LoadedModel LoadModel(const std::string& dir, int threads_per_policy = 1);

// Loading of trained models is provided by learning/ (registered by the apps that link it), so
// eval/ itself does not depend on torch.
using TrainedModelLoader = std::function<LoadedModel(const std::string& dir, int threads_per_policy)>;
void RegisterTrainedModelLoader(TrainedModelLoader loader);

// The paper's display name of a method ("lmp" -> "Play-LMP").
std::string MethodLabel(const std::string& method);

}  // namespace pg::eval
