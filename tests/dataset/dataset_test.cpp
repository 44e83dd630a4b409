// dataset/dataset: write -> read round trip, byte-reproducible files, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include <H5Cpp.h>

#include "dataset/dataset.h"
#include "core/error.h"
#include "synthetic.h"
#include "episode_checks.h"
#include "h5_edit.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

using test::ReadBytes;
using test::WriteBytes;

std::vector<dataset::Episode> ThreeEpisodes() {
  // Written out of natural order on purpose; 5000 samples span several chunks.
  return {test::SyntheticEpisode("demo_10", 5000, 3, 150), test::SyntheticEpisode("demo_0", 1, 1, 150),
          test::SyntheticEpisode("demo_2", 301, 2, 150)};
}

const dataset::Masks kMasks = {{"train", {"demo_0", "demo_10"}}, {"val", {"demo_2"}}};

void CheckSame(const dataset::Episode& a, const dataset::Episode& b) { test::CheckSameEpisode(a, b); }

// Expects ReadDataset to throw a one-line pg::Error containing every needle.
void ExpectReadError(const std::string& path, const std::vector<std::string>& needles) {
  try {
    dataset::ReadDataset(path);
    FAIL("no error reading " << path);
  } catch (const Error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find('\n') == std::string::npos);
    CHECK(what.find(path) != std::string::npos);
    for (const auto& n : needles) CHECK(what.find(n) != std::string::npos);
  }
}

void Edit(const std::string& path, const std::function<void(hid_t)>& f) { test::EditH5(path, f); }

void Delete(hid_t file, const std::string& obj) { REQUIRE(H5Ldelete(file, obj.c_str(), H5P_DEFAULT) >= 0); }

// Replaces `obj` with a dataset of the given dims and type, filled from `data` (or zeros).
void Replace(hid_t file, const std::string& obj, std::vector<hsize_t> dims, hid_t type, const void* data = nullptr) {
  test::ReplaceH5(file, obj, std::move(dims), type, data);
}

void SetIntAttr(hid_t file, const std::string& obj, const std::string& name, int64_t v) {
  const hid_t o = H5Oopen(file, obj.c_str(), H5P_DEFAULT);
  REQUIRE(o >= 0);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  REQUIRE(a >= 0);
  REQUIRE(H5Awrite(a, H5T_NATIVE_INT64, &v) >= 0);
  H5Aclose(a);
  H5Oclose(o);
}

}  // namespace

TEST_CASE("dataset write -> read round trip is bit-exact", "[dataset][dataset]") {
  test::TempDir dir;
  const std::string path = (dir.path / "rt.h5").string();
  const auto eps = ThreeEpisodes();
  const dataset::DatasetInfo info = test::SyntheticInfo();
  dataset::WriteDataset(path, info, eps, kMasks);
  REQUIRE(fs::exists(path));
  for (const auto& f : fs::directory_iterator(dir.path)) CHECK(f.path().filename() == "rt.h5");  // no temporaries left

  const dataset::Dataset d = dataset::ReadDataset(path);
  CHECK(d.info.kind == info.kind);
  CHECK(d.info.env_json == info.env_json);
  CHECK(d.info.config_json == info.config_json);
  CHECK(d.info.control_hz == info.control_hz);
  CHECK(d.info.physics_hz == info.physics_hz);
  CHECK(d.info.model_hash == info.model_hash);
  CHECK(d.info.seed == info.seed);
  CHECK(d.info.git == info.git);
  CHECK(d.info.obs_names == info.obs_names);
  CHECK(d.info.action_names == info.action_names);
  CHECK(d.total == 5302);
  CHECK(d.masks == kMasks);
  REQUIRE(d.episodes.size() == 3);
  // Collection order is the natural order of the names.
  CHECK(d.episodes[0].name == "demo_0");
  CHECK(d.episodes[1].name == "demo_2");
  CHECK(d.episodes[2].name == "demo_10");
  for (const auto& e : eps) {
    const dataset::Episode* r = d.Find(e.name);
    REQUIRE(r);
    CheckSame(e, *r);
  }

  // The lazy reader gives the same, and the observation-only read.
  dataset::DatasetReader reader(path);
  CHECK(reader.NumSamples("demo_10") == 5000);
  CheckSame(eps[2], reader.Read("demo_2"));
  const dataset::Episode o = reader.ReadObservations("demo_10");
  CHECK(test::BitEqual(o.obs_state, eps[0].obs_state));
  CHECK(test::BitEqual(o.next_obs_state, eps[0].next_obs_state));
  CHECK_THROWS_AS(reader.Read("demo_3"), Error);
}

TEST_CASE("labels (corrective play) round trip beside the actions - a file without them reads none", "[dataset][dataset]") {
  test::TempDir dir;
  const std::string path = (dir.path / "labels.h5").string();
  dataset::Episode a = test::SyntheticEpisode("demo_0", 12, 4, 5);
  dataset::Episode b = test::SyntheticEpisode("demo_1", 7, 5, 5);
  a.labels = a.actions;
  for (size_t i = 0; i < a.labels.size(); ++i) a.labels[i] += 0.001 * static_cast<double>(i % 7);
  dataset::WriteDataset(path, test::SyntheticInfo(), {a, b}, {});
  const dataset::Dataset d = dataset::ReadDataset(path);
  REQUIRE(d.episodes.size() == 2);
  CheckSame(a, d.episodes[0]);
  CHECK(d.episodes[0].labels != d.episodes[0].actions);
  CHECK(d.episodes[1].labels.empty());
}

TEST_CASE("expert tasks and empty masks round trip", "[dataset][dataset]") {
  test::TempDir dir;
  const std::string path = (dir.path / "expert.h5").string();
  const std::vector<dataset::Episode> eps{test::SyntheticEpisode("demo_0", 20, 1, 5, "open_drawer"),
                                           test::SyntheticEpisode("demo_1", 30, 2, 100, "push_red_button")};
  dataset::WriteDataset(path, test::SyntheticInfo("expert"), eps, {{"train", {"demo_0", "demo_1"}}, {"test", {}}});
  const dataset::Dataset d = dataset::ReadDataset(path);
  CHECK(d.episodes[0].task == "open_drawer");
  CHECK(d.episodes[1].task == "push_red_button");
  CHECK(d.masks.at("test").empty());
  CHECK(d.masks.count("val") == 0);
  // An expert episode without a task is refused.
  CHECK_THROWS_WITH(dataset::WriteDataset((dir.path / "bad.h5").string(), test::SyntheticInfo("expert"),
                                           {test::SyntheticEpisode("demo_0", 5, 1)}, {}),
                    Catch::Contains("needs a task"));
}

TEST_CASE("the same inputs give byte-identical files", "[dataset][dataset][determinism]") {
  test::TempDir dir;
  const std::string a = (dir.path / "a.h5").string(), b = (dir.path / "b.h5").string();
  dataset::WriteDataset(a, test::SyntheticInfo(), ThreeEpisodes(), kMasks);
  dataset::WriteDataset(b, test::SyntheticInfo(), ThreeEpisodes(), kMasks);
  const std::string ba = ReadBytes(a), bb = ReadBytes(b);
  CHECK(ba.size() > 100000);
  CHECK(ba == bb);
  // ... also from two processes (a different pid, another time).
  const std::string c = (dir.path / "c.h5").string(), e = (dir.path / "e.h5").string();
  REQUIRE(test::Run(std::string(PG_WRITE_DATASET_EXE) + " --synthetic " + c + " 4 500 9").exit_code == 0);
  ::usleep(1100 * 1000);  // a second later: object times would show
  REQUIRE(test::Run(std::string(PG_WRITE_DATASET_EXE) + " --synthetic " + e + " 4 500 9").exit_code == 0);
  CHECK(ReadBytes(c) == ReadBytes(e));
}

TEST_CASE("a file written by an earlier build still reads the same", "[dataset][dataset][golden]") {
  // tests/data/tiny_play.h5 = pg-test-write-dataset --synthetic tiny_play.h5 2 40 5
  const std::string path = std::string(PG_TEST_DATA_DIR) + "/tiny_play.h5";
  const dataset::Dataset d = dataset::ReadDataset(path);
  REQUIRE(d.episodes.size() == 2);
  CHECK(d.info.seed == 5);
  for (int i = 0; i < 2; ++i) CheckSame(test::SyntheticEpisode("demo_" + std::to_string(i), 40, 5000 + i), d.episodes[i]);
}

TEST_CASE("natural order of episode names", "[dataset][dataset]") {
  CHECK(dataset::NaturalLess("demo_2", "demo_10"));
  CHECK_FALSE(dataset::NaturalLess("demo_10", "demo_2"));
  CHECK(dataset::NaturalLess("demo_9", "demo_10"));
  CHECK(dataset::NaturalLess("demo_1", "demo_01"));  // equal values: the shorter spelling first
  CHECK(dataset::NaturalLess("a", "b"));
  CHECK(dataset::NaturalLess("demo", "demo_0"));
  CHECK_FALSE(dataset::NaturalLess("demo_3", "demo_3"));
}

TEST_CASE("bad files give one-line errors naming the file and the object", "[dataset][dataset][bad-input]") {
  test::TempDir dir;
  const std::string good = (dir.path / "good.h5").string();
  const std::vector<dataset::Episode> eps{test::SyntheticEpisode("demo_0", 10, 1, 4), test::SyntheticEpisode("demo_1", 12, 2, 4)};
  dataset::WriteDataset(good, test::SyntheticInfo(), eps, {{"train", {"demo_0"}}, {"val", {"demo_1"}}});
  const std::string bytes = ReadBytes(good);
  auto copy = [&](const std::string& name) {
    const std::string p = (dir.path / name).string();
    WriteBytes(p, bytes);
    return p;
  };

  SECTION("missing file") { ExpectReadError((dir.path / "nope.h5").string(), {"cannot open"}); }
  SECTION("not an HDF5 file") {
    const std::string p = (dir.path / "text.h5").string();
    WriteBytes(p, "demo_0,1,2,3\nthis is not HDF5\n");
    ExpectReadError(p, {"not a readable HDF5 file"});
    WriteBytes(p, "");
    ExpectReadError(p, {"not a readable HDF5 file"});
  }
  SECTION("truncated files, cut anywhere") {
    for (double frac : {0.999, 0.9, 0.5, 0.2, 0.01}) {
      const std::string p = (dir.path / "cut.h5").string();
      WriteBytes(p, bytes.substr(0, static_cast<size_t>(bytes.size() * frac)));
      INFO("kept " << frac << " of " << bytes.size() << " bytes");
      ExpectReadError(p, {"not a readable HDF5 file"});
    }
  }
  SECTION("a foreign HDF5 file") {
    const std::string p = (dir.path / "foreign.h5").string();
    REQUIRE(test::Run(std::string(PG_WRITE_DATASET_EXE) + " --foreign " + p).exit_code == 0);
    // Unsealed: refused before HDF5 parses it; the import path parses it in a child process.
    ExpectReadError(p, {"not sealed by Playground", "pg-import"});
    try {
      dataset::ImportForeign(p, (dir.path / "imported.h5").string());
      FAIL("imported a file without /data");
    } catch (const Error& e) {
      CHECK(std::string(e.what()).find("/data: missing") != std::string::npos);
    }
    CHECK_FALSE(fs::exists(dir.path / "imported.h5"));
  }
  SECTION("a missing dataset") {
    const std::string p = copy("missing.h5");
    Edit(p, [](hid_t f) { Delete(f, "/data/demo_1/obs/state"); });
    ExpectReadError(p, {"/data/demo_1/obs/state: missing"});
  }
  SECTION("a missing group") {
    const std::string p = copy("missing_group.h5");
    Edit(p, [](hid_t f) { Delete(f, "/data/demo_0/next_obs"); });
    ExpectReadError(p, {"/data/demo_0/next_obs: missing"});
  }
  SECTION("a missing attribute") {
    const std::string p = copy("missing_attr.h5");
    Edit(p, [](hid_t f) { REQUIRE(H5Adelete_by_name(f, "/data", "env_args", H5P_DEFAULT) >= 0); });
    ExpectReadError(p, {"/data: attribute 'env_args' missing"});
  }
  SECTION("wrong shape") {
    const std::string p = copy("shape.h5");
    Edit(p, [](hid_t f) { Replace(f, "/data/demo_0/actions", {10, 7}, H5T_IEEE_F64LE); });
    ExpectReadError(p, {"/data/demo_0/actions: expected 10 x 8, got 10 x 7"});
  }
  SECTION("wrong number of rows") {
    const std::string p = copy("rows.h5");
    Edit(p, [](hid_t f) { Replace(f, "/data/demo_1/rewards", {11}, H5T_IEEE_F64LE); });
    ExpectReadError(p, {"/data/demo_1/rewards: expected 12, got 11"});
  }
  SECTION("wrong type") {
    const std::string p = copy("type.h5");
    Edit(p, [](hid_t f) { Replace(f, "/data/demo_0/next_obs/state", {10, 19}, H5T_IEEE_F32LE); });
    ExpectReadError(p, {"/data/demo_0/next_obs/state: expected float64, got float32"});
  }
  SECTION("a non-finite number") {
    const std::string p = copy("nan.h5");
    std::vector<double> obs = eps[0].obs_state;
    obs[3 * 19 + 5] = std::nan("");
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_0/obs/state", {10, 19}, H5T_IEEE_F64LE, obs.data()); });
    ExpectReadError(p, {"/data/demo_0/obs/state: row 3, column 5 (obs_5) is not finite"});
  }
  SECTION("a named observation key that disagrees with obs/state") {
    const std::string p = copy("key.h5");
    std::vector<double> block(10 * 3);
    for (int r = 0; r < 10; ++r)
      for (int c = 0; c < 3; ++c) block[r * 3 + c] = eps[0].obs_state[r * 19 + 8 + c];
    block[7 * 3 + 1] += 1;
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_0/obs/block_pos", {10, 3}, H5T_IEEE_F64LE, block.data()); });
    ExpectReadError(p, {"/data/demo_0/obs/block_pos: row 7 differs from obs/state column 9"});
  }
  SECTION("lamp values other than 0/1") {
    const std::string p = copy("lights.h5");
    std::vector<uint8_t> l = eps[1].lights;
    l[5] = 7;
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_1/obs/lights", {12, 3}, H5T_STD_U8LE, l.data()); });
    ExpectReadError(p, {"/data/demo_1/obs/lights: row 1, column 2 is 7, expected 0 or 1"});
  }
  SECTION("keyframe offsets inconsistent") {
    const std::string p = copy("offsets.h5");
    // demo_0: keyframes at 0, 4, 8, 10.
    const int64_t bad[5] = {0, 300, 200, 900, 1000};
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_0/states/offsets", {5}, H5T_STD_I64LE, bad); });
    ExpectReadError(p, {"/data/demo_0/states/offsets: offsets[2] = 200 does not exceed offsets[1] = 300"});
  }
  SECTION("keyframe offsets of the wrong count") {
    const std::string p = copy("offsets_n.h5");
    const int64_t bad[3] = {0, 300, 400};
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_0/states/offsets", {3}, H5T_STD_I64LE, bad); });
    ExpectReadError(p, {"/data/demo_0/states/offsets: expected 5, got 3"});
  }
  SECTION("keyframe offsets past the bytes") {
    const std::string p = copy("offsets_end.h5");
    int64_t total = 0;
    for (const auto& s : eps[0].keyframe_states) total += static_cast<int64_t>(s.size());
    const int64_t bad[5] = {0, 1, 2, 3, total + 1};
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_0/states/offsets", {5}, H5T_STD_I64LE, bad); });
    ExpectReadError(p, {"/data/demo_0/states/offsets: the last offset is " + std::to_string(total + 1)});
  }
  SECTION("keyframe steps not starting at 0") {
    const std::string p = copy("steps.h5");
    const int64_t bad[4] = {1, 4, 8, 10};
    Edit(p, [&](hid_t f) { Replace(f, "/data/demo_0/states/keyframe_steps", {4}, H5T_STD_I64LE, bad); });
    ExpectReadError(p, {"/data/demo_0/states/keyframe_steps: the first is 1, expected 0"});
  }
  SECTION("a total that does not add up") {
    const std::string p = copy("total.h5");
    Edit(p, [](hid_t f) { SetIntAttr(f, "/data", "total", 23); });
    ExpectReadError(p, {"/data: attribute 'total' is 23 but the episodes hold 22 samples"});
  }
  SECTION("num_samples disagreeing with the arrays") {
    const std::string p = copy("num.h5");
    Edit(p, [](hid_t f) {
      SetIntAttr(f, "/data/demo_0", "num_samples", 11);
      SetIntAttr(f, "/data", "total", 23);
    });
    ExpectReadError(p, {"/data/demo_0/actions: expected 11 x 8, got 10 x 8"});
  }
  SECTION("a mask naming an unknown episode") {
    const std::string p = copy("mask.h5");
    Edit(p, [](hid_t f) {
      const hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, H5T_VARIABLE);
      const char* names[1] = {"demo_7"};
      Replace(f, "/mask/val", {1}, t, names);
      H5Tclose(t);
    });
    ExpectReadError(p, {"/mask/val: names episode 'demo_7', which is not in /data"});
  }
  SECTION("an object of the wrong kind") {
    const std::string p = copy("kind.h5");
    Edit(p, [](hid_t f) { Replace(f, "/data/demo_1/states", {3}, H5T_STD_I64LE); });
    ExpectReadError(p, {"/data/demo_1/states: expected a group"});
  }
}

TEST_CASE("the writer refuses invalid episodes and leaves no file", "[dataset][dataset][bad-input]") {
  test::TempDir dir;
  const std::string path = (dir.path / "w.h5").string();
  auto expect = [&](const dataset::Episode& e, const std::string& needle, const dataset::Masks& masks = {}) {
    try {
      dataset::WriteDataset(path, test::SyntheticInfo(), {test::SyntheticEpisode("demo_0", 5, 1), e}, masks);
      FAIL("no error");
    } catch (const Error& err) {
      const std::string what = err.what();
      INFO(what);
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find(needle) != std::string::npos);
      CHECK(what.find('\n') == std::string::npos);
    }
    CHECK(fs::is_empty(dir.path));  // neither the file nor a temporary
  };
  dataset::Episode e = test::SyntheticEpisode("demo_1", 8, 2, 3);
  {
    auto b = e;
    b.actions.pop_back();
    expect(b, "/data/demo_1/actions: expected 8 x 8 values (64), got 63");
  }
  {
    auto b = e;
    b.labels = b.actions;
    b.labels.pop_back();
    expect(b, "/data/demo_1/labels: expected 8 x 8 values (64), got 63");
  }
  {
    auto b = e;
    b.labels = b.actions;
    b.labels[9] = NAN;
    expect(b, "/data/demo_1/labels: row 1, column 1 is not finite");
  }
  {
    auto b = e;
    b.next_obs_state[30] = INFINITY;
    expect(b, "/data/demo_1/next_obs/state: row 1, column 11 is not finite");
  }
  {
    auto b = e;
    b.keyframe_steps[1] = 0;
    expect(b, "/data/demo_1/states/keyframe_steps: [1] = 0 does not increase");
  }
  {
    auto b = e;
    b.keyframe_steps.back() = 9;
    expect(b, "/data/demo_1/states/keyframe_steps: [3] = 9 is beyond the episode");
  }
  {
    auto b = e;
    b.keyframe_states.pop_back();
    expect(b, "/data/demo_1/states: 4 keyframe steps but 3 keyframe states");
  }
  {
    auto b = e;
    b.dones[2] = 2;
    expect(b, "/data/demo_1/dones: row 2 is 2, expected 0 or 1");
  }
  {
    auto b = e;
    b.name = "demo_0";
    expect(b, "/data/demo_0: duplicate episode name");
  }
  {
    auto b = e;
    b.name = "a/b";
    expect(b, "is not a valid episode name");
  }
  expect(e, "/mask/train: names episode 'demo_9', which was not written", {{"train", {"demo_9"}}});
  // Bad dataset attributes.
  auto info = test::SyntheticInfo();
  info.env_json = "{\"env_name\": \"Playground\"";
  CHECK_THROWS_WITH(dataset::WriteDataset(path, info, {e}, {}), Catch::Contains("env_args: invalid JSON"));
  info.env_json = "{\"env_name\": \"Playground\", \"x\": [1, 2}";
  CHECK_THROWS_WITH(dataset::WriteDataset(path, info, {e}, {}), Catch::Contains("env_args: invalid JSON"));
  info = test::SyntheticInfo();
  info.config_json = "{\"scene\": \"szene_\xe4.scene\"}";  // a Latin-1 file name, stored byte for byte
  info.config_json += "x";  // ... and trailing garbage: refused
  CHECK_THROWS_WITH(dataset::WriteDataset(path, info, {e}, {}), Catch::Contains("config: invalid JSON"));
  info = test::SyntheticInfo("teleop");
  CHECK_THROWS_WITH(dataset::WriteDataset(path, info, {e}, {}), Catch::Contains("kind: 'teleop' is not one of"));
  info = test::SyntheticInfo();
  info.obs_names.pop_back();
  CHECK_THROWS_WITH(dataset::WriteDataset(path, info, {e}, {}), Catch::Contains("obs_names: expected 19 names, got 18"));
  CHECK(fs::is_empty(dir.path));
  // The check is JSON syntax only: a config naming a Latin-1 scene file (not UTF-8) is written
  // and read back.
  info = test::SyntheticInfo();
  info.config_json = "{\"scene\": \"szene_\xe4.scene\"}";
  const std::string latin = (dir.path / "latin.h5").string();
  REQUIRE_NOTHROW(dataset::WriteDataset(latin, info, {e}, {}));
  CHECK(dataset::DatasetReader(latin).info().config_json == info.config_json);
  fs::remove(latin);
}

TEST_CASE("an unfinished writer leaves nothing behind", "[dataset][dataset]") {
  test::TempDir dir;
  const std::string path = (dir.path / "u.h5").string();
  {
    dataset::DatasetWriter w(path, test::SyntheticInfo());
    w.Add(test::SyntheticEpisode("demo_0", 100, 1));
    CHECK(fs::exists(w.temp_path()));
    CHECK_FALSE(fs::exists(path));
  }  // destroyed without Finish (e.g. an exception in the collector)
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("damaged bytes anywhere give a pg::Error or a valid read, never a crash", "[dataset][dataset][bad-input]") {
  test::TempDir dir;
  const std::string good = (dir.path / "good.h5").string();
  dataset::WriteDataset(good, test::SyntheticInfo(), {test::SyntheticEpisode("demo_0", 30, 1, 10)}, {{"train", {"demo_0"}}});
  const std::string bytes = ReadBytes(good);
  const std::string p = (dir.path / "damaged.h5").string();
  int errors = 0, reads = 0;
  // (Damage inside the 512-byte header's padding, or wiping it, leaves a valid HDF5 file.)
  for (size_t off = 512; off + 32 < bytes.size(); off += 211) {
    std::string b = bytes;
    for (size_t i = off; i < off + 32; ++i) b[i] = static_cast<char>(0xff);
    WriteBytes(p, b);
    INFO("32 bytes of 0xff at offset " << off);
    try {
      dataset::ReadDataset(p);
      ++reads;  // hit unused space or padding
    } catch (const Error& e) {
      ++errors;
      const std::string what = e.what();
      CHECK(what.find('\n') == std::string::npos);
      CHECK(what.rfind(p + ": ", 0) == 0);
    }
  }
  CHECK(reads == 0);  // the seal catches every change
  CHECK(errors > 10);
}

TEST_CASE("the seal: a changed byte, an unfinished or edited file", "[dataset][dataset][bad-input]") {
  test::TempDir dir;
  const std::string good = (dir.path / "good.h5").string();
  dataset::WriteDataset(good, test::SyntheticInfo(), {test::SyntheticEpisode("demo_0", 30, 1, 10)}, {});
  const std::string bytes = ReadBytes(good);
  CHECK(bytes.rfind("PGDATASET1 sealed fnv1a64=", 0) == 0);
  const std::string p = (dir.path / "x.h5").string();
  {
    std::string b = bytes;
    b[b.size() / 2] ^= 1;  // one bit anywhere
    WriteBytes(p, b);
    ExpectReadError(p, {"content checksum mismatch"});
  }
  {
    WriteBytes(p, bytes + "x");
    ExpectReadError(p, {"modified after it was written: " + std::to_string(bytes.size() + 1) + " bytes, the writer sealed " +
                        std::to_string(bytes.size())});
    WriteBytes(p, bytes.substr(0, 4000));
    ExpectReadError(p, {"truncated: 4000 bytes"});
  }
  {
    std::string b = bytes;
    b.replace(11, 8, "unsealed");
    b[19] = '\n';
    WriteBytes(p, b);
    ExpectReadError(p, {"unfinished"});
    b = bytes;
    b[30] = 'z';
    WriteBytes(p, b);
    ExpectReadError(p, {"damaged header"});
  }
  {
    // A legitimate edit (here: a new group) needs a re-seal; without the header the file is
    // foreign: refused, and read only through ImportForeign (in a child process).
    WriteBytes(p, bytes);
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    H5Fclose(f);
    const hid_t f2 = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gcreate2(f2, "/mask", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    H5Fclose(f2);
    ExpectReadError(p, {"modified after it was written"});
    dataset::Seal(p, p);
    CHECK(dataset::ReadDataset(p).masks.empty());
    std::string b = ReadBytes(p);
    std::fill(b.begin(), b.begin() + 512, '\0');
    WriteBytes(p, b);
    ExpectReadError(p, {"not sealed by Playground"});
    const std::string imported = (dir.path / "imported.h5").string();
    dataset::ImportForeign(p, imported);
    CHECK(ReadBytes(imported).rfind("PGDATASET1 sealed fnv1a64=", 0) == 0);
    CHECK(dataset::ReadDataset(imported).episodes.size() == 1);
  }
}
