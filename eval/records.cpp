// records.csv: one line per rollout, written exactly and read back with every field checked.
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
}  // namespace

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

}  // namespace pg::eval
