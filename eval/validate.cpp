#include "eval/validate.h"

#include <map>

#include "core/error.h"
#include "scene/model.h"

namespace pg::eval {

SplitValidator::SplitValidator(const std::string& expert_file, const std::string& split,
                               const std::string& scene_file, int per_task, const EvalOptions& options)
    : options_(options) {
  model_ = scene::LoadModel(scene_file);
  const robot::Controller ctrl(model_);
  std::vector<TaskInstance> all = LoadInstances(expert_file, split, ctrl);
  for (auto& inst : all)
    if (per_task <= 0 || inst.index < per_task) instances_.push_back(std::move(inst));
  if (instances_.empty()) Fail(expert_file, "no '" + split + "' instances to validate on");
}

double SplitValidator::Success(const rollout::PolicyFactory& factory, const std::string& method, int task) const {
  std::vector<TaskInstance> insts;
  for (const auto& i : instances_)
    if (task < 0 || static_cast<int>(i.task) == task) insts.push_back(i);
  if (insts.empty()) return 0.0;
  // Not owned: the factory outlives the evaluation.
  const Agent m = TrainedAgent("(training)", method, "state", 0, 0,
                                     std::shared_ptr<rollout::PolicyFactory>(const_cast<rollout::PolicyFactory*>(&factory),
                                                                             [](rollout::PolicyFactory*) {}));
  const auto records = RunEvaluation(model_, {m}, insts, options_);
  std::map<std::string, std::pair<int, int>> per;  // task -> (successes, rollouts)
  for (const auto& r : records) {
    auto& p = per[r.task];
    p.first += r.success ? 1 : 0;
    ++p.second;
  }
  double sum = 0;
  for (const auto& [t, p] : per) sum += static_cast<double>(p.first) / p.second;
  return sum / static_cast<double>(per.size());
}

}  // namespace pg::eval
