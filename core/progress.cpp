#include "core/progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace pg {

Progress::Progress(std::string label, int64_t total, const char* unit, int64_t start, bool quiet)
    : label_(std::move(label)), total_(total), start_(start), unit_(unit), quiet_(quiet), tty_(isatty(2) != 0) {
  t0_ = last_ = std::chrono::steady_clock::now();
}

void Progress::Update(int64_t done, const std::string& detail, bool force) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  // On a terminal: redraw 5 times a second (and at the end). Otherwise: a line every 5 s.
  if (!force && since < (tty_ ? 0.2 : 5.0) && !(tty_ && done == total_)) return;
  last_ = now;
  last_detail_ = detail;
  Print(done, detail);
}

void Progress::Print(int64_t done, const std::string& detail) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double rate = el > 0 ? static_cast<double>(done - start_) / el : 0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0;
  const double frac = total_ > 0 ? std::min(1.0, std::max(0.0, static_cast<double>(done) / static_cast<double>(total_))) : 1;
  const int eta_s = static_cast<int>(eta + 0.5);
  char etab[32];
  std::snprintf(etab, sizeof etab, "%dm%02ds", eta_s / 60, eta_s % 60);
  const std::string tail = detail.empty() ? "" : " " + detail;
  if (tty_) {
    const int w = 30, fill = static_cast<int>(frac * w);
    std::fprintf(stderr, "\r%s [%s%s] %3.0f%% %.1f %s/s ETA %s%s   ", label_.c_str(), std::string(fill, '#').c_str(),
                 std::string(w - fill, '.').c_str(), 100 * frac, rate, unit_, etab, tail.c_str());
  } else {
    printed_ = true;
    last_printed_ = done;
    std::fprintf(stderr, "%s: %lld/%lld %s (%.0f%%), %.1f %s/s, ETA %s%s\n", label_.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_), unit_, 100 * frac, rate, unit_, etab, tail.c_str());
  }
  std::fflush(stderr);
}

void Progress::Finish() {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (tty_) {
    std::fprintf(stderr, "\n");
  } else if (printed_ && last_printed_ != total_) {
    Print(total_, last_detail_);
  }
}

}  // namespace pg
