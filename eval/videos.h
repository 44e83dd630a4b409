// Videos of an evaluation (pg-eval --video K): the first K rollouts per task of every model (at
// the first level) re-run with a camera — an MP4 each (live view | goal) and a contact sheet per
// model. A separate library (pg_eval_video) so that pg_eval itself needs no renderer.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/evaluate.h"
#include "eval/instances.h"
#include "eval/models.h"

namespace pg::eval {

struct VideoOptions {
  std::string dir;   // written into DIR (created)
  int per_task = 0;  // the first K rollouts per task and model
  int size = 128;    // image height and width
};

// Re-runs the rollouts on eval.threads workers (each with its own Env, cameras and policy; a video
// is encoded by the worker that ran it); sheets are assembled in input order, so every output is
// the same for any thread count. `records` are the whole (unsharded) run's, in job order: each
// re-run must reach its recorded final hash. Returns one line per rollout that did not;
// `progress(done, total)` is called on the calling thread.
std::vector<std::string> WriteVideos(const std::shared_ptr<const scene::Model>& model, const std::vector<Agent>& ms,
                                     const std::vector<TaskInstance>& instances, const std::vector<RolloutRecord>& records,
                                     const EvalOptions& eval, const VideoOptions& v,
                                     const std::function<void(int64_t done, int64_t total)>& progress = nullptr);

}  // namespace pg::eval
