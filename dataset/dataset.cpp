// Validation of datasets and episodes, natural ordering of episode names.
#include "dataset/h5_util.h"

namespace pg::dataset {
using namespace internal;

// -----------------------------------------------------------------------------------------------

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the numbers by value: strip leading zeros, then by length, then digit by digit.
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

const Episode* Dataset::Find(const std::string& name) const {
  for (const auto& e : episodes)
    if (e.name == name) return &e;
  return nullptr;
}

void ValidateInfo(const DatasetInfo& info, const std::string& where) {
  if (!Kinds().count(info.kind)) Fail(where, "kind: '" + Cite(info.kind) + "' is not one of expert, play, random");
  const std::string env = JsonProblem(info.env_json);
  if (!env.empty()) Fail(where, "env_args: " + env);
  const std::string cfg = JsonProblem(info.config_json);
  if (!cfg.empty()) Fail(where, "config: " + cfg);
  if (!(std::isfinite(info.control_hz) && info.control_hz > 0)) Fail(where, "control_hz: " + Num(info.control_hz) + " is not a positive number");
  if (!(std::isfinite(info.physics_hz) && info.physics_hz > 0)) Fail(where, "physics_hz: " + Num(info.physics_hz) + " is not a positive number");
  if (info.obs_names.size() != kObsCols)
    Fail(where, "obs_names: expected " + std::to_string(kObsCols) + " names, got " + std::to_string(info.obs_names.size()));
  if (info.action_names.size() != kActionCols)
    Fail(where, "action_names: expected " + std::to_string(kActionCols) + " names, got " + std::to_string(info.action_names.size()));
}

void ValidateEpisode(const Episode& e, const std::string& where, const std::string& kind) {
  const int64_t n = e.num_samples;
  if (!ValidName(e.name)) throw Error(where + ": '" + Cite(e.name) + "' is not a valid episode name");
  if (n < 1) throw Error(where + ": num_samples is " + std::to_string(n) + ", expected at least 1");
  auto size = [&](size_t got, int64_t cols, const char* what) {
    if (got != static_cast<size_t>(n * cols))
      throw Error(where + "/" + what + ": expected " + std::to_string(n) + (cols > 1 ? " x " + std::to_string(cols) : "") +
                  " values (" + std::to_string(n * cols) + "), got " + std::to_string(got));
  };
  size(e.actions.size(), kActionCols, "actions");
  if (!e.labels.empty()) size(e.labels.size(), kActionCols, "labels");
  size(e.obs_state.size(), kObsCols, "obs/state");
  size(e.next_obs_state.size(), kObsCols, "next_obs/state");
  size(e.lights.size(), kLightCols, "obs/lights");
  size(e.rewards.size(), 1, "rewards");
  size(e.dones.size(), 1, "dones");
  CheckFinite(e.actions, kActionCols, where + "/actions");
  CheckFinite(e.labels, kActionCols, where + "/labels");
  CheckFinite(e.obs_state, kObsCols, where + "/obs/state");
  CheckFinite(e.next_obs_state, kObsCols, where + "/next_obs/state");
  CheckFinite(e.rewards, 1, where + "/rewards");
  CheckFlags(e.lights, kLightCols, where + "/obs/lights");
  CheckFlags(e.dones, 1, where + "/dones");
  if (e.dones.back() != 1) throw Error(where + "/dones: the last step is not done (robomimic's convention: 1 at the end)");
  const size_t k = e.keyframe_steps.size();
  if (k == 0) throw Error(where + "/states/keyframe_steps: empty, expected at least the state at step 0");
  if (e.keyframe_states.size() != k)
    throw Error(where + "/states: " + std::to_string(k) + " keyframe steps but " + std::to_string(e.keyframe_states.size()) +
                " keyframe states");
  if (e.keyframe_steps[0] != 0)
    throw Error(where + "/states/keyframe_steps: the first is " + std::to_string(e.keyframe_steps[0]) + ", expected 0");
  for (size_t i = 0; i < k; ++i) {
    const int64_t s = e.keyframe_steps[i];
    if (i > 0 && s <= e.keyframe_steps[i - 1])
      throw Error(where + "/states/keyframe_steps: [" + std::to_string(i) + "] = " + std::to_string(s) +
                  " does not increase (previous " + std::to_string(e.keyframe_steps[i - 1]) + ")");
    if (s > n)
      throw Error(where + "/states/keyframe_steps: [" + std::to_string(i) + "] = " + std::to_string(s) +
                  " is beyond the episode (num_samples " + std::to_string(n) + ")");
    if (e.keyframe_states[i].empty()) throw Error(where + "/states/bytes: keyframe " + std::to_string(i) + " is empty");
  }
  if (kind == "expert" && e.task.empty()) throw Error(where + ": an expert episode needs a task");
  if (e.has_rgb()) {
    if (e.rgb_height < 1 || e.rgb_width < 1)
      throw Error(where + "/obs/rgb: image size " + std::to_string(e.rgb_height) + " x " + std::to_string(e.rgb_width) +
                  " (height x width), expected both >= 1");
    const uint64_t want = static_cast<uint64_t>(n) * static_cast<uint64_t>(e.rgb_height) *
                          static_cast<uint64_t>(e.rgb_width) * 3;
    if (e.rgb.size() != want)
      throw Error(where + "/obs/rgb: expected " + std::to_string(n) + " x " + std::to_string(e.rgb_height) + " x " +
                  std::to_string(e.rgb_width) + " x 3 bytes (" + std::to_string(want) + "), got " +
                  std::to_string(e.rgb.size()));
  }
}


}  // namespace pg::dataset
