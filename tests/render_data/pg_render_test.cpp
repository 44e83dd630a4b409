// Camera images in datasets: obs/rgb in learning/dataset, pg-render (exact re-simulation + render)
// and pg-collect --obs rgb, which must write the same bytes as pg-collect followed by pg-render.
#include <catch2/catch.hpp>

#include <sstream>

#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <thread>

#include <H5Cpp.h>

#include "dataset/dataset.h"
#include "physics/state.h"
#include "render/renderer.h"
#include "core/error.h"
#include "core/hash.h"
#include "synthetic.h"
#include "episode_checks.h"
#include "h5_edit.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

std::string Collect(const std::string& args) { return std::string(PG_COLLECT_EXE) + " " + args; }
std::string RenderCmd(const std::string& args) { return std::string(PG_RENDER_EXE) + " " + args; }

std::string Bytes(const std::string& path) { return test::ReadBytes(path); }
using test::WriteBytes;

// A small play dataset (2 episodes x 180 steps), collected once per test process.
const std::string& BasePlay() {
  static test::TempDir dir;
  static const std::string path = [] {
    const std::string p = (dir.path / "base.h5").string();
    const auto r = test::Run(Collect("play --minutes 0.2 --slot-minutes 0.1 --seed 3 --threads 2 --out " + p));
    if (r.exit_code != 0) throw Error("pg-collect failed: " + r.err);
    return p;
  }();
  return path;
}

std::string CopyOf(const std::string& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  return to.string();
}

// Everything but the images.
void CheckSameButImages(const dataset::Episode& a, const dataset::Episode& b) { test::CheckSameEpisode(a, b); }

// One line on stderr, naming every needle.
void CheckOneLineError(const test::ProcessResult& r, int code, const std::vector<std::string>& needles) {
  INFO(r.out << r.err);
  CHECK(r.exit_code == code);
  // Progress lines (a line every few seconds on a slow machine) aside, exactly one line.
  int lines = 0;
  std::istringstream in(r.err);
  for (std::string l; std::getline(in, l);)
    if (l.find("/s, ETA") == std::string::npos) ++lines;
  CHECK(lines == 1);
  for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
}

// Temporary files pg-render or the writer may have left in `dir`.
int Leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

void Edit(const std::string& path, const std::function<void(hid_t)>& f) { test::EditH5(path, f); }

void Replace(hid_t file, const std::string& obj, std::vector<hsize_t> dims, hid_t type) {
  test::ReplaceH5(file, obj, std::move(dims), type);
}

std::vector<uint8_t> Frame(const dataset::Episode& e, int64_t t) {
  const size_t b = static_cast<size_t>(e.rgb_height) * e.rgb_width * 3;
  return std::vector<uint8_t>(e.rgb.begin() + t * b, e.rgb.begin() + (t + 1) * b);
}

}  // namespace

TEST_CASE("obs/rgb round trips through the dataset writer and reader", "[render-data][dataset]") {
  test::TempDir dir;
  dataset::Episode a = test::SyntheticEpisode("demo_0", 7, 1, 3);
  a.rgb_height = 5, a.rgb_width = 4;
  for (size_t i = 0; i < 7u * 5 * 4 * 3; ++i) a.rgb.push_back(static_cast<uint8_t>(i * 37 + i / 11));
  const dataset::Episode b = test::SyntheticEpisode("demo_1", 3, 2, 3);  // no images
  const std::string p = (dir.path / "rgb.h5").string(), q = (dir.path / "rgb2.h5").string();
  dataset::WriteDataset(p, test::SyntheticInfo(), {a, b}, {{"train", {"demo_0", "demo_1"}}});
  dataset::WriteDataset(q, test::SyntheticInfo(), {a, b}, {{"train", {"demo_0", "demo_1"}}});
  CHECK(Bytes(p) == Bytes(q));  // byte-reproducible with images too

  const dataset::Dataset d = dataset::ReadDataset(p);
  REQUIRE(d.episodes.size() == 2);
  CheckSameButImages(d.episodes[0], a);
  CHECK(d.episodes[0].rgb == a.rgb);
  CHECK(d.episodes[0].rgb_height == 5);
  CHECK(d.episodes[0].rgb_width == 4);
  CHECK(!d.episodes[1].has_rgb());

  const dataset::DatasetReader r(p);
  int h = 0, w = 0;
  CHECK(r.HasRgb("demo_0", &h, &w));
  CHECK((h == 5 && w == 4));
  CHECK(!r.HasRgb("demo_1"));
  CHECK(r.ReadObservations("demo_0").rgb.empty());
  const std::vector<uint8_t> slice = r.ReadRgb("demo_0", 2, 3);
  CHECK(slice == std::vector<uint8_t>(a.rgb.begin() + 2 * 60, a.rgb.begin() + 5 * 60));
  CHECK(r.ReadRgb("demo_0", 7, 0).empty());
  CHECK_THROWS_WITH(r.ReadRgb("demo_0", 5, 3), Catch::Contains("/data/demo_0/obs/rgb: images [5, 8) are out of range"));
  CHECK_THROWS_WITH(r.ReadRgb("demo_1", 0, 1), Catch::Contains("/data/demo_1/obs/rgb: missing"));

  // Stored as documented: uint8 N x H x W x 3, one image per chunk, shuffle + deflate.
  {
    H5::Exception::dontPrint();
    H5::H5File f(p, H5F_ACC_RDONLY);
    H5::DataSet ds = f.openDataSet("/data/demo_0/obs/rgb");
    hsize_t dims[4], chunk[4];
    REQUIRE(ds.getSpace().getSimpleExtentNdims() == 4);
    ds.getSpace().getSimpleExtentDims(dims);
    CHECK((dims[0] == 7 && dims[1] == 5 && dims[2] == 4 && dims[3] == 3));
    const H5::DSetCreatPropList pl = ds.getCreatePlist();
    REQUIRE(pl.getChunk(4, chunk) == 4);
    CHECK((chunk[0] == 1 && chunk[1] == 5 && chunk[2] == 4 && chunk[3] == 3));
    CHECK(pl.getNfilters() == 2);
  }

  SECTION("the writer refuses inconsistent images") {
    dataset::Episode bad = a;
    bad.rgb.pop_back();
    CHECK_THROWS_WITH(dataset::WriteDataset((dir.path / "x.h5").string(), test::SyntheticInfo(), {bad}, {}),
                      Catch::Contains("/data/demo_0/obs/rgb: expected 7 x 5 x 4 x 3 bytes (420), got 419"));
    bad = a;
    bad.rgb_width = 0;
    CHECK_THROWS_WITH(dataset::WriteDataset((dir.path / "x.h5").string(), test::SyntheticInfo(), {bad}, {}),
                      Catch::Contains("/data/demo_0/obs/rgb: image size 5 x 0"));
    CHECK(!fs::exists(dir.path / "x.h5"));
  }
  SECTION("the reader refuses obs/rgb of the wrong shape or type") {
    const std::vector<std::pair<std::vector<hsize_t>, hid_t>> bad{
        {{6, 5, 4, 3}, H5T_STD_U8LE}, {{7, 5, 4}, H5T_STD_U8LE}, {{7, 5, 4, 4}, H5T_STD_U8LE},
        {{7, 0, 4, 3}, H5T_STD_U8LE}, {{7, 5, 4, 3}, H5T_STD_U16LE}};
    for (const auto& [dims, type] : bad) {
      const std::string e = CopyOf(p, dir.path / "edited.h5");
      Edit(e, [&](hid_t f) { Replace(f, "/data/demo_0/obs/rgb", dims, type); });
      try {
        dataset::ReadDataset(e);
        FAIL("no error");
      } catch (const Error& ex) {
        const std::string what = ex.what();
        INFO(what);
        CHECK(what.find(e + ": /data/demo_0/obs/rgb: ") == 0);
        CHECK(what.find('\n') == std::string::npos);
      }
      const dataset::DatasetReader er(e);
      CHECK_THROWS_WITH(er.HasRgb("demo_0"), Catch::Contains("/data/demo_0/obs/rgb: "));
    }
  }
}

TEST_CASE("pg-render adds obs/rgb and changes nothing else", "[render-data][pg-render]") {
  test::TempDir dir;
  const std::string in = CopyOf(BasePlay(), dir.path / "in.h5");
  const std::string before = Bytes(in);
  const std::string out = (dir.path / "out.h5").string();
  const auto r = test::Run(RenderCmd(in + " --size 32 --threads 2 --out " + out));
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("wrote " + out + ": 2 episodes, 360 images of 32 x 32") != std::string::npos);
  CHECK(Bytes(in) == before);  // --out leaves the input alone
  CHECK(Leftovers(dir.path) == 0);

  const dataset::Dataset a = dataset::ReadDataset(in), b = dataset::ReadDataset(out);
  CHECK(a.info.kind == b.info.kind);
  CHECK(a.info.env_json == b.info.env_json);
  CHECK(a.info.config_json == b.info.config_json);
  CHECK(a.info.git == b.info.git);
  CHECK(a.info.model_hash == b.info.model_hash);
  CHECK(a.info.seed == b.info.seed);
  CHECK(a.masks == b.masks);
  CHECK(a.total == b.total);
  REQUIRE(a.episodes.size() == b.episodes.size());
  const auto model = test::ShippedModel();
  render::Renderer renderer(model, 32, 32);
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    const dataset::Episode& e = b.episodes[i];
    CheckSameButImages(a.episodes[i], e);
    CHECK(!a.episodes[i].has_rgb());
    REQUIRE(e.rgb_height == 32);
    REQUIRE(e.rgb_width == 32);
    REQUIRE(e.rgb.size() == static_cast<size_t>(e.num_samples) * 32 * 32 * 3);
    // Image 0 is the restored keyframe 0, rendered directly.
    const physics::State s0 = physics::Deserialize(e.keyframe_states[0], *model, "keyframe 0");
    CHECK(Frame(e, 0) == renderer.Render(s0).rgb);
    // A keyframe k at step s is the state before action s: image s (s < N) shows it.
    for (size_t k = 1; k < e.keyframe_steps.size(); ++k) {
      if (e.keyframe_steps[k] >= e.num_samples) continue;
      const physics::State sk = physics::Deserialize(e.keyframe_states[k], *model, "keyframe");
      CHECK(Frame(e, e.keyframe_steps[k]) == renderer.Render(sk).rgb);
    }
    // Not constant: the scene is drawn (not just background), and the robot moves.
    const std::vector<uint8_t> f0 = Frame(e, 0);
    int drawn = 0;
    for (size_t p = 0; p < f0.size(); p += 3)
      drawn += f0[p] != render::kBackground[0] || f0[p + 1] != render::kBackground[1] || f0[p + 2] != render::kBackground[2];
    CHECK(drawn > 32 * 32 / 4);
    std::set<uint64_t> distinct;
    for (int64_t t = 0; t < e.num_samples; ++t) {
      const std::vector<uint8_t> f = Frame(e, t);
      Hasher hh;
      hh.Bytes(f.data(), f.size());
      distinct.insert(hh.Digest());
    }
    CHECK(distinct.size() > static_cast<size_t>(e.num_samples / 4));
  }
}

TEST_CASE("pg-render output is the same for every thread count, in place or not", "[render-data][pg-render][determinism]") {
  test::TempDir dir;
  const std::string in = CopyOf(BasePlay(), dir.path / "in.h5");
  const std::string o1 = (dir.path / "t1.h5").string(), o3 = (dir.path / "t3.h5").string();
  const auto r1 = test::Run(RenderCmd(in + " --size 24 --threads 1 --out " + o1));
  const auto r3 = test::Run(RenderCmd(in + " --size 24 --threads 3 --out " + o3));
  INFO(r1.err << r3.err);
  REQUIRE(r1.exit_code == 0);
  REQUIRE(r3.exit_code == 0);
  CHECK(Bytes(o1) == Bytes(o3));
  // In place: the input is replaced by the same bytes; rendering again at the same size is a no-op.
  const auto ri = test::Run(RenderCmd(in + " --size 24"));
  REQUIRE(ri.exit_code == 0);
  CHECK(Bytes(in) == Bytes(o1));
  const auto again = test::Run(RenderCmd(in + " --size 24 --threads 2"));
  REQUIRE(again.exit_code == 0);
  CHECK(Bytes(in) == Bytes(o1));
  CHECK(Leftovers(dir.path) == 0);
}

TEST_CASE("pg-collect --obs rgb writes the same bytes as pg-collect + pg-render", "[render-data][pg-collect]") {
  test::TempDir dir;
  // The play arguments are BasePlay()'s, whose file is the state-only collection.
  for (const std::string kind : {"play --minutes 0.2 --slot-minutes 0.1 --seed 3",
                                 "expert --demos 1 --val 0 --test 0 --tasks push_green --seed 4"}) {
    INFO(kind);
    const bool play = kind.rfind("play", 0) == 0;
    const std::string state = play ? BasePlay() : (dir.path / "state.h5").string();
    const std::string rgb = (dir.path / "rgb.h5").string(), rendered = (dir.path / "rendered.h5").string();
    if (!play) {
      const auto a = test::Run(Collect(kind + " --threads 2 --out " + state));
      INFO(a.err);
      REQUIRE(a.exit_code == 0);
    }
    const auto b = test::Run(Collect(kind + " --threads 2 --obs rgb --size 32 --out " + rgb));
    INFO(b.err);
    REQUIRE(b.exit_code == 0);
    const auto c = test::Run(RenderCmd(state + " --size 32 --out " + rendered));
    INFO(c.err);
    REQUIRE(c.exit_code == 0);
    CHECK(Bytes(rgb) == Bytes(rendered));
    const dataset::DatasetReader r(rgb);
    int h = 0, w = 0;
    CHECK(r.HasRgb(r.episode_names().front(), &h, &w));
    CHECK((h == 32 && w == 32));
  }
  // --obs state is the default (no images).
  const std::string s = (dir.path / "s.h5").string();
  REQUIRE(test::Run(Collect("play --minutes 0.2 --slot-minutes 0.1 --seed 3 --obs state --out " + s)).exit_code == 0);
  CHECK(Bytes(s) == Bytes(BasePlay()));
  CHECK(!dataset::DatasetReader(s).HasRgb("demo_0"));
  const auto bad = test::Run(Collect("random --minutes 0.1 --obs depth --out " + s));
  CHECK(bad.exit_code != 0);
}

TEST_CASE("pg-render: bad input exits 2 with one line naming file and dataset, a mismatch exits 1",
          "[render-data][pg-render][bad-input]") {
  test::TempDir dir;
  SECTION("missing file") {
    const std::string p = (dir.path / "nope.h5").string();
    CheckOneLineError(test::Run(RenderCmd(p + " --size 16")), 2, {"pg-render: error: ", p, "cannot open"});
  }
  SECTION("not a dataset") {
    const std::string p = (dir.path / "text.h5").string();
    WriteBytes(p, "not a dataset\n");
    CheckOneLineError(test::Run(RenderCmd(p + " --size 16")), 2, {p, "not a readable HDF5 file"});
    CHECK(Bytes(p) == "not a dataset\n");
  }
  SECTION("an episode of the wrong shape") {
    const std::string p = CopyOf(BasePlay(), dir.path / "shape.h5");
    Edit(p, [](hid_t f) { Replace(f, "/data/demo_1/obs/state", {180, 18}, H5T_IEEE_F64LE); });
    const std::string before = Bytes(p);
    CheckOneLineError(test::Run(RenderCmd(p + " --size 16 --threads 2")), 2,
                      {p + ": /data/demo_1/obs/state: expected 180 x 19, got 180 x 18"});
    CHECK(Bytes(p) == before);  // in place, failed: the input is untouched
    CHECK(Leftovers(dir.path) == 0);
  }
  SECTION("images of another size already there") {
    const std::string p = CopyOf(BasePlay(), dir.path / "sized.h5");
    REQUIRE(test::Run(RenderCmd(p + " --size 16")).exit_code == 0);
    const std::string before = Bytes(p);
    const std::string out = (dir.path / "out.h5").string();
    CheckOneLineError(test::Run(RenderCmd(p + " --size 20 --out " + out)), 2,
                      {p + ": /data/demo_0/obs/rgb: already holds 16 x 16 images"});
    CHECK(!fs::exists(out));
    CHECK(Bytes(p) == before);
  }
  SECTION("a stored action that does not reproduce the stored observations") {
    dataset::Dataset d = dataset::ReadDataset(BasePlay());
    d.episodes[1].actions[40 * 8 + 0] += 0.01;  // demo_1, step 40: the next observation differs
    const std::string p = (dir.path / "altered.h5").string(), out = (dir.path / "out.h5").string();
    dataset::WriteDataset(p, d.info, d.episodes, d.masks);
    CheckOneLineError(test::Run(RenderCmd(p + " --size 16 --out " + out)), 1,
                      {p + ": /data/demo_1/next_obs/state: step 40 ", "re-simulation differs"});
    CHECK(!fs::exists(out));
    CHECK(Leftovers(dir.path) == 0);
  }
  SECTION("usage") {
    CHECK(test::Run(RenderCmd("")).exit_code != 0);
    const auto h = test::Run(RenderCmd("--help"));
    CHECK(h.exit_code == 0);
    CHECK(h.out.find("--size") != std::string::npos);
    CHECK(h.out.find("128") != std::string::npos);  // defaults shown
  }
}

TEST_CASE("a pg-render killed mid-write leaves the input intact and no partial output", "[render-data][pg-render][atomic]") {
  test::TempDir dir;
  const std::string in = CopyOf(BasePlay(), dir.path / "in.h5");
  const std::string before = Bytes(in);
  const std::string out = (dir.path / "out.h5").string();
  for (const std::string& target : {std::string(""), " --out " + out}) {
    const std::string final_name = target.empty() ? in : out;
    const std::string cmd = RenderCmd(in + " --size 128 --threads 1" + target) + " > /dev/null 2>&1 & echo $!";
    const auto r = test::Run(cmd);
    const int pid = std::stoi(r.out);
    const fs::path tmp = final_name + ".tmp." + std::to_string(pid);
    // Kill once the temporary holds more than the empty file the writer starts with: an episode
    // with its images is being (or has been) written, the rename has not happened.
    std::error_code ec;
    uintmax_t first_size = 0;
    bool killed_mid_write = false;
    for (int i = 0; i < 60000 && test::Running(pid); ++i) {
      if (fs::exists(tmp, ec)) {
        const uintmax_t size = fs::file_size(tmp, ec);
        if (first_size == 0) first_size = size;
        if (size > first_size) {
          killed_mid_write = ::kill(pid, SIGKILL) == 0;
          break;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (int i = 0; i < 500 && test::Running(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    INFO("target: " << (target.empty() ? "in place" : target));
    REQUIRE(killed_mid_write);
    CHECK(Bytes(in) == before);  // the input is untouched
    if (!target.empty()) CHECK_FALSE(fs::exists(out));
    CHECK(fs::exists(tmp));
    fs::remove(tmp);
  }
}
