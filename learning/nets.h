// The networks (internal to learning/: includes torch). One module holds every part a method uses:
//   perception  Phi: state -> (state - mean) / std; rgb -> [conv embedding, standardised proprio]
//   features    the 22-d state as learner features (learning/data.h Featurize: rotation-matrix
//               columns for orientations by default), standardised
//   recognition (lmp)  MLP over evenly spaced frames of the window (or a bidirectional GRU)
//                      -> diagonal Gaussian over z
//   proposal    (lmp)  MLP on (Phi(s_c), goal) -> diagonal Gaussian over z
//   policy             MLP (or GRU) on [Phi(s_t), goal (lmp, gcbc), z (lmp), one-hot task (mtbc)]
//                      -> per action dimension a mixture of discretized logistics over the
//                      spec's action range
// Parameter names (a documented layout Python mirrors, benchmarks/pg_models.py):
//   conv1-3, vis_fc1, vis_fc2 (rgb), recog_mlp.<i> or recog_rnn, recog_out, prior.<i> (lmp),
//   policy_mlp.<i> or policy_rnn, policy_out; buffers norm_mean, norm_std (feature size), and
//   fourier_proj [policy input, fourier] when fourier > 0.
#pragma once

#include <torch/torch.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "learning/config.h"
#include "learning/data.h"
#include "learning/modl.h"
#include "learning/policies.h"

namespace pg::learning {

struct NetSpec {
  AnyConfig config;
  ObsKind obs = ObsKind::kState;
  int img_h = 0, img_w = 0;
  Normalizer norm;
  ActionRange range;  // the bins' range per action dimension
  Method method() const { return config.method; }
  int feat_dim() const;    // Phi(s) size
  int goal_dim() const;    // 0 for bc, mtbc
  int policy_goal_dim() const;  // the part of the goal the policy reads (lmp policy_goal)
  int policy_in() const;
};

// A training batch of B windows: the P steps the policy is trained on, each window's first step
// (the proposal's current state), last step (the goal) and the R frames plan recognition reads.
// States are learner features (Featurize), not yet standardised; images are uint8 HWC (rgb) or
// undefined.
struct Batch {
  torch::Tensor states, images;              // [B, P, F], [B, P, H, W, 3]
  torch::Tensor actions;                     // [B, P, 8] float in [-1, 1] (the spec's range mapped)
  torch::Tensor start, start_images;         // [B, 1, F]
  torch::Tensor goal, goal_images;           // [B, 1, F]
  torch::Tensor recog, recog_images;         // [B, R, F] (lmp) or undefined
  torch::Tensor task;                        // [B] int64 (mtbc) or undefined
  torch::Tensor vel;                         // [B, P, VelDim] motion features (vel_frames > 0), or undefined
  torch::Tensor noise;                       // [B, P, F + VelDim] added to the policy's step input, or undefined
  torch::Tensor noise_level;                 // [B, P, 1] (noise_cond): the level each sample's noise was scaled by
  torch::Tensor start_noise;                 // [B, 1, F + VelDim] (lmp prior_noise > 0) added to the proposal's state, or undefined
};

struct Losses {
  torch::Tensor total, nll, kl;  // scalars; kl = 0 without z
};

class NetImpl : public torch::nn::Module {
 public:
  explicit NetImpl(const NetSpec& spec);
  const NetSpec& spec() const { return spec_; }

  // Fills every parameter from `rng` (PyTorch's default ranges: U(+-1/sqrt(fan_in)), GRU
  // U(+-1/sqrt(hidden))), so weights depend on the seed alone.
  void Init(Rng& rng);

  torch::Tensor Features(const torch::Tensor& states, const torch::Tensor& images);  // [B, T, F]
  torch::Tensor Goal(const torch::Tensor& feat_last);                                // [B, G]
  void Recognize(const torch::Tensor& feats, torch::Tensor* mu, torch::Tensor* logvar);
  void Propose(const torch::Tensor& feat0, const torch::Tensor& goal, torch::Tensor* mu, torch::Tensor* logvar);
  // [B, T, P] from per-step features and per-window extras (each may be undefined).
  torch::Tensor PolicyInput(const torch::Tensor& feats, const torch::Tensor& goal, const torch::Tensor& z,
                            const torch::Tensor& task);
  // The bfloat16 copies of the policy's weights that `bf16` > 0 multiplies with (index i = the
  // MLP's layer i, empty where the layer stays float32; the last entry the output layer's), made
  // once for inference: a batch-1 step of the 3 x 1024 policy spent about half its time rounding
  // the same weights again. The same values as the per-product rounding, so the same actions.
  struct Bf16Weights {
    std::vector<torch::Tensor> w, b;
  };
  // Under no-grad or inference mode; null when the policy has no bfloat16 products. The copies
  // hold the weights of the moment: make new ones after the weights change.
  std::shared_ptr<const Bf16Weights> MakeBf16Weights();
  // GRU over the input from hidden state h (undefined = zeros); returns the MODL and sets *h_out.
  // `frozen` (inference only): the bfloat16 weights made by MakeBf16Weights from these weights.
  Modl Policy(const torch::Tensor& input, const torch::Tensor& h, torch::Tensor* h_out,
              const Bf16Weights* frozen = nullptr);
  // The policy head's output [..., chunk * 8 * 3K] split into the mixture's parameters.
  Modl SplitModl(torch::Tensor o) const;

  // eps: [B, z_dim] standard normal noise (lmp) for the reparameterised sample.
  Losses Loss(const Batch& b, const torch::Tensor& eps);

  // Named tensors (parameters then buffers) in registration order: the model file's layout.
  std::vector<std::pair<std::string, torch::Tensor>> NamedTensors();

 private:
  NetSpec spec_;
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, conv3{nullptr};
  torch::nn::Linear vis_fc1{nullptr}, vis_fc2{nullptr};
  torch::nn::GRU recog_rnn{nullptr};
  torch::nn::ModuleList recog_mlp{nullptr};
  torch::nn::Linear recog_out{nullptr};
  torch::nn::ModuleList prior{nullptr};
  torch::nn::GRU policy_rnn{nullptr};
  torch::nn::ModuleList policy_mlp{nullptr};
  torch::nn::Linear policy_out{nullptr};
  torch::Tensor norm_mean, norm_std;
  torch::Tensor fourier_proj;  // [policy_in, fourier] (fourier > 0), drawn in Init()
};
TORCH_MODULE(Net);

// Actions <-> [-1, 1]: absolute dimensions over `r` (the spec's range); with c.relative_pos /
// relative_rot > 0 the pose dimensions as (action - current end-effector pose) over +-relative_*
// (orientation differences wrapped to (-pi, pi]). `states` are the raw 22-d learner states
// [..., kStateDim] of the same steps (their first 8 values are the end-effector pose and fingers,
// the action's layout).
torch::Tensor NormalizeActions(const torch::Tensor& a, const torch::Tensor& states, const CommonConfig& c,
                               const ActionRange& r);
// The inverse for one step; `state` = the raw learner state the action is taken in. The result is
// inside robot::Bounds() (yaw wrapped, the rest clamped).
void DenormalizeAction(const double* x, const float* state, const CommonConfig& c, const ActionRange& r, double* a);

// The window offsets plan recognition reads for a window of `kappa` steps: every step, or
// recog_frames evenly spaced (first and last included). Empty for methods without recognition.
std::vector<int> RecogOffsets(const NetSpec& spec, int kappa);

// Seeded input noise for a batch (CommonConfig::state_noise): [B, P, F], zero on buttons and lamps;
// undefined when state_noise = 0 or for pixel models.
torch::Tensor InputNoise(const NetSpec& spec, int64_t B, int64_t P, Rng& rng);
// noise_along < 1: scales the component of the gripper position's noise (features 0-2, in metres)
// along the recorded motion of each policy step (window w[i], step w[i].start + po[i][j]) in place;
// the relative features of rot_features 3 follow. Draws nothing. A no-op at 1 or without noise.
void ScaleNoiseAlongMotion(const NetSpec& spec, const std::vector<EpisodeData>& eps, const std::vector<Window>& w,
                           const std::vector<std::vector<int>>& po, torch::Tensor* noise);

// A batch from episodes (images copied when the episodes have them): window i trains the policy on
// steps windows[i].start + policy_offsets[i][j], and plan recognition reads the steps at
// recog_offsets (the same for every window: one kappa per batch; empty = none). `overrides`
// (one list per window, or null) replaces state values in every frame of its window before the
// features are computed (CommonConfig::object_swap). `noise` (the batch's InputNoise, or null):
// with relative_observed the relative labels are taken from the noised pose (CommonConfig).
Batch MakeBatch(const std::vector<EpisodeData>& eps, const std::vector<Window>& windows,
                const std::vector<std::vector<int>>& policy_offsets, const std::vector<int>& recog_offsets,
                bool with_task, const NetSpec& spec, const std::vector<StateOverrides>* overrides = nullptr,
                const torch::Tensor* noise = nullptr);

// Policies over trained networks (learning/policies.h): bc keys its nets by task, others by -1.
std::unique_ptr<rollout::PolicyFactory> PoliciesFromNets(std::map<int, Net> nets, const PolicyOptions& opt);

}  // namespace pg::learning
