#include "learning/config.h"

#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace pg::learning {

const char* MethodName(Method m) {
  switch (m) {
    case Method::kLmp: return "lmp";
    case Method::kGcbc: return "gcbc";
    case Method::kBc: return "bc";
    case Method::kMtbc: return "mtbc";
  }
  return "?";
}
const char* ObsName(ObsKind o) { return o == ObsKind::kState ? "state" : "rgb"; }

Method MethodFromName(const std::string& s, const std::string& where) {
  for (Method m : {Method::kLmp, Method::kGcbc, Method::kBc, Method::kMtbc})
    if (s == MethodName(m)) return m;
  Fail(where, "unknown method '" + s + "' (lmp, gcbc, bc, mtbc)");
}
ObsKind ObsFromName(const std::string& s, const std::string& where) {
  if (s == "state") return ObsKind::kState;
  if (s == "rgb") return ObsKind::kRgb;
  Fail(where, "unknown observation kind '" + s + "' (state, rgb)");
}
bool UsesPlay(Method m) { return m == Method::kLmp || m == Method::kGcbc; }

const CommonConfig& AnyConfig::common() const {
  switch (method) {
    case Method::kLmp: return lmp;
    case Method::kGcbc: return gcbc;
    case Method::kBc: return bc;
    case Method::kMtbc: return mtbc;
  }
  return lmp;
}
CommonConfig& AnyConfig::common() { return const_cast<CommonConfig&>(static_cast<const AnyConfig*>(this)->common()); }

namespace {

// One list of keys per method, with their ranges: the reader, the writer and the validator all
// walk it, so a key cannot be read without being checked.
struct Field {
  std::string key;
  int* i = nullptr;
  double* d = nullptr;
  double lo, hi;
};

void CommonFields(CommonConfig& c, std::vector<Field>& f) {
  auto I = [&](const char* k, int& v, double lo, double hi) { f.push_back({k, &v, nullptr, lo, hi}); };
  auto D = [&](const char* k, double& v, double lo, double hi) { f.push_back({k, nullptr, &v, lo, hi}); };
  I("kappa_low", c.kappa_low, 2, 1000);
  I("kappa_high", c.kappa_high, 2, 1000);
  I("batch", c.batch, 1, 4096);
  D("lr", c.lr, 1e-7, 1.0);
  D("adam_beta1", c.adam_beta1, 0.0, 0.999999);
  D("adam_beta2", c.adam_beta2, 0.0, 0.999999);
  D("adam_eps", c.adam_eps, 1e-12, 1.0);
  D("grad_clip", c.grad_clip, 0.0, 1e6);
  D("ema", c.ema, 0.0, 0.99999);
  D("weight_decay", c.weight_decay, 0.0, 100.0);
  I("policy_frames", c.policy_frames, 0, 1000);
  D("static_keep", c.static_keep, 0.0, 1.0);
  I("glue_episodes", c.glue_episodes, 0, 1);
  D("event_goal", c.event_goal, 0.0, 1.0);
  I("event_tail", c.event_tail, 0, 1000);
  I("event_stable", c.event_stable, 1, 1000);
  I("event_max", c.event_max, 2, 100000);
  D("rest_goal_keep", c.rest_goal_keep, 0.0, 1.0);
  D("approach_keep", c.approach_keep, 0.0, 1.0);
  D("approach_lo", c.approach_lo, 0.0, 2.0);
  D("approach_hi", c.approach_hi, 0.0, 2.0);
  D("object_swap", c.object_swap, 0.0, 1.0);
  I("object_swap_margin", c.object_swap_margin, 0, 100000);
  D("object_swap_near", c.object_swap_near, 0.0, 10.0);
  I("cosine", c.cosine, 0, 1);
  D("lr_final", c.lr_final, 0.0, 1.0);
  I("policy_mlp", c.policy_mlp, 0, 1);
  I("policy_hidden", c.policy_hidden, 1, 8192);
  I("policy_layers", c.policy_layers, 1, 8);
  I("fourier", c.fourier, 0, 4096);
  D("fourier_scale", c.fourier_scale, 0.0, 1000.0);
  I("bf16", c.bf16, 0, 2);
  I("mixtures", c.mixtures, 1, 64);
  I("bins", c.bins, 2, 65536);
  D("log_scale_min", c.log_scale_min, -20.0, 0.0);
  I("rot_features", c.rot_features, 0, 3);
  D("std_floor", c.std_floor, 0.0, 10.0);
  D("state_noise", c.state_noise, 0.0, 10.0);
  D("object_noise", c.object_noise, 0.0, 10.0);
  D("noise_prob", c.noise_prob, 0.0, 1.0);
  I("noise_cond", c.noise_cond, 0, 1);
  D("noise_level", c.noise_level, 0.0, 1.0);
  D("noise_cond_full", c.noise_cond_full, 0.0, 1.0);
  D("noise_along", c.noise_along, 0.0, 1.0);
  D("block_pos_noise", c.block_pos_noise, -1.0, 10.0);
  I("data_range", c.data_range, 0, 1);
  I("label_lead", c.label_lead, 0, 300);
  D("label_gain", c.label_gain, 0.01, 100.0);
  D("gain_near_m", c.gain_near_m, 0.0, 2.0);
  I("image_embed", c.image_embed, 1, 4096);
  I("goal_proprio", c.goal_proprio, 0, 1);
  I("goal_delta", c.goal_delta, 0, 1);
  I("vel_frames", c.vel_frames, 0, 30);
  D("relative_pos", c.relative_pos, 0.0, 1.0);
  D("relative_rot", c.relative_rot, 0.0, 3.2);
  I("relative_observed", c.relative_observed, 0, 1);
  D("max_target_m", c.max_target_m, 0.0, 10.0);
  D("target_gain", c.target_gain, 0.0, 10.0);
  D("target_gain_rot", c.target_gain_rot, 0.0, 10.0);
  D("sample_noise", c.sample_noise, 0.0, 10.0);
  I("finger_mode", c.finger_mode, 0, 1);
  D("action_smooth", c.action_smooth, 0.0, 0.99);
  I("replan_every", c.replan_every, 1, 100000);
  I("chunk", c.chunk, 1, 64);
  I("chunk_exec", c.chunk_exec, 0, 64);
  I("joint_mixture", c.joint_mixture, 0, 1);
  I("log_every", c.log_every, 1, 1000000);
  I("val_every", c.val_every, 0, 1000000);
  I("val_batches", c.val_batches, 1, 1000);
}

std::vector<Field> Fields(AnyConfig& c) {
  std::vector<Field> f;
  CommonFields(c.common(), f);
  if (c.method == Method::kLmp) {
    auto& l = c.lmp;
    f.push_back({"z_dim", &l.z_dim, nullptr, 1, 4096});
    f.push_back({"encoder_mlp", &l.encoder_mlp, nullptr, 0, 1});
    f.push_back({"recog_frames", &l.recog_frames, nullptr, 0, 1000});
    f.push_back({"encoder_hidden", &l.encoder_hidden, nullptr, 1, 8192});
    f.push_back({"prior_hidden", &l.prior_hidden, nullptr, 1, 8192});
    f.push_back({"prior_layers", &l.prior_layers, nullptr, 1, 8});
    f.push_back({"plan_bf16", &l.plan_bf16, nullptr, 0, 2});
    f.push_back({"beta", nullptr, &l.beta, 0.0, 1.0});
    f.push_back({"prior_noise", nullptr, &l.prior_noise, 0.0, 10.0});
    f.push_back({"policy_goal", &l.policy_goal, nullptr, 0, 2});
    f.push_back({"plan_span", &l.plan_span, nullptr, 0, 100000});
    f.push_back({"prior_share", nullptr, &l.prior_share, 0.0, 1.0});
  }
  return f;
}

std::string Num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace

AnyConfig DefaultConfig(Method m) {
  AnyConfig c;
  c.method = m;
  if (UsesPlay(m)) {
    // Both play methods: windows of 0.5-3.2 s (kappa [16, 96]), a policy of 3 x 1024 with its
    // hidden-to-hidden and output products in bfloat16 (bf16 2), input noise on the arm only
    // (object_noise 0). GCBC since the twelfth / thirteenth sessions of 2026-12-24 and `01929b0`
    // (docs/learning.md, "Width, third seed", "bfloat16 products", "The scene's input noise"):
    // 3 x 1024 scored 73.9% over three seeds on the validation split against 68.7 at 512 units,
    // bfloat16 level with float32 at 2.3-3.4 times the update rate, the arm-only noise 69.4 / 73.3
    // against 59.4 / 57.2. LMP since the seventeenth session of 2026-12-25 (docs/learning.md, "The
    // proposal's plans in training"): on the 720-rollout dev set 73.9 / 72.1 / 80.7 / 73.2% on
    // seeds 1-4 (mean 75.0) against 73.2 / 69.4 / 68.2 (mean 70.3) with its earlier 3 x 512
    // float32 policy, kappa [64, 160] and the scene noised; its update costs about 1.2 times the
    // earlier one (the shorter windows pay for most of the width).
    c.common().kappa_low = 16;
    c.common().kappa_high = 96;
    c.common().policy_hidden = 1024;
    c.common().bf16 = 2;
    c.common().object_noise = 0.0;
  } else {
    // No goal: a window of 2 is a uniformly drawn step (and the one after it).
    c.common().kappa_low = 2;
    c.common().kappa_high = 2;
    // BC: the policy's hidden and output products in bfloat16 (bf16 2, since the fourteenth
    // session of 2026-12-24). An update runs about 4 times faster (learning_bench beside two
    // trainings: 4.2 against 16.4 ms), which makes room in the main job's lane for GCBC's longer
    // schedule; on the validation split (all 10 instances per task, seed 1) the 18 models scored
    // 92.2% against 89.4 in float32 (docs/learning.md, "bfloat16 products"). Multitask BC keeps
    // float32 (not measured).
    if (m == Method::kBc) c.common().bf16 = 2;
  }
  return c;
}

AnyConfig PaperConfig(Method m) {
  AnyConfig c = DefaultConfig(m);
  auto& k = c.common();
  k.policy_hidden = 2048;
  k.policy_layers = 2;
  k.policy_mlp = 0;
  k.policy_frames = 0;
  k.batch = 32;
  k.lr = 1e-4;
  k.cosine = 0;
  k.bf16 = 0;  // the paper's recurrent policy, in float32
  if (!UsesPlay(m)) k.kappa_low = 32, k.kappa_high = 64;
  if (UsesPlay(m)) k.kappa_low = 64, k.kappa_high = 160;  // the recurrent learner's windows
  if (m == Method::kLmp) {
    c.lmp.encoder_hidden = 2048;
    c.lmp.encoder_mlp = 0;
    c.lmp.recog_frames = 0;
    c.lmp.prior_hidden = 2048;
    c.lmp.prior_layers = 4;
    c.lmp.z_dim = 256;
    c.lmp.beta = 0.001;
  }
  return c;
}

void ValidateConfig(const AnyConfig& config, const std::string& where) {
  AnyConfig c = config;
  for (const Field& f : Fields(c)) {
    const double v = f.i ? *f.i : *f.d;
    if (!(v >= f.lo && v <= f.hi))
      Fail(where, "key '" + f.key + "': " + Num(v) + " is out of range [" + Num(f.lo) + ", " + Num(f.hi) + "]");
  }
  const CommonConfig& k = c.common();
  if (k.kappa_high < k.kappa_low)
    Fail(where, "key 'kappa_high': " + std::to_string(k.kappa_high) + " is below kappa_low " +
                    std::to_string(k.kappa_low));
  if (c.method == Method::kLmp && c.lmp.beta >= 1.0) Fail(where, "key 'beta': must be < 1");
  if (k.approach_hi < k.approach_lo)
    Fail(where, "key 'approach_hi': " + Num(k.approach_hi) + " is below approach_lo " + Num(k.approach_lo));
  if (k.relative_observed && k.relative_pos <= 0)
    Fail(where, "key 'relative_observed': needs relative targets (relative_pos > 0)");
  if (k.relative_observed && k.relative_rot > 0 && k.rot_features)
    Fail(where, "key 'relative_observed': relative orientation targets (relative_rot > 0) need Euler features "
                "(rot_features 0): the noised rotation-matrix input has no Euler angles to be relative to");
  if (!k.policy_mlp && k.policy_frames != 0)
    Fail(where, "key 'policy_frames': a recurrent policy (policy_mlp 0) trains on whole windows: set it to 0");
  if (k.policy_frames > k.kappa_low - 1)
    Fail(where, "key 'policy_frames': " + std::to_string(k.policy_frames) + " is more than the kappa_low - 1 = " +
                    std::to_string(k.kappa_low - 1) + " steps a window has before its goal");
  if (k.noise_cond && !(k.state_noise > 0))
    Fail(where, "key 'noise_cond': needs input noise (state_noise > 0) whose level it conditions on");
  if (k.vel_frames > 0 && k.goal_delta)
    Fail(where, "key 'vel_frames': not with goal_delta 1 (set one of them to 0)");
  if (k.fourier > 0 && !k.policy_mlp)
    Fail(where, "key 'fourier': Fourier input features need the MLP policy (policy_mlp 1)");
  if (k.bf16 > 0 && !k.policy_mlp)
    Fail(where, "key 'bf16': bfloat16 products need the MLP policy (policy_mlp 1); set bf16 0 for a recurrent policy "
                "(gcbc's default is 2)");
  if (k.chunk > 1 && !k.policy_mlp)
    Fail(where, "key 'chunk': action chunks need the MLP policy (policy_mlp 1)");
  if (k.chunk_exec > k.chunk)
    Fail(where, "key 'chunk_exec': " + std::to_string(k.chunk_exec) + " is more than the chunk of " +
                    std::to_string(k.chunk) + " actions");
  if (c.method == Method::kLmp) {
    if (c.lmp.encoder_mlp && c.lmp.recog_frames < 2)
      Fail(where, "key 'recog_frames': the MLP encoder (encoder_mlp 1) needs at least 2 frames");
    if (c.lmp.policy_goal < 2 && k.goal_delta)
      Fail(where, "key 'policy_goal': not with goal_delta 1 (set goal_delta to 0)");
    if (c.lmp.policy_goal == 1 && !k.goal_proprio)
      Fail(where, "key 'policy_goal': 1 drops the goal's proprioception, which goal_proprio 0 already drops (use 2)");
    if (c.lmp.plan_span > 0 && k.policy_frames == 0)
      Fail(where, "key 'plan_span': the policy trains on every step of the window (policy_frames 0); set policy_frames >= 1");
    if (c.lmp.plan_bf16 > 0 && !c.lmp.encoder_mlp)
      Fail(where, "key 'plan_bf16': bfloat16 plan nets need the MLP encoder (encoder_mlp 1); set plan_bf16 0 for the GRU encoder");
    if (c.lmp.recog_frames > k.kappa_low)
      Fail(where, "key 'recog_frames': " + std::to_string(c.lmp.recog_frames) + " is more than kappa_low " +
                      std::to_string(k.kappa_low));
  }
}

AnyConfig ParseConfig(Method m, const std::string& text, const std::string& where) {
  AnyConfig c = DefaultConfig(m);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    for (char& ch : what)
      if (ch == '\n') ch = ' ';
    Fail(where, "not valid JSON: " + what);
  }
  if (!j.is_object()) Fail(where, "expected a JSON object of config keys");
  std::vector<Field> fields = Fields(c);
  for (auto it = j.begin(); it != j.end(); ++it) {
    const Field* f = nullptr;
    for (const Field& x : fields)
      if (x.key == it.key()) f = &x;
    if (!f) Fail(where, "key '" + it.key() + "': unknown key for method " + MethodName(m));
    const auto& v = it.value();
    if (f->i) {
      if (!v.is_number_integer()) Fail(where, "key '" + f->key + "': expected an integer");
      const int64_t x = v.get<int64_t>();
      if (x < f->lo || x > f->hi)
        Fail(where, "key '" + f->key + "': " + std::to_string(x) + " is out of range [" + Num(f->lo) + ", " +
                        Num(f->hi) + "]");
      *f->i = static_cast<int>(x);
    } else {
      if (!v.is_number()) Fail(where, "key '" + f->key + "': expected a number");
      *f->d = v.get<double>();
    }
  }
  ValidateConfig(c, where);
  return c;
}

AnyConfig ReadConfigFile(Method m, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot read config file");
  std::stringstream s;
  s << in.rdbuf();
  return ParseConfig(m, s.str(), path);
}

std::string ConfigJson(const AnyConfig& config) {
  AnyConfig c = config;
  nlohmann::ordered_json j;
  for (const Field& f : Fields(c)) {
    if (f.i)
      j[f.key] = *f.i;
    else
      j[f.key] = *f.d;
  }
  return j.dump(2);
}

}  // namespace pg::learning
