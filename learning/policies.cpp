#include "learning/policies.h"

#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <omp.h>
#include <vector>

#include "core/error.h"
#include "learning/model_io.h"
#include "learning/nets.h"

namespace pg::learning {

namespace {

// Features of one observation: [1, 1, F].
torch::Tensor ObsFeatures(Net& net, const rollout::Observation& o) {
  const NetSpec& spec = net->spec();
  const auto s = rollout::StateVector(o);
  float raw[kStateDim];
  for (int k = 0; k < kStateDim; ++k) raw[k] = static_cast<float>(s[k]);
  const int F = FeatureDim(spec.config.common());
  torch::Tensor st = torch::empty({1, 1, F});
  Featurize(raw, spec.config.common(), st.data_ptr<float>());
  torch::Tensor img;
  if (spec.obs == ObsKind::kRgb) {
    if (o.rgb_height != spec.img_h || o.rgb_width != spec.img_w ||
        o.rgb.size() != static_cast<size_t>(spec.img_h) * spec.img_w * 3)
      Fail("policy " + std::string(MethodName(spec.method())),
           "needs a " + std::to_string(spec.img_h) + "x" + std::to_string(spec.img_w) + " camera image in the observation");
    img = torch::from_blob(const_cast<uint8_t*>(o.rgb.data()), {1, 1, spec.img_h, spec.img_w, 3}, torch::kUInt8).clone();
  }
  return net->Features(st, img);
}

// A policy acts on one input at a time, on whichever thread runs its rollout. Torch's matrix
// products go to OpenBLAS's OpenMP build, which splits a product over omp_get_max_threads() of the
// calling thread: 1 on the thread that set it (torch::set_num_threads), the machine's core count on
// every other (a rollout worker). From 1024 units on (OpenBLAS threads a product above
// 65536 x 4 multiply-adds) each worker's batch-1 step then waited on an OpenMP team of its own;
// beside two trainings on two cores a 1024-unit GCBC's evaluation ran 11 times slower (155 s
// against 13.6 s for 20 rollouts). A policy's step therefore runs on one OpenMP thread, and the
// calling thread's setting is restored after it (pg-train validates on its training thread).
// Restored whatever happened inside: torch's first parallel operation on a thread (making the
// bfloat16 weights is one) sets that thread's OpenMP count to torch's own.
thread_local int step_omp_threads = 0;  // PolicyStepOmpThreads()

class OneOmpThread {
 public:
  OneOmpThread() : prev_(omp_get_max_threads()) {
    if (prev_ != 1) omp_set_num_threads(1);
    step_omp_threads = omp_get_max_threads();
  }
  ~OneOmpThread() {
    if (omp_get_max_threads() != prev_) omp_set_num_threads(prev_);
  }
  OneOmpThread(const OneOmpThread&) = delete;
  OneOmpThread& operator=(const OneOmpThread&) = delete;

 private:
  int prev_;
};

class NetPolicy : public rollout::Policy {
 public:
  using Frozen = std::map<int, std::shared_ptr<const NetImpl::Bf16Weights>>;
  NetPolicy(std::map<int, Net> nets, Frozen frozen, PolicyOptions opt)
      : nets_(std::move(nets)), frozen_(std::move(frozen)), opt_(opt) {}

  void Reset(const rollout::Goal& goal, uint64_t seed) override {
    OneOmpThread one;
    torch::InferenceMode im;
    rng_ = Rng(seed);
    goal_ = rollout::Goal();
    task_ = torch::Tensor();
    goal_emb_ = torch::Tensor();
    h_ = torch::Tensor();
    t_ = 0;
    history_.clear();
    queue_.clear();
    next_ = 0;
    const Method m = nets_.begin()->second->spec().method();
    if (m == Method::kBc) {
      auto it = nets_.find(goal.task);
      if (it == nets_.end()) Fail("policy bc", "no model for task " + std::to_string(goal.task));
      net_ = it->second;
      frozen_net_ = frozen_.at(goal.task).get();
    } else {
      net_ = nets_.begin()->second;
      frozen_net_ = frozen_.begin()->second.get();
    }
    if (m == Method::kMtbc) {
      if (goal.task < 0 || goal.task >= kNumTasks) Fail("policy mtbc", "the goal needs a task id (0..17)");
      task_ = torch::tensor({static_cast<int64_t>(goal.task)}, torch::kInt64);
    }
    if (UsesPlay(m)) {
      if (!goal.has_obs) Fail(std::string("policy ") + MethodName(m), "the goal needs an observation");
      goal_emb_ = net_->Goal(ObsFeatures(net_, goal.obs).select(1, 0));
    }
    replan_ = opt_.replan_every > 0 ? opt_.replan_every : net_->spec().config.common().replan_every;
    plan_fixed_ = false;
    if (opt_.plan_from_demo && m == Method::kLmp) {
      // The plan recognition reads the demo as it reads a training window: recog_frames evenly
      // spaced states, the first and the goal included.
      const NetSpec& spec = net_->spec();
      if (spec.obs != ObsKind::kState) Fail("policy lmp", "plan_from_demo needs a state model");
      const int n = static_cast<int>(goal.demo_states.size());
      if (n < 2) Fail("policy lmp", "plan_from_demo needs the goal's demo states (at least 2)");
      const std::vector<int> ro = RecogOffsets(spec, n);
      const int F = FeatureDim(spec.config.common());
      torch::Tensor st = torch::empty({1, static_cast<int64_t>(ro.size()), F});
      for (size_t r = 0; r < ro.size(); ++r) {
        float raw[kStateDim];
        for (int k = 0; k < kStateDim; ++k) raw[k] = static_cast<float>(goal.demo_states[static_cast<size_t>(ro[r])][k]);
        Featurize(raw, spec.config.common(), st.data_ptr<float>() + r * F);
      }
      torch::Tensor mu, lv;
      net_->Recognize(net_->Features(st, torch::Tensor()), &mu, &lv);
      z_ = DrawPlan(mu, lv);
      plan_fixed_ = true;
    }
    if (opt_.chunk_exec > net_->spec().config.common().chunk)
      Fail("policy " + std::string(MethodName(m)), "chunk_exec " + std::to_string(opt_.chunk_exec) +
                                                       " is more than the model's chunk of " +
                                                       std::to_string(net_->spec().config.common().chunk) + " actions");
  }

  robot::Action Act(const rollout::Observation& obs) override {
    OneOmpThread one;
    torch::InferenceMode im;
    const NetSpec& spec = net_->spec();
    const CommonConfig& c = spec.config.common();
    const torch::Tensor f = ObsFeatures(net_, obs);
    const auto sv = rollout::StateVector(obs);
    torch::Tensor fv = f;  // the policy's step input: the features, then the motion features
    const int H = c.vel_frames;
    if (H > 0) {
      // The motion over the last H observations (the first observation stands in for the steps
      // before it, as an episode's first state does in training).
      std::array<float, kStateDim> now{};
      for (int k = 0; k < kStateDim; ++k) now[k] = static_cast<float>(sv[k]);
      history_.push_back(now);
      const std::array<float, kStateDim>& past = history_[history_.size() > static_cast<size_t>(H) ? history_.size() - 1 - H : 0];
      float v[kVelDim];
      VelFeatures(now.data(), past.data(), H, v);
      fv = torch::cat({f, torch::from_blob(v, {1, 1, kVelDim}).clone()}, -1);
      if (history_.size() > static_cast<size_t>(H) + 1) history_.erase(history_.begin());
    }
    if (c.noise_cond) {
      // noise_cond: the input noise level the policy is told its state has (1 = the training's
      // full noise, 0 = clean).
      const float lv = static_cast<float>(opt_.noise_level >= 0 ? opt_.noise_level : c.noise_level);
      fv = torch::cat({fv, torch::full({1, 1, 1}, lv)}, -1);
    }
    if (t_ % replan_ == 0) {
      h_ = torch::Tensor();
      queue_.clear();
      if (spec.method() == Method::kLmp && !plan_fixed_) {
        torch::Tensor mu, lv;
        net_->Propose(f.select(1, 0), goal_emb_, &mu, &lv);
        z_ = DrawPlan(mu, lv);
      }
    }
    const int64_t K = c.chunk, exec = opt_.chunk_exec > 0 ? opt_.chunk_exec : c.chunk_exec > 0 ? c.chunk_exec : c.chunk;
    if (next_ >= queue_.size()) {
      // A new chunk: K steps' mixtures from this observation; the first `exec` are drawn (in step
      // order, each step's 8 dimensions as one sample) and executed one per call.
      const torch::Tensor in = net_->PolicyInput(fv, goal_emb_, spec.method() == Method::kLmp ? z_ : torch::Tensor(), task_);
      torch::Tensor h;
      Modl m = net_->Policy(in, h_, &h, frozen_net_);
      h_ = h;
      const torch::Tensor lg = m.logits.reshape({K, kActionDim, -1}), mu = m.means.reshape({K, kActionDim, -1}),
                          ls = m.log_scales.reshape({K, kActionDim, -1});
      float st[kStateDim];
      for (int k = 0; k < kStateDim; ++k) st[k] = static_cast<float>(sv[k]);
      queue_.assign(static_cast<size_t>(exec), robot::Action{});
      next_ = 0;
      const double noise = opt_.sample_noise >= 0 ? opt_.sample_noise : c.sample_noise;
      // One draw of the chunk's first `exec` steps into `out` (a joint mixture: one component for
      // the whole chunk).
      auto draw = [&](double* out) {
        if (c.joint_mixture) {
          Modl all{m.logits.reshape({K * kActionDim, -1}).contiguous(), m.means.reshape({K * kActionDim, -1}).contiguous(),
                   m.log_scales.reshape({K * kActionDim, -1}).contiguous()};
          ModlSample(all, c.bins, c.log_scale_min, rng_, opt_.action_mode, out, noise, true);
          return;
        }
        for (int64_t i = 0; i < exec; ++i) {
          Modl one{lg[i].contiguous(), mu[i].contiguous(), ls[i].contiguous()};
          ModlSample(one, c.bins, c.log_scale_min, rng_, opt_.action_mode, out + i * kActionDim, noise);
        }
      };
      std::vector<double> x(static_cast<size_t>(K * kActionDim));
      draw(x.data());
      // action_samples > 1: the mean of that many draws, per value, rounded to a bin.
      const int n = opt_.action_mode ? 1 : std::max(1, opt_.action_samples);
      if (n > 1) {
        std::vector<double> y(x.size());
        for (int s = 1; s < n; ++s) {
          draw(y.data());
          for (size_t k = 0; k < x.size(); ++k) x[k] += y[k];
        }
        for (double& v : x) v = QuantizeToBin(v / n, c.bins);
      }
      if (opt_.finger_mode >= 0 ? opt_.finger_mode : c.finger_mode) {
        // The finger target from the most probable component (after the sample, so that the RNG
        // stream and every other dimension are those of a fully sampled action).
        for (int64_t i = 0; i < exec; ++i) {
          Modl f{lg[i].slice(0, kActionDim - 1).contiguous(), mu[i].slice(0, kActionDim - 1).contiguous(),
                 ls[i].slice(0, kActionDim - 1).contiguous()};
          ModlSample(f, c.bins, c.log_scale_min, rng_, true, x.data() + i * kActionDim + kActionDim - 1, 0.0);
        }
      }
      for (int64_t i = 0; i < exec; ++i)
        DenormalizeAction(x.data() + i * kActionDim, st, c, spec.range, queue_[static_cast<size_t>(i)].data());
    }
    robot::Action a = queue_[next_++];
    const double smooth = opt_.action_smooth >= 0 ? opt_.action_smooth : c.action_smooth;
    if (smooth > 0) {
      if (t_ > 0)
        for (int k : {0, 1, 2, kActionDim - 1}) a[k] = smooth * last_[k] + (1.0 - smooth) * a[k];
      last_ = a;
    }
    ++t_;
    // The pose target's offset from the observed pose times the gains (position, orientation
    // wrapped), kept inside robot::Bounds().
    // gain_near_m > 0: the labels were magnified near the block only; execute at 1 / that gain.
    double near_gain = 1.0;
    if (c.gain_near_m > 0) {
      float sf[kStateDim];
      for (int k = 0; k < kStateDim; ++k) sf[k] = static_cast<float>(sv[k]);
      near_gain = 1.0 / GainAt(c.label_gain, c.gain_near_m, BlockDistance(sf));
    }
    const double gain = opt_.target_gain >= 0 ? opt_.target_gain : c.gain_near_m > 0 ? near_gain : c.target_gain;
    const double gain_rot = c.gain_near_m > 0 ? near_gain : c.target_gain_rot;
    if (gain != 1.0 || gain_rot != 1.0) {
      const robot::ActionBounds& b = robot::Bounds();
      for (int k = 0; k < 6; ++k) {
        const double g = k < 3 ? gain : gain_rot;
        if (g == 1.0) continue;
        a[k] = k < 3 ? sv[k] + g * (a[k] - sv[k]) : sv[k] + g * WrapAngle(a[k] - sv[k]);
        if (k == 5) a[k] = WrapAngle(a[k]);
        a[k] = std::clamp(a[k], b.lo[k], b.hi[k]);
      }
    }
    const double max_target = opt_.max_target_m >= 0 ? opt_.max_target_m : c.max_target_m;
    if (max_target > 0) {
      const double d[3] = {a[0] - sv[0], a[1] - sv[1], a[2] - sv[2]};
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (n > max_target)
        for (int k = 0; k < 3; ++k) a[k] = sv[k] + d[k] * (max_target / n);
    }
    return a;
  }

  std::string name() const override { return MethodName(nets_.begin()->second->spec().method()); }

 private:
  std::map<int, Net> nets_;
  Frozen frozen_;  // per net: its bfloat16 weights (null without bfloat16 products), shared by the factory's policies
  const NetImpl::Bf16Weights* frozen_net_ = nullptr;
  // A plan from a diagonal Gaussian (mu, log-variance): its mean with plan_mean, else one sample.
  torch::Tensor DrawPlan(const torch::Tensor& mu, const torch::Tensor& lv) {
    if (opt_.plan_mean) return mu;
    const int64_t Z = mu.size(-1);
    std::vector<float> e(static_cast<size_t>(Z));
    for (auto& x : e) x = static_cast<float>(rng_.Normal());
    return mu + torch::exp(0.5 * lv) * torch::from_blob(e.data(), {1, Z}).clone();
  }

  PolicyOptions opt_;
  Net net_{nullptr};
  Rng rng_;
  rollout::Goal goal_;
  torch::Tensor task_, goal_emb_, h_, z_;
  bool plan_fixed_ = false;  // plan_from_demo: z_ was recognised from the demo and is kept
  std::vector<std::array<float, kStateDim>> history_;  // vel_frames: the last vel_frames + 1 observations
  robot::Action last_{};  // action_smooth: the previous executed target
  std::vector<robot::Action> queue_;  // the current chunk's drawn actions, executed from next_
  size_t next_ = 0;
  int64_t t_ = 0;
  int replan_ = 32;
};

class Factory : public rollout::PolicyFactory {
 public:
  // The bfloat16 weights are made here, once, from the weights of the moment (a training's
  // validation makes a new factory each time), and only read by the policies on the workers.
  Factory(std::map<int, Net> nets, PolicyOptions opt) : nets_(std::move(nets)), opt_(opt) {
    OneOmpThread one;  // leaves the caller's OpenMP setting as it found it
    torch::InferenceMode im;
    for (auto& [k, n] : nets_) frozen_[k] = n->MakeBf16Weights();
  }
  std::unique_ptr<rollout::Policy> Make() const override { return std::make_unique<NetPolicy>(nets_, frozen_, opt_); }

 private:
  std::map<int, Net> nets_;
  NetPolicy::Frozen frozen_;
  PolicyOptions opt_;
};

}  // namespace

int PolicyStepOmpThreads() { return step_omp_threads; }

std::unique_ptr<rollout::PolicyFactory> PoliciesFromNets(std::map<int, Net> nets, const PolicyOptions& opt) {
  if (nets.empty()) Fail("policy", "no networks");
  return std::make_unique<Factory>(std::move(nets), opt);
}

std::unique_ptr<rollout::PolicyFactory> LoadPolicies(const std::string& dir, const PolicyOptions& opt) {
  namespace fs = std::filesystem;
  if (opt.threads > 0) torch::set_num_threads(opt.threads);
  std::map<int, Net> nets;
  if (fs::exists(dir + "/model.json")) {
    int task = -1;
    Net n = LoadNet(dir, &task);
    nets.emplace(n->spec().method() == Method::kBc ? task : -1, n);
  } else {
    for (int t = 0; t < kNumTasks; ++t) {
      const std::string d = dir + "/" + TaskNames()[t];
      if (!fs::exists(d + "/model.json")) continue;
      int task = -1;
      Net n = LoadNet(d, &task);
      if (n->spec().method() != Method::kBc || task != t) Fail(d + "/model.json", "not the bc model of " + TaskNames()[t]);
      nets.emplace(t, n);
    }
    if (nets.empty()) Fail(dir, "no model.json here (nor bc task subdirectories): not a pg-train run directory");
  }
  return std::make_unique<Factory>(std::move(nets), opt);
}

}  // namespace pg::learning
