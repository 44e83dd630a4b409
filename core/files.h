// Atomic file output: write to a temporary name in the same directory, then rename, so a killed
// or failed job never leaves a half-written file under the final name.
#pragma once

#include <string>
#include <vector>

namespace pg {

// Writes `bytes` to `path` atomically: every write, the fsync and the close are checked. Throws
// pg::Error naming `path` and the cause (e.g. "No space left on device"); on failure the
// temporary file is removed and nothing appears under `path`. Removes stale temporaries of
// `path` first (RemoveStaleTemps).
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// The temporary name every writer uses for `path` in this process: path + ".tmp." + pid, then
// `ext` (e.g. ".mp4" where a library picks the format from the name).
std::string TempNameFor(const std::string& path, const std::string& ext = "");

// Removes the temporaries of `path` (path + ".tmp." + pid [+ extension]) left by processes that
// no longer exist (killed jobs), files and staging directories alike; prints one line on stderr
// per removal. Temporaries of live processes are left alone. Returns how many were removed.
int RemoveStaleTemps(const std::string& path);

// Several files that appear together or not at all: Add() writes each to its temporary name
// (checked like WriteFileAtomic); Commit() renames them all into place once every one was
// written. Without Commit() (an exception), the destructor removes the temporaries.
class FileGroup {
 public:
  FileGroup() = default;
  ~FileGroup();
  FileGroup(const FileGroup&) = delete;
  FileGroup& operator=(const FileGroup&) = delete;
  void Add(const std::string& path, const std::string& bytes);
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;  // final, temporary
};

// Writes `bytes` to the already-open descriptor `fd` (retrying short writes and EINTR), then
// fsyncs and closes it. Returns 0 or the errno of the first failure; fd is closed either way.
int WriteSyncClose(int fd, const std::string& bytes);

// The whole file as bytes. Throws pg::Error naming `path` if it cannot be read.
std::string ReadFileText(const std::string& path);

}  // namespace pg
