// pg-train's work (no torch in this header): train a method on a dataset into a run directory,
// or resume one. Layout of DIR (docs/learning.md):
//   config.json   resolved: method, obs, data, dataset_hash, steps, seed, threads, checkpoint_every,
//                 git, the method's config keys, split sizes
//   model.pt, model.json   the trained model (learning/model_io.h), normalisation stats in model.json
//   metrics.csv   step,loss,nll,kl,val_loss,lr,seconds,val_success
//   checkpoint.pt weights + Adam state + RNG + metrics, written atomically every checkpoint_every
//   curve.png     the training curve
// bc: the same per task in DIR/<task>/ (config.json at the top).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "learning/config.h"
#include "rollout/policy.h"

namespace pg::learning {

struct TrainOptions {
  Method method = Method::kLmp;
  ObsKind obs = ObsKind::kState;
  std::string data;
  int64_t steps = 10000;
  uint64_t seed = 1;
  int threads = 2;
  std::string out;
  std::string config_path;  // empty = defaults
  int64_t checkpoint_every = 500;
  std::string resume;       // a run directory: everything else comes from its config.json
  std::vector<std::string> tasks;  // bc: the tasks to train (empty = all 18)
  bool quiet = false;       // no progress output (tests)
  // Closed-loop validation (not part of config.json: the app sets it up again on --resume): every
  // validate_every steps and at the end, the success (0..1) of the current weights as policies for
  // `method` (a bc model: only its `task`, else -1). The weights with the best success (the
  // earliest on ties) become DIR/model.pt; the last ones are kept in DIR/last/, the best in DIR/best/.
  std::function<double(const rollout::PolicyFactory&, const std::string& method, int task)> validate;
  int64_t validate_every = 0;
  // > 0: a model stops training once its validation success reaches this (0..1]. Its model.pt is
  // then what the full schedule would have kept as best whenever the full schedule's best is that
  // first validation to reach it (the earliest weights win ties): only DIR/last/ differs.
  double validate_stop = 0;
  std::string validation_json;  // recorded in config.json as "validation" (JSON text; empty = null)
};

// Throws pg::Error (one line) on bad input before anything is written; DIR must not exist or be
// empty unless resuming.
void Train(const TrainOptions& o);

}  // namespace pg::learning
