// The simulator side of the module: _core.Sim (one rollout::Env, the primitives playground.Env
// is written over), the task checkers, the spaces' bounds and the batched rollout.
#include <memory>
#include <mutex>
#include <optional>

#include "convert.h"
#include "core/error.h"
#include "render/env_camera.h"
#include "rollout/agents.h"
#include "rollout/env.h"
#include "rollout/episode.h"
#include "rollout/parallel.h"
#include "rollout/perturb.h"
#include "rollout/seeds.h"
#include "scene/model.h"
#include "tasks/experts.h"
#include "tasks/tasks.h"

namespace pg::py_binding {

// DefaultScenePath: models/ of the source tree, or PG_SCENE / PG_MODELS.
std::shared_ptr<const scene::Model> SharedModel() {
  static std::mutex mu;
  static std::shared_ptr<const scene::Model> model;
  std::lock_guard<std::mutex> lock(mu);
  if (!model) model = scene::LoadModel(scene::DefaultScenePath());
  return model;
}

namespace {

tasks::Snapshot SnapshotFrom(const py::handle& x, const char* what) {
  return rollout::SnapshotOf(ObservationFrom(x, what));
}

int TaskIndex(int task) {
  if (task < 0 || task >= tasks::kNumTasks)
    throw py::value_error("task index must be in [0, " + std::to_string(tasks::kNumTasks) + "), got " +
                          std::to_string(task));
  return task;
}

py::array_t<uint8_t> ImageArray(std::vector<uint8_t>&& rgb, int h, int w) { return Owned(std::move(rgb), {h, w, 3}); }

class Sim {
 public:
  Sim() : env_(SharedModel()) {}

  // Exactly the state of `bytes` (physics::Serialize; get_state() or a dataset keyframe).
  void SetState(const py::handle& bytes) {
    const auto b = ToBytes(bytes, "state");
    std::lock_guard<std::mutex> lock(mu_);
    env_.ResetToBytes(b, "state");
  }
  py::bytes GetState() const {
    std::lock_guard<std::mutex> lock(mu_);
    return FromBytes(physics::Serialize(env_.state()));
  }
  uint64_t StateHash() const {
    std::lock_guard<std::mutex> lock(mu_);
    return env_.state_hash();
  }

  // The play and random collectors' start for seed s (rollout/seeds.h): Controller::InitialState
  // with the end effector moved by U(0, 0.03) m, both drawn from Rng(s).
  void ResetInitial(uint64_t seed) {
    Rng rng(seed);
    const double perturb_m = rng.Uniform(0.0, 0.03);
    std::lock_guard<std::mutex> lock(mu_);
    env_.Reset(env_.controller().InitialState(perturb_m, rng));
  }

  // The expert protocol's start for task t under seed s (rollout::MakeExpertSpec, attempt 0):
  // resets to it and returns the goal the task's expert aims at (22-d) as the checker's goal.
  py::array_t<double> ResetTask(int task, uint64_t seed) {
    const auto t = static_cast<tasks::Task>(TaskIndex(task));
    std::lock_guard<std::mutex> lock(mu_);
    tasks::Experts experts(env_.controller());
    physics::World scratch(env_.model_ptr());
    const rollout::EpisodeSpec spec = rollout::MakeExpertSpec(experts, t, seed, 0, &scratch);
    env_.Reset(spec.start);
    return StateArray(spec.goal.obs);
  }

  // The paper's robustness perturbation (rollout/perturb.h) from the current state.
  py::dict Perturb(double distance_m, uint64_t seed) {
    Rng rng(seed);
    rollout::PerturbResult r;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mu_);
      r = rollout::PerturbEndEffector(&env_, distance_m, rng);
    }
    py::dict d;
    d["direction"] = py::array_t<double>(3, r.direction.data());
    d["commanded_m"] = r.commanded_m;
    d["achieved_m"] = r.achieved_m;
    d["redraws"] = r.redraws;
    d["steps"] = r.steps;
    return d;
  }

  // One control step; returns the 22-d state after it.
  py::array_t<double> Step(const py::handle& action) {
    const robot::Action a = ToVector<robot::kActionDim>(action, "action");
    rollout::Observation o;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mu_);
      o = env_.Step(a);
    }
    return StateArray(o);
  }

  py::array_t<double> Observe() const {
    std::lock_guard<std::mutex> lock(mu_);
    return StateArray(env_.Observe());
  }
  int64_t ActionsClipped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return env_.state().actions_clipped;
  }

  // The model's camera at size x size (the renderer is made on first use, and again for a new size).
  py::array_t<uint8_t> Render(int size) {
    if (size <= 0 || size > 4096) throw py::value_error("render size must be in [1, 4096], got " + std::to_string(size));
    rollout::Observation o;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mu_);
      if (!camera_ || camera_size_ != size) {
        camera_ = std::make_unique<render::EnvCamera>(env_.model_ptr(), size);
        camera_size_ = size;
      }
      camera_->Render(env_.state(), &o);
    }
    return ImageArray(std::move(o.rgb), o.rgb_height, o.rgb_width);
  }

 private:
  // Python threads may share a Sim; the GIL is released while it steps, so this serialises them
  // (taken only without the GIL held or while holding it without waiting for it: no deadlock).
  mutable std::mutex mu_;
  rollout::Env env_;
  std::unique_ptr<render::EnvCamera> camera_;
  int camera_size_ = 0;
};

// One rollout of playground.rollout: the state before every action and after the last.
struct RolloutOut {
  std::vector<double> obs;  // (T + 1) x 22
  std::vector<uint8_t> final_state;
  uint64_t final_hash = 0;
  int64_t clipped = 0;
};

py::list Rollout(const py::sequence& states, const py::sequence& actions, int threads) {
  const size_t n = py::len(states);
  if (py::len(actions) != n)
    throw py::value_error("rollout: " + std::to_string(n) + " states but " + std::to_string(py::len(actions)) +
                          " action sequences");
  if (threads < 1) throw py::value_error("rollout: threads must be >= 1, got " + std::to_string(threads));
  auto model = SharedModel();
  // Everything is converted (and checked) before the GIL is released.
  std::vector<physics::State> starts(n);
  std::vector<std::vector<robot::Action>> acts(n);
  for (size_t i = 0; i < n; ++i) {
    const std::string where = "states[" + std::to_string(i) + "]";
    starts[i] = physics::Deserialize(ToBytes(states[i], where.c_str()), *model, where);
    DoubleArray a;
    try {
      a = DoubleArray::ensure(actions[i]);
    } catch (...) {
    }
    PyErr_Clear();
    if (!a || a.ndim() != 2 || a.shape(1) != robot::kActionDim)
      throw py::value_error("rollout: actions[" + std::to_string(i) + "] must be a T x 8 array of numbers");
    acts[i].resize(a.shape(0));
    for (py::ssize_t t = 0; t < a.shape(0); ++t)
      for (int k = 0; k < robot::kActionDim; ++k) {
        const double v = a.data()[t * robot::kActionDim + k];
        if (!std::isfinite(v))
          throw py::value_error("rollout: actions[" + std::to_string(i) + "][" + std::to_string(t) + "][" +
                                std::to_string(k) + "] is " + std::to_string(v) + ": it must be finite");
        acts[i][t][k] = v;
      }
  }
  std::vector<RolloutOut> out(n);
  {
    py::gil_scoped_release release;
    rollout::OrderedParallel(
        static_cast<int64_t>(n), threads, 4 * threads, [&] { return std::make_unique<rollout::Env>(model); },
        [&](std::unique_ptr<rollout::Env>& env, int64_t i, const std::atomic<bool>&) {
          RolloutOut r;
          auto push = [&r](const rollout::Observation& o) {
            const auto s = rollout::StateVector(o);
            r.obs.insert(r.obs.end(), s.begin(), s.end());
          };
          push(env->Reset(starts[i]));
          for (const auto& a : acts[i]) push(env->Step(a));
          r.final_state = physics::Serialize(env->state());
          r.final_hash = env->state_hash();
          r.clipped = env->state().actions_clipped;
          return r;
        },
        [&](int64_t i, RolloutOut&& r) { out[i] = std::move(r); });
  }
  py::list result;
  for (auto& r : out) {
    py::dict d;
    const py::ssize_t rows = static_cast<py::ssize_t>(r.obs.size() / rollout::kStateDim);
    d["obs"] = Owned(std::move(r.obs), {rows, rollout::kStateDim});
    d["state"] = FromBytes(r.final_state);
    d["state_hash"] = r.final_hash;
    d["actions_clipped"] = r.clipped;
    result.append(d);
  }
  return result;
}

// A Python object as a rollout::Policy: reset(goal, seed) (if it has one) and act(obs) or a plain
// callable obs -> action. Every call takes the GIL. An object with reset() has per-episode state,
// so every worker gets its own copy (copy.deepcopy): the results do not depend on the thread
// count. A plain callable is shared.
class PythonPolicy : public rollout::Policy {
 public:
  explicit PythonPolicy(PyObject* obj) {
    py::gil_scoped_acquire gil;
    py::handle h(obj);
    obj_ = py::hasattr(h, "reset") ? py::module_::import("copy").attr("deepcopy")(h) : py::reinterpret_borrow<py::object>(h);
  }
  ~PythonPolicy() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }
  void Reset(const rollout::Goal& goal, uint64_t seed) override {
    py::gil_scoped_acquire gil;
    if (py::hasattr(obj_, "reset")) obj_.attr("reset")(py::arg("goal") = StateArray(goal.obs), py::arg("seed") = seed);
  }
  robot::Action Act(const rollout::Observation& obs) override {
    py::gil_scoped_acquire gil;
    py::object a = py::hasattr(obj_, "act") ? obj_.attr("act")(StateArray(obs)) : obj_(StateArray(obs));
    return ToVector<robot::kActionDim>(a, "the policy's action");
  }
  std::string name() const override { return "python"; }

 private:
  py::object obj_;
};

// Closed-loop rollouts of a trained policy: the episode loop of collection and evaluation
// (rollout::RunEpisodes), each rollout with its own start, goal and policy seed.
py::list PolicyRollout(const py::object& policy, const py::sequence& states, const py::object& goals,
                       const py::object& seeds, int64_t horizon, const py::object& task, bool stop_on_success,
                       int threads) {
  const size_t n = py::len(states);
  if (threads < 1) throw py::value_error("rollout: threads must be >= 1, got " + std::to_string(threads));
  if (horizon < 1) throw py::value_error("rollout: horizon must be >= 1, got " + std::to_string(horizon));
  if (!goals.is_none() && py::len(goals) != n)
    throw py::value_error("rollout: " + std::to_string(n) + " states but " + std::to_string(py::len(goals)) + " goals");
  if (!seeds.is_none() && py::len(seeds) != n)
    throw py::value_error("rollout: " + std::to_string(n) + " states but " + std::to_string(py::len(seeds)) + " seeds");
  const int t = task.is_none() ? -1 : TaskIndex(task.cast<int>());
  auto factory = AnyFactory(policy);
  auto model = SharedModel();
  robot::Controller ctrl(model);
  std::vector<rollout::EpisodeSpec> specs(n);
  for (size_t i = 0; i < n; ++i) {
    auto& s = specs[i];
    const std::string where = "states[" + std::to_string(i) + "]";
    s.name = "rollout " + std::to_string(i);
    s.start = physics::Deserialize(ToBytes(states[i], where.c_str()), *model, where);
    const std::string gw = "goals[" + std::to_string(i) + "]";
    s.goal.obs = goals.is_none() ? rollout::ObservationOf(ctrl, s.start) : ObservationFrom(goals[py::int_(i)], gw.c_str());
    s.goal.has_obs = true;
    s.goal.task = t;
    s.task = t;
    s.policy_seed = seeds.is_none() ? i : seeds[py::int_(i)].cast<uint64_t>();
    s.horizon = horizon;
    s.stop_on_success = stop_on_success && t >= 0;
    s.record = true;
    s.keyframe_every = horizon + 1;  // keyframes: the start and the end
  }
  std::vector<rollout::EpisodeResult> results;
  {
    py::gil_scoped_release release;
    rollout::RunOptions opt;
    opt.threads = threads;
    results = rollout::RunEpisodes(model, *factory, specs, opt);
  }
  py::list out;
  for (auto& r : results) {
    dataset::Episode& e = r.episode;
    const py::ssize_t steps = e.num_samples;
    std::vector<double> obs;
    obs.reserve((steps + 1) * rollout::kStateDim);
    for (py::ssize_t k = 0; k < steps; ++k) {
      const auto v = rollout::StateVector(&e.obs_state[k * robot::kObsDim], &e.lights[k * robot::kLampCount]);
      obs.insert(obs.end(), v.begin(), v.end());
    }
    const physics::State last = physics::Deserialize(e.keyframe_states.back(), *model, "final state");
    const auto v = rollout::StateVector(rollout::ObservationOf(ctrl, last));
    obs.insert(obs.end(), v.begin(), v.end());
    py::dict d;
    d["obs"] = Owned(std::move(obs), {steps + 1, rollout::kStateDim});
    d["actions"] = Owned(std::move(e.actions), {steps, robot::kActionDim});
    d["state"] = FromBytes(e.keyframe_states.back());
    d["state_hash"] = r.final_hash;
    if (t >= 0) {
      d["success"] = r.success;
      d["first_success"] = r.first_success;
    }
    out.append(d);
  }
  return out;
}

}  // namespace

std::shared_ptr<rollout::PolicyFactory> PythonFactory(PyObject* obj) {
  return std::make_shared<rollout::FunctionFactory>([obj] { return std::make_unique<PythonPolicy>(obj); });
}

std::shared_ptr<rollout::PolicyFactory> AnyFactory(const py::object& policy) {
  if (IsTrainedPolicy(policy)) return FactoryOf(policy);  // C++ all the way
  if (py::hasattr(policy, "act") || PyCallable_Check(policy.ptr())) return PythonFactory(policy.ptr());
  throw py::type_error("policy must be a playground.Policy, an object with act(obs) (and reset(goal, seed)) or a callable");
}

void BindSim(py::module_& m) {
  py::class_<Sim>(m, "Sim", "One simulated playground (rollout::Env); playground.Env is built on it.")
      .def(py::init<>())
      .def("set_state", &Sim::SetState, py::arg("state"))
      .def("get_state", &Sim::GetState)
      .def("state_hash", &Sim::StateHash)
      .def("reset_initial", &Sim::ResetInitial, py::arg("seed"))
      .def("reset_task", &Sim::ResetTask, py::arg("task"), py::arg("seed"))
      .def("perturb", &Sim::Perturb, py::arg("distance_m"), py::arg("seed"))
      .def("step", &Sim::Step, py::arg("action"))
      .def("observe", &Sim::Observe)
      .def("actions_clipped", &Sim::ActionsClipped)
      .def("render", &Sim::Render, py::arg("size"));

  m.def(
      "success",
      [](int task, const py::handle& start, const py::handle& goal, const py::handle& now) {
        return tasks::Success(static_cast<tasks::Task>(TaskIndex(task)), SnapshotFrom(start, "start"),
                              SnapshotFrom(goal, "goal"), SnapshotFrom(now, "now"));
      },
      py::arg("task"), py::arg("start"), py::arg("goal"), py::arg("now"),
      "The task's checker on 22-d states (tasks::Success).");
  m.def(
      "check_state",
      [](const py::handle& x, const std::string& what) { return StateArray(ObservationFrom(x, what.c_str())); },
      py::arg("x"), py::arg("what") = "state", "A 22-d state as float64 (ValueError unless finite, lamps 0/1).");
  m.def(
      "initial_state",
      [](double perturb_m, uint64_t seed) {
        if (!std::isfinite(perturb_m) || perturb_m < 0 || perturb_m > 1)
          throw py::value_error("perturb_m must be in [0, 1] m, got " + std::to_string(perturb_m));
        robot::Controller c(SharedModel());
        Rng rng(seed);
        return FromBytes(physics::Serialize(c.InitialState(perturb_m, rng)));
      },
      py::arg("perturb_m") = 0.0, py::arg("seed") = 0,
      "The scene's initial state as bytes, the end effector moved by perturb_m in a direction drawn from "
      "Rng(seed) (pg-sim --perturb-ee M --seed S).");
  m.def("task_names", [] {
    std::vector<std::string> names;
    for (auto t : tasks::AllTasks()) names.push_back(tasks::Name(t));
    return names;
  });
  m.def("task_index", [](const std::string& name) {
    try {
      return static_cast<int>(tasks::FromName(name));
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
  });
  m.def("action_bounds", [] {
    const auto& b = robot::Bounds();
    return py::make_tuple(py::array_t<double>(robot::kActionDim, b.lo.data()),
                          py::array_t<double>(robot::kActionDim, b.hi.data()));
  });
  m.def("obs_names", [] {
    std::vector<std::string> names(robot::kObsNames.begin(), robot::kObsNames.end());
    for (const char* l : {"red_lamp", "green_lamp", "blue_lamp"}) names.push_back(l);
    return names;
  });
  m.def("action_names", [] { return std::vector<std::string>(robot::kActionNames.begin(), robot::kActionNames.end()); });
  m.def("sub_seed", &rollout::SubSeed, py::arg("seed"), py::arg("a"), py::arg("b"),
        "The seeding rule of rollout/seeds.h: SubSeed(seed, a, b).");
  m.def("control_hz", [] { return SharedModel()->control_hz; });
  m.def("rollout", &Rollout, py::arg("states"), py::arg("actions"), py::arg("threads") = 1,
        "Open-loop rollouts from serialized states, in input order, GIL released.");
  m.def("policy_rollout", &PolicyRollout, py::arg("policy"), py::arg("states"), py::arg("goals"), py::arg("seeds"),
        py::arg("horizon"), py::arg("task"), py::arg("stop_on_success"), py::arg("threads"),
        "Closed-loop rollouts of a playground.Policy (rollout::RunEpisodes), in input order, GIL released.");
}

}  // namespace pg::py_binding
