#include "learning/latent.h"

#include "core/error.h"
#include "core/rng.h"
#include "learning/model_io.h"
#include "learning/nets.h"

namespace pg::learning {
namespace {

void Embed(Net& net, const std::vector<EpisodeData>& eps, const std::vector<Window>& ws, const std::string& label_or_task,
           LatentPoints* out) {
  for (const Window& w : ws) {
    const Batch b = MakeBatch(eps, {w}, {{0}}, RecogOffsets(net->spec(), w.length), false, net->spec());
    torch::Tensor mu, logvar;
    net->Recognize(net->Features(b.recog, b.recog_images), &mu, &logvar);
    mu = mu.to(torch::kDouble).contiguous();
    out->dim = static_cast<int>(mu.size(1));
    const double* p = mu.data_ptr<double>();
    out->z.insert(out->z.end(), p, p + out->dim);
    out->label.push_back(label_or_task.empty() ? TaskNames().at(eps[w.episode].task) : label_or_task);
  }
}

}  // namespace

LatentPoints EmbedPlans(const std::string& model_dir, const std::string& play_path, int windows, uint64_t seed,
                        const std::string& expert_path) {
  torch::NoGradGuard no_grad;
  Net net = LoadNet(model_dir);
  if (net->spec().method() != Method::kLmp) Fail(model_dir, "the latent plan space needs a Play-LMP model (method lmp)");
  if (net->spec().obs != ObsKind::kState) Fail(model_dir, "latent embedding is implemented for state models");
  LatentPoints out;
  const TrainData play = LoadTrainData(play_path, Method::kLmp, ObsKind::kState);
  std::vector<int64_t> lengths;
  for (const auto& e : play.train) lengths.push_back(e.n);
  const CommonConfig& c = net->spec().config.common();
  const WindowSampler sampler(lengths, c.kappa_low, c.kappa_high);
  Rng rng(seed);
  std::vector<Window> ws;
  for (int i = 0; i < windows; ++i) ws.push_back(sampler.Draw(rng, sampler.DrawKappa(rng)));
  Embed(net, play.train, ws, "play", &out);
  const TrainData expert = LoadTrainData(expert_path, Method::kMtbc, ObsKind::kState);
  if (expert.val.empty()) Fail(expert_path, "/mask/val: no validation demos to embed");
  std::vector<Window> demos;
  for (size_t i = 0; i < expert.val.size(); ++i) demos.push_back({static_cast<int>(i), 0, static_cast<int>(expert.val[i].n)});
  Embed(net, expert.val, demos, "", &out);
  return out;
}

}  // namespace pg::learning
