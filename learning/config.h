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
  // (DefaultConfig gives lmp and gcbc [64, 160]; bc and mtbc keep these.)
  int kappa_low = 32;
  int kappa_high = 64;
  // Optimisation (Adam).
  int batch = 64;
  double lr = 1e-3;
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-8;
  double grad_clip = 1.0;  // global gradient norm; 0 = off
  // Policy: a GRU of policy_layers x policy_hidden -> mixture of discretized logistics.
  int policy_hidden = 128;
  int policy_layers = 2;
  int mixtures = 10;
  int bins = 256;
  double log_scale_min = -7.0;
  // Pixels (--obs rgb): conv encoder -> image embedding (the goal), proprioception concatenated.
  int image_embed = 64;
  // Action frame. With relative_pos / relative_rot > 0 the end-effector position (3) / orientation
  // (3) targets are learned relative to the current end-effector pose, over +-relative_pos m /
  // +-relative_rot rad (0.08 and 0.5 give 0.6 mm and 3.9 mrad bins); the fingers stay absolute.
  // 0 (default) = absolute targets over robot::Bounds(), as in the paper (5.3 mm bins in x): on the
  // validation split relative targets did worse in closed loop (docs/learning.md).
  double relative_pos = 0.0;
  double relative_rot = 0.0;
  // Inference: the recurrent state (and LMP's plan) is renewed every replan_every steps.
  int replan_every = 32;
  // Bookkeeping.
  int log_every = 50;      // metrics row every N steps
  int val_every = 250;     // validation loss every N steps (0 = never)
  int val_batches = 4;     // fixed validation batches (drawn once from the val split)
};

struct LmpConfig : CommonConfig {
  int z_dim = 32;
  int encoder_hidden = 128;  // bidirectional GRU, per direction
  int prior_hidden = 256;
  int prior_layers = 2;
  double beta = 0.01;        // KL weight (< 1; see docs/learning.md)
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
