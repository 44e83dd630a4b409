// Closed-loop success of a policy on one split of an expert set: what pg-train measures during
// training to keep the best checkpoint (robomimic's practice). The same rollouts as pg-eval (the
// instances, seeds and horizon of eval/evaluate.h), so a validation figure printed by pg-train
// equals pg-eval --split val on the same weights.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/evaluate.h"
#include "eval/instances.h"

namespace pg::eval {

class SplitValidator {
 public:
  // Loads the scene and the split's instances once. Throws pg::Error naming the file on anything
  // wrong. `per_task` > 0 keeps at most that many instances per task (the first in mask order).
  SplitValidator(const std::string& expert_file, const std::string& split, const std::string& scene_file,
                 int per_task, const EvalOptions& options);
  // Mean over the tasks present of the per-task success rate (0..1) of `factory`'s policies, for
  // `method` (lmp, gcbc, bc, mtbc); `task` >= 0: only that task's instances (a bc model).
  double Success(const rollout::PolicyFactory& factory, const std::string& method, int task) const;
  int64_t instances() const { return static_cast<int64_t>(instances_.size()); }

 private:
  std::shared_ptr<const scene::Model> model_;
  std::vector<TaskInstance> instances_;
  EvalOptions options_;
};

}  // namespace pg::eval
