// Helpers shared by the tests: the shipped model, process running, scratch directories.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "physics/world.h"
#include "robot/control.h"
#include "robot/script.h"
#include "core/rng.h"

namespace pg::test {

inline std::shared_ptr<const scene::Model> ShippedModel() {
  static std::shared_ptr<const scene::Model> m = scene::LoadModel(std::string(PG_SOURCE_DIR) + "/models/playground.scene");
  return m;
}

struct ProcessResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs a shell command, capturing stdout and stderr separately.
inline ProcessResult Run(const std::string& cmd) {
  static int counter = 0;
  const std::string errfile = (std::filesystem::temp_directory_path() /
                               ("pg_test_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++))).string();
  ProcessResult r;
  FILE* p = ::popen((cmd + " 2>" + errfile).c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  FILE* e = std::fopen(errfile.c_str(), "r");
  if (e) {
    while ((n = std::fread(buf.data(), 1, buf.size(), e)) > 0) r.err.append(buf.data(), n);
    std::fclose(e);
  }
  std::remove(errfile.c_str());
  return r;
}

// Whole-file bytes, and writing them back.
inline std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
inline void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// The last line of a program's output (the pg-sim "state-hash:" line).
inline std::string LastLine(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const size_t nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

// A scratch directory removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() / ("pg_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// The tour script followed by a seeded random walk of the gripper over the desk (opening and
// closing the fingers), `total` control steps in all: plenty of contacts of every kind.
inline std::vector<robot::Action> ContactRichActions(const robot::Controller& c, size_t total, uint64_t seed) {
  const physics::State s0 = physics::InitialState(c.model());
  std::vector<robot::Action> a = robot::Interpolate(c.HoldAction(s0), robot::Script("tour"), c.model().control_hz);
  Rng rng(seed);
  while (a.size() < total) {
    std::vector<robot::Waypoint> w;
    for (int k = 0; k < 4; ++k) {
      w.push_back({Eigen::Vector3d(rng.Uniform(-0.35, 0.35), rng.Uniform(-0.22, 0.08), rng.Uniform(0.60, 0.85)),
                   Eigen::Vector3d(0, 0, rng.Uniform(-1.6, 1.6)), rng.Uniform(0.0, 0.045), rng.Uniform(0.4, 1.2)});
    }
    const auto seg = robot::Interpolate(a.back(), w, c.model().control_hz);
    a.insert(a.end(), seg.begin(), seg.end());
  }
  a.resize(total);
  return a;
}

// Alive and not a zombie (a killed background process may wait for a reaper that never comes).
inline bool Running(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

}  // namespace pg::test
