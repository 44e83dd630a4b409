// pg-plot: the paper's figures that combine several runs.
//   pg-plot latent   --model LMP_DIR --play play.h5 --tasks expert.h5 --out DIR   (Fig. 6)
//   pg-plot ablation --eval 30=DIR 60=DIR ... --out FILE.png                      (Fig. 5)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "core/error.h"
#include "core/json_file.h"
#include "eval/evaluate.h"
#include "eval/tsne.h"
#include "learning/latent.h"

namespace pg {
namespace {

// summary.csv: a regular file of at most 64 MiB.
std::string ReadText(const std::string& path) { return ReadRegularFile(path, size_t{64} << 20); }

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

// A finite number written as a number ("1e3", "0.5"), nothing after it; else nullopt-like false.
bool ParseNumber(const std::string& text, double* v) {
  if (text.empty() || text.find_first_of("xX \t\r\n") != std::string::npos) return false;
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*v);
}

// summary.csv rows at perturbation 0: method label -> success. `labels`: only methods trained with
// those labels ("unlabeled" = play, "labeled" = expert demos); empty = all. The whole file is
// checked (header, every row's column count and numbers, the final newline): a truncated or edited
// file is refused naming the line, not drawn.
std::map<std::string, double> ReadSummary(const std::string& dir, const std::string& labels = "") {
  const std::string path = dir + "/summary.csv";
  const std::string text = ReadText(path);
  const std::string header = text.substr(0, text.find('\n'));
  if (header.rfind("method,label,labels,input,perturb_m,models,rollouts,success,", 0) != 0)
    Fail(path + ":1", "not a pg-eval summary.csv (header '" + Cite(header) + "')");
  size_t columns = 1;
  for (char c : header) columns += c == ',';
  if (text.empty() || text.back() != '\n') Fail(path, "truncated (no newline at the end of the last row)");
  std::map<std::string, double> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  int n = 1, rows = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string at = path + ":" + std::to_string(n);
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (f.size() != columns)
      Fail(at, "expected " + std::to_string(columns) + " columns, got " + std::to_string(f.size()) + " (truncated?)");
    double level = 0, success = 0;
    if (!ParseNumber(f[4], &level) || level < 0) Fail(at, "column perturb_m: '" + Cite(f[4]) + "' is not a level in m");
    if (!ParseNumber(f[7], &success) || success < 0 || success > 1)
      Fail(at, "column success: '" + Cite(f[7]) + "' is not a success rate in [0, 1]");
    if (f[2] != "unlabeled" && f[2] != "labeled" && f[2] != "none")
      Fail(at, "column labels: '" + Cite(f[2]) + "' is not unlabeled, labeled or none");
    ++rows;
    if (level == 0 && (labels.empty() || f[2] == labels)) {
      if (out.count(f[1])) Fail(at, "method '" + Cite(f[1]) + "' appears twice at perturbation 0");
      out[f[1]] = success;
    }
  }
  if (rows == 0) Fail(path, "no rows (truncated?)");
  return out;
}

int Ablation(const std::vector<std::string>& evals, const std::vector<std::string>& experts, const std::string& out) {
  std::map<std::string, std::vector<std::pair<double, double>>> pts;
  std::map<double, std::string> seen;
  for (const auto& e : evals) {
    const size_t eq = e.find('=');
    if (eq == std::string::npos) Fail("--eval", "expected MINUTES=DIR, got '" + Cite(e) + "'");
    double minutes = 0;
    if (!ParseNumber(e.substr(0, eq), &minutes) || minutes <= 0 || minutes > 1e6)
      Fail("--eval", "'" + Cite(e) + "': MINUTES must be a finite number of minutes in (0, 1000000]");
    if (seen.count(minutes))
      Fail("--eval", "'" + Cite(e) + "': " + Cite(e.substr(0, eq)) + " minutes is given twice (also by '" +
                         Cite(seen[minutes]) + "')");
    seen[minutes] = e;
    const auto play = ReadSummary(e.substr(eq + 1), "unlabeled");
    if (play.empty())
      Fail(e.substr(eq + 1) + "/summary.csv", "no play-trained method (labels 'unlabeled') at perturbation 0: not an "
                                              "evaluation of Play-LMP / Play-GCBC models");
    for (const auto& [label, v] : play) pts[label].push_back({minutes, v});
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
  latent->add_option("--windows", windows, "Random play windows")->capture_default_str()->check(apps::Int(1, 20000));
  latent->add_option("--seed", seed, "Seed of the windows and of t-SNE")->capture_default_str()->check(apps::Seed());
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
