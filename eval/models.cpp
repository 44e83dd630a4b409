#include "eval/models.h"

#include <filesystem>

#include "core/error.h"
#include "rollout/agents.h"

namespace pg::eval {
namespace {

TrainedModelLoader& Loader() {
  static TrainedModelLoader loader;
  return loader;
}

}  // namespace

void RegisterTrainedModelLoader(TrainedModelLoader loader) { Loader() = std::move(loader); }

std::string MethodLabel(const std::string& method) {
  if (method == "lmp") return "Play-LMP";
  if (method == "gcbc") return "Play-GCBC";
  if (method == "bc") return "BC";
  if (method == "mtbc") return "Multitask BC";
  if (method == "replay") return "Demo replay";
  if (method == "random") return "Random";
  return method;
}

LoadedModel LoadModel(const std::string& dir, int threads_per_policy) {
  LoadedModel m;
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
  if (!Loader()) Fail(dir, "this program cannot load trained models");
  return Loader()(dir, threads_per_policy);
}

}  // namespace pg::eval
