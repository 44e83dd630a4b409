// Every input under tests/fuzz/regressions/<fuzzer>/ (crashes found by scripts/fuzz.sh, kept as
// regression inputs) and every seed under tests/fuzz/corpus/<fuzzer>/ goes through the same code
// as the libFuzzer harness: a pg::Error or a clean result, never a crash or another exception.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "apps/common.h"
#include "core/error.h"
#include "core/json_file.h"
#include "dataset/dataset.h"
#include "eval/evaluate.h"
#include "physics/state.h"
#include "scene/model.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> Inputs(const std::string& fuzzer) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path d = fs::path(PG_SOURCE_DIR) / "tests" / "fuzz" / kind / fuzzer;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file() && e.path().filename() != "README") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void Each(const std::string& fuzzer, const std::function<void(const std::string& bytes, const test::TempDir&)>& f) {
  const auto inputs = Inputs(fuzzer);
  CHECK(!inputs.empty());
  for (const auto& p : inputs) {
    INFO(p.string());
    test::TempDir dir;
    fs::copy(fs::path(PG_SOURCE_DIR) / "models", dir.path / "models", fs::copy_options::recursive);
    try {
      f(test::ReadBytes(p.string()), dir);
    } catch (const Error&) {
    }
  }
}

}  // namespace

TEST_CASE("fuzz inputs: action CSV", "[hardening][fuzz]") {
  Each("action_csv", [](const std::string& b, const test::TempDir& d) {
    const std::string p = (d.path / "a.csv").string();
    test::WriteBytes(p, b);
    for (const auto& a : apps::ReadActionCsv(p))
      for (double v : a) CHECK(std::isfinite(v));
  });
}

TEST_CASE("fuzz inputs: scene file", "[hardening][fuzz]") {
  Each("scene", [](const std::string& b, const test::TempDir& d) {
    const std::string p = (d.path / "models" / "fuzz.scene").string();
    test::WriteBytes(p, b);
    scene::LoadModel(p);
  });
}

TEST_CASE("fuzz inputs: URDF", "[hardening][fuzz]") {
  Each("urdf", [](const std::string& b, const test::TempDir& d) {
    test::WriteBytes((d.path / "models" / "desk" / "fuzz.urdf").string(), b);
    const std::string scene = (d.path / "models" / "urdf_fuzz.scene").string();
    test::WriteBytes(scene, "physics_hz 240\ncontrol_hz 30\ncamera eye 1 1 1 target 0 0 0 up 0 0 1 fovy_deg 45 near 0.1 far 10\n"
                            "body fuzz desk/fuzz.urdf fixed 0 0 0 0 0 0\n");
    scene::LoadModel(scene);
  });
}

TEST_CASE("fuzz inputs: State deserialisation", "[hardening][fuzz]") {
  const auto model = test::ShippedModel();
  Each("state", [&](const std::string& b, const test::TempDir&) {
    const std::vector<uint8_t> bytes(b.begin(), b.end());
    const physics::State s = physics::Deserialize(bytes, *model, "fuzz");
    CHECK(physics::Serialize(s) == bytes);
  });
}

TEST_CASE("fuzz inputs: dataset reader", "[hardening][fuzz]") {
  Each("dataset", [](const std::string& b, const test::TempDir& d) {
    const std::string p = (d.path / "f.h5").string();
    test::WriteBytes(p, b);
    dataset::DatasetReader r(p);
    for (const auto& n : r.episode_names()) (void)r.Read(n);
  });
}

TEST_CASE("fuzz inputs: JSON", "[hardening][fuzz]") {
  Each("json", [](const std::string& b, const test::TempDir&) { (void)ParseJsonText(b, "fuzz.json").dump(); });
}

TEST_CASE("fuzz inputs: records.csv", "[hardening][fuzz]") {
  Each("records", [](const std::string& b, const test::TempDir&) {
    const auto recs = eval::ParseRecordsCsv(b, "records.csv");
    for (const auto& r : recs) CHECK(std::isfinite(r.perturb_m));
    CHECK(eval::RecordsCsv(eval::ParseRecordsCsv(eval::RecordsCsv(recs), "round trip")) == eval::RecordsCsv(recs));
  });
}
