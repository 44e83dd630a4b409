// pg-train as a process: bad input (one line, exit 2, nothing overwritten) and exact resume after
// SIGKILL.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "dataset/h5_edit.h"
#include "test_util.h"
#include "tiny_data.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

const std::string kExe = PG_TRAIN_EXE;

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// One line on stderr containing `what`, exit code 2.
void CheckFails(const std::string& args, const std::string& what) {
  const auto r = test::Run(kExe + " " + args);
  INFO(args << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(Lines(r.err) == 1);
  CHECK(r.err.find(what) != std::string::npos);
}

struct Files {
  test::TempDir dir;
  std::string play, expert, cfg, cfg_lmp;
  Files() {
    play = (dir.path / "play.h5").string();
    expert = (dir.path / "expert.h5").string();
    cfg = (dir.path / "tiny.json").string();
    cfg_lmp = (dir.path / "tiny_lmp.json").string();
    test::WriteTinyPlay(play, 4, 100);
    test::WriteTinyExpert(expert, 2, 2, 40);
    test::WriteBytes(cfg, test::TinyConfigJson(false));
    test::WriteBytes(cfg_lmp, test::TinyConfigJson(true));
  }
};

}  // namespace

TEST_CASE("pg-train: bad datasets, configs and run directories fail in one line with exit 2") {
  Files f;
  const std::string out = (f.dir.path / "run").string();
  const std::string base = " --steps 5 --threads 1 --out " + out;
  CheckFails("--method lmp --data " + f.expert + base + " --config " + f.cfg_lmp,
             "dataset kind is 'expert' but --method lmp needs a play dataset");
  CheckFails("--method bc --data " + f.play + base + " --config " + f.cfg, "needs an expert dataset");
  CheckFails("--method gcbc --data " + f.play + base + " --obs rgb --config " + f.cfg, "obs/rgb: missing");
  CheckFails("--method gcbc --data " + (f.dir.path / "none.h5").string() + base, "none.h5");
  // Config: unknown key, out of range, not JSON, a key of another method.
  const std::string bad = (f.dir.path / "bad.json").string();
  test::WriteBytes(bad, R"({"kappa_low": 8, "colour": 3})");
  CheckFails("--method gcbc --data " + f.play + base + " --config " + bad, bad + ": key 'colour': unknown key");
  test::WriteBytes(bad, R"({"lr": 5})");
  CheckFails("--method gcbc --data " + f.play + base + " --config " + bad, bad + ": key 'lr': 5 is out of range");
  test::WriteBytes(bad, R"({"lr": )");
  CheckFails("--method gcbc --data " + f.play + base + " --config " + bad, bad + ": not valid JSON");
  CheckFails("--method gcbc --data " + f.play + base + " --config " + f.cfg_lmp, "unknown key for method gcbc");
  CheckFails("--method nope --data " + f.play + base, "unknown method 'nope'");
  CHECK_FALSE(fs::exists(out));  // nothing was created by any of these

  // Datasets with a missing key and a wrong shape.
  const std::string missing = (f.dir.path / "missing.h5").string(), shape = (f.dir.path / "shape.h5").string();
  fs::copy_file(f.play, missing);
  fs::copy_file(f.play, shape);
  test::EditH5(missing, [](hid_t file) { REQUIRE(H5Ldelete(file, "/data/demo_1/obs/lights", H5P_DEFAULT) >= 0); });
  test::EditH5(shape, [](hid_t file) { test::ReplaceH5(file, "/data/demo_1/actions", {100, 7}, H5T_NATIVE_DOUBLE); });
  CheckFails("--method gcbc --data " + missing + base + " --config " + f.cfg, "demo_1");
  CheckFails("--method gcbc --data " + shape + base + " --config " + f.cfg, "demo_1/actions");
  CHECK_FALSE(fs::exists(out));

  // An existing run directory is never overwritten.
  fs::create_directories(out);
  test::WriteBytes(out + "/keep.txt", "mine");
  CheckFails("--method gcbc --data " + f.play + base + " --config " + f.cfg, "already exists and is not empty");
  CHECK(test::ReadBytes(out + "/keep.txt") == "mine");
  CHECK(fs::directory_iterator(out) != fs::directory_iterator() );
  CHECK(std::distance(fs::directory_iterator(out), fs::directory_iterator()) == 1);
}

TEST_CASE("pg-train: corrupted or truncated checkpoints and models fail in one line, untouched") {
  Files f;
  const std::string out = (f.dir.path / "run").string();
  const auto ok = test::Run(kExe + " --method gcbc --data " + f.play + " --steps 20 --checkpoint-every 10 --threads 1 --out " +
                            out + " --config " + f.cfg);
  REQUIRE(ok.exit_code == 0);
  const std::string ckpt = out + "/checkpoint.pt", model = out + "/model.pt";
  const std::string good_ckpt = test::ReadBytes(ckpt), good_model = test::ReadBytes(model);
  // A damaged model: resume (which checks the finished model) and loading both refuse it.
  std::string bytes = good_model;
  bytes[bytes.size() / 2] ^= 0x5a;
  test::WriteBytes(model, bytes);
  CheckFails("--resume " + out, "model.pt: truncated or corrupted");
  CHECK(test::ReadBytes(model) == bytes);
  // Unfinished run with a damaged checkpoint.
  fs::remove(model);
  fs::remove(out + "/model.json");
  bytes = good_ckpt;
  bytes[bytes.size() / 2] ^= 0x01;
  test::WriteBytes(ckpt, bytes);
  CheckFails("--resume " + out, "checkpoint.pt: truncated or corrupted checkpoint");
  CHECK(test::ReadBytes(ckpt) == bytes);
  test::WriteBytes(ckpt, good_ckpt.substr(0, good_ckpt.size() / 3));
  CheckFails("--resume " + out, "checkpoint.pt: truncated or corrupted checkpoint");
  test::WriteBytes(ckpt, good_ckpt.substr(0, 10));
  CheckFails("--resume " + out, "checkpoint.pt: not a pg-train checkpoint");
  CHECK(test::ReadBytes(ckpt) == good_ckpt.substr(0, 10));
  // A damaged run config.
  test::WriteBytes(out + "/config.json", "{\"method\": \"gcbc\"}");
  CheckFails("--resume " + out, "config.json");
}

TEST_CASE("pg-train: resume after SIGKILL continues to the same weights as an uninterrupted run") {
  Files f;
  const std::string a = (f.dir.path / "a").string(), b = (f.dir.path / "b").string();
  // With the cosine schedule and input noise on: both must continue exactly.
  std::string cfg = test::TinyConfigJson(true);
  cfg.replace(cfg.find("\"cosine\": 0"), 11, "\"cosine\": 1");
  cfg.replace(cfg.find("\"state_noise\": 0.0"), 18, "\"state_noise\": 0.1");
  // ... and the weight average and the scene-change resampling (their state is in the checkpoint
  // and the RNG).
  cfg.insert(cfg.rfind('}'), ", \"ema\": 0.95, \"static_keep\": 0.5, \"rest_goal_keep\": 0.5");
  const std::string cfg_path = (f.dir.path / "resume.json").string();
  test::WriteBytes(cfg_path, cfg);
  const std::string args = " --method lmp --data " + f.play + " --steps 400 --checkpoint-every 25 --threads 1 --seed 9 --config " + cfg_path;
  REQUIRE(test::Run(kExe + args + " --out " + a).exit_code == 0);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec " + kExe + args + " --out " + b + " > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it as soon as its third checkpoint (step 75) is seen: mid-run, and inside a log window
  // (rows every 10 steps), so the resumed run must also restore the window's partial sums for its
  // step-80 row to be the uninterrupted run's.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> seen;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (fs::exists(b + "/checkpoint.pt")) {
      std::string c = test::ReadBytes(b + "/checkpoint.pt");
      if (seen.empty() || c != seen.back()) seen.push_back(std::move(c));
      if (seen.size() >= 3) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE_FALSE(fs::exists(b + "/model.pt"));  // killed before the end
  const auto r = test::Run(kExe + " --resume " + b);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(test::ReadBytes(b + "/model.pt") == test::ReadBytes(a + "/model.pt"));
  CHECK(test::ReadBytes(b + "/model.json") == test::ReadBytes(a + "/model.json"));
  // The metrics rows (without the seconds column) are the same too.
  auto strip = [](const std::string& csv) {
    std::string o, line;
    std::istringstream in(csv);
    while (std::getline(in, line)) {  // drop column 7 (seconds) of step,loss,nll,kl,val_loss,lr,seconds,val_success
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      for (size_t i = 0; i < f.size(); ++i)
        if (i != 6) o += f[i] + ",";
      o += "\n";
    }
    return o;
  };
  CHECK(strip(test::ReadBytes(b + "/metrics.csv")) == strip(test::ReadBytes(a + "/metrics.csv")));
}
