// A writer killed mid-write leaves nothing under the final name.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <thread>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dataset/dataset.h"
#include "core/error.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace

TEST_CASE("a dataset writer killed mid-write leaves no file under the final name", "[dataset][dataset][atomic]") {
  test::TempDir dir;
  const std::string path = (dir.path / "big.h5").string();
  // 100 episodes x 3000 steps = 300k samples: several seconds of writing.
  const pid_t pid = Spawn({PG_WRITE_DATASET_EXE, "--synthetic", path, "100", "3000"});
  REQUIRE(pid > 0);
  const std::string tmp = path + ".tmp." + std::to_string(pid);
  // Wait until the temporary holds a few MB (the writer is well under way), then SIGKILL it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool exited = false;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (fs::exists(tmp, ec) && fs::file_size(tmp, ec) > (4u << 20)) break;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  REQUIRE_FALSE(exited);  // finished before we could kill it: make the dataset bigger
  REQUIRE(::kill(pid, SIGKILL) == 0);
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFSIGNALED(status));
  CHECK_FALSE(fs::exists(path));
  CHECK(fs::exists(tmp));  // the half-written temporary is all that remains
  // Reading the half-written temporary is a clean one-line error, not a crash.
  try {
    dataset::ReadDataset(tmp);
    FAIL("a half-written file read without error");
  } catch (const Error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find(tmp) != std::string::npos);
    CHECK(what.find("unfinished") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  fs::remove(tmp);

  // Left alone, the same writer finishes: the file appears under its name, the temporary is gone.
  const pid_t pid2 = Spawn({PG_WRITE_DATASET_EXE, "--synthetic", path, "3", "200"});
  REQUIRE(::waitpid(pid2, &status, 0) == pid2);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp." + std::to_string(pid2)));
  CHECK(dataset::ReadDataset(path).total == 600);
}
