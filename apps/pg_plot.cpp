// pg-plot: the paper's figures that combine several runs.
//   pg-plot latent   --model LMP_DIR --play play.h5 --tasks expert.h5 --out DIR   (Fig. 6)
//   pg-plot ablation --eval 30=DIR 60=DIR ... --out FILE.png                      (Fig. 5)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "core/error.h"
#include "eval/evaluate.h"
#include "eval/tsne.h"
#include "learning/latent.h"

namespace pg {
namespace {

std::string ReadText(const std::string& path) { return ReadFileText(path); }

int Latent(const std::string& model, const std::string& play, const std::string& expert, int windows, uint64_t seed,
           const std::string& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) Fail(out, "cannot create the output directory (" + ec.message() + ")");
  const learning::LatentPoints pts = learning::EmbedPlans(model, play, windows, seed, expert);
  eval::TsneOptions o;
  o.seed = seed;
  const auto xy = eval::Tsne(pts.z, pts.dim, o);
  std::string csv = "label,x,y\n";
  char buf[96];
  for (size_t i = 0; i < xy.size(); ++i) {
    std::snprintf(buf, sizeof buf, ",%.9g,%.9g\n", xy[i][0], xy[i][1]);
    csv += pts.label[i] + buf;
  }
  const auto png = eval::PlotLatent(xy, pts.label);
  WriteFileAtomic(out + "/latent.csv", csv);
  WriteFileAtomic(out + "/latent.png", std::string(png.begin(), png.end()));
  WriteFileAtomic(out + "/latent_config.json", "{\"command\": \"pg-plot latent\", \"model\": " + JsonString(model) +
                                                   ", \"play\": " + JsonString(play) + ", \"tasks\": " + JsonString(expert) +
                                                   ", \"windows\": " + std::to_string(windows) + ", \"seed\": " +
                                                   std::to_string(seed) + ", \"git\": " + JsonString(GitHash()) + "}\n");
  std::printf("wrote %s/latent.png: %zu points (%d play windows), z of %d dimensions\n", out.c_str(), xy.size(), windows, pts.dim);
  return 0;
}

// summary.csv rows at perturbation 0: method label -> success. `labels`: only methods trained with
// those labels ("unlabeled" = play, "labeled" = expert demos); empty = all.
std::map<std::string, double> ReadSummary(const std::string& dir, const std::string& labels = "") {
  std::map<std::string, double> out;
  std::istringstream in(ReadText(dir + "/summary.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() < 8) Fail(dir + "/summary.csv", "malformed row");
    if (std::stod(f[4]) == 0 && (labels.empty() || f[2] == labels)) out[f[1]] = std::stod(f[7]);
  }
  return out;
}

int Ablation(const std::vector<std::string>& evals, const std::vector<std::string>& experts, const std::string& out) {
  std::map<std::string, std::vector<std::pair<double, double>>> pts;
  for (const auto& e : evals) {
    const size_t eq = e.find('=');
    if (eq == std::string::npos) Fail("--eval", "expected MINUTES=DIR, got '" + e + "'");
    const double minutes = std::stod(e.substr(0, eq));
    for (const auto& [label, v] : ReadSummary(e.substr(eq + 1), "unlabeled")) pts[label].push_back({minutes, v});
  }
  std::map<std::string, double> lines;
  for (const auto& d : experts)
    for (const auto& [label, v] : ReadSummary(d, "labeled")) lines[label + " (expert data)"] = v;
  const auto png = eval::PlotAblation(pts, lines);
  WriteFileAtomic(out, std::string(png.begin(), png.end()));
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

int PlotMain(int argc, char** argv) {
  CLI::App app{"pg-plot: figures over several runs: the latent plan space of a Play-LMP model (t-SNE of plan\n"
               "recognition means of play windows and validation demos, Fig. 6), and the data ablation (success\n"
               "against minutes of play, Fig. 5)."};
  app.require_subcommand(1);
  std::string model, play, expert, out;
  int windows = 512;
  uint64_t seed = 0;
  auto* latent = app.add_subcommand("latent", "t-SNE map of the latent plan space");
  latent->add_option("--model", model, "Play-LMP run directory (pg-train --method lmp)")->required();
  latent->add_option("--play", play, "Play dataset the windows are drawn from")->required();
  latent->add_option("--tasks", expert, "Expert set whose validation demos are embedded")->required();
  latent->add_option("--windows", windows, "Random play windows")->capture_default_str()->check(CLI::Range(1, 20000));
  latent->add_option("--seed", seed, "Seed of the windows and of t-SNE")->capture_default_str();
  latent->add_option("--out", out, "Output directory")->required();
  std::vector<std::string> evals, experts;
  std::string png;
  auto* ablation = app.add_subcommand("ablation", "success against minutes of play");
  ablation->add_option("--eval", evals, "MINUTES=DIR: pg-eval output of models trained on that much play")->required();
  ablation->add_option("--expert", experts, "pg-eval output of expert-trained models (drawn as lines)");
  ablation->add_option("--out", png, "Output PNG")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-plot");
  }
  if (*latent) return Latent(model, play, expert, windows, seed, out);
  return Ablation(evals, experts, png);
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-plot", pg::PlotMain, argc, argv); }
