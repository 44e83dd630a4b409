#include "eval/instances.h"

#include <set>

#include "core/error.h"
#include "core/hash.h"
#include "dataset/dataset.h"
#include "rollout/env.h"

namespace pg::eval {

std::vector<TaskInstance> LoadInstances(const std::string& path, const std::string& split, const robot::Controller& c) {
  const dataset::DatasetReader reader(path);
  if (reader.info().kind != "expert")
    Fail(path, "/data: a task file must be an expert set (kind 'expert'), this one is '" + reader.info().kind + "'");
  if (reader.info().model_hash != c.model().content_hash)
    Fail(path, "/data: recorded with model " + HexDigest(reader.info().model_hash) + ", the scene is model " +
                   HexDigest(c.model().content_hash));
  const auto& masks = reader.masks();
  auto it = masks.find(split);
  if (it == masks.end() || it->second.empty()) {
    std::string have;
    for (const auto& [k, v] : masks)
      if (k.rfind("task_", 0) != 0 && !v.empty()) have += (have.empty() ? "" : ", ") + k;
    Fail(path, "/mask/" + split + ": no such split (the file has: " + (have.empty() ? "none" : have) + ")");
  }
  const std::set<std::string> in_split(it->second.begin(), it->second.end());
  std::vector<TaskInstance> out;
  for (tasks::Task t : tasks::AllTasks()) {
    const std::string mask = std::string("task_") + tasks::Name(t);
    auto m = masks.find(mask);
    if (m == masks.end()) Fail(path, "/mask/" + mask + ": missing (every task needs its mask)");
    int index = 0;
    for (const std::string& name : m->second) {
      if (!in_split.count(name)) continue;
      const dataset::Episode e = reader.Read(name);
      const std::string where = path + ": /data/" + name;
      if (e.task != tasks::Name(t)) Fail(where, "listed in " + mask + " but its task is '" + e.task + "'");
      if (e.keyframe_steps.empty() || e.keyframe_steps.front() != 0 || e.keyframe_steps.back() != e.num_samples)
        Fail(where, "/states: needs keyframes at step 0 and at the end");
      TaskInstance inst;
      inst.task = t;
      inst.index = index++;
      inst.demo = name;
      inst.demo_steps = e.num_samples;
      inst.start = physics::Deserialize(e.keyframe_states.front(), c.model(), where + "/states/bytes[keyframe 0]");
      inst.final = physics::Deserialize(e.keyframe_states.back(), c.model(), where + "/states/bytes[last keyframe]");
      inst.goal_obs = rollout::ObservationOf(c, inst.final, e.num_samples);
      inst.demo_actions.resize(static_cast<size_t>(e.num_samples));
      for (int64_t k = 0; k < e.num_samples; ++k)
        for (int d = 0; d < robot::kActionDim; ++d) inst.demo_actions[k][d] = e.actions[k * robot::kActionDim + d];
      inst.demo_states.reserve(static_cast<size_t>(e.num_samples) + 1);
      for (int64_t k = 0; k < e.num_samples; ++k)
        inst.demo_states.push_back(rollout::StateVector(&e.obs_state[k * robot::kObsDim], &e.lights[k * 3]));
      inst.demo_states.push_back(rollout::StateVector(inst.goal_obs));
      out.push_back(std::move(inst));
    }
    if (index == 0) Fail(path, "/mask/" + split + ": no demo of task " + tasks::Name(t));
  }
  return out;
}

}  // namespace pg::eval
