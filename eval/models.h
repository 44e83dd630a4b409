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

// Reads a trained model directory (pg-train --out). eval/ does not link learning/ (torch): a
// program that does passes learning::LoadTrainedRun wrapped in TrainedModel (apps/pg_eval.cpp).
using TrainedModelLoader = std::function<LoadedModel(const std::string& dir)>;

// A model directory or builtin name. Directories are read by `trained` (without one, only the
// built-ins load). Throws pg::Error naming the directory and what is wrong (not a directory,
// missing config.json, unknown method, unreadable or corrupted weights).
LoadedModel LoadModel(const std::string& dir, const TrainedModelLoader& trained = nullptr);

// A trained model as evaluated: the paper's label, labelled or not, goal-conditioned or not
// follow from the method.
LoadedModel TrainedModel(const std::string& dir, const std::string& method, const std::string& input, int image_size,
                         uint64_t train_seed, std::shared_ptr<rollout::PolicyFactory> factory);

// The paper's display name of a method ("lmp" -> "Play-LMP").
std::string MethodLabel(const std::string& method);

}  // namespace pg::eval
