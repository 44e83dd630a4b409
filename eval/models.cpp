#include "eval/models.h"

#include <filesystem>

#include "core/error.h"
#include "rollout/agents.h"

namespace pg::eval {
std::string MethodLabel(const std::string& method) {
  if (method == "lmp") return "Play-LMP";
  if (method == "gcbc") return "Play-GCBC";
  if (method == "bc") return "BC";
  if (method == "mtbc") return "Multitask BC";
  if (method == "replay") return "Demo replay";
  if (method == "random") return "Random";
  return method;
}

Agent LoadAgent(const std::string& dir, const AgentLoader& trained) {
  Agent m;
  m.info.dir = dir;
  if (dir == "builtin:replay" || dir == "builtin:random") {
    m.info.method = dir.substr(8);
    m.info.label = MethodLabel(m.info.method);
    m.info.labels = m.info.method == "replay" ? "labeled" : "none";
    m.info.input = "state";
    if (m.info.method == "random")
      m.factory = std::make_shared<rollout::FunctionFactory>([] { return std::make_unique<rollout::RandomPolicy>(); });
    return m;
  }
  if (dir.rfind("builtin:", 0) == 0) Fail(dir, "unknown built-in model (builtin:replay, builtin:random)");
  if (!std::filesystem::is_directory(dir)) Fail(dir, "not a model directory (pg-train --out DIR) or builtin:replay|random");
  if (!trained) Fail(dir, "this program cannot load trained models");
  return trained(dir);
}

Agent TrainedAgent(const std::string& dir, const std::string& method, const std::string& input, int image_size,
                         uint64_t train_seed, std::shared_ptr<rollout::PolicyFactory> factory) {
  Agent m;
  m.info.dir = dir;
  m.info.method = method;
  m.info.input = input;
  m.info.image_size = image_size;
  m.info.train_seed = train_seed;
  m.info.label = MethodLabel(method);
  m.info.goal_conditioned = method == "lmp" || method == "gcbc";
  m.info.labels = m.info.goal_conditioned ? "unlabeled" : "labeled";
  m.factory = std::move(factory);
  return m;
}

}  // namespace pg::eval
