// Training configuration: one struct per method, read from and written to JSON (nlohmann), validated
// in one place (config.cpp). No torch here: apps and tests include this freely.
//
// A config file is a flat JSON object of the method's keys (see --help of pg-train or docs/learning.md);
// keys left out keep their defaults; an unknown key, a wrong type or an out-of-range value is a
// one-line pg::Error "<file>: key '<key>': <what>".
#pragma once

#include <cstdint>
#include <string>

namespace pg::learning {

enum class Method { kLmp, kGcbc, kBc, kMtbc };
enum class ObsKind { kState, kRgb };

const char* MethodName(Method m);  // "lmp", "gcbc", "bc", "mtbc"
const char* ObsName(ObsKind o);    // "state", "rgb"
// Throw pg::Error("<where>: ...") listing the choices.
Method MethodFromName(const std::string& s, const std::string& where);
ObsKind ObsFromName(const std::string& s, const std::string& where);
// Whether the method trains on play windows (lmp, gcbc) or on expert demonstrations (bc, mtbc).
bool UsesPlay(Method m);

// Keys shared by every method. Defaults are the "default size" (docs/learning.md: why).
struct CommonConfig {
  // Windows: kappa ~ U[kappa_low, kappa_high] steps, one kappa per batch, never across an episode.
  // (DefaultConfig gives lmp and gcbc [16, 96], bc and mtbc 2: one step and the next.)
  int kappa_low = 32;
  int kappa_high = 64;
  // Optimisation (Adam).
  int batch = 512;
  double lr = 1e-3;
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-8;
  double grad_clip = 1.0;  // global gradient norm; 0 = off
  // Weights: with ema = d > 0 the model (validated and saved) is the exponential moving average
  // of the weights over the updates (decay d per update); 0 = the last weights.
  double ema = 0.0;
  // Decoupled weight decay (AdamW: every weight matrix shrinks by lr * weight_decay per update
  // before the Adam step; biases do not). 0 = plain Adam.
  double weight_decay = 0.0;
  // Samples: each window trains the policy on policy_frames steps drawn at random inside it (the
  // goal is the window's last step); 0 = on every step of the window (what a recurrent policy
  // needs). Many cheap independent samples per update beat long correlated windows on 2 cores.
  int policy_frames = 1;
  // Play samples (lmp, gcbc): a sample whose scene (block, door, drawer, lamps) at its policy step
  // already equals the goal's is kept with probability static_keep (else drawn again), so that
  // more samples carry a goal the arm still has to bring about, as every evaluation goal does.
  // 1 = uniform over windows.
  double static_keep = 1.0;
  // Diagnostic (play methods): 1 = the training episodes, in file order, are joined into one, so
  // that windows run across the episodes' ends (an expert file then looks like chained play
  // whose behaviours end in a jump to the next demo's start). 0 = windows stay inside episodes.
  int glue_episodes = 0;
  // Play samples (gcbc): with probability event_goal a sample's window runs from a uniformly drawn
  // step to the end of the next change of the scene (block, door, drawer, lamps: the scene differs
  // from the start's, then holds still for event_stable steps) plus U(0, event_tail) steps — the
  // kind of goal every evaluation gives (one behaviour done, the arm off it). Starts with no such
  // change within event_max steps, and the other samples, use the uniform windows.
  double event_goal = 0.0;
  int event_tail = 20, event_stable = 15, event_max = 240;
  // Play samples: a window whose goal step finds the arm moving (the end effector travelled
  // 3 mm or more over the 3 steps before it) is kept with probability rest_goal_keep (else drawn
  // again), so that more goals are states the arm comes to rest in, as every evaluation goal (a
  // demo's last state) is. Uses only the recorded poses, no labels. 1 = uniform over windows.
  double rest_goal_keep = 1.0;
  // Samples near the block, not holding it: a sample whose (first) policy step has the gripper
  // outside [approach_lo, approach_hi] m of the block's centre is kept with probability
  // approach_keep (else drawn again; after 100 draws it is kept). The idea: the grasps fail on the
  // approach, which is 12% of the play steps (33% hold the block, within 4 cm). 1 = off: no draw.
  double approach_keep = 1.0;
  double approach_lo = 0.04, approach_hi = 0.15;
  // Play samples (lmp, gcbc): invariance to the objects a window does not touch. Each object
  // (the block; the door; the drawer; button i with lamp i) that holds still from the window's
  // start to object_swap_margin steps after its goal (the block also farther than
  // object_swap_near m from the end effector over that span) is, with probability object_swap,
  // given in every frame of the sample (state, goal, plan recognition) the values it has at a
  // uniformly drawn step of the training data. Play scenes never repeat, so without it a policy
  // can key its behaviour on where the untouched objects happen to be. 0 = off.
  double object_swap = 0.0;
  int object_swap_margin = 30;
  double object_swap_near = 0.08;
  // Learning rate: cosine decay from lr to lr_final over the run's steps when cosine = 1.
  int cosine = 1;
  double lr_final = 1e-5;
  // Policy: policy_mlp = 1: an MLP of policy_layers x policy_hidden on [state, goal, z, task],
  // no recurrence; 0: a GRU of policy_layers x policy_hidden (needs policy_frames = 0). Either
  // ends in a mixture of discretized logistics per action dimension.
  int policy_mlp = 1;
  int policy_hidden = 256;
  int policy_layers = 3;
  // fourier = F > 0: the policy's input x (standardised) is extended by 2F random Fourier features
  // [sin(x W), cos(x W)] (Tancik et al. 2020), W a fixed [input, F] matrix of N(0, fourier_scale^2)
  // entries drawn with the weights (a buffer of the model). They let an MLP draw sharp boundaries in
  // its input (where to go down, where to close) at little cost. 0 = the input as it is.
  int fourier = 0;
  double fourier_scale = 1.0;
  // bf16 = 1: the MLP policy's hidden-to-hidden products (layers 2 .. policy_layers) run in
  // bfloat16 (inputs and weights rounded to 8 significant bits, sums in float32 inside oneDNN), the
  // input layer and the output layer in float32; 2: the output layer too. The weights, their
  // gradients and Adam's moments stay float32 (mixed precision). On a CPU with AVX512-BF16 a
  // 1024 x 1024 product runs about 4 times faster than in float32 (a 3 x 1024 policy update 2.3-3.4 times).
  // The results then depend on the CPU's bfloat16 kernel as the float32 ones do on its BLAS kernel.
  // Training and inference use the same precision. 0 = float32 throughout (and needed by the
  // recurrent policy, policy_mlp 0). DefaultConfig gives gcbc 2, the others 0 (docs/learning.md).
  int bf16 = 0;
  int mixtures = 10;
  int bins = 256;
  double log_scale_min = -7.0;
  // State features: rot_features = 1 gives orientations (gripper, block) as the first two columns
  // of their rotation matrices (continuous everywhere; Euler angles jump at the upright block's
  // gimbal lock and at the yaw seam); 0 = the 22-d state as stored (Euler). A feature's standard
  // deviation is floored at std_floor, in the features' own units (metres, rotation-matrix entries,
  // metres of finger opening). At 0.01 the gripper's rotation entries in one task's demos sat at the
  // floor, so a 3-degree tilt (0.05) read as 5 standard deviations, and per-task BC answered with
  // targets 70 mm the wrong way (push_blue: a 6-step cycle in place; docs/learning.md).
  // 2 appends the block relative to the gripper in the world and the block's frame (34 values,
  // independent input noise); 3 appends it in the world frame only (31 values), its input noise the
  // difference of the block's and the gripper's noise in metres.
  int rot_features = 1;
  double std_floor = 0.05;
  // Input noise: the policy's state input (not its goal, not the label) gets Gaussian noise of
  // state_noise standard deviations on the continuous features (poses, fingers, door, drawer; not
  // buttons and lamps) during training. Labels stay the recorded absolute targets, so a perturbed
  // state learns to steer back to the demonstrated path instead of extrapolating (state models).
  double state_noise = 0.1;
  // The scene's share of that noise (block pose, door, drawer): 1 = the same as the arm's; 0 = only
  // the arm's features (its pose and fingers) are perturbed. In closed loop the arm drifts off the
  // demonstrated path while the simulator reports the block exactly; the block's noise (about 2 cm
  // at 0.1 standard deviations) blurs the block-gripper offset a grasp needs.
  double object_noise = 1.0;
  // The block position's share of the input noise (its three features only; -1 = object_noise, as
  // before). The scale changes, not the draws: the RNG stream is the same for every value.
  double block_pos_noise = -1.0;
  // The share of samples that get the input noise at all (1 = every sample; below 1 each sample is
  // noised with that probability and otherwise left clean, one uniform draw per sample). The idea:
  // a policy trained only on noised inputs may answer as if its input were off by the noise (about
  // 2 cm on the gripper's position) even in closed loop, where it is exact. Measured no better
  // (GCBC, 0.5: docs/learning.md, seventh session).
  double noise_prob = 1.0;
  // noise_cond = 1: every sample's input noise is multiplied by a level drawn U(0, 1), and the level
  // is an input of the policy, so that one model has learned both the corrective, blurred answer of
  // a noised input (level 1, what the default trains) and the sharp one of a clean input (level 0);
  // in closed loop the policy reads noise_level (pg-eval --noise-level), 1 by default. 0 = off.
  int noise_cond = 0;
  double noise_level = 1.0;
  double noise_cond_full = 0.0;  // noise_cond: the share of samples kept at level 1 (the rest U(0, 1))
  // The share of the gripper position's input noise kept along its direction of motion (the
  // recorded s_{t+1} - s_t of the policy's step, where the gripper moves at least 0.5 mm per step;
  // 1 = all of it, as before; 0 = the noise is perpendicular to the motion). The label of a noised
  // state is the recorded target: noise across the path teaches the way back to it, noise along
  // the path only hides how far along it the arm is, which spreads the label forwards and
  // backwards by the noise (the sampled targets' scatter) while the motion per step is a few
  // millimetres. The same draws for every value: only the noise's component along the motion is scaled.
  double noise_along = 1.0;
  // Action labels: with label_lead = H > 0 the pose part (6) of the label of step t is the
  // end-effector pose observed at step t + H (the episode's last pose near its end), the fingers
  // as recorded. The recorded targets trail the pose by a fraction of a bin (the servo's lag); the
  // pose H steps later leads it by centimetres. Off by default: in closed loop such targets drive
  // the arm H steps ahead of the data's pace and it cuts corners into the desk (BC on the
  // validation split, docs/learning.md). 0 = the recorded actions.
  int label_lead = 0;
  // Action labels: with label_gain = K the pose part of a label is the pose plus K times the
  // recorded target's offset from it (applied after label_lead), to be executed with target_gain
  // 1 / K: the offset that carries the direction of motion spans K times as many bins and the
  // policy's scatter about it is divided by K when executed, without a lead's corner cutting.
  // 1 = the labels as recorded (or led).
  double label_gain = 1.0;
  // > 0: label_gain applies only near the block — in full with the gripper within this distance
  // of it (metres, the recorded state), not at all beyond twice the distance, linearly between —
  // and the policy executes the drawn pose offset at 1 / that gain from the observed distance
  // (target_gain and target_gain_rot are then not used). The idea: magnified labels make the
  // grasps decisive and cost the paths away from the block (docs/learning.md). 0 = everywhere.
  double gain_near_m = 0.0;
  // Bins: with data_range = 1 the absolute action dimensions are binned over the range the
  // training actions use (plus a 10% margin, inside robot::Bounds()), not the whole workspace.
  int data_range = 1;
  // Pixels (--obs rgb): conv encoder -> image embedding (the goal), proprioception concatenated.
  int image_embed = 64;
  // Goal (lmp, gcbc, state): goal_proprio = 1 gives the goal's whole feature vector; 0 drops its
  // proprioceptive part (end-effector pose, fingers: the first ProprioDim features), so the goal
  // says what the scene should become, not where the arm happens to be at the window's end (the
  // rgb goal is the image embedding only, as in the paper).
  int goal_proprio = 1;
  // goal_delta = 1 (lmp, gcbc, state): the policy also reads goal - state (feature-wise, over the
  // goal's features), so what must still change is an input rather than something to infer.
  int goal_delta = 0;
  // vel_frames = H > 0: the policy also reads how the arm moved over the last H steps (VelFeatures,
  // learning/data.h: end-effector displacement, yaw and finger change, in fixed physical units),
  // from the recorded states in training and the observed ones in a rollout (the first step's
  // history is the first state itself, as at an episode's start). An MLP policy without it sees
  // one state: an arm passing through a point and one paused there look alike. 0 = off.
  int vel_frames = 0;
  // Action frame. With relative_pos / relative_rot > 0 the end-effector position (3) / orientation
  // (3) targets are learned relative to the current end-effector pose, over +-relative_pos m /
  // +-relative_rot rad (0.08 and 0.5 give 0.6 mm and 3.9 mrad bins); the fingers stay absolute.
  // 0 (default) = absolute targets over robot::Bounds(), as in the paper (5.3 mm bins in x): on the
  // validation split relative targets did worse in closed loop (docs/learning.md).
  double relative_pos = 0.0;
  double relative_rot = 0.0;
  // relative_observed = 1 (with relative_pos > 0): a relative target is the offset from the pose
  // the policy reads - in training its input with the input noise added, in metres (radians) -
  // not from the recorded pose. With the recorded pose as the reference, a noised input cannot tell
  // the policy how far it is off the path, so it learns the motion but never the way back (the
  // relative runs failed at once); with the observed pose the label is the absolute target seen
  // from the input, as informative as an absolute label, on bins as fine as the relative range.
  // The orientation is relative to the observed one only with Euler features (rot_features 0).
  // 0 = the recorded pose.
  int relative_observed = 0;
  // Inference: a position target further than max_target_m from the observed end effector is
  // pulled in to that distance along the same direction (0 = never). The arm's IK is local: a
  // target half a metre away (a far tail sample of the mixture) can leave it in a local minimum,
  // stuck; the demonstrations' targets stay within ~0.1 m (p99.9 95 mm).
  double max_target_m = 0.1;
  // Inference: the drawn position target's offset from the observed end effector is scaled by
  // target_gain (before the max_target_m clamp; pg-eval --target-gain overrides it), the
  // orientation's offset (wrapped) by target_gain_rot. Meant for label_lead = H (a label is the
  // pose H steps ahead; executing 1/H of its offset per step keeps the data's pace instead of
  // running H steps ahead) and label_gain = K (executed at 1/K). 1 = the target as drawn.
  double target_gain = 1.0;
  double target_gain_rot = 1.0;
  // Inference: actions are drawn from the mixture with the drawn component's logistic noise
  // scaled by sample_noise (1 = a true sample, 0 = the component's mean: the mixture still
  // chooses among its modes, without the logistic's heavy tails).
  double sample_noise = 1.0;
  // Inference: finger_mode = 1 takes the finger target (action dimension 7) from the most probable
  // component's mean instead of a sample, while the pose is still sampled. A sampled finger target
  // flickers between open and closed on the approach and the fingers settle half-closed.
  int finger_mode = 0;
  // Inference: action_smooth = a in [0, 1) executes an exponential moving average of the drawn
  // position and finger targets, x_t = a x_(t-1) + (1 - a) sample_t (the orientation as drawn),
  // which averages out the per-step sampling jitter. 0 = the samples as drawn.
  double action_smooth = 0.0;
  // Inference: the recurrent state (and LMP's plan) is renewed every replan_every steps.
  int replan_every = 32;
  // Action chunks (MLP policies): with chunk = k > 1 the policy predicts the actions of the next k
  // steps at once (a mixture per dimension per step; the label of step t + i is the recorded
  // action of that step, held at the goal's step for play windows and at the episode's end), and
  // at inference draws a chunk every chunk_exec steps (0 = k) and executes its first chunk_exec
  // actions open loop (the target clamp still uses the observed pose). A chunk commits the arm to
  // a short stretch of motion instead of a new decision every 33 ms. 1 = one action per step.
  int chunk = 1;
  int chunk_exec = 0;
  // joint_mixture = 1: the mixture is over the whole action (all 8 dimensions, and all of a
  // chunk's steps) - one component drawn for every dimension, so a sample is one coherent mode
  // (e.g. "descend" or "slide left") instead of each dimension choosing its own; 0 = one mixture
  // per dimension (the paper's).
  int joint_mixture = 0;
  // Bookkeeping.
  int log_every = 50;      // metrics row every N steps
  int val_every = 250;     // validation loss every N steps (0 = never)
  int val_batches = 4;     // fixed validation batches (drawn once from the val split)
};

struct LmpConfig : CommonConfig {
  int z_dim = 32;
  // Plan recognition: encoder_mlp = 1: an MLP (2 x encoder_hidden) over recog_frames steps evenly
  // spaced over the window (first and last included); 0: a bidirectional GRU (encoder_hidden per
  // direction) over recog_frames such steps, or over every step when recog_frames = 0.
  int encoder_mlp = 1;
  int recog_frames = 8;
  int encoder_hidden = 256;
  int prior_hidden = 256;
  int prior_layers = 2;
  // plan_bf16 = 1 (MLP recognition, encoder_mlp 1): the products of plan recognition and of the
  // proposal after their input layers (hidden-to-hidden and output) run in bfloat16, as bf16 does
  // for the policy (inputs and weights rounded, float32 weights, gradients and Adam moments; the
  // plan's mean and log-variance leave in float32); 2: their input layers too. In training and at
  // inference alike. By a count of multiply-adds the two nets are about a quarter of an LMP
  // update beside the bfloat16 policy; the speed-up is not measured yet (docs/learning.md,
  // nineteenth session). 0 = float32 (the default: the same bytes as before).
  int plan_bf16 = 0;
  double beta = 0.01;        // KL weight (< 1; see docs/learning.md)
  // The proposal's current-state input gets prior_noise times the policy's input noise in training
  // (0 = clean, the default): in closed loop the proposal reads states off the play data's paths.
  double prior_noise = 0.0;
  // What of the goal the policy reads (the proposal always reads the goal as goal_proprio says):
  // 2 = the goal (the paper's pi(a | s, s_g, z)); 1 = the goal without its proprioceptive part (the
  // arm's pose and fingers at the window's end), so the arm's destination reaches the policy only
  // through the plan; 0 = no goal at all, pi(a | s, z): the plan must carry all of the intent.
  int policy_goal = 2;
  // plan_span = N > 0: the policy's steps (policy_frames of them) are drawn among the first N steps
  // of the window instead of anywhere before the goal. In closed loop a plan drawn at a state serves
  // the replan_every steps after it (32 by default), while a window's plan is recognised from its
  // start and, with N = 0, explains steps up to kappa_high - 1 after it: with N = replan_every the
  // policy learns to act on a plan only as far into it as inference will. 0 = off (the paper's).
  int plan_span = 0;
  // prior_share = p > 0: the first round(p * batch) samples of every batch give the policy a plan
  // drawn from the proposal p(z | s_0, s_g) (reparameterised, so the policy's loss trains the
  // proposal too) instead of plan recognition's q(z | window); the KL term is over every sample.
  // In closed loop the policy only ever reads the proposal's plans, which with beta 0.01 it never
  // saw in training: a recognised plan can carry what the proposal cannot know (KL 2-12 nats).
  // 0 = off (the paper's): the same bytes as before.
  double prior_share = 0.0;
};
struct GcbcConfig : CommonConfig {};
struct BcConfig : CommonConfig {};
struct MtbcConfig : CommonConfig {};

// The config of whichever method, as the trainer and loader see it.
struct AnyConfig {
  Method method = Method::kLmp;
  LmpConfig lmp;
  GcbcConfig gcbc;
  BcConfig bc;
  MtbcConfig mtbc;
  const CommonConfig& common() const;
  CommonConfig& common();
};

// Defaults of `m`.
AnyConfig DefaultConfig(Method m);
// The paper-scale configuration (appendix: 2-layer 2048-unit recurrent policy; 2048 encoder, 4x2048
// proposal as public reimplementations use): documented, far too slow for this machine.
AnyConfig PaperConfig(Method m);

// Parses JSON text into `m`'s config (starting from the defaults). `where` names the file in errors.
AnyConfig ParseConfig(Method m, const std::string& json_text, const std::string& where);
// Reads a file (missing/unreadable -> pg::Error naming it).
AnyConfig ReadConfigFile(Method m, const std::string& path);
// The method's keys and values as a JSON object text (pretty, 2-space indent).
std::string ConfigJson(const AnyConfig& c);
// Validates ranges and cross-key constraints; throws "<where>: key '<k>': ...".
void ValidateConfig(const AnyConfig& c, const std::string& where);

}  // namespace pg::learning
