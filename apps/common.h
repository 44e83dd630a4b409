// Shared pieces of the command-line apps: action files, progress reporting, run metadata.
#pragma once

#include <chrono>
#include <mutex>
#include <cstdio>
#include <string>
#include <vector>

#include "core/build_info.h"
#include "core/files.h"
#include "core/json.h"
#include "robot/control.h"

namespace pg::apps {

// Reads an action CSV: one control step per line, kActionDim comma-separated numbers, lines
// starting with '#' (and blank lines) ignored. Throws pg::Error "FILE:LINE: what".
std::vector<robot::Action> ReadActionCsv(const std::string& path);

// Writes actions in the format ReadActionCsv reads (17 significant digits: exact round trip),
// atomically (temporary file, then rename).
void WriteActionCsv(const std::string& path, const std::vector<robot::Action>& actions);

using pg::WriteFileAtomic;  // core/files.h
using pg::JsonString;       // core/json.h
using pg::GitHash;          // core/build_info.h

// Runs `body` and turns pg::Error (and other exceptions) into one line on stderr + exit code 2.
int Main(const char* app, int (*body)(int, char**), int argc, char** argv);

// Progress on stderr: a bar with rate and ETA on a terminal, a plain line every few seconds
// otherwise. Update() may be called from several threads.
class Progress {
 public:
  Progress(std::string label, int64_t total, const char* unit = "steps");
  void Update(int64_t done, bool force = false);
  void Finish();

 private:
  std::string label_;
  int64_t total_;
  const char* unit_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool finished_ = false;
  bool printed_ = false;
  std::mutex mu_;
};

}  // namespace pg::apps
