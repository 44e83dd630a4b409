#include "core/json_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.h"
#include "core/hash.h"

namespace pg {

std::string ReadRegularFile(const std::string& path, size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) Fail(path, std::string("cannot read: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    Fail(path, S_ISDIR(st.st_mode) ? "is a directory, not a file" : "not a regular file");
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    Fail(path, "is " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
                   " allowed for this file");
  }
  std::string out;
  out.reserve(static_cast<size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      Fail(path, std::string("read error: ") + std::strerror(err));
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
    if (out.size() > max_bytes) {  // grew while being read
      ::close(fd);
      Fail(path, "more than the " + std::to_string(max_bytes) + " bytes allowed for this file");
    }
  }
  ::close(fd);
  return out;
}

void CheckJsonDepth(const std::string& text, const std::string& where, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  size_t line = 1;
  for (const char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        Fail(where + ":" + std::to_string(line), "JSON nested deeper than " + std::to_string(max_depth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

nlohmann::ordered_json ParseJsonText(const std::string& text, const std::string& where, int max_depth) {
  CheckJsonDepth(text, where, max_depth);
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // e.g. "parse error at line 3, column 7: syntax error ..." or "number overflow parsing '1e400'"
    std::string what = e.what();
    const size_t b = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && b != std::string::npos) what = what.substr(b + 2);
    Fail(where, "not valid JSON: " + what);
  }
}

std::string ReadJsonText(const std::string& path, size_t max_bytes, int max_depth) {
  std::string text = ReadRegularFile(path, max_bytes);
  ParseJsonText(text, path, max_depth);
  return text;
}

namespace {
std::string ContentHash(const nlohmann::ordered_json& j) {
  Hasher h;
  h.String(j.dump());
  return HexDigest(h.Digest());
}
}  // namespace

std::string SealJson(nlohmann::ordered_json j) {
  j.erase("content_hash");
  const std::string h = ContentHash(j);
  j["content_hash"] = h;
  return j.dump(2) + "\n";
}

nlohmann::ordered_json CheckJsonSeal(nlohmann::ordered_json j, const std::string& path) {
  if (!j.is_object()) Fail(path, "expected a JSON object");
  if (!j.contains("content_hash"))
    Fail(path, "key 'content_hash': missing (written by a pg-train before files were sealed, or not by pg-train): "
               "train the run again");
  const auto& v = j.at("content_hash");
  const std::string want = v.is_string() ? v.get<std::string>() : v.dump();
  j.erase("content_hash");
  if (ContentHash(j) != want)
    Fail(path, "edited or corrupted: its content differs from its content_hash (a changed value changes every "
               "result; retrain instead of editing)");
  return j;
}

nlohmann::ordered_json ReadJsonFile(const std::string& path, size_t max_bytes, int max_depth) {
  return ParseJsonText(ReadRegularFile(path, max_bytes), path, max_depth);
}

}  // namespace pg
