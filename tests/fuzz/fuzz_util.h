// Shared pieces of the libFuzzer harnesses (tests/fuzz): a private scratch directory holding a
// copy of the models, and the rule that only pg::Error may escape a parser.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.h"

namespace pg::fuzz {

namespace fs = std::filesystem;

inline fs::path g_scratch;  // removed at exit

// A per-process scratch directory with a copy of the repository's models/ (created once).
inline const fs::path& Scratch() {
  if (g_scratch.empty()) {
    const char* base = std::getenv("TMPDIR");
    g_scratch = fs::path(base ? base : "/tmp") / ("pg_fuzz." + std::to_string(::getpid()));
    fs::remove_all(g_scratch);
    fs::create_directories(g_scratch);
    fs::copy(PG_MODELS_DIR, g_scratch / "models", fs::copy_options::recursive);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(g_scratch, ec);
    });
  }
  return g_scratch;
}

inline void WriteBytes(const fs::path& p, const uint8_t* data, size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Runs `f`: a pg::Error is the expected outcome of bad input; any other exception is a finding.
template <class F>
void Expect(F&& f) {
  try {
    f();
  } catch (const pg::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: escaped exception (not pg::Error): %s\n", e.what());
    std::abort();
  }
}

}  // namespace pg::fuzz
