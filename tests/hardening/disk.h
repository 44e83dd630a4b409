// A small full disk for tests: a 2 MB tmpfs mounted on a scratch directory (needs root, as in
// CI here). Where mount is refused the tests that need it say so and skip.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/statvfs.h>
#include <unistd.h>

#include <catch2/catch.hpp>

namespace pg::test {

struct SmallDisk {
  std::filesystem::path dir;
  bool mounted = false;
  SmallDisk() {
    static int counter = 0;
    dir = std::filesystem::temp_directory_path() / ("pg_disk_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(dir);
    if (::geteuid() == 0)
      mounted = std::system(("mount -t tmpfs -o size=2m tmpfs " + dir.string() + " 2>/dev/null").c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted) (void)std::system(("umount " + dir.string() + " 2>/dev/null").c_str());
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  uint64_t Free() const {
    struct statvfs v;
    return ::statvfs(dir.c_str(), &v) == 0 ? uint64_t(v.f_bavail) * v.f_frsize : 0;
  }
  // Leaves about `keep` bytes free (a filler file takes the rest).
  void Fill(uint64_t keep) {
    const uint64_t free = Free();
    if (free <= keep) return;
    std::ofstream f(dir / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (uint64_t n = 0; n + block.size() <= free - keep; n += block.size()) f.write(block.data(), block.size());
  }
  // Files in the directory other than the filler.
  std::vector<std::string> Others() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().filename() != "filler") out.push_back(e.path().filename().string());
    return out;
  }
};

}  // namespace pg::test

// Skips the rest of a test case (with a visible warning) where no small disk can be mounted.
#define PG_REQUIRE_SMALL_DISK(disk)                                                              \
  if (!(disk).mounted) {                                                                         \
    WARN("skipped: cannot mount a 2 MB tmpfs here (needs root); the full-disk case is untested"); \
    return;                                                                                      \
  }
