#include "learning/nets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "robot/spaces.h"

namespace pg::learning {

namespace F = torch::nn::functional;

int NetSpec::feat_dim() const {
  const CommonConfig& c = config.common();
  return obs == ObsKind::kState ? FeatureDim(c) : c.image_embed + ProprioDim(c);
}
int NetSpec::goal_dim() const {
  if (!UsesPlay(method())) return 0;
  const CommonConfig& c = config.common();
  if (obs != ObsKind::kState) return c.image_embed;
  return c.goal_proprio ? FeatureDim(c) : FeatureDim(c) - ProprioDim(c);
}
int NetSpec::policy_goal_dim() const {
  if (method() != Method::kLmp || config.lmp.policy_goal == 2) return goal_dim();
  if (config.lmp.policy_goal == 0) return 0;
  return obs == ObsKind::kState ? goal_dim() - ProprioDim(config.common()) : goal_dim();
}
int NetSpec::policy_in() const {
  int n = feat_dim() + VelDim(config.common()) + policy_goal_dim();
  if (config.common().goal_delta && obs == ObsKind::kState) n += goal_dim();
  if (method() == Method::kLmp) n += config.lmp.z_dim;
  if (method() == Method::kMtbc) n += kNumTasks;
  if (config.common().noise_cond) n += 1;
  return n;
}

namespace {
int ConvOut(int n, int k, int s) { return (n - k) / s + 1; }
// y = x W^T + b with x, W and b rounded to bfloat16: the product (oneDNN sums in float32) is
// rounded to bfloat16, then the bias is added and the sum rounded again (the arithmetic of
// F::linear on a [B, T, in] input). The rounding is differentiable: the gradients reach the
// float32 weights as float32.
// `wb`, `bb`: W and b in bfloat16 (rounded per product in training, once per policy factory in
// inference: NetImpl::MakeBf16Weights), so both run this one arithmetic.
torch::Tensor LinearBf16(const torch::Tensor& x, const torch::Tensor& wb, const torch::Tensor& bb) {
  return torch::matmul(x.to(torch::kBFloat16), wb.t()) + bb;
}
torch::Tensor Bf16(const torch::Tensor& t) { return t.to(torch::kBFloat16); }
}  // namespace

NetImpl::NetImpl(const NetSpec& spec) : spec_(spec) {
  const CommonConfig& c = spec.config.common();
  if (spec.obs == ObsKind::kRgb) {
    const int h = ConvOut(ConvOut(ConvOut(spec.img_h, 8, 4), 4, 2), 3, 1);
    const int w = ConvOut(ConvOut(ConvOut(spec.img_w, 8, 4), 4, 2), 3, 1);
    if (h < 1 || w < 1)
      Fail("obs/rgb", "images of " + std::to_string(spec.img_h) + "x" + std::to_string(spec.img_w) +
                          " are too small for the conv encoder (need at least 36x36)");
    conv1 = register_module("conv1", torch::nn::Conv2d(torch::nn::Conv2dOptions(3, 32, 8).stride(4)));
    conv2 = register_module("conv2", torch::nn::Conv2d(torch::nn::Conv2dOptions(32, 64, 4).stride(2)));
    conv3 = register_module("conv3", torch::nn::Conv2d(torch::nn::Conv2dOptions(64, 64, 3).stride(1)));
    vis_fc1 = register_module("vis_fc1", torch::nn::Linear(128, 256));
    vis_fc2 = register_module("vis_fc2", torch::nn::Linear(256, c.image_embed));
  }
  const int fd = spec.feat_dim();
  if (spec.method() == Method::kLmp) {
    const auto& l = spec.config.lmp;
    if (l.encoder_mlp) {
      recog_mlp = register_module("recog_mlp", torch::nn::ModuleList());
      recog_mlp->push_back(torch::nn::Linear(fd * l.recog_frames, l.encoder_hidden));
      recog_mlp->push_back(torch::nn::Linear(l.encoder_hidden, l.encoder_hidden));
      recog_out = register_module("recog_out", torch::nn::Linear(l.encoder_hidden, 2 * l.z_dim));
    } else {
      recog_rnn = register_module(
          "recog_rnn",
          torch::nn::GRU(torch::nn::GRUOptions(fd, l.encoder_hidden).batch_first(true).bidirectional(true)));
      recog_out = register_module("recog_out", torch::nn::Linear(2 * l.encoder_hidden, 2 * l.z_dim));
    }
    prior = register_module("prior", torch::nn::ModuleList());
    int in = fd + spec.goal_dim();
    for (int i = 0; i < l.prior_layers; ++i) {
      prior->push_back(torch::nn::Linear(in, l.prior_hidden));
      in = l.prior_hidden;
    }
    prior->push_back(torch::nn::Linear(in, 2 * l.z_dim));
  }
  if (c.policy_mlp) {
    policy_mlp = register_module("policy_mlp", torch::nn::ModuleList());
    int in = spec.policy_in() + 2 * c.fourier;
    for (int i = 0; i < c.policy_layers; ++i) {
      policy_mlp->push_back(torch::nn::Linear(in, c.policy_hidden));
      in = c.policy_hidden;
    }
  } else {
    policy_rnn = register_module(
        "policy_rnn",
        torch::nn::GRU(torch::nn::GRUOptions(spec.policy_in(), c.policy_hidden).num_layers(c.policy_layers).batch_first(true)));
  }
  policy_out = register_module("policy_out", torch::nn::Linear(c.policy_hidden, c.chunk * kActionDim * 3 * c.mixtures));
  const int F = FeatureDim(c);
  if (static_cast<int>(spec.norm.mean.size()) != F || static_cast<int>(spec.norm.std.size()) != F)
    Fail("model", "normaliser has " + std::to_string(spec.norm.mean.size()) + " values, the features " + std::to_string(F));
  if (spec.range.lo.size() != kActionDim || spec.range.hi.size() != kActionDim)
    Fail("model", "action range needs " + std::to_string(kActionDim) + " values per end");
  norm_mean = register_buffer("norm_mean", torch::from_blob(const_cast<float*>(spec.norm.mean.data()), {F}).clone());
  norm_std = register_buffer("norm_std", torch::from_blob(const_cast<float*>(spec.norm.std.data()), {F}).clone());
  if (c.fourier > 0) fourier_proj = register_buffer("fourier_proj", torch::zeros({spec.policy_in(), c.fourier}));
}

void NetImpl::Init(Rng& rng) {
  torch::NoGradGuard ng;
  double last_bound = 0.1;
  for (auto& kv : named_parameters(true)) {
    const std::string& name = kv.key();
    torch::Tensor p = kv.value();
    double bound;
    const bool rnn = name.find("_rnn.") != std::string::npos;
    if (rnn) {
      bound = 1.0 / std::sqrt(static_cast<double>(p.size(0) / 3));
    } else if (p.dim() >= 2) {
      bound = 1.0 / std::sqrt(static_cast<double>(p.numel() / p.size(0)));
      last_bound = bound;
    } else {
      bound = last_bound;  // a bias follows its weight
    }
    std::vector<float> v(static_cast<size_t>(p.numel()));
    for (auto& x : v) x = static_cast<float>(rng.Uniform(-bound, bound));
    p.copy_(torch::from_blob(v.data(), p.sizes()));
  }
  // After every parameter, so that without it the weights are those of before.
  if (fourier_proj.defined()) {
    const double sc = spec_.config.common().fourier_scale;
    std::vector<float> v(static_cast<size_t>(fourier_proj.numel()));
    for (auto& x : v) x = static_cast<float>(sc * rng.Normal());
    fourier_proj.copy_(torch::from_blob(v.data(), fourier_proj.sizes()));
  }
}

torch::Tensor NetImpl::Features(const torch::Tensor& states, const torch::Tensor& images) {
  const torch::Tensor z = (states - norm_mean) / norm_std;
  if (spec_.obs == ObsKind::kState) return z;
  const int64_t B = images.size(0), T = images.size(1);
  torch::Tensor x = images.reshape({B * T, images.size(2), images.size(3), 3}).permute({0, 3, 1, 2}).to(torch::kFloat32) / 255.0;
  x = torch::relu(conv1(x));
  x = torch::relu(conv2(x));
  x = conv3(x);  // [N, 64, h, w]
  // Spatial softmax: each channel's expected (x, y) image position.
  const int64_t N = x.size(0), C = x.size(1), h = x.size(2), w = x.size(3);
  const torch::Tensor att = torch::softmax(x.reshape({N, C, h * w}), -1).reshape({N, C, h, w});
  const torch::Tensor ys = torch::linspace(-1.0, 1.0, h).view({1, 1, h, 1});
  const torch::Tensor xs = torch::linspace(-1.0, 1.0, w).view({1, 1, 1, w});
  const torch::Tensor kp = torch::cat({(att * xs).sum({2, 3}), (att * ys).sum({2, 3})}, 1);  // [N, 128]
  torch::Tensor e = vis_fc2(torch::relu(vis_fc1(kp))).reshape({B, T, -1});
  return torch::cat({e, z.slice(-1, 0, ProprioDim(spec_.config.common()))}, -1);
}

torch::Tensor NetImpl::Goal(const torch::Tensor& feat_last) {
  const CommonConfig& c = spec_.config.common();
  if (spec_.obs == ObsKind::kState) return c.goal_proprio ? feat_last : feat_last.slice(-1, ProprioDim(c));
  return feat_last.slice(-1, 0, c.image_embed);
}

namespace {
// Layer i of one of the plan nets (i = 0 its input layer, the last its output layer), in bfloat16
// as plan_bf16 says: 1 = every layer after the input layer, 2 = every layer, 0 = none.
torch::Tensor PlanLinear(torch::nn::LinearImpl& l, const torch::Tensor& x, size_t i, int plan_bf16) {
  const bool round = plan_bf16 > 0 && i + 1 >= static_cast<size_t>(3 - plan_bf16);
  return round ? LinearBf16(x, Bf16(l.weight), Bf16(l.bias)) : l.forward(x);
}
}  // namespace

void NetImpl::Recognize(const torch::Tensor& feats, torch::Tensor* mu, torch::Tensor* logvar) {
  const int H = spec_.config.lmp.encoder_hidden;
  if (recog_mlp) {
    const int pb = spec_.config.lmp.plan_bf16;
    torch::Tensor x = feats.reshape({feats.size(0), -1});
    for (size_t i = 0; i < recog_mlp->size(); ++i)
      x = torch::relu(PlanLinear(*recog_mlp[i]->as<torch::nn::Linear>(), x, i, pb));
    const auto ml = PlanLinear(*recog_out, x, recog_mlp->size(), pb).to(torch::kFloat32).chunk(2, -1);
    *mu = ml[0];
    *logvar = ml[1];
    return;
  }
  const torch::Tensor out = std::get<0>(recog_rnn->forward(feats));  // [B, T, 2H]
  const int64_t T = out.size(1);
  // Forward direction's last output and backward direction's first: each has read the whole window.
  const torch::Tensor h = torch::cat({out.select(1, T - 1).slice(-1, 0, H), out.select(1, 0).slice(-1, H, 2 * H)}, -1);
  const auto ml = recog_out(h).chunk(2, -1);
  *mu = ml[0];
  *logvar = ml[1];
}

void NetImpl::Propose(const torch::Tensor& feat0, const torch::Tensor& goal, torch::Tensor* mu, torch::Tensor* logvar) {
  torch::Tensor x = torch::cat({feat0, goal}, -1);
  const size_t n = prior->size();
  const int pb = spec_.config.lmp.plan_bf16;
  for (size_t i = 0; i < n; ++i) {
    x = PlanLinear(*prior[i]->as<torch::nn::Linear>(), x, i, pb);
    if (i + 1 < n) x = torch::relu(x);
  }
  const auto ml = x.to(torch::kFloat32).chunk(2, -1);
  *mu = ml[0];
  *logvar = ml[1];
}

torch::Tensor NetImpl::PolicyInput(const torch::Tensor& feats, const torch::Tensor& goal, const torch::Tensor& z,
                                   const torch::Tensor& task) {
  const int64_t B = feats.size(0), T = feats.size(1);
  std::vector<torch::Tensor> parts{feats};
  torch::Tensor g = goal;
  if (g.defined() && spec_.method() == Method::kLmp && spec_.config.lmp.policy_goal < 2) {
    // The proposal read the whole goal; the policy reads the scene's part of it, or nothing.
    // (An rgb goal is the image embedding alone: nothing proprioceptive to drop.)
    if (spec_.config.lmp.policy_goal == 0) g = torch::Tensor();
    else if (spec_.obs == ObsKind::kState) g = g.slice(-1, ProprioDim(spec_.config.common()));
  }
  if (g.defined()) {
    parts.push_back(g.unsqueeze(1).expand({B, T, g.size(-1)}));
    const CommonConfig& c = spec_.config.common();
    if (c.goal_delta && spec_.obs == ObsKind::kState) {
      const torch::Tensor now = c.goal_proprio ? feats : feats.slice(-1, ProprioDim(c));
      parts.push_back(goal.unsqueeze(1) - now);
    }
  }
  if (z.defined()) parts.push_back(z.unsqueeze(1).expand({B, T, z.size(-1)}));
  if (task.defined()) {
    const torch::Tensor oh = F::one_hot(task, kNumTasks).to(torch::kFloat32);
    parts.push_back(oh.unsqueeze(1).expand({B, T, kNumTasks}));
  }
  return torch::cat(parts, -1);
}

std::shared_ptr<const NetImpl::Bf16Weights> NetImpl::MakeBf16Weights() {
  const int bf16 = spec_.config.common().bf16;
  if (!policy_mlp || bf16 <= 0) return nullptr;
  if (torch::GradMode::is_enabled()) Fail("policy", "MakeBf16Weights: call it under no-grad or inference mode");
  auto f = std::make_shared<Bf16Weights>();
  for (size_t i = 0; i < policy_mlp->size(); ++i) {
    auto* l = policy_mlp[i]->as<torch::nn::Linear>();
    const bool round = i > 0;  // the input layer stays float32
    f->w.push_back(round ? Bf16(l->weight) : torch::Tensor());
    f->b.push_back(round ? Bf16(l->bias) : torch::Tensor());
  }
  f->w.push_back(bf16 > 1 ? Bf16(policy_out->weight) : torch::Tensor());
  f->b.push_back(bf16 > 1 ? Bf16(policy_out->bias) : torch::Tensor());
  return f;
}

Modl NetImpl::Policy(const torch::Tensor& input, const torch::Tensor& h, torch::Tensor* h_out, const Bf16Weights* frozen) {
  if (frozen && torch::GradMode::is_enabled()) Fail("policy", "frozen bfloat16 weights are for inference only");
  torch::Tensor hidden;
  if (policy_mlp) {
    hidden = input;
    if (fourier_proj.defined()) {
      const torch::Tensor p = torch::matmul(input, fourier_proj);
      hidden = torch::cat({input, torch::sin(p), torch::cos(p)}, -1);
    }
    const int bf16 = spec_.config.common().bf16;
    // Layer i (the output layer is i = the MLP's size) in bfloat16: with the frozen copies, or
    // rounding the live weights for this product.
    auto linear_bf16 = [&](size_t i, const torch::nn::LinearImpl& l) {
      return frozen ? LinearBf16(hidden, frozen->w[i], frozen->b[i]) : LinearBf16(hidden, Bf16(l.weight), Bf16(l.bias));
    };
    for (size_t i = 0; i < policy_mlp->size(); ++i) {
      auto* l = policy_mlp[i]->as<torch::nn::Linear>();
      // bf16: the hidden-to-hidden products in bfloat16 (config.h); the input layer in float32.
      hidden = torch::relu(bf16 > 0 && i > 0 ? linear_bf16(i, *l) : l->forward(hidden));
    }
    if (h_out) *h_out = torch::Tensor();
    if (bf16 > 1) return SplitModl(linear_bf16(policy_mlp->size(), *policy_out).to(torch::kFloat32));
    if (bf16 > 0) hidden = hidden.to(torch::kFloat32);
  } else {
    auto r = h.defined() ? policy_rnn->forward(input, h) : policy_rnn->forward(input);
    if (h_out) *h_out = std::get<1>(r);
    hidden = std::get<0>(r);
  }
  return SplitModl(policy_out(hidden));
}

Modl NetImpl::SplitModl(torch::Tensor o) const {
  const int K = spec_.config.common().mixtures;
  std::vector<int64_t> shape(o.sizes().begin(), o.sizes().end() - 1);
  shape.push_back(spec_.config.common().chunk * kActionDim);  // step-major: step i's dims at 8i..8i+7
  shape.push_back(3 * K);
  o = o.view(shape);
  const auto p = o.chunk(3, -1);
  // A joint mixture has one set of weights (dimension 0's) for every dimension: each dimension's
  // marginal is then the mixture with those weights (ModlBinProbs, ModlLogProb stay marginals).
  if (spec_.config.common().joint_mixture) return Modl{p[0].narrow(-2, 0, 1).expand_as(p[0]), p[1], p[2]};
  return Modl{p[0], p[1], p[2]};
}

Losses NetImpl::Loss(const Batch& b, const torch::Tensor& eps) {
  const CommonConfig& c = spec_.config.common();
  torch::Tensor steps = Features(b.states, b.images);
  if (b.vel.defined()) steps = torch::cat({steps, b.vel}, -1);
  if (b.noise.defined()) steps = steps + b.noise;
  if (c.noise_cond) {
    // The level the step's noise was drawn at (0 for clean inputs: the validation loss).
    const torch::Tensor lv = b.noise_level.defined() ? b.noise_level : torch::zeros({steps.size(0), steps.size(1), 1});
    steps = torch::cat({steps, lv}, -1);
  }
  torch::Tensor goal, z, task;
  Losses L;
  L.kl = torch::zeros({});
  if (UsesPlay(spec_.method())) goal = Goal(Features(b.goal, b.goal_images).select(1, 0));
  if (spec_.method() == Method::kLmp) {
    torch::Tensor mq, lq, mp, lp;
    Recognize(Features(b.recog, b.recog_images), &mq, &lq);
    torch::Tensor start = Features(b.start, b.start_images);
    if (b.start_noise.defined()) start = start + b.start_noise.slice(-1, 0, start.size(-1));
    Propose(start.select(1, 0), goal, &mp, &lp);
    z = mq + torch::exp(0.5 * lq) * eps;
    const int64_t np = std::llround(spec_.config.lmp.prior_share * static_cast<double>(z.size(0)));
    if (np > 0) {
      // The first np samples act on the proposal's plan (the same noise draw, its mean and scale).
      const torch::Tensor zp = mp.slice(0, 0, np) + torch::exp(0.5 * lp.slice(0, 0, np)) * eps.slice(0, 0, np);
      z = torch::cat({zp, z.slice(0, np)}, 0);
    }
    L.kl = GaussianKl(mq, lq, mp, lp).mean();
  }
  if (spec_.method() == Method::kMtbc) task = b.task;
  const Modl m = Policy(PolicyInput(steps, goal, z, task), torch::Tensor(), nullptr);
  // Summed over the action dimensions, averaged over a chunk's steps (chunk = 1: one step).
  L.nll = c.joint_mixture ? -ModlJointLogProb(m, b.actions, c.bins, c.log_scale_min).mean() / c.chunk
                          : -ModlLogProb(m, b.actions, c.bins, c.log_scale_min).sum(-1).mean() / c.chunk;
  L.total = spec_.method() == Method::kLmp ? L.nll + spec_.config.lmp.beta * L.kl : L.nll;
  return L;
}

std::vector<std::pair<std::string, torch::Tensor>> NetImpl::NamedTensors() {
  std::vector<std::pair<std::string, torch::Tensor>> v;
  for (auto& kv : named_parameters(true)) v.emplace_back(kv.key(), kv.value());
  for (auto& kv : named_buffers(true)) v.emplace_back(kv.key(), kv.value());
  return v;
}

namespace {
// Per action dimension: the half-range of a relative dimension, or 0 when it is absolute.
std::array<double, kActionDim> RelativeRange(const CommonConfig& c) {
  return {c.relative_pos, c.relative_pos, c.relative_pos, c.relative_rot, c.relative_rot, c.relative_rot, 0.0, 0.0};
}
}  // namespace

torch::Tensor NormalizeActions(const torch::Tensor& a, const torch::Tensor& states, const CommonConfig& c,
                               const ActionRange& b) {
  const auto r = RelativeRange(c);
  std::vector<torch::Tensor> cols;
  for (int k = 0; k < kActionDim; ++k) {
    const torch::Tensor ak = a.select(-1, k);
    if (r[k] > 0) {
      torch::Tensor d = ak - states.select(-1, k);
      if (k >= 3) d = d - 2.0 * M_PI * torch::floor((d + M_PI) / (2.0 * M_PI));  // wrap to [-pi, pi)
      cols.push_back(d / r[k]);
    } else {
      cols.push_back(2.0 * (ak - b.lo[k]) / (b.hi[k] - b.lo[k]) - 1.0);
    }
  }
  return torch::stack(cols, -1).clamp(-1.0, 1.0);
}

void DenormalizeAction(const double* x, const float* state, const CommonConfig& c, const ActionRange& ar, double* a) {
  const auto& b = robot::Bounds();
  const auto r = RelativeRange(c);
  for (int k = 0; k < kActionDim; ++k) {
    if (r[k] > 0) {
      a[k] = static_cast<double>(state[k]) + x[k] * r[k];
      if (k == 5) a[k] = WrapAngle(a[k]);
    } else {
      a[k] = ar.lo[k] + (x[k] + 1.0) * 0.5 * (ar.hi[k] - ar.lo[k]);
    }
    a[k] = std::clamp(a[k], b.lo[k], b.hi[k]);
  }
}

namespace {
// Learner features of the listed steps of windows: [B, n_i, F] (every window the same count).
torch::Tensor Gather(const std::vector<EpisodeData>& eps, const std::vector<Window>& ws,
                     const std::vector<std::vector<int>>& offsets, const CommonConfig& c, torch::Tensor* images,
                     const std::vector<StateOverrides>* overrides) {
  const int64_t B = static_cast<int64_t>(ws.size()), T = static_cast<int64_t>(offsets.front().size());
  const int F = FeatureDim(c);
  torch::Tensor out = torch::empty({B, T, F});
  float* o = out.data_ptr<float>();
  const EpisodeData& e0 = eps[ws[0].episode];
  const bool rgb = !e0.rgb.empty();
  const size_t img = static_cast<size_t>(e0.h) * e0.w * 3;
  if (rgb) *images = torch::empty({B, T, e0.h, e0.w, 3}, torch::kUInt8);
  for (int64_t i = 0; i < B; ++i) {
    const EpisodeData& e = eps[ws[i].episode];
    for (int64_t j = 0; j < T; ++j) {
      const int64_t t = ws[i].start + offsets[i][j];
      if (overrides && !(*overrides)[i].empty()) {
        float s[kStateDim];
        std::memcpy(s, &e.state[t * kStateDim], sizeof s);
        for (const auto& [k, v] : (*overrides)[i]) s[k] = v;
        Featurize(s, c, o + (i * T + j) * F);
      } else {
        Featurize(&e.state[t * kStateDim], c, o + (i * T + j) * F);
      }
      if (rgb) std::memcpy(images->data_ptr<uint8_t>() + (i * T + j) * img, &e.rgb[t * img], img);
    }
  }
  return out;
}
}  // namespace

torch::Tensor InputNoise(const NetSpec& spec, int64_t B, int64_t P, Rng& rng) {
  const CommonConfig& c = spec.config.common();
  if (c.state_noise <= 0 || spec.obs != ObsKind::kState) return torch::Tensor();
  const int F = FeatureDim(c) + VelDim(c);
  // Buttons and lamps (six features after door and drawer) get none; rot_features 2 appends six
  // continuous relative features after them, rot_features 3 three.
  const int discrete_begin = (c.rot_features ? 28 : kStateDim) - 6, discrete_end = discrete_begin + 6;
  // The scene's features (everything after the arm's: the block, door, drawer, the relative
  // features; motion features stay the arm's) get object_noise times as much.
  const int arm = ProprioDim(c), feat = FeatureDim(c);
  // The block's position: the three features right after the arm's (every rot_features layout).
  const double block_pos = c.block_pos_noise >= 0 ? c.block_pos_noise : c.object_noise;
  std::vector<float> v(static_cast<size_t>(B * P * F), 0.0f);
  for (int64_t i = 0; i < B * P; ++i) {
    // noise_prob < 1: this sample stays clean with probability 1 - noise_prob (no draw at 1).
    if (c.noise_prob < 1.0 && rng.Uniform(0.0, 1.0) >= c.noise_prob) continue;
    for (int k = 0; k < F; ++k)
      if (k < discrete_begin || k >= discrete_end) {
        const double scale = k >= arm && k < arm + 3 ? block_pos : k >= arm && k < feat ? c.object_noise : 1.0;
        // rot_features 3: the relative features (block - gripper) are not drawn but follow from
        // the gripper's and the block's noise, in metres, so that the three stay consistent.
        if (c.rot_features == 3 && k >= kFeatRelative && k < kFeatRelative + 3) continue;
        v[i * F + k] = static_cast<float>(c.state_noise * scale * rng.Normal());
      }
  }
  if (c.rot_features == 3) {
    const auto& sd = spec.norm.std;
    for (int64_t i = 0; i < B * P; ++i)
      for (int a = 0; a < 3; ++a) {
        const double metres = double(v[i * F + kFeatBlockPos + a]) * sd[kFeatBlockPos + a] - double(v[i * F + a]) * sd[a];
        v[i * F + kFeatRelative + a] = static_cast<float>(metres / sd[kFeatRelative + a]);
      }
  }
  return torch::from_blob(v.data(), {B, P, F}).clone();
}

void ScaleNoiseAlongMotion(const NetSpec& spec, const std::vector<EpisodeData>& eps, const std::vector<Window>& w,
                           const std::vector<std::vector<int>>& po, torch::Tensor* noise) {
  const CommonConfig& c = spec.config.common();
  if (c.noise_along >= 1.0 || !noise || !noise->defined()) return;
  const int64_t B = noise->size(0), P = noise->size(1), F = noise->size(2);
  float* v = noise->data_ptr<float>();
  const auto& sd = spec.norm.std;
  constexpr double kMinStep = 0.0005;  // m per control step: slower counts as at rest (noise kept)
  for (int64_t i = 0; i < B; ++i) {
    const EpisodeData& e = eps[static_cast<size_t>(w[static_cast<size_t>(i)].episode)];
    for (int64_t j = 0; j < P; ++j) {
      const int64_t t = w[static_cast<size_t>(i)].start + po[static_cast<size_t>(i)][static_cast<size_t>(j)];
      const int64_t t0 = t + 1 < e.n ? t : t - 1;
      if (t0 < 0) continue;
      const float* a = e.state.data() + t0 * kStateDim;
      const float* b = a + kStateDim;
      double d[3], len2 = 0;
      for (int k = 0; k < 3; ++k) d[k] = double(b[k]) - double(a[k]), len2 += d[k] * d[k];
      if (len2 < kMinStep * kMinStep) continue;
      const double len = std::sqrt(len2);
      float* n = v + (i * P + j) * F;
      double m[3], along = 0;
      for (int k = 0; k < 3; ++k) m[k] = double(n[k]) * sd[k], along += m[k] * d[k] / len;
      for (int k = 0; k < 3; ++k) {
        const double scaled = m[k] - (1.0 - c.noise_along) * along * d[k] / len;
        n[k] = static_cast<float>(scaled / sd[k]);
        if (c.rot_features == 3)  // block - gripper, in metres, stays consistent with the two
          n[kFeatRelative + k] = static_cast<float>((double(n[kFeatBlockPos + k]) * sd[kFeatBlockPos + k] - scaled) /
                                                    sd[kFeatRelative + k]);
      }
    }
  }
}

std::vector<int> RecogOffsets(const NetSpec& spec, int kappa) {
  std::vector<int> ro;
  if (spec.method() != Method::kLmp) return ro;
  const int R = spec.config.lmp.recog_frames;
  if (R == 0) {
    for (int t = 0; t < kappa; ++t) ro.push_back(t);
  } else {
    for (int r = 0; r < R; ++r) ro.push_back(static_cast<int>(std::lround(static_cast<double>(r) * (kappa - 1) / (R - 1))));
  }
  return ro;
}

Batch MakeBatch(const std::vector<EpisodeData>& eps, const std::vector<Window>& ws,
                const std::vector<std::vector<int>>& po, const std::vector<int>& ro, bool with_task,
                const NetSpec& spec, const std::vector<StateOverrides>* overrides, const torch::Tensor* noise) {
  const CommonConfig& c = spec.config.common();
  const int64_t B = static_cast<int64_t>(ws.size()), P = static_cast<int64_t>(po.front().size());
  const int64_t K = c.chunk;
  const bool play = UsesPlay(spec.method());
  Batch b;
  b.states = Gather(eps, ws, po, c, &b.images, overrides);
  torch::Tensor raw = torch::empty({B, P, 1, kStateDim}), acts = torch::empty({B, P, K, kActionDim});
  std::vector<int64_t> tasks(B);
  for (int64_t i = 0; i < B; ++i) {
    const EpisodeData& e = eps[ws[i].episode];
    // A chunk's labels stop at the last step before the goal (play) or the episode's last step.
    const int64_t last = play ? ws[i].start + ws[i].length - 2 : e.n - 1;
    for (int64_t j = 0; j < P; ++j) {
      const int64_t t = ws[i].start + po[i][j];
      std::memcpy(raw.data_ptr<float>() + (i * P + j) * kStateDim, &e.state[t * kStateDim], sizeof(float) * kStateDim);
      for (int64_t k = 0; k < K; ++k) {
        const int64_t u = std::max(t, std::min(t + k, last));
        std::memcpy(acts.data_ptr<float>() + ((i * P + j) * K + k) * kActionDim, &e.actions[u * kActionDim],
                    sizeof(float) * kActionDim);
      }
    }
    tasks[i] = e.task;
  }
  if (c.relative_observed && noise && noise->defined()) {
    // The reference pose of a relative label is the one the policy reads: the recorded pose plus
    // the input noise in physical units (features 0-2 are the position in every layout; with
    // Euler features, 3-5 are the orientation).
    const int dims = c.rot_features ? 3 : 6;
    const auto& sd = spec.norm.std;
    const float* n = noise->data_ptr<float>();
    const int64_t F = noise->size(-1);
    float* r = raw.data_ptr<float>();
    for (int64_t i = 0; i < B * P; ++i)
      for (int k = 0; k < dims; ++k) r[i * kStateDim + k] += static_cast<float>(double(n[i * F + k]) * sd[k]);
  }
  b.actions = NormalizeActions(acts, raw, c, spec.range).reshape({B, P, K * kActionDim});
  if (c.vel_frames > 0) {
    b.vel = torch::empty({B, P, kVelDim});
    for (int64_t i = 0; i < B; ++i) {
      const EpisodeData& e = eps[ws[i].episode];
      for (int64_t j = 0; j < P; ++j) {
        const int64_t t = ws[i].start + po[i][j], u = std::max<int64_t>(0, t - c.vel_frames);
        VelFeatures(&e.state[t * kStateDim], &e.state[u * kStateDim], c.vel_frames,
                    b.vel.data_ptr<float>() + (i * P + j) * kVelDim);
      }
    }
  }
  if (UsesPlay(spec.method())) {
    std::vector<std::vector<int>> first(B, std::vector<int>{0}), last(B);
    for (int64_t i = 0; i < B; ++i) last[i] = {ws[i].length - 1};
    b.start = Gather(eps, ws, first, c, &b.start_images, overrides);
    b.goal = Gather(eps, ws, last, c, &b.goal_images, overrides);
  }
  if (!ro.empty()) b.recog = Gather(eps, ws, std::vector<std::vector<int>>(B, ro), c, &b.recog_images, overrides);
  if (with_task) b.task = torch::from_blob(tasks.data(), {B}, torch::kInt64).clone();
  return b;
}

}  // namespace pg::learning
