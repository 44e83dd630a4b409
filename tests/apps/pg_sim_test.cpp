// pg-sim as a process: reproducibility across processes, golden hashes, restore check, bad input.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>

#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

std::string Sim(const std::string& args) { return std::string(PG_SIM_EXE) + " " + args; }

std::string Golden(const std::string& name) { return std::string(PG_GOLDEN_DIR) + "/" + name; }


// A bad run: exit code 2 and exactly one line on stderr containing every needle.
void ExpectOneLineError(const std::string& args, const std::vector<std::string>& needles) {
  const test::ProcessResult r = test::Run(Sim(args));
  INFO("pg-sim " << args << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
}

}  // namespace

TEST_CASE("the last line is a 16-digit state hash", "[apps][pg-sim]") {
  const test::ProcessResult r = test::Run(Sim("--script door --steps 30"));
  CHECK(r.exit_code == 0);
  CHECK(std::regex_match(test::LastLine(r.out), std::regex("state-hash: [0-9a-f]{16}")));
}

TEST_CASE("two pg-sim processes print the same hashes", "[apps][pg-sim][determinism]") {
  const std::string args = "--actions " + Golden("walk.csv") + " --hash-every 25";
  const test::ProcessResult a = test::Run(Sim(args)), b = test::Run(Sim(args));
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK(std::count(a.out.begin(), a.out.end(), '\n') == 900 / 25 + 1);
  CHECK(a.out == b.out);
  // A different seed with a perturbed start changes the result.
  const test::ProcessResult c = test::Run(Sim(args + " --perturb-ee 0.05 --seed 1"));
  CHECK(c.out != a.out);
}

TEST_CASE("golden hashes of fixed action files are unchanged", "[apps][pg-sim][golden]") {
  std::ifstream in(Golden("hashes.txt"));
  REQUIRE(in);
  std::string line, toolchain;
  int checked = 0;
  while (std::getline(in, line)) {
    if (line.rfind("# compiler:", 0) == 0 || line.rfind("# arch:", 0) == 0) toolchain += line + "; ";
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, hash, rest;
    ls >> name >> hash;
    std::getline(ls, rest);
    const test::ProcessResult r = test::Run("cd " + std::string(PG_GOLDEN_DIR) + " && " + Sim(rest));
    INFO("golden run '" << name << "' (" << rest << "), recorded with " << toolchain
                        << "if the toolchain or the physics changed on purpose, run scripts/regen_golden.sh");
    CHECK(r.exit_code == 0);
    CHECK(test::LastLine(r.out) == "state-hash: " + hash);
    ++checked;
  }
  CHECK(checked >= 5);
}

TEST_CASE("pg-sim --check-restore passes mid-contact and mid-grasp", "[apps][pg-sim][restore]") {
  for (const char* k : {"100", "333"}) {
    const test::ProcessResult r = test::Run(Sim(std::string("--actions ") + Golden("walk.csv") + " --steps 500 --check-restore " + k));
    INFO(r.out);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("restore: bit-identical") != std::string::npos);
  }
  const test::ProcessResult g = test::Run(Sim("--script grasp --check-restore 100"));
  CHECK(g.exit_code == 0);
}

TEST_CASE("bad action files give one line naming file and line, and exit 2", "[apps][pg-sim][bad-input]") {
  test::TempDir dir;
  auto file = [&](const std::string& name, const std::string& body) {
    const std::string p = (dir.path / name).string();
    std::ofstream(p) << body;
    return p;
  };
  const std::string ok = "0,-0.03,0.75,0,0,0,0.04,0.04\n";
  std::string f = file("nan.csv", "# comment\n" + ok + "0,-0.03,nan,0,0,0,0.04,0.04\n");
  ExpectOneLineError("--actions " + f, {f + ":3:", "ee_z", "not finite"});
  f = file("inf.csv", ok + "0,-0.03,0.75,0,0,inf,0.04,0.04\n");
  ExpectOneLineError("--actions " + f, {f + ":2:", "not finite"});
  f = file("cols.csv", ok + ok + "0,-0.03,0.75,0,0,0,0.04\n");
  ExpectOneLineError("--actions " + f, {f + ":3:", "expected 8 columns, got 7"});
  f = file("more.csv", "0,-0.03,0.75,0,0,0,0.04,0.04,1\n");
  ExpectOneLineError("--actions " + f, {f + ":1:", "got more"});
  f = file("text.csv", ok + "0,-0.03,0.75,zero,0,0,0.04,0.04\n");
  ExpectOneLineError("--actions " + f, {f + ":2:", "'zero' is not a number"});
  f = file("empty.csv", "# nothing\n");
  ExpectOneLineError("--actions " + f, {f, "no actions"});
  ExpectOneLineError("--actions " + (dir.path / "missing.csv").string(), {"missing.csv", "cannot open"});
  ExpectOneLineError("--script nosuch", {"unknown script 'nosuch'"});
  // Bad arguments too: one line, exit 2.
  ExpectOneLineError("--bogus", {"pg-sim: error:", "--bogus"});
  ExpectOneLineError("--perturb-ee 5", {"pg-sim: error:", "--perturb-ee"});
  ExpectOneLineError("--steps many", {"pg-sim: error:", "--steps"});
}

TEST_CASE("bad assets through pg-sim: one line, exit 2, never a crash", "[apps][pg-sim][bad-input]") {
  test::TempDir dir;
  fs::copy(fs::path(PG_SOURCE_DIR) / "models", dir.path / "models", fs::copy_options::recursive);
  const std::string scene = (dir.path / "models" / "playground.scene").string();
  {
    std::ofstream(dir.path / "models" / "robot" / "robot.urdf") << "<robot name='x'><link name='a'></robot>";
    ExpectOneLineError("--scene " + scene, {"robot.urdf", "invalid URDF"});
  }
  fs::copy(fs::path(PG_SOURCE_DIR) / "models" / "robot" / "robot.urdf", dir.path / "models" / "robot" / "robot.urdf",
           fs::copy_options::overwrite_existing);
  fs::remove(dir.path / "models" / "robot" / "meshes" / "flange_hull.obj");
  ExpectOneLineError("--scene " + scene, {"robot.urdf", "flange_hull.obj", "not found"});
  ExpectOneLineError("--scene " + (dir.path / "nope.scene").string(), {"nope.scene", "not found"});
}
