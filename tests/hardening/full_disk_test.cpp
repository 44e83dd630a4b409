// Full disks: every writer fails with one line naming the file and the cause, exit 2, and leaves
// nothing under the final name and no temporary (issue 11). Needs a mountable tmpfs (root).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/files.h"
#include "disk.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

// The error lines of a failed app run (stderr without "note:" and progress lines).
std::vector<std::string> ErrorLines(const std::string& err) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (pos < err.size()) {
    size_t nl = err.find('\n', pos);
    if (nl == std::string::npos) nl = err.size();
    const std::string line = err.substr(pos, nl - pos);
    const bool progress = line.find(" steps (") != std::string::npos || line.find(" frames (") != std::string::npos;
    if (!line.empty() && line.rfind("note: ", 0) != 0 && !progress) out.push_back(line);
    pos = nl + 1;
  }
  return out;
}

void ExpectDiskFullFailure(const test::ProcessResult& r, const std::string& name) {
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 2);
  const auto lines = ErrorLines(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].find(name) != std::string::npos);
  CHECK(lines[0].find("No space left on device") != std::string::npos);
}

const std::string kTiny = std::string(PG_SOURCE_DIR) + "/tests/data/tiny_play.h5";

}  // namespace

TEST_CASE("WriteFileAtomic on a full disk: error with the cause, no file, no temporary", "[hardening][full-disk]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  const std::string p = (disk.dir / "big.bin").string();
  try {
    WriteFileAtomic(p, std::string(3 << 20, 'a'));
    FAIL("a 3 MB file fitted on a 2 MB disk");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("No space left on device") != std::string::npos);
  }
  CHECK(disk.Others().empty());
}

TEST_CASE("pg-collect on a full disk: exit 2, one line, no file, no temporary, no crash", "[hardening][full-disk]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  disk.Fill(64 << 10);
  const std::string out = (disk.dir / "random.h5").string();
  const auto r = test::Run(std::string(PG_COLLECT_EXE) + " random --minutes 0.5 --slot-minutes 0.5 --threads 1 --out " + out);
  ExpectDiskFullFailure(r, "random.h5");
  CHECK(disk.Others().empty());
}

TEST_CASE("pg-render on a full disk: exit 2, one line, no file, no temporary, no crash", "[hardening][full-disk]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  test::TempDir src;
  const std::string in = (src.path / "rec.h5").string();
  REQUIRE(test::Run(std::string(PG_COLLECT_EXE) + " random --minutes 0.05 --slot-minutes 0.1 --threads 1 --out " + in).exit_code == 0);
  disk.Fill(48 << 10);
  const std::string out = (disk.dir / "rgb.h5").string();
  const auto r = test::Run(std::string(PG_RENDER_EXE) + " " + in + " --size 64 --threads 1 --out " + out);
  ExpectDiskFullFailure(r, "rgb.h5");
  CHECK(disk.Others().empty());
}

TEST_CASE("pg-sim --video on a full disk: exit 2, no truncated MP4", "[hardening][full-disk]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  disk.Fill(24 << 10);
  const std::string out = (disk.dir / "tour.mp4").string();
  const auto r = test::Run(std::string(PG_SIM_EXE) + " --script tour --size 96 --video " + out);
  ExpectDiskFullFailure(r, "tour.mp4");
  CHECK(disk.Others().empty());
}

TEST_CASE("pg-sim --frames on a full disk: exit 2, no frames at all", "[hardening][full-disk]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  const std::string out = (disk.dir / "frames").string();
  const auto r = test::Run(std::string(PG_SIM_EXE) + " --script tour --size 128 --frames " + out);
  ExpectDiskFullFailure(r, "frame");
  CHECK(disk.Others().empty());  // neither the directory nor its staging copy
}

TEST_CASE("pg-coverage on a full disk: the CSV, plot and config appear together or not at all", "[hardening][full-disk]") {
  test::SmallDisk disk;
  PG_REQUIRE_SMALL_DISK(disk);
  fs::create_directories(disk.dir / "cov");
  disk.Fill(12 << 10);  // room for the CSV, not for the plot
  const auto r = test::Run(std::string(PG_COVERAGE_EXE) + " " + kTiny + " --every 1 --out " + (disk.dir / "cov").string());
  ExpectDiskFullFailure(r, "coverage");
  CHECK(fs::is_empty(disk.dir / "cov"));
}

TEST_CASE("stale temporaries of dead processes are removed by the next writer", "[hardening][stale]") {
  test::TempDir dir;
  // A process id that is certainly dead: a child that has exited and been reaped.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  int status = 0;
  ::waitpid(dead, &status, 0);
  const std::string p = (dir.path / "out.txt").string();
  const std::string stale = p + ".tmp." + std::to_string(dead);
  const std::string stale_ext = p + ".tmp." + std::to_string(dead) + ".mp4";
  const std::string live = p + ".tmp." + std::to_string(::getppid());  // our parent runs
  test::WriteBytes(stale, "half");
  test::WriteBytes(stale_ext, "half");
  test::WriteBytes(live, "busy");
  WriteFileAtomic(p, "done");
  CHECK_FALSE(fs::exists(stale));
  CHECK_FALSE(fs::exists(stale_ext));
  CHECK(fs::exists(live));  // a running process's temporary is left alone
  CHECK(test::ReadBytes(p) == "done");
  SECTION("the dataset writer too") {
    const std::string h5 = (dir.path / "d.h5").string();
    const std::string s2 = h5 + ".tmp." + std::to_string(dead);
    test::WriteBytes(s2, "half");
    const auto r = test::Run(std::string(PG_COLLECT_EXE) + " random --minutes 0.05 --slot-minutes 0.1 --threads 1 --out " + h5);
    CHECK(r.exit_code == 0);
    CHECK_FALSE(fs::exists(s2));
    CHECK(r.err.find("note: removed") != std::string::npos);
  }
}
