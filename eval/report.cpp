// The reports of an evaluation: per-method summaries with intervals, results.md, summary.csv.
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

std::vector<MethodSummary> Summarize(const std::vector<RolloutRecord>& records, const std::vector<AgentInfo>& models) {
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
