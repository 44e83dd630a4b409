// A directory held by one writer: flock(LOCK_EX | LOCK_NB) on the directory itself (no lock file
// inside it, so an empty run directory stays empty). Held until destruction or process exit (a
// killed writer releases it). Two pg-train processes on the same new --out both used to exit 0,
// leaving one run's config.json beside the other's model.pt.
#pragma once

#include <string>

namespace pg {

class DirLock {
 public:
  // Throws pg::Error "<dir>: another process is writing this directory (...)" when it is locked.
  explicit DirLock(const std::string& dir);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace pg
