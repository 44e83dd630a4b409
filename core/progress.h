// Progress of a long job on stderr — the one implementation every layer uses (collection,
// evaluation, rendering, training): on a terminal a bar with percentage, rate and ETA, redrawn a
// few times a second; otherwise a plain line every 5 s (a short job stays quiet). Update() may be
// called from several threads.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace pg {

class Progress {
 public:
  // `start`: work already done before this run (a resumed training): the rate counts only this
  // run's work. `quiet`: print nothing.
  Progress(std::string label, int64_t total, const char* unit = "steps", int64_t start = 0, bool quiet = false);
  // `done` of `total`; `detail` is appended to the line (e.g. "loss 16.4 val 14.9").
  void Update(int64_t done, const std::string& detail = std::string(), bool force = false);
  // Ends the bar's line on a terminal; elsewhere prints the final count if anything was printed.
  void Finish();

 private:
  void Print(int64_t done, const std::string& detail);
  std::string label_;
  int64_t total_, start_;
  const char* unit_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_, last_;
  bool finished_ = false, printed_ = false;
  std::string last_detail_;
  int64_t last_printed_ = -1;
  std::mutex mu_;
};

}  // namespace pg
