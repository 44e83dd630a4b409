// What pg-eval and pg-robustness evaluate — an Agent: a source of policies (a trained run
// directory of pg-train, or a built-in) and what it is. One name per idea: scene::Model is the
// simulated scene (models/ holds its files), learning::Net a trained network, eval::Agent what an
// evaluation scores. The two built-in reference agents need no training:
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

struct AgentInfo {
  std::string dir;          // as given on the command line
  std::string method;       // lmp | gcbc | bc | mtbc | replay | random
  std::string label;        // the paper's name: Play-LMP, Play-GCBC, BC, Multitask BC, ...
  std::string labels;       // training labels: unlabeled | labeled | none
  std::string input;        // state | rgb
  int image_size = 0;       // rgb models: image height = width
  uint64_t train_seed = 0;
  bool goal_conditioned = false;  // reads Goal::obs (else Goal::task)
};

struct Agent {
  AgentInfo info;
  std::shared_ptr<rollout::PolicyFactory> factory;  // null for builtin:replay (made per rollout)
};

// Reads a trained run directory (pg-train --out). eval/ does not link learning/ (torch): a
// program that does passes learning::LoadTrainedRun wrapped in TrainedAgent (apps/pg_eval.cpp).
using AgentLoader = std::function<Agent(const std::string& dir)>;

// A run directory or builtin name. Directories are read by `trained` (without one, only the
// built-ins load). Throws pg::Error naming the directory and what is wrong (not a directory,
// missing config.json, unknown method, unreadable or corrupted weights).
Agent LoadAgent(const std::string& dir, const AgentLoader& trained = nullptr);

// A trained agent: the paper's label, labelled or not, goal-conditioned or not follow from the
// method.
Agent TrainedAgent(const std::string& dir, const std::string& method, const std::string& input, int image_size,
                   uint64_t train_seed, std::shared_ptr<rollout::PolicyFactory> factory);

// The paper's display name of a method ("lmp" -> "Play-LMP").
std::string MethodLabel(const std::string& method);

}  // namespace pg::eval
