#include "eval/evaluate.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/hash.h"
#include "core/json.h"
#include "rollout/agents.h"
#include "rollout/parallel.h"
#include "rollout/seeds.h"

namespace pg::eval {
namespace {

std::string Num(double v) { return ExactNumber(v); }

std::string Short(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string Pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100 * v);
  return b;
}

// Student t 0.975 quantiles for 1..30 degrees of freedom.
double T975(int df) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  return df <= 0 ? 0 : df <= 30 ? t[df - 1] : 1.96;
}

}  // namespace

std::vector<Job> MakeJobs(size_t levels, size_t models, size_t instances) {
  std::vector<Job> jobs;
  jobs.reserve(levels * models * instances);
  for (size_t l = 0; l < levels; ++l)
    for (size_t m = 0; m < models; ++m)
      for (size_t i = 0; i < instances; ++i) jobs.push_back({static_cast<int>(l), static_cast<int>(m), static_cast<int>(i)});
  return jobs;
}

rollout::EpisodeSpec MakeSpec(const TaskInstance& inst, const ModelInfo& m, double level, const EvalOptions& o) {
  rollout::EpisodeSpec spec;
  const uint64_t s = rollout::SubSeed(o.seed, static_cast<uint64_t>(inst.task), static_cast<uint64_t>(inst.index));
  spec.name = m.dir + " " + tasks::Name(inst.task) + "/" + inst.demo;
  spec.start = inst.start;
  spec.task = static_cast<int>(inst.task);
  spec.goal.task = static_cast<int>(inst.task);
  spec.goal.has_obs = true;
  spec.goal.obs = inst.goal_obs;
  spec.check_goal = rollout::SnapshotOf(inst.goal_obs);
  spec.policy_seed = rollout::SubSeed(s, 1, 0);
  spec.perturb_m = level;
  spec.perturb_seed = rollout::SubSeed(s, 2, 0);  // the same for every model and level
  spec.horizon = o.horizon;
  spec.stop_on_success = o.stop_on_success;
  return spec;
}

std::vector<RolloutRecord> RunEvaluation(const std::shared_ptr<const scene::Model>& model,
                                         const std::vector<LoadedModel>& models,
                                         const std::vector<TaskInstance>& instances, const EvalOptions& o,
                                         const std::function<void(int64_t, int64_t)>& progress,
                                         const CameraFactory& make_camera) {
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards) Fail("--shard", "must be K/N with 0 <= K < N");
  if (o.horizon < 1) Fail("--horizon", "must be at least 1");
  const std::vector<Job> all = MakeJobs(o.levels.size(), models.size(), instances.size());
  std::vector<int64_t> mine;
  for (size_t j = 0; j < all.size(); ++j)
    if (static_cast<int>(j % o.shards) == o.shard) mine.push_back(static_cast<int64_t>(j));
  // A bc run directory holds one model per task and may have been trained on some tasks only:
  // every task of the instances is checked before any rollout runs (it failed mid-evaluation).
  for (const auto& m : models) {
    if (!m.factory || m.info.method != "bc") continue;
    const std::unique_ptr<rollout::Policy> p = m.factory->Make();
    std::set<int> seen;
    for (const auto& inst : instances) {
      if (!seen.insert(static_cast<int>(inst.task)).second) continue;
      const rollout::EpisodeSpec spec = MakeSpec(inst, m.info, 0.0, o);
      try {
        p->Reset(spec.goal, spec.policy_seed);
      } catch (const Error&) {
        Fail(m.info.dir, std::string("has no bc model of task ") + tasks::Name(inst.task) +
                             " (trained with --tasks without it?): evaluate it with --only, or train that task");
      }
    }
  }
  // Pixel models need an Env camera; the goal image is rendered from the demo's final state.
  int camera = 0;
  for (const auto& m : models)
    if (m.info.input == "rgb") camera = std::max(camera, m.info.image_size);
  struct Worker {
    std::unique_ptr<rollout::Env> env;
    std::vector<std::unique_ptr<rollout::Policy>> policies;  // per model (null: replay)
  };
  std::vector<RolloutRecord> out;
  out.reserve(mine.size());
  rollout::OrderedParallel(
      static_cast<int64_t>(mine.size()), o.threads, static_cast<int64_t>(mine.size()),
      [&] {
        Worker w;
        std::unique_ptr<rollout::ImageSource> cam;
        if (camera > 0) {
          if (!make_camera) Fail("evaluation", "pixel models need a camera");
          cam = make_camera(camera);
        }
        w.env = std::make_unique<rollout::Env>(model, std::move(cam));
        for (const auto& m : models) w.policies.push_back(m.factory ? m.factory->Make() : nullptr);
        return w;
      },
      [&](Worker& w, int64_t k, const std::atomic<bool>&) {
        const int64_t j = mine[k];
        const Job& job = all[j];
        const LoadedModel& m = models[job.model];
        const TaskInstance& inst = instances[job.instance];
        const rollout::EpisodeSpec spec = MakeSpec(inst, m.info, o.levels[job.level], o);
        std::unique_ptr<rollout::Policy> replay;
        rollout::Policy* policy = w.policies[job.model].get();
        if (!policy) {
          replay = std::make_unique<rollout::ReplayPolicy>(inst.demo_actions);
          policy = replay.get();
        }
        const rollout::EpisodeResult r = rollout::RunEpisode(w.env.get(), policy, spec);
        RolloutRecord rec;
        rec.job = j;
        rec.model = m.info.dir;
        rec.method = m.info.method;
        rec.task = tasks::Name(inst.task);
        rec.demo = inst.demo;
        rec.demo_index = inst.index;
        rec.perturb_m = o.levels[job.level];
        rec.seed = rollout::SubSeed(o.seed, static_cast<uint64_t>(inst.task), static_cast<uint64_t>(inst.index));
        rec.success = r.success;
        rec.success_end = r.success_end;
        rec.first_success = r.first_success;
        rec.steps = r.steps;
        rec.final_hash = r.final_hash;
        rec.perturb_achieved_m = r.perturb.achieved_m;
        rec.perturb_redraws = r.perturb.redraws;
        return rec;
      },
      [&](int64_t k, RolloutRecord&& r) {
        out.push_back(std::move(r));
        if (progress) progress(k + 1, static_cast<int64_t>(mine.size()));
      });
  return out;
}

namespace {
// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string CsvField(const std::string& f) {
  if (f.find_first_of(",\"\r\n") == std::string::npos) return f;
  std::string q = "\"";
  for (char c : f) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
// The rows of a CSV text (quoted fields may hold commas, quotes and line breaks); the line number
// where each row starts in `lines`.
std::vector<std::vector<std::string>> CsvRows(const std::string& text, std::vector<int>* lines, const std::string& where) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  int line = 1, row_line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"' && field.empty()) {
      quoted = any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !field.empty()) {
        row.push_back(field);
        rows.push_back(row);
        lines->push_back(row_line);
      }
      row.clear();
      field.clear();
      any = false;
      row_line = ++line;
    } else {
      field += c;
      any = true;
    }
  }
  if (quoted) Fail(where + ":" + std::to_string(row_line), "unterminated quoted field");
  if (any || !field.empty()) {
    row.push_back(field);
    rows.push_back(row);
    lines->push_back(row_line);
  }
  return rows;
}
}  // namespace

std::string RecordsCsv(const std::vector<RolloutRecord>& records) {
  std::string s = "job,model,method,task,demo,demo_index,perturb_m,seed,success,success_end,first_success,steps,"
                  "final_hash,perturb_achieved_m,perturb_redraws\n";
  for (const auto& r : records) {
    s += std::to_string(r.job) + "," + CsvField(r.model) + "," + CsvField(r.method) + "," + CsvField(r.task) + "," +
         CsvField(r.demo) + "," +
         std::to_string(r.demo_index) + "," + Num(r.perturb_m) + "," + std::to_string(r.seed) + "," +
         (r.success ? "1" : "0") + "," + (r.success_end ? "1" : "0") + "," + std::to_string(r.first_success) + "," +
         std::to_string(r.steps) + "," + HexDigest(r.final_hash) + "," + Num(r.perturb_achieved_m) + "," +
         std::to_string(r.perturb_redraws) + "\n";
  }
  return s;
}

std::vector<RolloutRecord> ParseRecordsCsv(const std::string& text, const std::string& where) {
  std::vector<RolloutRecord> out;
  std::vector<int> lines;
  const auto rows = CsvRows(text, &lines, where);
  if (rows.empty() || rows[0].size() < 3 || rows[0][0] != "job" || rows[0][1] != "model" || rows[0][2] != "method")
    Fail(where, "not a records.csv (header: " + text.substr(0, std::min<size_t>(text.find('\n'), 60)) + ")");
  for (size_t k = 1; k < rows.size(); ++k) {
    const std::vector<std::string>& f = rows[k];
    const int n = lines[k];
    const std::string at = where + ":" + std::to_string(n);
    if (f.size() != 15) Fail(at, "expected 15 columns, got " + std::to_string(f.size()));
    // Every field whole and in its range: a hand-edited success of 2, a NaN perturbation or a job
    // index with trailing text is refused naming the line and the column, not read as something else.
    static const char* const kCols[15] = {"job", "model", "method", "task", "demo", "demo_index", "perturb_m", "seed",
                                         "success", "success_end", "first_success", "steps", "final_hash",
                                         "perturb_achieved_m", "perturb_redraws"};
    auto bad = [&](int c, const std::string& want) -> void {
      Fail(at, std::string("column ") + kCols[c] + ": '" + Cite(f[static_cast<size_t>(c)]) + "' is not " + want);
    };
    auto whole = [&](int c, long long lo, long long hi) -> long long {
      const std::string& t = f[static_cast<size_t>(c)];
      const bool neg = !t.empty() && t[0] == '-';
      const std::string digits = neg ? t.substr(1) : t;
      if (digits.empty() || digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos ||
          (digits.size() > 1 && digits[0] == '0'))
        bad(c, "a whole number");
      const long long v = neg ? -std::stoll(digits) : std::stoll(digits);
      if (v < lo || v > hi) bad(c, "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return v;
    };
    auto real = [&](int c) -> double {
      const std::string& t = f[static_cast<size_t>(c)];
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v) || v < 0 || v > 1e3 ||
          t.find_first_of("xX ") != std::string::npos)
        bad(c, "a finite distance in m");
      return v;
    };
    auto flag = [&](int c) -> bool {
      if (f[static_cast<size_t>(c)] != "0" && f[static_cast<size_t>(c)] != "1") bad(c, "0 or 1");
      return f[static_cast<size_t>(c)] == "1";
    };
    RolloutRecord r;
    r.job = whole(0, 0, 999999999999999LL);
    r.model = f[1];
    r.method = f[2];
    r.task = f[3];
    r.demo = f[4];
    r.demo_index = static_cast<int>(whole(5, 0, 100000000));
    r.perturb_m = real(6);
    {
      const std::string& t = f[7];
      errno = 0;
      char* end = nullptr;
      r.seed = std::strtoull(t.c_str(), &end, 10);
      if (t.empty() || t[0] < '0' || t[0] > '9' || end != t.c_str() + t.size() || errno == ERANGE ||
          (t.size() > 1 && t[0] == '0'))
        bad(7, "a seed (a decimal whole number)");
    }
    r.success = flag(8);
    r.success_end = flag(9);
    r.first_success = whole(10, -1, 100000000);
    r.steps = whole(11, 0, 100000000);
    {
      const std::string& t = f[12];
      if (t.size() != 16 || t.find_first_not_of("0123456789abcdef") != std::string::npos) bad(12, "16 hex digits");
      r.final_hash = std::stoull(t, nullptr, 16);
    }
    r.perturb_achieved_m = real(13);
    r.perturb_redraws = static_cast<int>(whole(14, 0, 100000000));
    if (r.success != (r.first_success >= 0)) Fail(at, "columns success and first_success disagree");
    out.push_back(r);
  }
  return out;
}

std::vector<MethodSummary> Summarize(const std::vector<RolloutRecord>& records, const std::vector<ModelInfo>& models) {
  // Methods in first-seen model order; levels ascending.
  std::vector<std::string> methods;
  for (const auto& m : models)
    if (std::find(methods.begin(), methods.end(), m.method) == methods.end()) methods.push_back(m.method);
  std::set<double> levels;
  for (const auto& r : records) levels.insert(r.perturb_m);
  std::vector<MethodSummary> out;
  for (double level : levels)
    for (const std::string& method : methods) {
      MethodSummary s;
      s.method = method;
      s.perturb_m = level;
      for (const auto& m : models)
        if (m.method == method) {
          s.label = m.label;
          s.labels = m.labels;
          s.input = m.input;
          ++s.models;
        }
      // Per model (training seed): per-task rates, then their mean over tasks.
      std::map<std::string, std::map<std::string, std::pair<int64_t, int64_t>>> by_model;  // model -> task -> (ok, n)
      std::map<std::string, std::pair<int64_t, int64_t>> pooled, pooled_end;
      for (const auto& r : records) {
        if (r.method != method || r.perturb_m != level) continue;
        auto& c = by_model[r.model][r.task];
        c.first += r.success;
        c.second += 1;
        pooled[r.task].first += r.success;
        pooled[r.task].second += 1;
        pooled_end[r.task].first += r.success_end;
        pooled_end[r.task].second += 1;
        ++s.rollouts;
      }
      if (s.rollouts == 0) continue;
      double sum = 0, sum_end = 0;
      for (const auto& [task, c] : pooled) {
        s.per_task[task] = static_cast<double>(c.first) / c.second;
        s.per_task_n[task] = c.second;
        sum += s.per_task[task];
        sum_end += static_cast<double>(pooled_end[task].first) / pooled_end[task].second;
      }
      s.mean = sum / pooled.size();
      s.mean_end = sum_end / pooled.size();
      if (by_model.size() >= 2) {
        std::vector<double> means;
        for (const auto& [model, tasks_of] : by_model) {
          double ms = 0;
          for (const auto& [task, c] : tasks_of) ms += static_cast<double>(c.first) / c.second;
          means.push_back(ms / tasks_of.size());
        }
        double mu = 0, var = 0;
        for (double v : means) mu += v;
        mu /= means.size();
        for (double v : means) var += (v - mu) * (v - mu);
        var /= (means.size() - 1);
        s.ci95 = T975(static_cast<int>(means.size()) - 1) * std::sqrt(var / means.size());
        s.ci_kind = "seeds";
      } else {
        // Wilson score interval of the pooled success rate, half-width, centred on the mean.
        const double n = static_cast<double>(s.rollouts), z = 1.96, p = s.mean;
        s.ci95 = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
        s.ci_kind = "rollouts";
      }
      out.push_back(std::move(s));
    }
  return out;
}

std::string ReportMarkdown(const std::vector<MethodSummary>& ss, const std::string& title) {
  std::ostringstream o;
  o << "# " << title << "\n\n";
  std::set<double> levels;
  for (const auto& s : ss) levels.insert(s.perturb_m);
  const double first = levels.empty() ? 0 : *levels.begin();
  o << "## 18-task success" << (first > 0 ? " (perturbation " + Short(first) + " m)" : "") << "\n\n";
  o << "| Method | training labels | input | success % | 95% CI | models | rollouts | success at end % |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : ss)
    if (s.perturb_m == first)
      o << "| " << s.label << " | " << s.labels << " | " << s.input << " | **" << Pct(s.mean) << "** | ± "
        << Pct(s.ci95) << " (" << s.ci_kind << ") | " << s.models << " | " << s.rollouts << " | " << Pct(s.mean_end) << " |\n";
  o << "\n## Per task (success %)\n\n| task |";
  std::vector<const MethodSummary*> at0;
  for (const auto& s : ss)
    if (s.perturb_m == first) at0.push_back(&s);
  for (auto* s : at0) o << " " << s->label << " |";
  o << "\n|---|";
  for (size_t i = 0; i < at0.size(); ++i) o << "---|";
  o << "\n";
  for (tasks::Task t : tasks::AllTasks()) {
    o << "| " << tasks::Name(t) << " |";
    for (auto* s : at0) {
      auto it = s->per_task.find(tasks::Name(t));
      o << " " << (it == s->per_task.end() ? "-" : Pct(it->second)) << " |";
    }
    o << "\n";
  }
  auto find = [&](const std::string& m) -> const MethodSummary* {
    for (auto* s : at0)
      if (s->method == m) return s;
    return nullptr;
  };
  const MethodSummary* lmp = find("lmp");
  for (const char* other : {"gcbc", "bc"}) {
    const MethodSummary* b = find(other);
    if (!lmp || !b) continue;
    o << "\n## Play-LMP − " << b->label << " per task (percentage points)\n\n| task | difference |\n|---|---|\n";
    for (tasks::Task t : tasks::AllTasks()) {
      auto a = lmp->per_task.find(tasks::Name(t));
      auto c = b->per_task.find(tasks::Name(t));
      if (a == lmp->per_task.end() || c == b->per_task.end()) continue;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%+.1f", 100 * (a->second - c->second));
      o << "| " << tasks::Name(t) << " | " << buf << " |\n";
    }
  }
  if (levels.size() > 1) {
    o << "\n## Success % against end-effector perturbation\n\n| method |";
    for (double l : levels) o << " " << Short(l) << " m |";
    o << "\n|---|";
    for (size_t i = 0; i < levels.size(); ++i) o << "---|";
    o << "\n";
    std::vector<std::string> methods;
    for (const auto& s : ss)
      if (std::find(methods.begin(), methods.end(), s.method) == methods.end()) methods.push_back(s.method);
    for (const auto& m : methods) {
      std::string label;
      for (const auto& s : ss)
        if (s.method == m) label = s.label;
      o << "| " << label << " |";
      for (double l : levels) {
        std::string v = "-";
        for (const auto& s : ss)
          if (s.method == m && s.perturb_m == l) v = Pct(s.mean);
        o << " " << v << " |";
      }
      o << "\n";
    }
  }
  return o.str();
}

std::string SummaryCsv(const std::vector<MethodSummary>& ss) {
  std::string s = "method,label,labels,input,perturb_m,models,rollouts,success,ci95,ci_kind,success_end";
  for (tasks::Task t : tasks::AllTasks()) s += std::string(",") + tasks::Name(t);
  s += "\n";
  for (const auto& m : ss) {
    s += m.method + "," + m.label + "," + m.labels + "," + m.input + "," + Num(m.perturb_m) + "," + std::to_string(m.models) +
         "," + std::to_string(m.rollouts) + "," + Num(m.mean) + "," + Num(m.ci95) + "," + m.ci_kind + "," + Num(m.mean_end);
    for (tasks::Task t : tasks::AllTasks()) {
      auto it = m.per_task.find(tasks::Name(t));
      s += "," + (it == m.per_task.end() ? std::string("") : Num(it->second));
    }
    s += "\n";
  }
  return s;
}

std::string ReportJson(const std::vector<MethodSummary>& ss, const std::vector<RolloutRecord>& records,
                       const std::string& config_json) {
  std::ostringstream o;
  o << "{\"config\": " << config_json << ",\n \"summary\": [";
  for (size_t i = 0; i < ss.size(); ++i) {
    const auto& m = ss[i];
    o << (i ? ",\n  " : "\n  ") << "{\"method\": " << JsonString(m.method) << ", \"label\": " << JsonString(m.label)
      << ", \"labels\": " << JsonString(m.labels) << ", \"input\": " << JsonString(m.input)
      << ", \"perturb_m\": " << Num(m.perturb_m) << ", \"models\": " << m.models << ", \"rollouts\": " << m.rollouts
      << ", \"success\": " << Num(m.mean) << ", \"ci95\": " << Num(m.ci95) << ", \"ci_kind\": " << JsonString(m.ci_kind)
      << ", \"success_end\": " << Num(m.mean_end) << ", \"per_task\": {";
    bool first = true;
    for (const auto& [t, v] : m.per_task) {
      o << (first ? "" : ", ") << JsonString(t) << ": " << Num(v);
      first = false;
    }
    o << "}}";
  }
  o << "\n ],\n \"rollouts\": [";
  for (size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    o << (i ? ",\n  " : "\n  ") << "{\"job\": " << r.job << ", \"model\": " << JsonString(r.model)
      << ", \"method\": " << JsonString(r.method) << ", \"task\": " << JsonString(r.task) << ", \"demo\": " << JsonString(r.demo)
      << ", \"perturb_m\": " << Num(r.perturb_m) << ", \"seed\": " << r.seed << ", \"success\": " << (r.success ? "true" : "false")
      << ", \"success_end\": " << (r.success_end ? "true" : "false") << ", \"first_success\": " << r.first_success
      << ", \"steps\": " << r.steps << ", \"final_hash\": " << JsonString(HexDigest(r.final_hash)) << "}";
  }
  o << "\n ]}\n";
  return o.str();
}

}  // namespace pg::eval
