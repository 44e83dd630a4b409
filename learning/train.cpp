#include "learning/train.h"

#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/build_info.h"
#include "core/dir_lock.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/files.h"
#include "core/hash.h"
#include "core/json_file.h"
#include "core/limits.h"
#include "learning/curve.h"
#include "learning/data.h"
#include "learning/memory.h"
#include "learning/model_io.h"
#include "learning/nets.h"
#include "learning/optim.h"

namespace pg::learning {

namespace fs = std::filesystem;

namespace {

torch::Tensor Noise(Rng& rng, int64_t b, int64_t z) {
  std::vector<float> v(static_cast<size_t>(b * z));
  for (auto& x : v) x = static_cast<float>(rng.Normal());
  return torch::from_blob(v.data(), {b, z}).clone();
}

struct Drawn {
  Batch batch;
  torch::Tensor eps;
};

Drawn Draw(const std::vector<EpisodeData>& eps, const WindowSampler& ws, Rng& rng, const NetSpec& spec,
           const EventEnds* ev = nullptr, const ObjectSwapIndex* swap = nullptr) {
  const CommonConfig& c = spec.config.common();
  const int kappa = ws.DrawKappa(rng);
  // A policy step of a window of `length` steps: any before the goal, or (lmp, plan_span > 0) one
  // of the window's first plan_span.
  const int span = spec.method() == Method::kLmp ? spec.config.lmp.plan_span : 0;
  auto policy_step = [&](int length) {
    const int n = span > 0 ? std::min(length - 1, span) : length - 1;
    return static_cast<int>(rng.Below(static_cast<uint64_t>(n)));
  };
  std::vector<Window> w(static_cast<size_t>(c.batch));
  std::vector<std::vector<int>> po(w.size());
  for (size_t i = 0; i < w.size(); ++i) {
    if (ev && rng.Uniform(0.0, 1.0) < c.event_goal) {
      // A start uniformly over all steps; its window ends where the next scene change settles.
      const EpisodeStep at = FlatStep(eps, rng.Below(static_cast<uint64_t>(ev->steps)));
      const size_t ep = at.episode;
      const int64_t t = at.t;
      const int32_t end = ev->end[ep][static_cast<size_t>(t)];
      const uint64_t tail = rng.Below(static_cast<uint64_t>(c.event_tail) + 1);
      if (end > t) {
        const int64_t g = std::min<int64_t>(eps[ep].n - 1, end + static_cast<int64_t>(tail));
        w[i] = Window{static_cast<int>(ep), t, static_cast<int>(g - t + 1)};
        po[i].clear();
        for (int j = 0; j < std::max(1, c.policy_frames); ++j)
          po[i].push_back(policy_step(w[i].length));
        continue;
      }
    }
    for (int tries = 0;; ++tries) {
      w[i] = ws.Draw(rng, kappa);
      po[i].clear();
      // The policy's steps: every step before the goal, or policy_frames drawn among them.
      if (c.policy_frames == 0) {
        for (int t = 0; t + 1 < kappa; ++t) po[i].push_back(t);
      } else {
        for (int j = 0; j < c.policy_frames; ++j) po[i].push_back(policy_step(kappa));
      }
      const EpisodeData& e = eps[static_cast<size_t>(w[i].episode)];
      const int64_t g = w[i].start + w[i].length - 1;  // the goal step
      // rest_goal_keep < 1 (play methods): a goal with the arm in motion is kept only with that
      // probability (after 100 draws the sample is kept).
      if (c.rest_goal_keep < 1.0 && UsesPlay(spec.method()) && tries < 100) {
        if (g >= 3) {
          const float* a = e.state.data() + g * kStateDim;
          const float* b = e.state.data() + (g - 3) * kStateDim;
          const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
          if (dx * dx + dy * dy + dz * dz >= 0.003 * 0.003 && rng.Uniform(0.0, 1.0) >= c.rest_goal_keep) continue;
        }
      }
      // approach_keep < 1: a sample whose policy step has the gripper outside the approach band
      // around the block is kept only with that probability.
      if (c.approach_keep < 1.0 && tries < 100) {
        const float* s = e.state.data() + (w[i].start + po[i].front()) * kStateDim;
        const double dx = s[0] - s[8], dy = s[1] - s[9], dz = s[2] - s[10];
        const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
        if ((d < c.approach_lo || d > c.approach_hi) && rng.Uniform(0.0, 1.0) >= c.approach_keep) continue;
      }
      // static_keep < 1 (play methods): a sample whose scene is already the goal's at its
      // (first) policy step is kept only with that probability, else drawn again.
      // (After 100 draws the sample is kept: data without any change cannot loop forever.)
      if (c.static_keep >= 1.0 || !UsesPlay(spec.method()) || tries >= 100) break;
      if (SceneChanges(e.state.data() + (w[i].start + po[i].front()) * kStateDim, e.state.data() + g * kStateDim))
        break;
      if (rng.Uniform(0.0, 1.0) < c.static_keep) break;
    }
  }
  std::vector<StateOverrides> swaps;
  if (swap) {
    swaps.resize(w.size());
    for (size_t i = 0; i < w.size(); ++i) swaps[i] = DrawObjectSwap(eps, *swap, w[i], c, rng);
  }
  const std::vector<int> ro = RecogOffsets(spec, kappa);
  Drawn d;
  // The noise is drawn before the batch is made (MakeBatch draws nothing: the stream is that of
  // before), so that relative_observed can take the labels from the noised pose.
  torch::Tensor noise = InputNoise(spec, c.batch, static_cast<int64_t>(po.front().size()), rng);
  ScaleNoiseAlongMotion(spec, eps, w, po, &noise);
  torch::Tensor level;
  if (c.noise_cond && noise.defined()) {
    // One level per sample, U(0, 1), drawn after the noise (off: no draw).
    const int64_t B = noise.size(0), P = noise.size(1);
    std::vector<float> lv(static_cast<size_t>(B * P));
    for (auto& x : lv) {
      x = static_cast<float>(rng.Uniform(0.0, 1.0));
      // noise_cond_full > 0: that share at level 1 (one more draw per sample; none at 0).
      if (c.noise_cond_full > 0 && rng.Uniform(0.0, 1.0) < c.noise_cond_full) x = 1.0f;
    }
    level = torch::from_blob(lv.data(), {B, P, 1}).clone();
    noise = noise * level;
  }
  d.batch = MakeBatch(eps, w, po, ro, spec.method() == Method::kMtbc, spec, swap ? &swaps : nullptr, &noise);
  d.batch.noise = noise;
  if (level.defined()) d.batch.noise_level = level;
  if (spec.method() == Method::kLmp) d.eps = Noise(rng, c.batch, spec.config.lmp.z_dim);
  // prior_noise > 0 (lmp): the proposal's current state gets that share of the input noise, drawn
  // after everything else (off: no draw, the stream is unchanged).
  if (spec.method() == Method::kLmp && spec.config.lmp.prior_noise > 0) {
    const torch::Tensor n = InputNoise(spec, c.batch, 1, rng);
    if (n.defined()) d.batch.start_noise = n * spec.config.lmp.prior_noise;
  }
  return d;
}

std::vector<int64_t> Lengths(const std::vector<EpisodeData>& eps) {
  std::vector<int64_t> n;
  for (const auto& e : eps) n.push_back(e.n);
  return n;
}

// --- checkpoints: "PGCKPT1 <16 hex hash of the payload>\n" + pickled dict ---------------------
const char kMagic[] = "PGCKPT1 ";

// `partial`: the sums of loss, NLL and KL and their count since the last metrics row, so that a
// resumed run writes the same row for a log window a checkpoint falls inside.
void WriteCheckpoint(const std::string& path, Net& net, const Adam& opt, int64_t step, const Rng& rng,
                     double seconds, const std::string& metrics, const std::array<double, 4>& partial) {
  std::vector<std::pair<std::string, torch::Tensor>> t;
  for (auto& [k, v] : net->NamedTensors()) t.emplace_back("net/" + k, v);
  for (size_t i = 0; i < opt.names.size(); ++i) {
    t.emplace_back("adam_m/" + opt.names[i], opt.m[i]);
    t.emplace_back("adam_v/" + opt.names[i], opt.v[i]);
    if (!opt.ema.empty()) t.emplace_back("ema/" + opt.names[i], opt.ema[i]);
  }
  int64_t w[4];
  std::memcpy(w, rng.words().data(), sizeof w);
  t.emplace_back("meta/step", torch::tensor({step}, torch::kInt64));
  t.emplace_back("meta/adam_t", torch::tensor({opt.t}, torch::kInt64));
  t.emplace_back("meta/rng", torch::from_blob(w, {4}, torch::kInt64).clone());
  t.emplace_back("meta/seconds", torch::tensor({seconds}, torch::kFloat64));
  t.emplace_back("meta/partial", torch::tensor({partial[0], partial[1], partial[2], partial[3]}, torch::kFloat64));
  t.emplace_back("meta/metrics",
                 torch::from_blob(const_cast<char*>(metrics.data()), {static_cast<int64_t>(metrics.size())}, torch::kUInt8).clone());
  const std::vector<char> bytes = PickleTensors(t);
  Hasher h;
  h.Bytes(bytes.data(), bytes.size());
  std::string out = kMagic + HexDigest(h.Digest()) + "\n";
  out.append(bytes.begin(), bytes.end());
  WriteFileAtomic(path, out);
}

void ReadCheckpoint(const std::string& path, Net& net, Adam& opt, int64_t* step, Rng* rng, double* seconds,
                    std::string* metrics, std::array<double, 4>* partial) {
  const std::vector<char> all = ReadBytes(path);
  const size_t head = sizeof(kMagic) - 1 + 16 + 1;
  if (all.size() < head || std::memcmp(all.data(), kMagic, sizeof(kMagic) - 1) != 0)
    Fail(path, "not a pg-train checkpoint (bad header; truncated?)");
  const std::vector<char> bytes(all.begin() + static_cast<long>(head), all.end());
  Hasher h;
  h.Bytes(bytes.data(), bytes.size());
  if (std::string(all.data() + sizeof(kMagic) - 1, 16) != HexDigest(h.Digest()))
    Fail(path, "truncated or corrupted checkpoint (hash mismatch)");
  const auto t = UnpickleTensors(bytes, path);
  LoadInto(net, t, "net/", path);
  std::map<std::string, torch::Tensor> m(t.begin(), t.end());
  torch::NoGradGuard ng;
  for (size_t i = 0; i < opt.names.size(); ++i) {
    for (auto [pre, dst] : {std::pair{"adam_m/", &opt.m[i]}, std::pair{"adam_v/", &opt.v[i]}}) {
      auto it = m.find(pre + opt.names[i]);
      if (it == m.end() || it->second.sizes() != dst->sizes()) Fail(path, std::string("missing or misshapen ") + pre + opt.names[i]);
      dst->copy_(it->second);
    }
    if (!opt.ema.empty()) {
      auto it = m.find("ema/" + opt.names[i]);
      if (it == m.end() || it->second.sizes() != opt.ema[i].sizes()) Fail(path, "missing or misshapen ema/" + opt.names[i]);
      opt.ema[i].copy_(it->second);
    }
  }
  for (const char* k : {"meta/step", "meta/adam_t", "meta/rng", "meta/seconds", "meta/metrics"})
    if (!m.count(k)) Fail(path, std::string("missing ") + k);
  *step = m["meta/step"].item<int64_t>();
  opt.t = m["meta/adam_t"].item<int64_t>();
  const torch::Tensor r = m["meta/rng"].contiguous();
  if (r.numel() != 4) Fail(path, "meta/rng: expected 4 words");
  std::memcpy(rng->words().data(), r.data_ptr<int64_t>(), 4 * sizeof(int64_t));
  *seconds = m["meta/seconds"].item<double>();
  // Checkpoints written before 2026-12-24 have no partial sums: the row then averages the steps
  // after the resume only, as it did.
  partial->fill(0.0);
  if (m.count("meta/partial")) {
    const torch::Tensor p = m["meta/partial"].to(torch::kFloat64).contiguous();
    if (p.numel() != 4) Fail(path, "meta/partial: expected 4 values");
    std::memcpy(partial->data(), p.data_ptr<double>(), 4 * sizeof(double));
    for (double x : *partial)
      if (!std::isfinite(x)) Fail(path, "meta/partial: a value is not finite");
    if ((*partial)[3] < 0 || (*partial)[3] != std::floor((*partial)[3])) Fail(path, "meta/partial: the count is not a whole number >= 0");
  }
  const torch::Tensor mt = m["meta/metrics"].contiguous();
  metrics->assign(reinterpret_cast<const char*>(mt.data_ptr<uint8_t>()), static_cast<size_t>(mt.numel()));
}

std::string Fmt(double x) {
  if (!std::isfinite(x)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

struct Job {
  std::string dir;  // where model, metrics, checkpoint go
  std::string label;
  int task = -1;
  uint64_t seed = 0;
};

// The learning rate at (1-based) step `step` of `steps`: constant, or cosine from lr to lr_final.
double LrAt(const CommonConfig& c, int64_t step, int64_t steps) {
  if (!c.cosine || steps <= 1) return c.lr;
  const double f = static_cast<double>(step - 1) / static_cast<double>(steps - 1);
  return c.lr_final + 0.5 * (c.lr - c.lr_final) * (1.0 + std::cos(M_PI * f));
}

// The best closed-loop validation so far of a run (DIR/best/score.json), or -1.
double ReadBestScore(const std::string& dir) {
  const std::string p = dir + "/best/score.json";
  if (!fs::exists(p) || !fs::exists(dir + "/best/model.pt")) return -1;
  try {
    return ReadJsonFile(p).at("val_success").get<double>();
  } catch (const nlohmann::json::exception& e) {
    Fail(p, std::string("unreadable: ") + e.what());
  }
}

// Trains one model into job.dir, continuing from job.dir/checkpoint.pt when it exists.
void TrainOne(const Job& job, const AnyConfig& config, ObsKind obs, const TrainData& td,
              const std::vector<EpisodeData>& train, const std::vector<EpisodeData>& val, int64_t steps,
              int64_t checkpoint_every, bool quiet, const TrainOptions& opts) {
  if (fs::exists(job.dir + "/model.pt") && fs::exists(job.dir + "/model.json")) {
    LoadNet(job.dir);  // finished earlier: check it is intact
    return;
  }
  fs::create_directories(job.dir);
  NetSpec spec;
  spec.config = config;
  spec.obs = obs;
  spec.img_h = td.h;
  spec.img_w = td.w;
  const CommonConfig& c = config.common();
  spec.norm = ComputeNormalizer(train, c);
  spec.range = ComputeActionRange(train, c);

  Rng root(job.seed);
  Rng init = root.Fork(), rng = root.Fork(), vrng = root.Fork();
  Net net(spec);
  net->Init(init);
  Adam opt(net, c);
  const WindowSampler sampler(Lengths(train), c.kappa_low, c.kappa_high);
  EventEnds events;
  if (c.event_goal > 0 && UsesPlay(spec.method())) {
    if (spec.method() != Method::kGcbc) Fail(job.dir, "config key 'event_goal': gcbc only");
    if (c.policy_frames == 0) Fail(job.dir, "config key 'event_goal': needs policy_frames >= 1");
    events = ComputeEventEnds(train, c.event_stable, c.event_max);
  }
  ObjectSwapIndex swap_index;
  if (c.object_swap > 0 && UsesPlay(spec.method())) swap_index = BuildObjectSwapIndex(train);

  std::vector<Drawn> vb;
  if (!val.empty() && c.val_every > 0) {
    const WindowSampler vs(Lengths(val), c.kappa_low, c.kappa_high);
    for (int i = 0; i < c.val_batches; ++i) {
      vb.push_back(Draw(val, vs, vrng, spec));
      vb.back().batch.noise = torch::Tensor();  // validation loss on clean inputs
      vb.back().batch.start_noise = torch::Tensor();
    }
  }
  auto val_loss = [&]() {
    torch::NoGradGuard ng;
    double s = 0;
    for (const auto& d : vb) s += net->Loss(d.batch, d.eps).total.item<double>();
    return s / vb.size();
  };

  const std::string ckpt = job.dir + "/checkpoint.pt";
  std::string metrics = "step,loss,nll,kl,val_loss,lr,seconds,val_success\n";
  int64_t step = 0;
  double seconds0 = 0;
  std::array<double, 4> partial{};  // sums of loss, NLL, KL and their count since the last row
  if (fs::exists(ckpt)) ReadCheckpoint(ckpt, net, opt, &step, &rng, &seconds0, &metrics, &partial);
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return seconds0 + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  const bool validating = opts.validate && opts.validate_every > 0;
  double best = validating ? ReadBestScore(job.dir) : -1;
  // Validation and the saved models use the EMA weights when there is one (opt.SwapEma).
  auto validate = [&]() {
    opt.SwapEma();
    net->eval();
    std::map<int, Net> nets;
    nets.emplace(job.task, net);
    const auto factory = PoliciesFromNets(nets, PolicyOptions());
    const double sr = opts.validate(*factory, MethodName(config.method), job.task);
    net->train();
    if (sr > best) {
      best = sr;
      fs::create_directories(job.dir + "/best");
      SaveNet(job.dir + "/best", net, job.task);
      nlohmann::ordered_json j;
      j["step"] = step;
      j["val_success"] = sr;
      WriteFileAtomic(job.dir + "/best/score.json", j.dump(2) + "\n");
    }
    opt.SwapEma();
    return sr;
  };

  Progress prog(job.label, steps, "steps", step, quiet);
  double loss_avg = NAN, nll_avg = 0, kl_avg = 0;
  double last_val = NAN;
  int n_avg = static_cast<int>(partial[3]);
  double sum_loss = partial[0], sum_nll = partial[1], sum_kl = partial[2];
  net->train();
  const bool stopping = validating && opts.validate_stop > 0;
  while (step < steps && !(stopping && best >= opts.validate_stop)) {
    const Drawn d = Draw(train, sampler, rng, spec, events.steps > 0 ? &events : nullptr,
                         swap_index.steps > 0 ? &swap_index : nullptr);
    opt.lr = LrAt(c, step + 1, steps);
    const Losses L = TrainStep(net, opt, d.batch, d.eps, c.grad_clip);
    ++step;
    const double lt = L.total.item<double>();
    if (!std::isfinite(lt)) Fail(job.dir, "loss is not finite at step " + std::to_string(step) + " (lower lr?)");
    sum_loss += lt;
    sum_nll += L.nll.item<double>();
    sum_kl += L.kl.item<double>();
    ++n_avg;
    double vl = NAN;
    if (!vb.empty() && (step % c.val_every == 0 || step == steps)) vl = last_val = val_loss();
    double vs = NAN;
    if (validating && (step % opts.validate_every == 0 || step == steps)) {
      vs = validate();
      if (!quiet) std::fprintf(stderr, "%s: step %lld closed-loop val success %.1f%% (best %.1f%%)%s\n", job.label.c_str(),
                               static_cast<long long>(step), 100 * vs, 100 * best,
                               stopping && best >= opts.validate_stop && step < steps ? ": reached --val-stop, stopping" : "");
    }
    if (step % c.log_every == 0 || step == steps || std::isfinite(vl) || std::isfinite(vs)) {
      loss_avg = sum_loss / n_avg;
      nll_avg = sum_nll / n_avg;
      kl_avg = sum_kl / n_avg;
      metrics += std::to_string(step) + "," + Fmt(loss_avg) + "," + Fmt(nll_avg) + "," + Fmt(kl_avg) + "," + Fmt(vl) +
                 "," + Fmt(opt.lr) + "," + Fmt(seconds()) + "," + Fmt(vs) + "\n";
      sum_loss = sum_nll = sum_kl = 0;
      n_avg = 0;
    }
    {
      char detail[64];
      const int n = std::snprintf(detail, sizeof detail, "loss %.4f", std::isfinite(loss_avg) ? loss_avg : lt);
      if (std::isfinite(last_val)) std::snprintf(detail + n, sizeof detail - n, " val %.4f", last_val);
      prog.Update(step, detail, step == steps);
    }
    if (checkpoint_every > 0 && step % checkpoint_every == 0 && step < steps) {
      WriteCheckpoint(ckpt, net, opt, step, rng, seconds(), metrics, {sum_loss, sum_nll, sum_kl, double(n_avg)});
      WriteFileAtomic(job.dir + "/metrics.csv", metrics);
    }
  }
  prog.Finish();
  WriteCheckpoint(ckpt, net, opt, step, rng, seconds(), metrics, {sum_loss, sum_nll, sum_kl, double(n_avg)});
  WriteFileAtomic(job.dir + "/metrics.csv", metrics);
  DrawCurve(ReadMetricsCsv(metrics), job.label + " (" + std::to_string(steps) + " steps)", job.dir + "/curve.png");
  opt.SwapEma();  // the saved weights are the EMA's (the checkpoint above keeps both)
  if (validating && fs::exists(job.dir + "/best/model.pt")) {
    // The best validated weights are the run's model; the last ones stay beside them.
    fs::create_directories(job.dir + "/last");
    SaveNet(job.dir + "/last", net, job.task);
    Net b = LoadNet(job.dir + "/best");
    SaveNet(job.dir, b, job.task);
  } else {
    SaveNet(job.dir, net, job.task);
  }
}

struct Resolved {
  TrainOptions o;
  AnyConfig config;
};

// A whole number of a run's config.json in [lo, hi] (the ranges of pg-train's options): a hand-edited
// "steps": -10 or "threads": 100000 is refused naming the file and the key, as the option would be.
int64_t RunInt(const nlohmann::ordered_json& j, const std::string& key, int64_t lo, int64_t hi, const std::string& p) {
  if (!j.contains(key)) Fail(p, "key '" + key + "': missing");
  const auto& v = j.at(key);
  if (!v.is_number_integer()) Fail(p, "key '" + key + "': expected a whole number, got " + Cite(v.dump()));
  const bool ok = v.is_number_unsigned() ? v.get<uint64_t>() <= static_cast<uint64_t>(hi)
                                         : v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
  if (!ok || (v.is_number_unsigned() && lo > 0 && v.get<uint64_t>() < static_cast<uint64_t>(lo)))
    Fail(p, "key '" + key + "': " + v.dump() + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v.get<int64_t>();
}

Resolved ReadRunConfig(const std::string& dir) {
  const std::string p = dir + "/config.json";
  Resolved r;
  const auto j = ReadJsonFile(p);  // size and depth capped; errors name the file
  try {
    if (!j.is_object()) Fail(p, "not a pg-train run config (expected a JSON object)");
    r.o.method = MethodFromName(j.at("method").get<std::string>(), p + ": key 'method'");
    r.o.obs = ObsFromName(j.at("obs").get<std::string>(), p + ": key 'obs'");
    r.o.data = j.at("data").get<std::string>();
    r.o.steps = RunInt(j, "steps", 1, kMaxTrainSteps, p);
    if (!j.contains("seed") || !j.at("seed").is_number_unsigned())
      Fail(p, "key 'seed': expected a whole number in [0, 18446744073709551615]");
    r.o.seed = j.at("seed").get<uint64_t>();
    r.o.threads = static_cast<int>(RunInt(j, "threads", 1, MaxThreads(), p));
    r.o.checkpoint_every = RunInt(j, "checkpoint_every", 0, kMaxTrainSteps, p);
    r.o.tasks = j.at("tasks").get<std::vector<std::string>>();
    r.config = ParseConfig(r.o.method, j.at("config").dump(), p + ": config");
    // Values first (a bad one is named by its key), then the seal: a valid but edited value is refused.
    CheckJsonSeal(j, p);
    const std::string hash = j.at("dataset_hash").get<std::string>();
    if (HexDigest(FileHash(r.o.data)) != hash)
      Fail(r.o.data, "dataset changed since the run started (hash differs from " + p + ")");
  } catch (const nlohmann::json::exception& e) {
    std::string w = e.what();
    for (char& c : w)
      if (c == '\n') c = ' ';
    Fail(p, w);
  }
  r.o.out = dir;
  return r;
}

}  // namespace

void Train(const TrainOptions& in) {
  Resolved r;
  const bool resume = !in.resume.empty();
  std::unique_ptr<DirLock> lock;  // one writer per run directory, held to the end
  if (resume) {
    lock = std::make_unique<DirLock>(in.resume);
    r = ReadRunConfig(in.resume);
    r.o.quiet = in.quiet;
  } else {
    r.o = in;
    r.config = in.config_path.empty() ? DefaultConfig(in.method) : ParseConfig(in.method, ReadJsonText(in.config_path), in.config_path);
    if (in.out.empty()) Fail("--out", "a run directory is required");
    if (fs::exists(in.out) && !(fs::is_directory(in.out) && fs::is_empty(in.out)))
      Fail(in.out, "already exists and is not empty (use --resume " + in.out + " to continue it)");
    if (in.steps < 1 || in.steps > kMaxTrainSteps) Fail("--steps", "must be in [1, " + std::to_string(kMaxTrainSteps) + "]");
    if (in.threads < 1 || in.threads > MaxThreads())
      Fail("--threads", "must be in [1, " + std::to_string(MaxThreads()) + "] (4 per hardware thread)");
    if (in.checkpoint_every < 0 || in.checkpoint_every > kMaxTrainSteps)
      Fail("--checkpoint-every", "must be in [0, " + std::to_string(kMaxTrainSteps) + "]");
  }
  TrainOptions& o = r.o;
  std::vector<int> tasks;
  if (o.method == Method::kBc) {
    if (o.tasks.empty()) o.tasks = TaskNames();
    for (const auto& t : o.tasks) {
      const int i = TaskIndex(t);
      if (i < 0) Fail(resume ? in.resume + "/config.json: key 'tasks'" : "--tasks", "unknown task '" + Cite(t) + "'");
      tasks.push_back(i);
    }
  } else if (!o.tasks.empty()) {
    Fail(resume ? in.resume + "/config.json: key 'tasks'" : "--tasks", "only for --method bc");
  }
  // Where the config came from, for the errors about it.
  const std::string config_where =
      resume ? in.resume + "/config.json" : (o.config_path.empty() ? std::string("the default config") : o.config_path);
  if (o.obs == ObsKind::kRgb && r.config.common().noise_cond)
    Fail(config_where + ": key 'noise_cond'", "pixel models get no input noise to condition on");
  torch::set_num_threads(o.threads);
  TrainData td = LoadTrainData(o.data, o.method, o.obs);
  {  // Before any network is allocated: refuse a config this machine cannot hold.
    int64_t longest = 0;
    for (const auto& e : td.train) longest = std::max(longest, e.n);
    CheckMemory(EstimateTraining(r.config, o.obs, td.h, td.w, longest), config_where);
  }
  // The labels as the config asks (label_lead, then label_gain), once, before any per-task split.
  auto relabel = [&](std::vector<EpisodeData>* eps) {
    RelabelLead(eps, r.config.common().label_lead);
    RelabelGain(eps, r.config.common().label_gain, r.config.common().gain_near_m);
  };
  relabel(&td.train);
  if (r.config.common().glue_episodes && UsesPlay(o.method) && td.train.size() > 1) {
    EpisodeData all;
    all.name = "glued";
    for (auto& e : td.train) {
      all.state.insert(all.state.end(), e.state.begin(), e.state.end());
      all.actions.insert(all.actions.end(), e.actions.begin(), e.actions.end());
      all.n += e.n;
    }
    if (td.h == 0) td.train = {std::move(all)};
    else Fail(o.data, "glue_episodes: state observations only");
  }
  relabel(&td.val);
  if (o.method == Method::kBc)
    for (int t : tasks) {
      bool any = false;
      for (const auto& e : td.train) any = any || e.task == t;
      if (!any) Fail(o.data, "no training demos of task '" + TaskNames()[t] + "'");
    }
  if (!resume) {
    fs::create_directories(o.out);
    lock = std::make_unique<DirLock>(o.out);
    // Checked again under the lock: another pg-train may have started on it since.
    if (!fs::is_empty(o.out)) Fail(o.out, "already exists and is not empty (use --resume " + o.out + " to continue it)");
    nlohmann::ordered_json j;
    j["method"] = MethodName(o.method);
    j["obs"] = ObsName(o.obs);
    j["data"] = fs::absolute(o.data).string();
    j["dataset_hash"] = HexDigest(td.file_hash);
    j["dataset_kind"] = td.kind;
    j["action_labels"] = td.labelled > 0 ? "labels" : "actions";  // corrective play: the intended targets
    j["train_episodes"] = td.train.size();
    j["val_episodes"] = td.val.size();
    double mean_s, std_s;
    LengthStats(td.train, &mean_s, &std_s);
    j["train_episode_seconds_mean"] = mean_s;
    j["steps"] = o.steps;
    j["seed"] = o.seed;
    j["threads"] = o.threads;
    j["checkpoint_every"] = o.checkpoint_every;
    j["tasks"] = o.tasks;
    j["validation"] = in.validation_json.empty() ? nlohmann::ordered_json(nullptr)
                                                 : nlohmann::ordered_json::parse(in.validation_json);
    j["config_file"] = o.config_path.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.config_path);
    j["git"] = GitHash();
    j["torch_threads"] = torch::get_num_threads();
    j["config"] = nlohmann::ordered_json::parse(ConfigJson(r.config));
    WriteFileAtomic(o.out + "/config.json", SealJson(std::move(j)));  // + content_hash
  }
  const std::string base = std::string("pg-train ") + MethodName(o.method);
  if (o.method != Method::kBc) {
    TrainOne(Job{o.out, base, -1, o.seed}, r.config, o.obs, td, td.train, td.val, o.steps, o.checkpoint_every, o.quiet, in);
    return;
  }
  for (size_t i = 0; i < tasks.size(); ++i) {
    const int t = tasks[i];
    std::vector<EpisodeData> tr, va;
    for (const auto& e : td.train)
      if (e.task == t) tr.push_back(e);
    for (const auto& e : td.val)
      if (e.task == t) va.push_back(e);
    Rng seeds(o.seed);
    for (int k = 0; k <= t; ++k) seeds.NextU64();
    Job job{o.out + "/" + TaskNames()[t],
            base + " " + TaskNames()[t] + " (" + std::to_string(i + 1) + "/" + std::to_string(tasks.size()) + ")", t,
            seeds.NextU64()};
    TrainOne(job, r.config, o.obs, td, tr, va, o.steps, o.checkpoint_every, o.quiet, in);
  }
}

}  // namespace pg::learning
