// playground.evaluate: the paper's evaluation protocol (eval::LoadInstances + eval::RunEvaluation,
// what pg-eval and pg-robustness run) for one policy, returning the per-rollout records. The policy
// is handed over as an argument: no global loader registry.
#include "convert.h"
#include "core/error.h"
#include "eval/evaluate.h"
#include "eval/instances.h"
#include "eval/models.h"
#include "robot/control.h"

namespace pg::py_binding {
namespace {

py::list Evaluate(const py::object& policy, const std::string& tasks_file, const std::string& split, uint64_t seed,
                  int64_t horizon, const std::vector<double>& levels, int threads, bool stop_on_success) {
  if (threads < 1) throw py::value_error("evaluate: threads must be >= 1, got " + std::to_string(threads));
  if (horizon < 1) throw py::value_error("evaluate: horizon must be >= 1, got " + std::to_string(horizon));
  if (levels.empty()) throw py::value_error("evaluate: give at least one perturbation level");
  for (double l : levels)
    if (!(l >= 0 && l <= 1)) throw py::value_error("evaluate: perturbation levels must be in [0, 1] m");
  eval::Agent m;
  if (py::isinstance<py::str>(policy)) {
    m = eval::LoadAgent(policy.cast<std::string>());  // builtin:replay, builtin:random
  } else {
    if (IsTrainedPolicy(policy)) {
      m = eval::TrainedAgent(PolicyDir(policy), py::str(policy.attr("name")).cast<std::string>(), "state", 0, 0,
                             AnyFactory(policy));
    } else {
      m.factory = AnyFactory(policy);
      m.info.input = "state";
      m.info.dir = "python";
      m.info.method = "python";
      m.info.label = eval::MethodLabel(m.info.method);
    }
  }
  auto model = SharedModel();
  robot::Controller ctrl(model);
  const std::vector<eval::TaskInstance> instances = eval::LoadInstances(tasks_file, split, ctrl);
  eval::EvalOptions o;
  o.seed = seed;
  o.horizon = horizon;
  o.levels = levels;
  o.threads = threads;
  o.stop_on_success = stop_on_success;
  std::vector<eval::RolloutRecord> records;
  {
    py::gil_scoped_release release;
    records = eval::RunEvaluation(model, {m}, instances, o);
  }
  py::list out;
  for (const auto& r : records) {
    py::dict d;
    d["job"] = r.job;
    d["model"] = r.model;
    d["method"] = r.method;
    d["task"] = r.task;
    d["demo"] = r.demo;
    d["demo_index"] = r.demo_index;
    d["perturb_m"] = r.perturb_m;
    d["seed"] = r.seed;
    d["success"] = r.success;
    d["success_end"] = r.success_end;
    d["first_success"] = r.first_success;
    d["steps"] = r.steps;
    d["final_hash"] = r.final_hash;
    d["perturb_achieved_m"] = r.perturb_achieved_m;
    d["perturb_redraws"] = r.perturb_redraws;
    out.append(d);
  }
  return out;
}

}  // namespace

void BindEval(py::module_& m) {
  m.def("evaluate", &Evaluate, py::arg("policy"), py::arg("tasks_file"), py::arg("split") = "test",
        py::arg("seed") = 0, py::arg("horizon") = 300, py::arg("levels") = std::vector<double>{0.0},
        py::arg("threads") = 2, py::arg("stop_on_success") = false,
        "The paper's evaluation (pg-eval's protocol and records) of one policy on an expert file's split.");
}

}  // namespace pg::py_binding
