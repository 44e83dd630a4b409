// learning_bench: ms per training update of Play-LMP, Play-GCBC and BC at the default size on state
// observations (the default batch, windows of kappa 48) with the policy's products in float32 and in
// bfloat16 (config key bf16 1 and 2; for LMP also its plan nets, plan_bf16 1 and 2), the same
// network in Python (benchmarks/pg_models.py under /usr/bin/python3, torch.optim.Adam) timed in the
// same run, and one policy step at batch 1.
// Usage: learning_bench [--threads T] [--steps N] (--help).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "learning/config.h"
#include "learning/model_io.h"
#include "learning/nets.h"
#include "learning/optim.h"
#include "learning/policies.h"

using namespace pg;
using namespace pg::learning;

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

NetSpec Spec(Method m, int bf16, int plan_bf16 = 0) {
  NetSpec s;
  s.config = DefaultConfig(m);
  s.config.common().bf16 = bf16;
  s.config.lmp.plan_bf16 = plan_bf16;
  const int F = FeatureDim(s.config.common());
  s.norm.mean.assign(F, 0.0f);
  s.norm.std.assign(F, 1.0f);
  s.range = ComputeActionRange({}, s.config.common());
  return s;
}

// One update of the default config (MLP policy: policy_frames steps per window, recognition over
// recog_frames frames) with random inputs of the batch's shapes.
double CppStep(Method m, int steps, int kappa, int bf16, int plan_bf16 = 0) {
  const NetSpec spec = Spec(m, bf16, plan_bf16);
  const CommonConfig& c = spec.config.common();
  Net net(spec);
  Rng rng(1);
  net->Init(rng);
  Adam opt(net, c);
  Batch b;
  const int B = c.batch, F = FeatureDim(c);
  const int P = c.policy_frames > 0 ? c.policy_frames : kappa - 1;
  b.states = torch::randn({B, P, F});
  b.actions = torch::rand({B, P, kActionDim}) * 2 - 1;
  b.start = torch::randn({B, 1, F});
  b.goal = torch::randn({B, 1, F});
  if (m == Method::kLmp) b.recog = torch::randn({B, static_cast<int>(RecogOffsets(spec, kappa).size()), F});
  const torch::Tensor eps = torch::randn({B, m == Method::kLmp ? spec.config.lmp.z_dim : 1});
  std::vector<double> t;
  for (int i = 0; i < steps + 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    TrainStep(net, opt, b, eps, c.grad_clip);
    if (i >= 3) t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return Median(t);
}

double PythonStep(Method m, int steps, int threads, int kappa, const std::string& script) {
  AnyConfig c = DefaultConfig(m);
  std::string json = ConfigJson(c);
  std::string flat;
  for (char ch : json)
    if (ch != '\n') flat += ch;
  const std::string cmd = "/usr/bin/python3 " + script + " bench " + MethodName(m) + " '" + flat + "' --steps " +
                          std::to_string(steps) + " --threads " + std::to_string(threads) + " --batch " +
                          std::to_string(c.common().batch) + " --kappa " + std::to_string(kappa);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return NAN;
  char buf[512];
  std::string out;
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  const size_t at = out.find("median ");
  return at == std::string::npos ? NAN : std::atof(out.c_str() + at + 7);
}

double PolicyStep(Method m, int n, int bf16) {
  const std::string dir = std::filesystem::temp_directory_path() / ("pg_bench_policy_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  Net net(Spec(m, bf16));
  Rng rng(2);
  net->Init(rng);
  SaveNet(dir, net, -1);
  auto p = LoadPolicies(dir)->Make();
  std::filesystem::remove_all(dir);
  rollout::Goal g;
  g.has_obs = true;
  g.obs.state[2] = 0.6;
  p->Reset(g, 1);
  rollout::Observation o;
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    o.state[0] = 0.001 * i;
    const auto t0 = std::chrono::steady_clock::now();
    p->Act(o);
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  double mean = 0;
  for (double x : t) mean += x;
  std::printf("policy step at batch 1 (%s default, bf16 %d): median %.3f ms, mean %.3f ms over %d steps\n",
              MethodName(m), bf16, Median(t), mean / n, n);
  return Median(t);
}

}  // namespace

int main(int argc, char** argv) {
  if (!std::getenv("OMP_WAIT_POLICY")) {  // as pg-train does (apps/pg_train.cpp)
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);
  }
  int threads = 2, steps = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("learning_bench: ms per training update of Play-LMP, Play-GCBC and BC at the default size (C++),\n"
                  "the same network in Python, and one policy step at batch 1.\n"
                  "Usage: learning_bench [--threads T (default 2)] [--steps N (default 20, updates timed)]\n");
      return 0;
    }
    if ((a == "--threads" || a == "--steps") && i + 1 < argc) {
      const std::string v = argv[++i];
      const bool digits = !v.empty() && v.size() < 7 && std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; });
      const int n = digits ? std::atoi(v.c_str()) : 0;
      if (n < 1) {
        std::fprintf(stderr, "learning_bench: %s: '%s' is not a whole number >= 1\n", a.c_str(), v.c_str());
        return 2;
      }
      (a == "--threads" ? threads : steps) = n;
      continue;
    }
    std::fprintf(stderr, "learning_bench: unknown or incomplete argument '%s' (--help)\n", a.c_str());
    return 2;
  }
  torch::set_num_threads(threads);
  const std::string script = PG_SOURCE_DIR "/benchmarks/pg_models.py";
  const int kappa = 48;
  std::printf("training update, state obs, default config (batch %d, MLP policy, %d policy step(s) per window), "
              "%d threads, median of %d updates\n", DefaultConfig(Method::kLmp).common().batch,
              DefaultConfig(Method::kLmp).common().policy_frames, threads, steps);
  for (Method m : {Method::kLmp, Method::kGcbc, Method::kBc}) {
    const int def = DefaultConfig(m).common().bf16;
    for (int bf16 : {0, 1, 2}) {
      const double cpp = CppStep(m, steps, kappa, bf16);
      std::printf("%-5s C++ %8.2f ms per update (bf16 %d%s; width %d)\n", MethodName(m), cpp, bf16,
                  bf16 == def ? ", the default" : "", DefaultConfig(m).common().policy_hidden);
      std::fflush(stdout);
    }
    if (m != Method::kLmp) continue;
    // LMP's plan recognition and proposal in bfloat16 too (config key plan_bf16), beside the
    // default policy.
    for (int pb : {1, 2}) {
      const double cpp = CppStep(m, steps, kappa, def, pb);
      std::printf("%-5s C++ %8.2f ms per update (bf16 %d, plan_bf16 %d)\n", MethodName(m), cpp, def, pb);
      std::fflush(stdout);
    }
  }
  // The same network in Python (benchmarks/pg_models.py) on its whole-window layout, as a check
  // that the kernels are the same: Python times every step of a kappa window (more work).
  const double py = PythonStep(Method::kGcbc, steps, threads, kappa, script);
  std::printf("gcbc  Python whole-window (%d steps x batch) %8.2f ms per update\n", kappa, py);
  torch::set_num_threads(1);
  for (Method m : {Method::kLmp, Method::kGcbc})
    for (int bf16 : {0, 2}) PolicyStep(m, 2000, bf16);
  return 0;
}
