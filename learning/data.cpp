#include "learning/data.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.h"
#include "core/hash.h"
#include "dataset/dataset.h"
#include "robot/spaces.h"

namespace pg::learning {

const std::vector<std::string>& TaskNames() {
  static const std::vector<std::string> names = {
      "grasp_lift",  "grasp_upright", "grasp_flat",  "open_sliding", "close_sliding",  "open_drawer",
      "close_drawer", "sweep_object", "knock_object", "push_red",    "push_green",     "push_blue",
      "rotate_left", "rotate_right",  "sweep_left",  "sweep_right",  "put_into_shelf", "pull_out_of_shelf"};
  return names;
}

int TaskIndex(const std::string& name) {
  const auto& n = TaskNames();
  for (size_t i = 0; i < n.size(); ++i)
    if (n[i] == name) return static_cast<int>(i);
  return -1;
}

uint64_t FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot read");
  Hasher h;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h.Bytes(buf.data(), static_cast<size_t>(in.gcount()));
  }
  return h.Digest();
}

namespace {

EpisodeData Convert(const dataset::Episode& e, const std::string& where, bool rgb, int task) {
  EpisodeData d;
  d.name = e.name;
  d.n = e.num_samples;
  d.task = task;
  d.state.resize(static_cast<size_t>(d.n) * kStateDim);
  d.actions.resize(static_cast<size_t>(d.n) * kActionDim);
  const auto& b = robot::Bounds();
  // Corrective play stores what the operator meant beside what was executed: the label.
  const std::vector<double>& src = e.labels.empty() ? e.actions : e.labels;
  for (int64_t t = 0; t < d.n; ++t) {
    const auto s = rollout::StateVector(&e.obs_state[t * robot::kObsDim], &e.lights[t * robot::kLampCount]);
    for (int k = 0; k < kStateDim; ++k) d.state[t * kStateDim + k] = static_cast<float>(s[k]);
    for (int k = 0; k < kActionDim; ++k) {
      const double a = std::clamp(src[t * kActionDim + k], b.lo[k], b.hi[k]);
      d.actions[t * kActionDim + k] = static_cast<float>(a);
    }
  }
  if (rgb) {
    if (!e.has_rgb()) Fail(where, "/data/" + e.name + "/obs/rgb: missing (--obs rgb needs images: run pg-render)");
    d.rgb = e.rgb;
    d.h = e.rgb_height;
    d.w = e.rgb_width;
  }
  return d;
}

}  // namespace

TrainData LoadTrainData(const std::string& path, Method method, ObsKind obs, int task) {
  dataset::DatasetReader r(path);
  TrainData td;
  td.path = path;
  td.kind = r.info().kind;
  const std::string need = UsesPlay(method) ? "play" : "expert";
  if (td.kind != need)
    Fail(path, "dataset kind is '" + td.kind + "' but --method " + MethodName(method) + " needs " + std::string(need == "expert" ? "an " : "a ") + need +
                   " dataset");
  const bool rgb = obs == ObsKind::kRgb;
  std::vector<std::string> train_names, val_names;
  const auto& masks = r.masks();
  if (masks.count("train")) {
    train_names = masks.at("train");
    if (masks.count("val")) val_names = masks.at("val");
  } else {
    train_names = r.episode_names();
  }
  auto load = [&](const std::vector<std::string>& names, std::vector<EpisodeData>& out) {
    for (const auto& name : names) {
      dataset::Episode e = r.Read(name);
      int ti = -1;
      if (!UsesPlay(method)) {
        ti = TaskIndex(e.task);
        if (ti < 0) Fail(path, "/data/" + name + ": unknown task '" + e.task + "'");
        if (task >= 0 && ti != task) continue;
      }
      if (e.num_samples < 2) continue;  // a window needs a current state and a goal
      if (!e.labels.empty()) ++td.labelled;
      out.push_back(Convert(e, path, rgb, ti));
      if (rgb) {
        if (td.h == 0) {
          td.h = out.back().h;
          td.w = out.back().w;
        } else if (td.h != out.back().h || td.w != out.back().w) {
          Fail(path, "/data/" + name + "/obs/rgb: image size differs from the other episodes'");
        }
      }
    }
  };
  // Without a val mask, the last training episode is held out for validation (play files are
  // written with a train mask only); a file of one episode has no validation.
  if (val_names.empty() && train_names.size() >= 2 && UsesPlay(method)) {
    val_names.push_back(train_names.back());
    train_names.pop_back();
  }
  load(train_names, td.train);
  load(val_names, td.val);
  if (td.train.empty())
    Fail(path, task >= 0 ? "no training demos of task '" + TaskNames()[task] + "'" : "no training episodes");
  td.file_hash = FileHash(path);
  return td;
}

int FeatureDim(const CommonConfig& c) {
  return c.rot_features == 2 ? 34 : c.rot_features == 3 ? 31 : c.rot_features ? 28 : kStateDim;
}
int ProprioDim(const CommonConfig& c) { return c.rot_features ? 11 : kProprioDim; }
int VelDim(const CommonConfig& c) { return c.vel_frames > 0 ? kVelDim : 0; }

void VelFeatures(const float* now, const float* past, int frames, float* out) {
  const double h = std::max(frames, 1);
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>((double(now[k]) - past[k]) / (0.01 * h));
  double dyaw = double(now[5]) - past[5];
  dyaw -= 2.0 * M_PI * std::floor((dyaw + M_PI) / (2.0 * M_PI));
  out[3] = static_cast<float>(dyaw / (0.05 * h));
  out[4] = static_cast<float>((double(now[6]) - past[6]) / (0.003 * h));
}

namespace {
// SceneChanges on rot_features-1 features.
bool FeatureSceneChanges(const float* fa, const float* fb) {
  double d2 = 0;
  for (int k = 11; k < 14; ++k) d2 += (fa[k] - fb[k]) * (fa[k] - fb[k]);
  if (d2 > 0.02 * 0.02) return true;
  for (int k = 14; k < 20; ++k)
    if (std::fabs(fa[k] - fb[k]) > 0.3f) return true;
  for (int k = 20; k < 22; ++k)
    if (std::fabs(fa[k] - fb[k]) > 0.1f) return true;
  for (int k = 25; k < 28; ++k)
    if (std::fabs(fa[k] - fb[k]) > 0.5f) return true;
  return false;
}
}  // namespace

bool SceneChanges(const float* a, const float* b) {
  CommonConfig rc;
  rc.rot_features = 1;
  float fa[32], fb[32];
  Featurize(a, rc, fa);
  Featurize(b, rc, fb);
  return FeatureSceneChanges(fa, fb);
}

EventEnds ComputeEventEnds(const std::vector<EpisodeData>& eps, int stable, int max_steps) {
  CommonConfig rc;
  rc.rot_features = 1;
  constexpr int F = 28;
  EventEnds ev;
  for (const auto& e : eps) {
    const int64_t n = e.n;
    std::vector<float> f(static_cast<size_t>(n * F));
    for (int64_t t = 0; t < n; ++t) Featurize(&e.state[t * kStateDim], rc, &f[t * F]);
    // settled[v]: the scene holds from v to v + stable.
    std::vector<uint8_t> settled(static_cast<size_t>(n), 0);
    for (int64_t v = 0; v + stable < n; ++v) {
      bool moved = false;
      for (int64_t u = v + 1; u <= v + stable && !moved; ++u) moved = FeatureSceneChanges(&f[v * F], &f[u * F]);
      settled[v] = !moved;
    }
    std::vector<int32_t> end(static_cast<size_t>(n), -1);
    for (int64_t t = 0; t < n; ++t) {
      int64_t c = -1;
      for (int64_t u = t + 1; u < n && u <= t + max_steps; ++u)
        if (FeatureSceneChanges(&f[t * F], &f[u * F])) {
          c = u;
          break;
        }
      if (c < 0) continue;
      for (int64_t v = c; v < n && v <= c + max_steps; ++v)
        if (settled[v]) {
          end[t] = static_cast<int32_t>(v);
          break;
        }
    }
    ev.steps += n;
    ev.end.push_back(std::move(end));
  }
  return ev;
}

namespace {
// Columns 0 and 1 of Rz(yaw) Ry(pitch) Rx(roll).
void RotColumns(double r, double p, double y, float* out) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y),
               sy = std::sin(y);
  const double col[6] = {cy * cp, sy * cp, -sp, cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr};
  for (int i = 0; i < 6; ++i) out[i] = static_cast<float>(col[i]);
}
}  // namespace

ObjectSwapIndex BuildObjectSwapIndex(const std::vector<EpisodeData>& eps) {
  ObjectSwapIndex x;
  for (const auto& e : eps) {
    std::vector<float> r(static_cast<size_t>(e.n * 6));
    for (int64_t t = 0; t < e.n; ++t) {
      const float* s = &e.state[t * kStateDim];
      RotColumns(s[11], s[12], s[13], &r[t * 6]);
    }
    x.block_rot.push_back(std::move(r));
    x.steps += e.n;
  }
  return x;
}

EpisodeStep FlatStep(const std::vector<EpisodeData>& eps, uint64_t r) {
  size_t ep = 0;
  while (ep < eps.size() && r >= static_cast<uint64_t>(eps[ep].n)) r -= static_cast<uint64_t>(eps[ep++].n);
  if (ep == eps.size()) throw Error("FlatStep: step beyond the episodes' total");
  return {ep, static_cast<int64_t>(r)};
}

StateOverrides DrawObjectSwap(const std::vector<EpisodeData>& eps, const ObjectSwapIndex& index, const Window& w,
                              const CommonConfig& c, Rng& rng) {
  StateOverrides out;
  const EpisodeData& e = eps[static_cast<size_t>(w.episode)];
  const int64_t a = w.start, b = std::min<int64_t>(e.n - 1, w.start + w.length - 1 + c.object_swap_margin);
  const float* s0 = &e.state[a * kStateDim];
  const float* r0 = &index.block_rot[static_cast<size_t>(w.episode)][a * 6];
  bool still[6] = {true, true, true, true, true, true};  // block, door, drawer, buttons 0-2
  const double near2 = c.object_swap_near * c.object_swap_near;
  for (int64_t t = a; t <= b; ++t) {
    const float* s = &e.state[t * kStateDim];
    if (still[0]) {
      double d2 = 0, n2 = 0;
      for (int k = 0; k < 3; ++k) {
        d2 += (s[8 + k] - s0[8 + k]) * (s[8 + k] - s0[8 + k]);
        n2 += (s[8 + k] - s[k]) * (s[8 + k] - s[k]);
      }
      const float* r = &index.block_rot[static_cast<size_t>(w.episode)][t * 6];
      bool turned = false;
      for (int k = 0; k < 6; ++k) turned = turned || std::fabs(r[k] - r0[k]) > 0.1f;
      if (d2 > 0.01 * 0.01 || n2 < near2 || turned) still[0] = false;
    }
    if (std::fabs(s[14] - s0[14]) > 0.02f) still[1] = false;
    if (std::fabs(s[15] - s0[15]) > 0.02f) still[2] = false;
    for (int i = 0; i < 3; ++i)
      if (std::fabs(s[16 + i] - s0[16 + i]) > 0.1f || s[19 + i] != s0[19 + i]) still[3 + i] = false;
  }
  for (int g = 0; g < 6; ++g) {
    if (!still[g] || rng.Uniform(0.0, 1.0) >= c.object_swap) continue;
    const EpisodeStep donor = FlatStep(eps, rng.Below(static_cast<uint64_t>(index.steps)));
    const float* d = &eps[donor.episode].state[donor.t * kStateDim];
    if (g == 0) {
      for (int k = 8; k < 14; ++k) out.emplace_back(k, d[k]);
    } else if (g <= 2) {
      out.emplace_back(13 + g, d[13 + g]);
    } else {
      out.emplace_back(13 + g, d[13 + g]);
      out.emplace_back(16 + g, d[16 + g]);
    }
  }
  return out;
}

void Featurize(const float* s, const CommonConfig& c, float* out) {
  if (!c.rot_features) {
    std::copy(s, s + kStateDim, out);
    return;
  }
  std::copy(s, s + 3, out);          // ee position
  RotColumns(s[3], s[4], s[5], out + 3);
  std::copy(s + 6, s + 11, out + 9);  // fingers, block position
  RotColumns(s[11], s[12], s[13], out + 14);
  std::copy(s + 14, s + kStateDim, out + 20);  // door, drawer, buttons, lamps
  if (c.rot_features == 2) {
    // The block relative to the gripper: in the world frame, then in the block's own frame
    // (R^T d with R = Rz Ry Rx of the block; columns 0 and 1 are out[14..19], column 2 = c0 x c1).
    const double d[3] = {double(s[8]) - s[0], double(s[9]) - s[1], double(s[10]) - s[2]};
    const float* c0 = out + 14;
    const float* c1 = out + 17;
    const double c2[3] = {double(c0[1]) * c1[2] - double(c0[2]) * c1[1], double(c0[2]) * c1[0] - double(c0[0]) * c1[2],
                          double(c0[0]) * c1[1] - double(c0[1]) * c1[0]};
    for (int i = 0; i < 3; ++i) out[28 + i] = static_cast<float>(d[i]);
    out[31] = static_cast<float>(c0[0] * d[0] + c0[1] * d[1] + c0[2] * d[2]);
    out[32] = static_cast<float>(c1[0] * d[0] + c1[1] * d[1] + c1[2] * d[2]);
    out[33] = static_cast<float>(c2[0] * d[0] + c2[1] * d[1] + c2[2] * d[2]);
  } else if (c.rot_features == 3) {
    // The block relative to the gripper in the world frame only (its input noise is the arm's and
    // the block's own noise seen through the difference: InputNoise).
    for (int i = 0; i < 3; ++i) out[kFeatRelative + i] = static_cast<float>(double(s[8 + i]) - s[i]);
  }
}

Normalizer ComputeNormalizer(const std::vector<EpisodeData>& eps, const CommonConfig& c) {
  const int F = FeatureDim(c);
  std::vector<double> sum(F, 0.0), sq(F, 0.0);
  std::vector<float> f(F);
  int64_t n = 0;
  for (const auto& e : eps) {
    for (int64_t t = 0; t < e.n; ++t) {
      Featurize(&e.state[t * kStateDim], c, f.data());
      for (int k = 0; k < F; ++k) sum[k] += f[k];
    }
    n += e.n;
  }
  Normalizer z;
  z.mean.resize(F);
  z.std.resize(F);
  for (int k = 0; k < F; ++k) z.mean[k] = static_cast<float>(sum[k] / std::max<int64_t>(n, 1));
  for (const auto& e : eps)
    for (int64_t t = 0; t < e.n; ++t) {
      Featurize(&e.state[t * kStateDim], c, f.data());
      for (int k = 0; k < F; ++k) {
        const double d = f[k] - z.mean[k];
        sq[k] += d * d;
      }
    }
  for (int k = 0; k < F; ++k) {
    const double s = std::sqrt(sq[k] / std::max<int64_t>(n, 1));
    z.std[k] = s < 1e-6 ? 1.0f : static_cast<float>(std::max(s, c.std_floor));
  }
  return z;
}

void RelabelLead(std::vector<EpisodeData>* eps, int lead) {
  if (lead <= 0) return;
  for (auto& e : *eps)
    for (int64_t t = 0; t < e.n; ++t) {
      const int64_t u = std::min(e.n - 1, t + lead);
      for (int k = 0; k < 6; ++k) e.actions[t * kActionDim + k] = e.state[u * kStateDim + k];
    }
}

double WrapAngle(double x) { return x - 2.0 * M_PI * std::floor((x + M_PI) / (2.0 * M_PI)); }

double GainAt(double gain, double near_m, double d) {
  if (near_m <= 0) return gain;
  return 1.0 + (gain - 1.0) * std::clamp((2.0 * near_m - d) / near_m, 0.0, 1.0);
}

void RelabelGain(std::vector<EpisodeData>* eps, double gain_all, double near_m) {
  if (gain_all == 1.0) return;
  for (auto& e : *eps)
    for (int64_t t = 0; t < e.n; ++t) {
      const double gain = GainAt(gain_all, near_m, BlockDistance(e.state.data() + t * kStateDim));
      if (gain == 1.0) continue;
      for (int k = 0; k < 6; ++k) {
        float& a = e.actions[t * kActionDim + k];
        const double s = e.state[t * kStateDim + k];
        double v = k < 3 ? s + gain * (double(a) - s) : s + gain * WrapAngle(double(a) - s);
        if (k == 5) v = WrapAngle(v);
        a = static_cast<float>(v);
      }
    }
}

ActionRange ComputeActionRange(const std::vector<EpisodeData>& eps, const CommonConfig& c) {
  const auto& b = robot::Bounds();
  ActionRange r;
  r.lo.assign(b.lo.begin(), b.lo.end());
  r.hi.assign(b.hi.begin(), b.hi.end());
  if (!c.data_range) return r;
  std::vector<double> lo(kActionDim, INFINITY), hi(kActionDim, -INFINITY);
  for (const auto& e : eps)
    for (int64_t t = 0; t < e.n; ++t)
      for (int k = 0; k < kActionDim; ++k) {
        const double v = e.actions[t * kActionDim + k];
        lo[k] = std::min(lo[k], v);
        hi[k] = std::max(hi[k], v);
      }
  for (int k = 0; k < kActionDim; ++k) {
    if (!(lo[k] <= hi[k])) continue;  // no data: keep the bounds
    const double min_margin = k < 3 ? 0.01 : k < 6 ? 0.05 : 0.002;
    const double m = std::max(0.1 * (hi[k] - lo[k]), min_margin);
    r.lo[k] = std::max(b.lo[k], lo[k] - m);
    r.hi[k] = std::min(b.hi[k], hi[k] + m);
    if (!(r.hi[k] > r.lo[k])) r.lo[k] = b.lo[k], r.hi[k] = b.hi[k];
  }
  return r;
}

WindowSampler::WindowSampler(const std::vector<int64_t>& lengths, int lo, int hi)
    : lengths_(lengths), lo_(lo), hi_(hi) {
  for (int64_t n : lengths_) max_len_ = std::max(max_len_, n);
}

int WindowSampler::DrawKappa(Rng& rng) const {
  const int k = lo_ + static_cast<int>(rng.Below(static_cast<uint64_t>(hi_ - lo_ + 1)));
  return static_cast<int>(std::min<int64_t>(k, max_len_));
}

Window WindowSampler::Draw(Rng& rng, int kappa) const {
  uint64_t total = 0;
  for (int64_t n : lengths_)
    if (n >= kappa) total += static_cast<uint64_t>(n - kappa + 1);
  uint64_t r = rng.Below(total);
  for (size_t e = 0; e < lengths_.size(); ++e) {
    const int64_t n = lengths_[e];
    if (n < kappa) continue;
    const uint64_t starts = static_cast<uint64_t>(n - kappa + 1);
    if (r < starts) return Window{static_cast<int>(e), static_cast<int64_t>(r), kappa};
    r -= starts;
  }
  return Window{};  // unreachable: r < total
}

void LengthStats(const std::vector<EpisodeData>& eps, double* mean_s, double* std_s) {
  double s = 0, q = 0;
  for (const auto& e : eps) s += e.n / 30.0;
  const double m = eps.empty() ? 0 : s / eps.size();
  for (const auto& e : eps) q += (e.n / 30.0 - m) * (e.n / 30.0 - m);
  *mean_s = m;
  *std_s = eps.empty() ? 0 : std::sqrt(q / eps.size());
}

}  // namespace pg::learning
