#include "rollout/record.h"

#include <filesystem>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/build_info.h"
#include "core/json.h"
#include "core/error.h"
#include "core/hash.h"

namespace pg::rollout {
namespace {

std::string Num(double v) { return ExactNumber(v); }

template <size_t N>
void Append(std::vector<double>* v, const std::array<double, N>& a) {
  v->insert(v->end(), a.begin(), a.end());
}

}  // namespace

EpisodeRecorder::EpisodeRecorder(const robot::Controller& controller, int64_t keyframe_every)
    : c_(controller), keyframe_every_(keyframe_every) {
  if (keyframe_every < 1) Fail("EpisodeRecorder", "keyframe_every must be at least 1, got " + std::to_string(keyframe_every));
}

void EpisodeRecorder::Keyframe(const physics::World& world) {
  e_.keyframe_steps.push_back(steps_);
  e_.keyframe_states.push_back(physics::Serialize(world.GetState()));
}

void EpisodeRecorder::Begin(const physics::World& world) {
  e_ = dataset::Episode();
  steps_ = 0;
  begun_ = true;
  Keyframe(world);
}

void EpisodeRecorder::Step(physics::World* world, const robot::Action& action, const robot::Action* label) {
  if (!begun_) Fail("EpisodeRecorder", "Step() before Begin()");
  const physics::State before = world->GetState();
  const robot::Observation obs = c_.Observe(before);
  c_.Step(world, action);  // throws pg::Error on a non-finite action, before changing the world
  Append(&e_.obs_state, obs);
  const auto lit = c_.Lights(before);
  e_.lights.insert(e_.lights.end(), lit.begin(), lit.end());
  Append(&e_.actions, action);
  if (label || !e_.labels.empty()) {
    if (e_.labels.empty()) e_.labels.assign(e_.actions.begin(), e_.actions.end() - robot::kActionDim);
    Append(&e_.labels, label ? *label : action);
  }
  last_ = world->GetState();
  Append(&e_.next_obs_state, c_.Observe(last_));
  e_.rewards.push_back(0.0);
  e_.dones.push_back(0);
  ++steps_;
  if (steps_ % keyframe_every_ == 0) {
    e_.keyframe_steps.push_back(steps_);
    e_.keyframe_states.push_back(physics::Serialize(last_));
  }
}

dataset::Episode EpisodeRecorder::Finish(const std::string& name, const std::string& task, uint64_t seed, bool success) {
  if (!begun_) Fail("EpisodeRecorder", "Finish() before Begin()");
  if (steps_ == 0) Fail("EpisodeRecorder", "episode '" + name + "' has no steps");
  if (e_.keyframe_steps.back() != steps_) {  // the state after the last action
    e_.keyframe_steps.push_back(steps_);
    e_.keyframe_states.push_back(physics::Serialize(last_));
  }
  dataset::Episode out = std::move(e_);
  e_ = dataset::Episode();
  last_ = physics::State();
  out.name = name;
  out.task = task;
  out.seed = seed;
  out.num_samples = steps_;
  out.dones.back() = 1;
  out.rewards.back() = success ? 1.0 : 0.0;
  begun_ = false;
  steps_ = 0;
  return out;
}

std::string EnvArgsJson(const scene::Model& m) {
  auto names = [](const auto& list) {
    std::string s = "[";
    for (size_t i = 0; i < list.size(); ++i) s += (i ? ", " : "") + JsonString(list[i]);
    return s + "]";
  };
  auto nums = [](const robot::Action& a) {
    std::string s = "[";
    for (size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + Num(a[i]);
    return s + "]";
  };
  std::string j = "{\"env_name\": \"Playground\", \"type\": \"playground\", \"env_version\": 1, \"env_kwargs\": {";
  // The scene relative to the models root (the scene file's directory), never a path of the
  // machine that made the file; model_hash identifies the exact model.
  j += "\"scene\": " + JsonString(std::filesystem::path(m.scene_file).filename().string());
  j += ", \"control_hz\": " + Num(m.control_hz) + ", \"physics_hz\": " + Num(m.physics_hz);
  j += ", \"substeps\": " + std::to_string(m.substeps);
  j += ", \"model_hash\": " + JsonString(HexDigest(m.content_hash));
  j += ", \"obs_names\": " + names(robot::kObsNames) + ", \"action_names\": " + names(robot::kActionNames);
  j += ", \"action_lo\": " + nums(robot::Bounds().lo) + ", \"action_hi\": " + nums(robot::Bounds().hi);
  j += ", \"action_semantics\": \"absolute end-effector pose and finger targets, as commanded (clipped by the controller)\"";
  j += "}}";
  return j;
}

dataset::DatasetInfo MakeDatasetInfo(const scene::Model& model, const std::string& kind, uint64_t seed,
                                      const std::string& config_json) {
  dataset::DatasetInfo i;
  i.kind = kind;
  i.env_json = EnvArgsJson(model);
  i.config_json = config_json;
  i.control_hz = model.control_hz;
  i.physics_hz = model.physics_hz;
  i.model_hash = model.content_hash;
  i.seed = seed;
  i.git = GitHash();
  for (const char* n : robot::kObsNames) i.obs_names.push_back(n);
  for (const char* n : robot::kActionNames) i.action_names.push_back(n);
  return i;
}

ReplayResult ReplayEpisode(const robot::Controller& c, physics::World* world, const dataset::Episode& e,
                           const std::string& where, const ReplayOptions& opt) {
  const scene::Model& model = world->model();
  ReplayResult r;
  if (e.keyframe_states.empty()) Fail(where, "no keyframe states");
  r.initial = physics::Deserialize(e.keyframe_states[0], model, where + "/states/bytes[keyframe 0]");
  world->SetState(r.initial);
  int64_t n = e.num_samples;
  if (opt.steps >= 0 && opt.steps < n) n = opt.steps;

  auto mismatch = [&](const std::string& what) {
    if (r.mismatches++ == 0) r.first_mismatch = where + "/" + what;
  };
  size_t next_key = 0;
  auto check_keyframe = [&](int64_t t) {
    while (next_key < e.keyframe_steps.size() && e.keyframe_steps[next_key] < t) ++next_key;
    if (next_key >= e.keyframe_steps.size() || e.keyframe_steps[next_key] != t) return;
    const physics::State now = world->GetState();
    const std::vector<uint8_t> bytes = physics::Serialize(now);
    ++r.checked_keyframes;
    const std::vector<uint8_t>& stored = e.keyframe_states[next_key];
    if (bytes != stored) {
      std::string diff;
      try {
        const physics::State s = physics::Deserialize(stored, model, "stored");
        diff = physics::FirstDifference(s, now);
        if (diff.empty()) diff = "serialized bytes";
      } catch (const Error& err) {
        diff = std::string("stored state unreadable: ") + err.what();
      }
      mismatch("states: keyframe " + std::to_string(next_key) + " (step " + std::to_string(t) +
               ") differs from the replayed state in " + diff);
    }
    ++next_key;
  };
  auto check_obs = [&](const char* dataset, int64_t t, const robot::Observation& o, const double* stored) {
    r.checked_values += robot::kObsDim;
    if (std::memcmp(o.data(), stored, sizeof(double) * robot::kObsDim) == 0) return;
    for (int i = 0; i < robot::kObsDim; ++i) {
      if (std::memcmp(&o[i], &stored[i], sizeof(double)) == 0) continue;
      mismatch(std::string(dataset) + ": step " + std::to_string(t) + " column " + std::to_string(i) + " (" +
               robot::kObsNames[i] + "): stored " + Num(stored[i]) + ", replayed " + Num(o[i]));
    }
  };

  for (int64_t t = 0; t < n; ++t) {
    if (opt.verify) {
      check_keyframe(t);
      const physics::State before = world->GetState();
      check_obs("obs/state", t, c.Observe(before), &e.obs_state[t * robot::kObsDim]);
      for (int k = 0; k < 3; ++k) {
        ++r.checked_values;
        const uint8_t lit = c.Lights(before)[k];
        if (lit != e.lights[t * 3 + k])
          mismatch("obs/lights: step " + std::to_string(t) + " column " + std::to_string(k) + ": stored " +
                   std::to_string(e.lights[t * 3 + k]) + ", replayed " + std::to_string(lit));
      }
    }
    robot::Action a;
    std::memcpy(a.data(), &e.actions[t * robot::kActionDim], sizeof(double) * robot::kActionDim);
    c.Step(world, a);
    if (opt.verify) check_obs("next_obs/state", t, c.Observe(world->GetState()), &e.next_obs_state[t * robot::kObsDim]);
    if (opt.on_step) opt.on_step(t, *world);
  }
  if (opt.verify) check_keyframe(n);
  r.steps = n;
  r.final_hash = physics::Hash(world->GetState());
  return r;
}

}  // namespace pg::rollout
