#include "learning/model_io.h"

#include <torch/script.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "core/hash.h"
#include "core/json_file.h"
#include "robot/spaces.h"

namespace pg::learning {

std::vector<char> ReadBytes(const std::string& path) {
  // A regular file only (a directory named model.pt is refused naming it), at most 16 GiB.
  const std::string s = ReadRegularFile(path, size_t{16} << 30);
  return std::vector<char>(s.begin(), s.end());
}

std::vector<char> PickleTensors(const std::vector<std::pair<std::string, torch::Tensor>>& named) {
  c10::Dict<std::string, at::Tensor> d;
  for (const auto& [k, v] : named) d.insert(k, v.detach().contiguous());
  return torch::pickle_save(c10::IValue(d));
}

std::vector<std::pair<std::string, torch::Tensor>> UnpickleTensors(const std::vector<char>& bytes,
                                                                   const std::string& where) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  try {
    const c10::IValue v = torch::pickle_load(bytes);
    if (!v.isGenericDict()) Fail(where, "not a dict of tensors");
    for (const auto& kv : v.toGenericDict()) {
      if (!kv.key().isString() || !kv.value().isTensor()) Fail(where, "not a dict of tensors");
      out.emplace_back(kv.key().toStringRef(), kv.value().toTensor());
    }
  } catch (const c10::Error& e) {
    std::string w = e.what_without_backtrace();
    w = w.substr(0, w.find('\n'));
    Fail(where, "unreadable tensor file: " + w);
  }
  return out;
}

void LoadInto(Net& net, const std::vector<std::pair<std::string, torch::Tensor>>& named, const std::string& prefix,
              const std::string& where) {
  torch::NoGradGuard ng;
  std::map<std::string, torch::Tensor> m;
  for (const auto& [k, v] : named)
    if (k.rfind(prefix, 0) == 0) m[k.substr(prefix.size())] = v;
  for (auto& [name, t] : net->NamedTensors()) {
    auto it = m.find(name);
    if (it == m.end()) Fail(where, "missing tensor '" + prefix + name + "'");
    if (it->second.sizes() != t.sizes() || it->second.scalar_type() != t.scalar_type())
      Fail(where, "tensor '" + prefix + name + "' has the wrong shape or type");
    if (!torch::isfinite(it->second).all().item<bool>()) Fail(where, "tensor '" + prefix + name + "' is not finite");
    t.copy_(it->second);
  }
}

std::string SpecJson(const NetSpec& s, int task, const std::string& model_hash) {
  nlohmann::ordered_json j;
  j["format"] = "pg-learning-model-2";
  j["method"] = MethodName(s.method());
  j["obs"] = ObsName(s.obs);
  j["img_h"] = s.img_h;
  j["img_w"] = s.img_w;
  j["task"] = task >= 0 ? nlohmann::ordered_json(TaskNames()[task]) : nlohmann::ordered_json(nullptr);
  j["state_dim"] = kStateDim;
  j["action_dim"] = kActionDim;
  j["feature_dim"] = FeatureDim(s.config.common());
  j["action_lo"] = s.range.lo;
  j["action_hi"] = s.range.hi;
  j["norm_mean"] = s.norm.mean;
  j["norm_std"] = s.norm.std;
  j["config"] = nlohmann::ordered_json::parse(ConfigJson(s.config));
  j["model_hash"] = model_hash;
  return SealJson(std::move(j));  // + content_hash: an edited model.json is refused on load
}

NetSpec SpecFromJson(const std::string& text, const std::string& where, int* task, std::string* model_hash) {
  NetSpec s;
  try {
    const auto j = nlohmann::json::parse(text);
    if (j.value("format", "") != "pg-learning-model-2") Fail(where, "key 'format': not a pg-learning-model-2 file (models of older versions must be retrained)");
    const Method m = MethodFromName(j.at("method").get<std::string>(), where + ": key 'method'");
    s.obs = ObsFromName(j.at("obs").get<std::string>(), where + ": key 'obs'");
    s.img_h = j.at("img_h").get<int>();
    s.img_w = j.at("img_w").get<int>();
    s.config = ParseConfig(m, j.at("config").dump(), where + ": config");
    const size_t F = static_cast<size_t>(FeatureDim(s.config.common()));
    s.norm.mean = j.at("norm_mean").get<std::vector<float>>();
    s.norm.std = j.at("norm_std").get<std::vector<float>>();
    if (s.norm.mean.size() != F || s.norm.std.size() != F)
      Fail(where, "key 'norm_mean'/'norm_std': expected " + std::to_string(F) + " values");
    for (float v : s.norm.std)
      if (!(v > 0) || !std::isfinite(v)) Fail(where, "key 'norm_std': values must be finite and > 0");
    for (float v : s.norm.mean)
      if (!std::isfinite(v)) Fail(where, "key 'norm_mean': values must be finite");
    s.range.lo = j.at("action_lo").get<std::vector<double>>();
    s.range.hi = j.at("action_hi").get<std::vector<double>>();
    if (s.range.lo.size() != kActionDim || s.range.hi.size() != kActionDim)
      Fail(where, "key 'action_lo'/'action_hi': expected " + std::to_string(kActionDim) + " values");
    const auto& b = robot::Bounds();
    for (int k = 0; k < kActionDim; ++k)
      if (!(s.range.lo[k] >= b.lo[k] && s.range.hi[k] <= b.hi[k] && s.range.hi[k] > s.range.lo[k]))
        Fail(where, "key 'action_lo'/'action_hi': element " + std::to_string(k) + " is not an interval inside the action bounds");
    const int t = j.at("task").is_null() ? -1 : TaskIndex(j.at("task").get<std::string>());
    if (!j.at("task").is_null() && t < 0) Fail(where, "key 'task': unknown task");
    if (task) *task = t;
    if (model_hash) *model_hash = j.at("model_hash").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    std::string w = e.what();
    for (char& c : w)
      if (c == '\n') c = ' ';
    Fail(where, w);
  }
  return s;
}

void SaveNet(const std::string& dir, Net& net, int task) {
  const std::vector<char> bytes = PickleTensors(net->NamedTensors());
  Hasher h;
  h.Bytes(bytes.data(), bytes.size());
  WriteFileAtomic(dir + "/model.pt", std::string(bytes.begin(), bytes.end()));
  WriteFileAtomic(dir + "/model.json", SpecJson(net->spec(), task, HexDigest(h.Digest())));
}

Net LoadNet(const std::string& dir, int* task) {
  const std::string jp = dir + "/model.json", mp = dir + "/model.pt";
  std::string want;
  // Size and depth capped, sealed (content_hash), then validated.
  NetSpec spec = SpecFromJson(CheckJsonSeal(ReadJsonFile(jp), jp).dump(), jp, task, &want);
  const std::vector<char> bytes = ReadBytes(mp);
  Hasher h;
  h.Bytes(bytes.data(), bytes.size());
  if (HexDigest(h.Digest()) != want)
    Fail(mp, "truncated or corrupted (its hash differs from model.json's model_hash)");
  Net net(spec);
  LoadInto(net, UnpickleTensors(bytes, mp), "", mp);
  net->eval();
  return net;
}

}  // namespace pg::learning
