// Datasets (the C++ reader: sealed files only) and trained policies (learning::LoadPolicies) for
// Python. No torch here: learning/policies.h hides it.
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "convert.h"
#include "core/error.h"
#include "dataset/dataset.h"
#include "learning/policies.h"
#include "tasks/tasks.h"

namespace pg::py_binding {
namespace {

py::dict EpisodeDict(dataset::Episode&& e) {
  const py::ssize_t n = e.num_samples;
  py::dict d;
  d["name"] = e.name;
  d["num_samples"] = e.num_samples;
  d["task"] = e.task.empty() ? py::object(py::none()) : py::object(py::str(e.task));
  d["seed"] = e.seed;
  d["actions"] = Owned(std::move(e.actions), {n, dataset::kActionCols});
  // Corrective play only: the operator's unperturbed targets (the learner's labels).
  if (!e.labels.empty()) d["labels"] = Owned(std::move(e.labels), {n, dataset::kActionCols});
  d["obs"] = Owned(std::move(e.obs_state), {n, dataset::kObsCols});
  d["next_obs"] = Owned(std::move(e.next_obs_state), {n, dataset::kObsCols});
  d["lights"] = Owned(std::move(e.lights), {n, dataset::kLightCols});
  d["rewards"] = Owned(std::move(e.rewards), {n});
  d["dones"] = Owned(std::move(e.dones), {n});
  const py::ssize_t k = static_cast<py::ssize_t>(e.keyframe_steps.size());
  d["keyframe_steps"] = Owned(std::move(e.keyframe_steps), {k});
  py::list states;
  for (const auto& s : e.keyframe_states) states.append(FromBytes(s));
  d["keyframes"] = states;
  if (e.has_rgb()) d["rgb"] = Owned(std::move(e.rgb), {n, e.rgb_height, e.rgb_width, 3});
  return d;
}

class PyDataset {
 public:
  explicit PyDataset(const std::string& path) {
    // The reader's own message for a missing file names HDF5; say it plainly.
    if (!std::filesystem::exists(path)) throw py::value_error(path + ": no such file");
    reader_ = std::make_unique<dataset::DatasetReader>(path);
  }
  const dataset::DatasetReader& r() const {
    if (!reader_) throw std::runtime_error("dataset is closed");
    return *reader_;
  }
  void Close() { reader_.reset(); }
  std::string path() const { return r().path(); }
  std::vector<std::string> names() const { return r().episode_names(); }
  std::map<std::string, std::vector<std::string>> masks() const { return r().masks(); }
  int64_t total() const { return r().total(); }
  py::dict attrs() const {
    const auto& i = r().info();
    py::dict d;
    d["kind"] = i.kind;
    d["env_args"] = i.env_json;
    d["config"] = i.config_json;
    d["control_hz"] = i.control_hz;
    d["physics_hz"] = i.physics_hz;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(i.model_hash));
    d["model_hash"] = std::string(hex);
    d["seed"] = i.seed;
    d["git"] = i.git;
    d["obs_names"] = i.obs_names;
    d["action_names"] = i.action_names;
    d["total"] = r().total();
    return d;
  }
  std::string Name(const py::handle& key) const {
    if (py::isinstance<py::str>(key)) {
      const std::string name = key.cast<std::string>();
      if (!r().Has(name)) throw py::key_error(r().path() + ": /data/" + name + ": no such episode");
      return name;
    }
    if (py::isinstance<py::int_>(key)) {
      int64_t i = key.cast<int64_t>();
      const int64_t n = static_cast<int64_t>(r().episode_names().size());
      if (i < 0) i += n;
      if (i < 0 || i >= n) throw py::index_error("episode index out of range (" + std::to_string(n) + " episodes)");
      return r().episode_names()[i];
    }
    throw py::type_error("an episode is named by its name (str) or its position (int)");
  }
  py::dict Episode(const py::handle& key) const {
    const std::string name = Name(key);
    // Read with the GIL held: HDF5 (Debian's serial build) is not thread-safe, and the GIL is
    // what serialises every HDF5 call made from Python.
    return EpisodeDict(r().Read(name));
  }
  int64_t NumSamples(const py::handle& key) const { return r().NumSamples(Name(key)); }

 private:
  std::unique_ptr<dataset::DatasetReader> reader_;
};

// One trained policy (its own recurrent state and random numbers).
class PyPolicy {
 public:
  PyPolicy(const std::string& dir, const learning::PolicyOptions& o) {
    if (!std::filesystem::is_directory(dir)) throw py::value_error(dir + ": no such run directory");
    factory_ = learning::LoadPolicies(dir, o);
    policy_ = factory_->Make();
    dir_ = dir;
  }
  const std::string& dir() const { return dir_; }
  const std::shared_ptr<rollout::PolicyFactory>& factory() const { return factory_; }
  std::string name() const { return policy_->name(); }
  void Reset(const py::object& goal, uint64_t seed, const py::object& task, const py::object& goal_image) {
    rollout::Goal g;
    if (!goal.is_none()) {
      g.obs = ObservationFrom(goal, "goal");
      g.has_obs = true;
    }
    if (!goal_image.is_none()) {
      if (goal.is_none()) throw py::value_error("goal_image needs the goal state too");
      ImageInto(goal_image, "goal_image", &g.obs);
    }
    if (!task.is_none()) {
      if (py::isinstance<py::str>(task)) {
        try {
          g.task = static_cast<int>(tasks::FromName(task.cast<std::string>()));
        } catch (const Error& e) {
          throw py::value_error(e.what());
        }
      } else {
        g.task = task.cast<int>();
        if (g.task < 0 || g.task >= tasks::kNumTasks)
          throw py::value_error("task index must be in [0, 18), got " + std::to_string(g.task));
      }
    }
    std::lock_guard<std::mutex> lock(mu_);
    policy_->Reset(g, seed);
    reset_ = true;
  }
  py::array_t<double> Act(const py::handle& obs, const py::object& image) {
    if (!reset_) throw std::runtime_error("policy: call reset(goal, seed) before act(obs)");
    rollout::Observation o = ObservationFrom(obs, "obs");
    if (!image.is_none()) ImageInto(image, "image", &o);
    robot::Action a;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mu_);  // Python threads may share a policy
      a = policy_->Act(o);
    }
    return py::array_t<double>(robot::kActionDim, a.data());
  }

 private:
  std::shared_ptr<rollout::PolicyFactory> factory_;
  std::unique_ptr<rollout::Policy> policy_;
  std::mutex mu_;
  std::string dir_;
  bool reset_ = false;
};

}  // namespace

bool IsTrainedPolicy(const py::handle& policy) { return py::isinstance<PyPolicy>(policy); }
std::string PolicyDir(const py::handle& policy) { return policy.cast<const PyPolicy&>().dir(); }

std::shared_ptr<rollout::PolicyFactory> FactoryOf(const py::handle& policy) {
  if (!py::isinstance<PyPolicy>(policy)) throw py::type_error("policy must be a playground.Policy (load_policy)");
  return policy.cast<const PyPolicy&>().factory();
}

void BindData(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset", "A sealed Playground dataset, read through the C++ reader.")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("path", &PyDataset::path)
      .def_property_readonly("episodes", &PyDataset::names, "episode names in collection order")
      .def_property_readonly("masks", &PyDataset::masks, "split name -> episode names")
      .def_property_readonly("attrs", &PyDataset::attrs, "the /data attributes")
      .def_property_readonly("total", &PyDataset::total, "sum of num_samples")
      .def("episode", &PyDataset::Episode, py::arg("key"), "one episode (name or position) as numpy arrays")
      .def("num_samples", &PyDataset::NumSamples, py::arg("key"))
      .def("close", &PyDataset::Close)
      .def("__getitem__", &PyDataset::Episode)
      .def("__len__", [](const PyDataset& d) { return d.names().size(); })
      .def("__contains__", [](const PyDataset& d, const std::string& name) { return d.r().Has(name); })
      .def("__iter__", [](const PyDataset& d) { return py::iter(py::cast(d.names())); })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PyDataset& d, py::args) { d.Close(); })
      .def("__repr__", [](const PyDataset& d) {
        return "<playground.Dataset " + d.path() + ": " + d.r().info().kind + ", " + std::to_string(d.names().size()) +
               " episodes, " + std::to_string(d.total()) + " steps>";
      });

  m.def(
      "import_h5",
      [](const std::string& in, const std::string& out, double timeout_s) {
        if (!std::filesystem::exists(in)) throw py::value_error(in + ": no such file");
        if (!(timeout_s > 0)) throw py::value_error("timeout_s must be > 0");
        dataset::ImportForeign(in, out, timeout_s);
      },
      py::arg("path"), py::arg("out"), py::arg("timeout_s") = 300.0,
      "A foreign (unsealed) HDF5 file, e.g. written with h5py, parsed and validated in a child process "
      "(pg-import), written as a sealed copy to `out`.");

  py::class_<PyPolicy>(m, "Policy", "A trained policy (learning::LoadPolicies), identical to the C++ one.")
      .def_property_readonly("name", &PyPolicy::name)
      .def_property_readonly("run_dir", &PyPolicy::dir)
      .def("reset", &PyPolicy::Reset, py::arg("goal") = py::none(), py::arg("seed") = 0, py::arg("task") = py::none(),
           py::arg("goal_image") = py::none(),
           "Starts an episode: goal = the 22-d goal state (goal-conditioned models), goal_image = its H x W x 3 "
           "uint8 camera image (pixel models: pg-train --obs rgb), task = name or index (BC, Multitask BC); "
           "everything random comes from seed.")
      .def("act", &PyPolicy::Act, py::arg("obs"), py::arg("image") = py::none(),
           "The action (8,) for a 22-d state (and, for pixel models, its H x W x 3 uint8 camera image, e.g. "
           "env.render() or an rgb Env's observation).");
  m.def(
      "load_policy",
      [](const std::string& dir, bool plan_mean, bool action_mode, int replan_every, int threads, double sample_noise) {
        learning::PolicyOptions o;
        o.plan_mean = plan_mean;
        o.action_mode = action_mode;
        o.replan_every = replan_every;
        o.threads = threads;
        o.sample_noise = sample_noise;
        return std::make_unique<PyPolicy>(dir, o);
      },
      py::arg("run_dir"), py::arg("plan_mean") = false, py::arg("action_mode") = false, py::arg("replan_every") = 0,
      py::arg("threads") = 0, py::arg("sample_noise") = -1.0,
      "A pg-train run directory (or a BC task's subdirectory) as a policy.");
}

}  // namespace pg::py_binding
