// The light pg-sim: runs that render (--video, --frames) are handed to pg-sim-render, the same
// program linked with the renderer, next to this executable. The check runs before main(), so
// nothing has been printed or written when the process image is replaced.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/video.h"

namespace {

bool Renders(const std::string& arg) {
  for (const char* opt : {"--video", "--frames"}) {
    const size_t n = std::strlen(opt);
    if (arg.compare(0, n, opt) == 0 && (arg.size() == n || arg[n] == '=')) return true;
  }
  return false;
}

const bool forwarded = [] {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  for (size_t at = 0; at < all.size();) {
    const size_t end = all.find('\0', at);
    args.push_back(all.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  bool renders = false;
  for (size_t i = 1; i < args.size(); ++i) renders |= Renders(args[i]);
  if (!renders) return false;
  char self[PATH_MAX];
  const ssize_t len = ::readlink("/proc/self/exe", self, sizeof self - 1);
  std::string target = len > 0 ? std::string(self, len) : std::string();
  target = target.substr(0, target.rfind('/') + 1) + "pg-sim-render";
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(target.c_str(), argv.data());
  std::fprintf(stderr, "pg-sim: --video/--frames need %s: %s\n", target.c_str(), std::strerror(errno));
  std::exit(2);
}();

}  // namespace

namespace pg::render {

Recorder::Recorder(std::shared_ptr<const scene::Model>, int, const std::string&, const std::string&) {
  Fail("pg-sim", "this build has no renderer; run pg-sim-render for --video/--frames");
}
void Recorder::Add(const physics::State&) {}
void Recorder::Close() {}

}  // namespace pg::render
