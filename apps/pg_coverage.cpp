// pg-coverage: interaction-space coverage of datasets against collection time (the paper's
// appendix "Coverage Analysis of Interaction Space"; quantization in dataset/coverage.h).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "dataset/dataset.h"
#include "core/error.h"
#include "dataset/coverage.h"
#include "tasks/events.h"

namespace pg {
namespace {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// --tasks: events per task in each dataset (tasks/events.h), as a table and DIR/tasks.csv.
int TaskEvents(const std::vector<std::string>& files, const std::string& out, double minutes,
               const tasks::EventOptions& opt) {
  std::string csv = "dataset,task,events,minutes,events_per_hour\n";
  for (const std::string& f : files) {
    dataset::DatasetReader reader(f);
    const double hz = reader.info().control_hz;
    const int64_t limit = minutes > 0 ? static_cast<int64_t>(std::llround(minutes * 60 * hz)) : reader.total();
    tasks::EventCounts counts;
    apps::Progress progress("pg-coverage --tasks " + f, std::min(limit, reader.total()), "steps");
    for (const std::string& name : reader.episode_names()) {
      if (counts.steps >= limit) break;
      const dataset::Episode e = reader.Read(name);
      const int64_t n = std::min(e.num_samples, limit - counts.steps);
      std::vector<tasks::Snapshot> steps(n);
      for (int64_t t = 0; t < n; ++t) {
        for (int k = 0; k < dataset::kObsCols; ++k) steps[t].obs[k] = e.obs_state[t * dataset::kObsCols + k];
        for (int k = 0; k < dataset::kLightCols; ++k) steps[t].lights[k] = e.lights[t * dataset::kLightCols + k];
      }
      counts.Add(tasks::FindEvents(steps, opt), n);
      progress.Update(counts.steps);
    }
    progress.Finish();
    const double mins = counts.steps / hz / 60;
    std::printf("%s: %s, %.1f minutes; window <= %d steps (starts every %d), hits <= %d steps apart merged\n",
                f.c_str(), reader.info().kind.c_str(), mins, opt.max_window_steps, opt.start_stride, opt.merge_gap_steps);
    std::printf("%-18s %8s %10s\n", "task", "events", "per hour");
    int64_t below = 0;
    for (tasks::Task t : tasks::AllTasks()) {
      const int64_t ev = counts.events[static_cast<int>(t)];
      const double per_hour = mins > 0 ? ev * 60.0 / mins : 0;
      below += per_hour < 10;
      std::printf("%-18s %8lld %10.1f\n", tasks::Name(t), static_cast<long long>(ev), per_hour);
      char buf[96];
      std::snprintf(buf, sizeof buf, ",%lld,%.4f,%.2f\n", static_cast<long long>(ev), mins, per_hour);
      csv += CsvField(f) + "," + tasks::Name(t) + buf;
    }
    std::printf("tasks below 10 events per hour: %lld\n", static_cast<long long>(below));
  }
  if (!out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) Fail(out, "cannot create the output directory: " + ec.message());
    apps::WriteFileAtomic(out + "/tasks.csv", csv);
    std::string cfg = "{\"command\": \"pg-coverage --tasks\", \"datasets\": [";
    for (size_t i = 0; i < files.size(); ++i) cfg += (i ? ", " : "") + apps::JsonString(files[i]);
    char buf[200];
    std::snprintf(buf, sizeof buf, "], \"minutes\": %.17g, \"max_window_steps\": %d, \"start_stride\": %d, "
                  "\"merge_gap_steps\": %d", minutes, opt.max_window_steps, opt.start_stride, opt.merge_gap_steps);
    cfg += buf;
    cfg += ", \"git\": " + apps::JsonString(apps::GitHash()) + "}\n";
    apps::WriteFileAtomic(out + "/tasks_config.json", cfg);
    std::printf("wrote %s/tasks.csv\n", out.c_str());
  }
  return 0;
}

int CoverageMain(int argc, char** argv) {
  std::vector<std::string> files;
  std::string out;
  double minutes = 0;
  double every = 30;
  CLI::App app{"pg-coverage: interaction-space coverage of datasets against collection time.\n"
               "The 11 object dimensions of the observation (block position and Euler angles, door,\n"
               "drawer, three buttons) are quantized into 10 bins each over fixed ranges (block x\n"
               "[-0.55, 0.55], y [-0.45, 0.35], z [0.35, 1.0] m, clamped; angles [-pi, pi]; the five\n"
               "articulations [0, 1]); each dataset's episodes are walked in collection order counting\n"
               "distinct cells. Writes DIR/coverage.csv (dataset, kind, minutes, cells) and\n"
               "DIR/coverage.png, and prints a summary (cells at equal collection time).\n"
               "--tasks instead counts, per task, the events in each dataset: windows (i, j) of one\n"
               "episode, 1 <= j - i <= --window steps, i every --stride steps, whose start and end pass\n"
               "the task's checker (the end as the goal); hit end steps at most --merge steps apart are\n"
               "one event. Prints a table (events, events per hour) and, with --out, writes DIR/tasks.csv."};
  bool task_events = false;
  tasks::EventOptions opt;
  app.add_option("datasets", files, "Dataset files (.h5) written by the collection tools")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "Output directory (created if missing; required unless --tasks)");
  app.add_flag("--tasks", task_events, "Count task events per dataset instead of interaction-space cells");
  app.add_option("--window", opt.max_window_steps, "--tasks: longest window in control steps")
      ->capture_default_str()->check(apps::Int(1, 100000));
  app.add_option("--stride", opt.start_stride, "--tasks: control steps between window starts")
      ->capture_default_str()->check(apps::Int(1, 100000));
  app.add_option("--merge", opt.merge_gap_steps, "--tasks: hits at most this many steps apart are one event")
      ->capture_default_str()->check(apps::Int(0, 100000));
  app.add_option("--minutes", minutes, "Truncate every dataset at this much collection time (0 = no limit)")
      ->capture_default_str()->check(apps::Num(0, 1e7));
  app.add_option("--every", every, "Seconds of collection time between CSV rows / plot points")
      ->capture_default_str()->check(apps::Num(0.1, 1e9));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-coverage");
  }
  if (task_events) return TaskEvents(files, out, minutes, opt);
  if (out.empty()) Fail("--out", "required (the output directory)");

  std::vector<std::unique_ptr<dataset::DatasetReader>> readers;
  std::vector<dataset::CoverageCurve> curves;
  for (const std::string& f : files) {
    readers.push_back(std::make_unique<dataset::DatasetReader>(f));
    curves.push_back(dataset::ComputeCoverage(*readers.back(), every, minutes > 0 ? minutes : std::numeric_limits<double>::infinity()));
  }

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) Fail(out, "cannot create the output directory: " + ec.message());
  std::string csv = "dataset,kind,minutes,cells\n";
  char buf[96];
  for (const auto& c : curves)
    for (const auto& p : c.points) {
      std::snprintf(buf, sizeof buf, ",%.4f,%lld\n", p.minutes, static_cast<long long>(p.cells));
      csv += CsvField(c.path) + "," + c.kind + buf;
    }
  // The three files appear together or not at all (each written in full first, then renamed).
  FileGroup outputs;
  outputs.Add(out + "/coverage.csv", csv);
  const std::vector<uint8_t> png = dataset::PlotCoveragePng(curves);
  outputs.Add(out + "/coverage.png", std::string(png.begin(), png.end()));
  // The resolved run configuration, next to the results.
  std::string cfg = "{\"command\": \"pg-coverage\", \"datasets\": [";
  for (size_t i = 0; i < files.size(); ++i) {
    cfg += (i ? ", " : "") + apps::JsonString(files[i]);
  }
  std::snprintf(buf, sizeof buf, "], \"minutes\": %.17g, \"every_s\": %.17g, \"bins\": 10", minutes, every);
  cfg += buf;
  cfg += ", \"git\": " + apps::JsonString(apps::GitHash()) + "}\n";
  outputs.Add(out + "/config.json", cfg);
  outputs.Commit();

  // Summary at equal collection time: the shortest dataset's.
  double common = std::numeric_limits<double>::infinity();
  size_t width = 7;
  for (const auto& c : curves) {
    common = std::min(common, c.minutes);
    width = std::max(width, c.label.size());
  }
  // Cells at exactly T: the end of a curve, a point on it, or a second, truncated walk.
  std::vector<int64_t> at_common;
  for (size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    bool exact = false;
    for (const auto& p : c.points) exact = exact || std::fabs(p.minutes - common) < 1e-9;
    at_common.push_back(exact ? dataset::CellsAt(c, common) : dataset::ComputeCoverage(*readers[i], every, common).cells);
  }
  const int64_t ref = at_common[0];
  std::printf("%-*s  %-6s  %8s  %9s  %8s  %9s  %8s\n", static_cast<int>(width), "dataset", "kind", "minutes", "samples",
              "cells", "cells@T", "ratio@T");
  for (size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    const int64_t at = at_common[i];
    std::printf("%-*s  %-6s  %8.1f  %9lld  %8lld  %9lld  %8s\n", static_cast<int>(width), c.label.c_str(), c.kind.c_str(),
                c.minutes, static_cast<long long>(c.samples), static_cast<long long>(c.cells), static_cast<long long>(at),
                ref > 0 ? (std::snprintf(buf, sizeof buf, "%.2f", double(at) / ref), buf) : "-");
  }
  std::printf("T = %.2f min (the shortest dataset); ratio@T = cells@T / cells@T of %s\n"
              "wrote %s/coverage.csv and %s/coverage.png\n",
              common, curves[0].label.c_str(), out.c_str(), out.c_str());
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-coverage", pg::CoverageMain, argc, argv); }
