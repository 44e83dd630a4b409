// Issue 16: hardening of the learning and evaluation apps (pg-train, pg-eval, pg-robustness,
// pg-plot) as processes. Every case: one line on stderr naming the option / file (and key or
// line), exit code 2, nothing written where it must not be.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "test_util.h"
#include "tiny_data.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Runs `exe args`: exit 2, one line on stderr, containing every string of `what`.
void Refused(const std::string& exe, const std::string& args, const std::vector<std::string>& what) {
  const auto r = test::Run(exe + " " + args);
  INFO(exe << " " << args << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(CountLines(r.err) == 1);
  for (const auto& w : what) CHECK(r.err.find(w) != std::string::npos);
}

const std::string kTrain = PG_TRAIN_EXE, kEval = PG_EVAL_EXE, kRobust = PG_ROBUSTNESS_EXE, kPlot = PG_PLOT_EXE;

// An expert set of one test demo per task (the evaluation's instances) in `dir`.
std::string OneDemoPerTask(const fs::path& dir) {
  const std::string expert = (dir / "expert.h5").string();
  const auto c = test::Run(std::string(PG_COLLECT_EXE) + " expert --demos 0 --val 0 --test 1 --seed 4 --threads 2 --out " + expert);
  INFO(c.err);
  REQUIRE(c.exit_code == 0);
  return expert;
}

// Trains a tiny model for 2 steps on one thread with the tiny config: `args` names the method,
// data and --out. Requires success.
void TrainTinyCli(const fs::path& dir, const std::string& args) {
  const std::string cfg = (dir / "tiny_cli.json").string();
  test::WriteBytes(cfg, test::TinyConfigJson(false));
  const auto t = test::Run(kTrain + " " + args + " --steps 2 --threads 1 --config " + cfg);
  INFO(t.err);
  REQUIRE(t.exit_code == 0);
}

}  // namespace

TEST_CASE("issue 16: integer options are decimal only, bounded, and unsigned ones refuse a sign", "[hardening16]") {
  test::TempDir dir;
  const std::string out = (dir.path / "run").string();
  const std::string base = "--method gcbc --data " + (dir.path / "none.h5").string() + " --out " + out + " ";
  // CLI11 converts integers with base 0: "010" was 8 steps, "0x1" hex, "-1" a seed of 2^64 - 1.
  Refused(kTrain, base + "--steps 010", {"--steps", "'010'", "decimal"});
  Refused(kTrain, base + "--steps 0x1", {"--steps", "'0x1'"});
  Refused(kTrain, base + "--steps 5abc", {"--steps", "'5abc'"});
  Refused(kTrain, base + "--steps 99999999999999999999", {"--steps", "[1, 1000000000]"});
  Refused(kTrain, base + "--steps 0", {"--steps"});
  Refused(kTrain, base + "--seed 010", {"--seed", "'010'"});
  Refused(kTrain, base + "--seed -1", {"--seed", "'-1'"});
  Refused(kTrain, base + "--seed 18446744073709551616", {"--seed"});
  Refused(kTrain, base + "--threads 010", {"--threads", "'010'"});
  Refused(kTrain, base + "--threads 100000", {"--threads", "'100000'"});
  Refused(kTrain, base + "--threads 0", {"--threads"});
  Refused(kTrain, base + "--checkpoint-every -5", {"--checkpoint-every", "'-5'"});
  Refused(kTrain, base + "--val-every 1e3", {"--val-every", "'1e3'"});
  CHECK_FALSE(fs::exists(out));
  // The evaluation apps: --job, --seed, --threads, --horizon; perturbation options finite.
  const std::string ev = "--models builtin:replay --tasks " + (dir.path / "none.h5").string() + " --out " + out + " ";
  Refused(kEval, ev + "--job -2", {"--job", "'-2'"});
  Refused(kEval, ev + "--job 0x1", {"--job"});
  Refused(kEval, ev + "--seed 010", {"--seed", "'010'"});
  Refused(kEval, ev + "--seed -1", {"--seed"});
  Refused(kEval, ev + "--threads 100000", {"--threads"});
  Refused(kEval, ev + "--horizon 0x10", {"--horizon"});
  Refused(kEval, ev + "--max-perturb nan", {"--max-perturb", "'nan'"});
  Refused(kEval, ev + "--step nan", {"--step", "'nan'"});
  Refused(kEval, ev + "--step 0x1p-4", {"--step"});
  Refused(kRobust, ev + "--max-perturb inf", {"--max-perturb"});
  Refused(kEval, ev + "--levels 0 nan", {"--levels", "'nan'"});
  Refused(kEval, ev + "--levels 0 -0.1", {"--levels"});
  Refused(kEval, ev + "--levels 0 0", {"--levels", "given twice"});
  Refused(kRobust, ev + "--levels 0.1 0.2 0.1", {"--levels", "given twice"});
  Refused(kPlot, "latent --model m --play p --tasks t --out o --seed -1", {"--seed"});
  Refused(kPlot, "latent --model m --play p --tasks t --out o --windows 010", {"--windows"});
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("issue 16: --shard K/N is strict", "[hardening16]") {
  test::TempDir dir;
  const std::string ev =
      "--models builtin:replay --tasks " + (dir.path / "none.h5").string() + " --out " + (dir.path / "o").string();
  for (const char* bad : {"1/2/3", "1.5/2", "1/2abc", "0x1/2", "-1/2", "1/0", "2/2", "/2", "1/", "01/2", "1 /2", "1"}) {
    INFO(bad);
    Refused(kEval, ev + " --shard '" + bad + "'", {"--shard"});
  }
}

TEST_CASE("issue 16: pg-train --resume refuses options it cannot apply and bad values in config.json", "[hardening16]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string(), cfg = (dir.path / "tiny.json").string();
  test::WriteTinyPlay(play, 4, 100);
  test::WriteBytes(cfg, test::TinyConfigJson(false));
  const std::string out = (dir.path / "run").string();
  const auto ok = test::Run(kTrain + " --method gcbc --data " + play + " --steps 4 --checkpoint-every 2 --threads 1 --out " +
                            out + " --config " + cfg);
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  // Options that cannot apply to a resumed run: one line, not silently ignored.
  for (const char* opt : {"--method lmp", "--steps 99", "--seed 3", "--threads 1", "--data x.h5", "--config c.json",
                          "--checkpoint-every 7", "--out elsewhere", "--val-data e.h5"}) {
    const std::string name = std::string(opt).substr(0, std::string(opt).find(' '));
    Refused(kTrain, "--resume " + out + " " + opt, {name, "cannot be used with --resume"});
  }
  // Values read back from config.json get the options' ranges, naming the file and the key.
  const std::string good = test::ReadBytes(out + "/config.json");
  fs::remove(out + "/model.pt");  // unfinished: resume reads the whole config
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    test::WriteBytes(out + "/config.json", t);
  };
  edit("\"steps\": 4", "\"steps\": -10");
  Refused(kTrain, "--resume " + out, {out + "/config.json", "key 'steps'", "-10"});
  edit("\"steps\": 4", "\"steps\": 99999999999");
  Refused(kTrain, "--resume " + out, {"config.json", "key 'steps'"});
  edit("\"threads\": 1", "\"threads\": 100000");
  Refused(kTrain, "--resume " + out, {"config.json", "key 'threads'", "100000"});
  edit("\"threads\": 1", "\"threads\": 0");
  Refused(kTrain, "--resume " + out, {"config.json", "key 'threads'"});
  edit("\"seed\": 1", "\"seed\": -1");
  Refused(kTrain, "--resume " + out, {"config.json", "key 'seed'"});
  edit("\"checkpoint_every\": 2", "\"checkpoint_every\": -5");
  Refused(kTrain, "--resume " + out, {"config.json", "key 'checkpoint_every'"});
}

TEST_CASE("issue 16: pg-plot ablation refuses bad labels, damaged summaries and inputs without play methods",
          "[hardening16]") {
  test::TempDir dir;
  std::string header = "method,label,labels,input,perturb_m,models,rollouts,success,ci95,ci_kind,success_end";
  for (int i = 0; i < 18; ++i) header += ",t" + std::to_string(i);
  auto row = [](const std::string& m, const std::string& label, const std::string& labels, const std::string& level,
                const std::string& success) {
    std::string r = m + "," + label + "," + labels + ",state," + level + ",1,18," + success + ",0.1,rollouts," + success;
    for (int i = 0; i < 18; ++i) r += ",0.5";
    return r + "\n";
  };
  auto write = [&](const std::string& name, const std::string& body) {
    fs::create_directories(dir.path / name);
    test::WriteBytes((dir.path / name / "summary.csv").string(), header + "\n" + body);
    return (dir.path / name).string();
  };
  const std::string play = write("play", row("lmp", "Play-LMP", "unlabeled", "0", "0.5") +
                                             row("gcbc", "Play-GCBC", "unlabeled", "0", "0.25"));
  const std::string expert = write("expert", row("bc", "BC", "labeled", "0", "0.6"));
  const std::string png = (dir.path / "a.png").string();
  const std::string tail = " --out " + png;
  // The good case draws.
  const auto r = test::Run(kPlot + " ablation --eval 30=" + play + " --expert " + expert + tail);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(png));
  fs::remove(png);
  for (const std::string label : {"inf", "nan", "-5", "1e308", "0", "abc", "", "0x10"})
    Refused(kPlot, "ablation --eval '" + label + "=" + play + "'" + tail, {"--eval", "MINUTES"});
  Refused(kPlot, "ablation --eval 30=" + play + " 30=" + play + tail, {"--eval", "given twice"});
  Refused(kPlot, "ablation --eval 30=" + play + " 3e1=" + play + tail, {"--eval", "given twice"});
  // Inputs with no play-trained method.
  Refused(kPlot, "ablation --eval 30=" + expert + tail, {expert + "/summary.csv", "no play-trained method"});
  // Truncated and edited summaries.
  const std::string good = test::ReadBytes(play + "/summary.csv");
  const std::string cut = write("cut", "");
  test::WriteBytes(cut + "/summary.csv", good.substr(0, good.size() - 30));
  Refused(kPlot, "ablation --eval 30=" + cut + tail, {cut + "/summary.csv"});
  test::WriteBytes(cut + "/summary.csv", header + "\n");
  Refused(kPlot, "ablation --eval 30=" + cut + tail, {cut + "/summary.csv", "no rows"});
  test::WriteBytes(cut + "/summary.csv", good.substr(0, good.find('\n') + 1) + row("lmp", "Play-LMP", "unlabeled", "0", "x"));
  Refused(kPlot, "ablation --eval 30=" + cut + tail, {cut + "/summary.csv:2", "success"});
  test::WriteBytes(cut + "/summary.csv", good.substr(0, good.find('\n') + 1) + row("lmp", "Play-LMP", "unlabeled", "0", "1.5"));
  Refused(kPlot, "ablation --eval 30=" + cut + tail, {cut + "/summary.csv:2", "success"});
  test::WriteBytes(cut + "/summary.csv", "garbage\n");
  Refused(kPlot, "ablation --eval 30=" + cut + tail, {cut + "/summary.csv:1"});
  CHECK_FALSE(fs::exists(png));
}

TEST_CASE("issue 16: JSON files are read with a size cap, regular files only and a nesting cap", "[hardening16]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string(), cfg = (dir.path / "tiny.json").string();
  test::WriteTinyPlay(play, 4, 100);
  test::WriteBytes(cfg, test::TinyConfigJson(false));
  const std::string out = (dir.path / "run").string();
  const std::string fresh = kTrain + " --method gcbc --data " + play + " --steps 4 --threads 1 --out " + out + " --config ";
  // --config: /dev/zero (read until OOM before), a directory, 10^6 nested arrays (SIGSEGV before),
  // a number out of double's range (named no file before).
  Refused(fresh, "/dev/zero", {"/dev/zero", "not a regular file"});
  Refused(fresh, dir.path.string(), {dir.path.string(), "directory"});
  const std::string deep = (dir.path / "deep.json").string();
  test::WriteBytes(deep, std::string(1000000, '[') + std::string(1000000, ']'));
  Refused(fresh, deep, {deep, "nested deeper than 64"});
  const std::string big = (dir.path / "big.json").string();
  test::WriteBytes(big, "{\"lr\": 0.001" + std::string(17 << 20, ' ') + "}");
  Refused(fresh, big, {big, "more than the 16777216"});
  fs::remove(big);
  const std::string huge = (dir.path / "huge.json").string();
  test::WriteBytes(huge, "{\"lr\": 1e400}");
  Refused(fresh, huge, {huge, "1e400"});
  CHECK_FALSE(fs::exists(out));
  // A finished run: config.json and model.json nested 10^6 deep are refused by --resume and pg-eval.
  const auto ok = test::Run(fresh + cfg);
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  const std::string cj = test::ReadBytes(out + "/config.json"), mj = test::ReadBytes(out + "/model.json");
  const std::string nested = "{\"a\": " + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  const std::string ev = " --tasks " + play + " --out " + (dir.path / "e").string();
  test::WriteBytes(out + "/config.json", nested);
  Refused(kTrain, "--resume " + out, {out + "/config.json", "nested deeper"});
  Refused(kEval, "--models " + out + ev, {out + "/config.json", "nested deeper"});
  test::WriteBytes(out + "/config.json", cj);
  test::WriteBytes(out + "/model.json", nested);
  Refused(kTrain, "--resume " + out, {out + "/model.json", "nested deeper"});
  Refused(kEval, "--models " + out + ev, {out + "/model.json", "nested deeper"});
  // model.pt that is a directory names it.
  test::WriteBytes(out + "/model.json", mj);
  fs::remove(out + "/model.pt");
  fs::create_directories(out + "/model.pt");
  Refused(kEval, "--models " + out + ev, {out + "/model.pt", "directory"});
}

TEST_CASE("issue 16: model.json and config.json are sealed: a one-digit edit is refused naming the file",
          "[hardening16]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string(), cfg = (dir.path / "tiny.json").string();
  test::WriteTinyPlay(play, 4, 100);
  test::WriteBytes(cfg, test::TinyConfigJson(false));
  const std::string out = (dir.path / "run").string();
  const auto ok = test::Run(kTrain + " --method gcbc --data " + play + " --steps 4 --threads 1 --out " + out +
                            " --config " + cfg);
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  const std::string cj = test::ReadBytes(out + "/config.json"), mj = test::ReadBytes(out + "/model.json");
  CHECK(cj.find("\"content_hash\"") != std::string::npos);
  CHECK(mj.find("\"content_hash\"") != std::string::npos);
  const std::string ev = " --tasks " + play + " --out " + (dir.path / "e").string();
  auto edit = [](const std::string& text, const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    return t;
  };
  // model.json: the replan interval and the bins, each one digit.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"replan_every\": 32", "\"replan_every\": 33"}, {"\"bins\": 256", "\"bins\": 257"}}) {
    INFO(from);
    test::WriteBytes(out + "/model.json", edit(mj, from, to));
    Refused(kTrain, "--resume " + out, {out + "/model.json", "content_hash"});
    Refused(kEval, "--models " + out + ev, {out + "/model.json", "content_hash"});
  }
  // Whitespace is not content: re-indented, the same model loads (the error is then the task set's).
  test::WriteBytes(out + "/model.json", edit(mj, "\"bins\": 256", "\"bins\":    256"));
  Refused(kEval, "--models " + out + ev, {"must be an expert set"});
  // Without the seal (a file of an older pg-train): refused, saying so.
  test::WriteBytes(out + "/model.json", edit(mj, "\"content_hash\"", "\"content_hash_\""));
  Refused(kEval, "--models " + out + ev, {out + "/model.json", "key 'content_hash': missing"});
  test::WriteBytes(out + "/model.json", mj);
  // config.json: the seed (a valid value) one digit off.
  test::WriteBytes(out + "/config.json", edit(cj, "\"seed\": 1", "\"seed\": 2"));
  Refused(kTrain, "--resume " + out, {out + "/config.json", "content_hash"});
  Refused(kEval, "--models " + out + ev, {out + "/config.json", "content_hash"});
  test::WriteBytes(out + "/config.json", cj);
  const auto back = test::Run(kTrain + " --resume " + out);
  INFO(back.err);
  CHECK(back.exit_code == 0);
}

TEST_CASE("issue 16: pg-eval --merge combines only parts of one evaluation, every job once and valid",
          "[hardening16]") {
  test::TempDir dir;
  const std::string expert = OneDemoPerTask(dir.path);
  const std::string common = " --models builtin:random builtin:replay --tasks " + expert +
                             " --only open_drawer,close_drawer --levels 0 0.1 --threads 1";
  auto part = [&](const std::string& exe, const std::string& name, const std::string& extra) {
    const std::string p = (dir.path / name).string();
    const std::string horizon = extra.find("--horizon") == std::string::npos ? " --horizon 30" : "";
    const auto r = test::Run(exe + common + horizon + extra + " --out " + p);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return p;
  };
  const std::string s0 = part(kEval, "s0", " --shard 0/2"), s1 = part(kEval, "s1", " --shard 1/2");
  const std::string m = (dir.path / "m").string();
  const auto ok = test::Run(kEval + " --merge " + s0 + " " + s1 + " --out " + m);
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  // Parts of other evaluations: another seed, horizon, action mode, a pg-robustness part, other shards.
  Refused(kEval, "--merge " + s0 + " " + part(kEval, "seed", " --shard 1/2 --seed 5") + " --out " + m, {"key 'seed'"});
  Refused(kEval, "--merge " + s0 + " " + part(kEval, "hor", " --shard 1/2 --horizon 31") + " --out " + m, {"key 'horizon'"});
  Refused(kEval, "--merge " + s0 + " " + part(kEval, "am", " --shard 1/2 --action-mode") + " --out " + m, {"key 'action_mode'"});
  Refused(kEval, "--merge " + s0 + " " + part(kRobust, "rob", " --shard 1/2") + " --out " + m, {"key 'command'"});
  Refused(kEval, "--merge " + s0 + " " + part(kEval, "s13", " --shard 1/3") + " --out " + m, {"key 'shards'"});
  Refused(kEval, "--merge " + s0 + " " + s0 + " --out " + m, {"appears twice"});
  Refused(kEval, "--merge " + s0 + " --out " + m, {"missing"});
  // --out equal to or inside an input.
  Refused(kEval, "--merge " + s0 + " " + s1 + " --out " + s0, {"--out", "is the input"});
  Refused(kEval, "--merge " + s0 + " " + s1 + " --out " + s1 + "/sub", {"--out", "inside the input"});
  fs::create_directories(dir.path / "model");
  Refused(kEval, "--models " + (dir.path / "model").string() + " --tasks " + expert + " --out " + (dir.path / "model").string(),
          {"--out", "is the input"});
  CHECK_FALSE(fs::exists(s1 + "/sub"));
  // Hand-edited records of a part.
  const std::string rp = s1 + "/records.csv", good = test::ReadBytes(rp);
  std::vector<std::string> lines;
  {
    std::istringstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  REQUIRE(lines.size() >= 3);
  auto with = [&](size_t row, int col, const std::string& value) {
    std::vector<std::string> f;
    std::stringstream ss(lines[row]);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    REQUIRE(f.size() == 15);
    f[static_cast<size_t>(col)] = value;
    std::string t;
    for (size_t i = 0; i < lines.size(); ++i) {
      std::string l = lines[i];
      if (i == row) {
        l.clear();
        for (size_t k = 0; k < f.size(); ++k) l += (k ? "," : "") + f[k];
      }
      t += l + "\n";
    }
    test::WriteBytes(rp, t);
  };
  const std::string merge = "--merge " + s0 + " " + s1 + " --out " + m;
  with(1, 8, "2");
  Refused(kEval, merge, {rp + ":2", "column success"});
  with(1, 0, "1x");
  Refused(kEval, merge, {rp + ":2", "column job"});
  with(1, 0, "99999");
  Refused(kEval, merge, {rp, "out of range"});
  with(1, 6, "nan");
  Refused(kEval, merge, {rp + ":2", "column perturb_m"});
  with(1, 6, "0.3");
  Refused(kEval, merge, {rp, "is not the job's level"});
  with(1, 2, "lmp");
  Refused(kEval, merge, {rp, "is not model"});
  with(1, 1, "runs/phantom");
  Refused(kEval, merge, {rp, "is not model"});
  with(1, 2, "\x1b[31mred");
  const auto esc = test::Run(kEval + " " + merge);
  CHECK(esc.exit_code == 2);
  CHECK(esc.err.find('\x1b') == std::string::npos);
  // A dropped row: the total is checked.
  std::string dropped;
  for (size_t i = 0; i < lines.size(); ++i)
    if (i != 2) dropped += lines[i] + "\n";
  test::WriteBytes(rp, dropped);
  Refused(kEval, merge, {"--merge", "missing"});
  test::WriteBytes(rp, good);
  CHECK(test::Run(kEval + " " + merge).exit_code == 0);
}

TEST_CASE("issue 16: a run or output directory has one writer at a time (flock)", "[hardening16]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string(), cfg = (dir.path / "tiny.json").string();
  test::WriteTinyPlay(play, 4, 100);
  test::WriteBytes(cfg, test::TinyConfigJson(false));
  const std::string out = (dir.path / "run").string();
  const std::string fresh = kTrain + " --method gcbc --data " + play + " --steps 4 --threads 1 --config " + cfg + " --out ";
  // This process holds the lock a writer would hold.
  auto hold = [](const std::string& d) {
    const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    return fd;
  };
  fs::create_directories(out);
  int fd = hold(out);
  Refused(fresh, out, {out, "another process is writing"});
  CHECK(fs::is_empty(out));
  ::close(fd);
  const auto ok = test::Run(fresh + out);
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  fd = hold(out);
  Refused(kTrain, "--resume " + out, {out, "another process is writing"});
  const std::string e = (dir.path / "e").string();
  fs::create_directories(e);
  const int fe = hold(e);
  Refused(kEval, "--models builtin:replay --tasks " + play + " --out " + e, {e, "another process is writing"});
  ::close(fe);
  ::close(fd);
  CHECK(test::Run(kTrain + " --resume " + out).exit_code == 0);
}

TEST_CASE("issue 16: the image size travels with an rgb model (a 64x64 model is evaluated with 64x64 images)",
          "[hardening16]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string();
  test::WriteTinyPlay(play, 4, 100, 64);
  const std::string out = (dir.path / "rgb").string();
  TrainTinyCli(dir.path, "--method gcbc --obs rgb --data " + play + " --out " + out);
  const std::string expert = OneDemoPerTask(dir.path);
  const auto r = test::Run(kEval + " --models " + out + " --tasks " + expert + " --only open_drawer --horizon 3 --threads 1 --out " +
                           (dir.path / "e").string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("camera image") == std::string::npos);
}

TEST_CASE("issue 16: pg-train estimates a config's memory and refuses one that cannot fit, before allocating",
          "[hardening16]") {
  test::TempDir dir;
  const std::string play = (dir.path / "play.h5").string(), cfg = (dir.path / "huge.json").string();
  test::WriteTinyPlay(play, 3, 120);
  // Every value within its allowed range, together far beyond any machine: a GRU policy of 8 x 8192
  // over whole windows of 4096 samples (~1.5 TB of activations). It was OOM-killed after ~20 s.
  test::WriteBytes(cfg, R"({"policy_mlp": 0, "policy_frames": 0, "bf16": 0, "policy_hidden": 8192, "policy_layers": 8,
                            "batch": 4096, "kappa_low": 100, "kappa_high": 110})");
  const std::string out = (dir.path / "run").string();
  Refused(kTrain, "--method gcbc --data " + play + " --steps 5 --out " + out + " --config " + cfg,
          {cfg, "needs about", "GiB available"});
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("issue 16: a bc run directory missing a task is refused before any rollout, naming the task",
          "[hardening16]") {
  test::TempDir dir;
  const std::string demos = (dir.path / "demos.h5").string();
  test::WriteTinyExpert(demos, 3, 2, 30);
  const std::string bc = (dir.path / "bc").string();
  TrainTinyCli(dir.path, "--method bc --tasks grasp_lift --data " + demos + " --out " + bc);
  const std::string expert = OneDemoPerTask(dir.path);
  const std::string out = (dir.path / "e").string();
  Refused(kEval, "--models " + bc + " --tasks " + expert + " --only grasp_lift,grasp_flat --horizon 3 --threads 1 --out " + out,
          {bc, "grasp_flat"});
  CHECK_FALSE(fs::exists(out + "/records.csv"));
  const auto ok = test::Run(kEval + " --models " + bc + " --tasks " + expert + " --only grasp_lift --horizon 3 --threads 1 --out " + out);
  INFO(ok.err);
  CHECK(ok.exit_code == 0);
}
