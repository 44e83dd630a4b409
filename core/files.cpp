#include "core/files.h"

#include <cerrno>
#include <fstream>
#include <sstream>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <unistd.h>

#include "core/error.h"

namespace fs = std::filesystem;

namespace pg {

std::string TempNameFor(const std::string& path, const std::string& ext) {
  return path + ".tmp." + std::to_string(::getpid()) + ext;
}

int RemoveStaleTemps(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string prefix = p.filename().string() + ".tmp.";
  int removed = 0;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    size_t i = prefix.size(), j = i;
    while (j < n.size() && n[j] >= '0' && n[j] <= '9') ++j;
    if (j == i || j - i > 9 || (j < n.size() && n[j] != '.')) continue;
    const long pid = std::stol(n.substr(i, j - i));
    if (pid == ::getpid()) continue;
    if (pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)) continue;  // alive (or not ours to judge)
    std::error_code rec;
    fs::remove_all(it->path(), rec);
    if (!rec) {
      ++removed;
      std::fprintf(stderr, "note: removed %s, left by process %ld, which no longer runs\n",
                   OneLine(it->path().string()).c_str(), pid);
    }
  }
  return removed;
}

int WriteSyncClose(int fd, const std::string& bytes) {
  size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<size_t>(n);
  }
  if (!err && ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) err = errno;
  if (::close(fd) != 0 && !err && errno != EINTR) err = errno;
  return err;
}

namespace {

// Writes the temporary of `path`; throws (after removing it) on failure.
void WriteTemp(const std::string& path, const std::string& tmp, const std::string& bytes) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, std::string("cannot write: ") + std::strerror(errno));
  const int err = WriteSyncClose(fd, bytes);
  if (err) {
    std::remove(tmp.c_str());
    Fail(path, std::string("write failed: ") + std::strerror(err));
  }
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  RemoveStaleTemps(path);
  const std::string tmp = TempNameFor(path);
  WriteTemp(path, tmp, bytes);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    Fail(path, std::string("cannot rename the temporary file into place: ") + std::strerror(err));
  }
}

FileGroup::~FileGroup() {
  for (const auto& f : files_) std::remove(f.second.c_str());
}

void FileGroup::Add(const std::string& path, const std::string& bytes) {
  RemoveStaleTemps(path);
  const std::string tmp = TempNameFor(path);
  WriteTemp(path, tmp, bytes);
  files_.emplace_back(path, tmp);
}

void FileGroup::Commit() {
  for (size_t i = 0; i < files_.size(); ++i) {
    if (std::rename(files_[i].second.c_str(), files_[i].first.c_str()) != 0) {
      const int err = errno;
      // Those already renamed stay (a rename cannot be undone atomically); the rest are removed.
      const std::string path = files_[i].first;
      files_.erase(files_.begin(), files_.begin() + static_cast<long>(i));
      Fail(path, std::string("cannot rename the temporary file into place: ") + std::strerror(err));
    }
  }
  files_.clear();
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot read: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) Fail(path, "read error");
  return ss.str();
}

}  // namespace pg
