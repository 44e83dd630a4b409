// learning_bench: ms per training step of Play-LMP and Play-GCBC at the default size on state
// observations (batch 64, kappa 48 = the middle of the default window range), the same models in
// Python (benchmarks/pg_models.py under /usr/bin/python3, torch.optim.Adam) timed in the same run,
// and one policy step at batch 1. Usage: learning_bench [--threads T] [--steps N]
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

NetSpec Spec(Method m) {
  NetSpec s;
  s.config = DefaultConfig(m);
  s.norm.mean.assign(kStateDim, 0.0f);
  s.norm.std.assign(kStateDim, 1.0f);
  return s;
}

double CppStep(Method m, int steps, int kappa) {
  const NetSpec spec = Spec(m);
  const CommonConfig& c = spec.config.common();
  Net net(spec);
  Rng rng(1);
  net->Init(rng);
  Adam opt(net, c);
  Batch b;
  const int B = c.batch;
  b.states = torch::randn({B, kappa, kStateDim});
  b.actions = torch::rand({B, kappa, kActionDim}) * 2 - 1;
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

double PolicyStep(int n) {
  const std::string dir = std::filesystem::temp_directory_path() / ("pg_bench_policy_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  Net net(Spec(Method::kLmp));
  Rng rng(2);
  net->Init(rng);
  SaveModel(dir, net, -1);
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
  std::printf("policy step at batch 1 (lmp default, replan every 32): median %.3f ms, mean %.3f ms over %d steps\n",
              Median(t), mean / n, n);
  return Median(t);
}

}  // namespace

int main(int argc, char** argv) {
  if (!std::getenv("OMP_WAIT_POLICY")) {  // as pg-train does (apps/pg_train.cpp)
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);
  }
  int threads = 2, steps = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--threads") threads = std::atoi(argv[i + 1]);
    if (std::string(argv[i]) == "--steps") steps = std::atoi(argv[i + 1]);
  }
  torch::set_num_threads(threads);
  const std::string script = PG_SOURCE_DIR "/benchmarks/pg_models.py";
  const int kappa = 48;
  std::printf("training step, state obs, default size, batch 64, kappa %d, %d threads, median of %d steps\n", kappa,
              threads, steps);
  for (Method m : {Method::kLmp, Method::kGcbc}) {
    const double cpp = CppStep(m, steps, kappa);
    const double py = PythonStep(m, steps, threads, kappa, script);
    std::printf("%-5s C++ %8.2f ms   Python %8.2f ms   C++/Python %.2f\n", MethodName(m), cpp, py, cpp / py);
    std::fflush(stdout);
  }
  torch::set_num_threads(1);
  PolicyStep(2000);
  return 0;
}
