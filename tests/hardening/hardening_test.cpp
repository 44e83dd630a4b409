// Issue 11: damaged and foreign HDF5, hostile models, a blown-up simulation, IK failure, bad
// options, long and binary lines, the pinned rasteriser, the recorded scene path.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <H5Cpp.h>

#include "core/error.h"
#include "core/hash.h"
#include "dataset/dataset.h"
#include "h5_edit.h"
#include "physics/check.h"
#include "rollout/record.h"
#include "scene/model.h"
#include "test_util.h"

#include "apps/common.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

const std::string kTiny = std::string(PG_SOURCE_DIR) + "/tests/data/tiny_play.h5";

size_t CountLines(const std::string& s) {
  size_t n = 0;
  for (size_t pos = 0; pos < s.size();) {
    size_t nl = s.find('\n', pos);
    if (nl == std::string::npos) nl = s.size();
    if (nl > pos && s.compare(pos, 6, "note: ") != 0) ++n;
    pos = nl + 1;
  }
  return n;
}

// An app run that must fail cleanly: exit 2, one line on stderr containing every needle.
void ExpectOneLine(const std::string& cmd, const std::vector<std::string>& needles) {
  const test::ProcessResult r = test::Run("timeout 60 " + cmd);
  INFO(cmd << "\nstderr: " << r.err.substr(0, 2000));
  CHECK(r.exit_code == 2);
  CHECK(CountLines(r.err) == 1);
  for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
}

// A small recorded dataset of the shipped model (pg-render re-simulates it), made once.
const std::string& Recorded() {
  static const std::string path = [] {
    const std::string p = (fs::temp_directory_path() / ("pg_hardening_rec_" + std::to_string(::getpid()) + ".h5")).string();
    const auto r = test::Run(std::string(PG_COLLECT_EXE) + " random --minutes 0.05 --slot-minutes 0.1 --threads 1 --out " + p);
    REQUIRE(r.exit_code == 0);
    std::atexit([] { std::remove((fs::temp_directory_path() / ("pg_hardening_rec_" + std::to_string(::getpid()) + ".h5")).c_str()); });
    return p;
  }();
  return path;
}

std::string ReaderError(const std::string& path) {
  try {
    dataset::ReadDataset(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string CopyTiny(const test::TempDir& dir, const std::string& name) {
  const std::string p = (dir.path / name).string();
  fs::copy_file(kTiny, p, fs::copy_options::overwrite_existing);
  return p;
}

// Offset of the first global heap collection ("GCOL": variable-length strings) after the seal.
size_t GlobalHeap(const std::string& bytes) {
  const size_t at = bytes.find("GCOL", 512);
  REQUIRE(at != std::string::npos);
  return at;
}

std::string LoadError(const std::string& scene) {
  try {
    scene::LoadModel(scene);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A copy of the models with one file replaced by `text`.
struct ModelCopy {
  test::TempDir dir;
  fs::path root;
  ModelCopy() : root(dir.path / "models") { fs::copy(fs::path(PG_SOURCE_DIR) / "models", root, fs::copy_options::recursive); }
  std::string Scene() const { return (root / "playground.scene").string(); }
  void Write(const std::string& rel, const std::string& text) const { std::ofstream(root / rel, std::ios::trunc) << text; }
  std::string Read(const std::string& rel) const { return test::ReadBytes((root / rel).string()); }
  void Replace(const std::string& rel, const std::string& from, const std::string& to) const {
    std::string t = Read(rel);
    const size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    Write(rel, t.replace(at, from.size(), to));
  }
  // A one-body scene around a URDF (no robot: a complete load ends in "no 'robot arm' line").
  std::string Around(const std::string& urdf_rel) const {
    const std::string p = (root / "one.scene").string();
    std::ofstream(p) << "physics_hz 240\ncontrol_hz 30\ncamera eye 1 1 1 target 0 0 0 up 0 0 1 fovy_deg 45 near 0.1 far 10\n"
                     << "body x " << urdf_rel << " fixed 0 0 0 0 0 0\n";
    return p;
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Damaged and foreign HDF5

TEST_CASE("a damaged seal line is refused by every reader before HDF5 parses anything", "[hardening][hdf5]") {
  test::TempDir dir;
  const std::string p = CopyTiny(dir, "flipped.h5");
  std::string b = test::ReadBytes(p);
  b[3] ^= 0x01;  // "PGDATASET1" -> "PGEATASET1": formerly read as a foreign file
  test::WriteBytes(p, b);
  CHECK(ReaderError(p).find("no Playground seal") != std::string::npos);
  ExpectOneLine(std::string(PG_COVERAGE_EXE) + " " + p + " --out " + (dir.path / "cov").string(), {"flipped.h5", "seal"});
  ExpectOneLine(std::string(PG_SIM_EXE) + " --replay " + p + " --episode demo_0", {"flipped.h5", "seal"});
  ExpectOneLine(std::string(PG_RENDER_EXE) + " " + p + " --out " + (dir.path / "r.h5").string(), {"flipped.h5", "seal"});
  CHECK_FALSE(fs::exists(dir.path / "cov" / "coverage.csv"));
}

TEST_CASE("a damaged global heap behind a damaged seal never crashes a reader", "[hardening][hdf5]") {
  test::TempDir dir;
  const std::string p = CopyTiny(dir, "heap.h5");
  std::string b = test::ReadBytes(p);
  const size_t heap = GlobalHeap(b);
  for (size_t i = heap + 8; i < heap + 64 && i < b.size(); ++i) b[i] = static_cast<char>(0xff);
  b[12] ^= 0x20;
  test::WriteBytes(p, b);
  CHECK_FALSE(ReaderError(p).empty());
  ExpectOneLine(std::string(PG_COVERAGE_EXE) + " " + p + " --out " + (dir.path / "cov").string(), {"heap.h5"});
  ExpectOneLine(std::string(PG_SIM_EXE) + " --replay " + p + " --episode demo_0", {"heap.h5"});
}

TEST_CASE("unsealed files are read only through the import, where an HDF5 crash is contained", "[hardening][hdf5]") {
  test::TempDir dir;
  const std::string good = CopyTiny(dir, "foreign.h5");
  {
    std::string b = test::ReadBytes(good);
    std::fill(b.begin(), b.begin() + 512, '\0');  // as h5py would leave a user block: no seal
    test::WriteBytes(good, b);
  }
  CHECK(ReaderError(good).find("not sealed by Playground") != std::string::npos);
  const std::string copy = (dir.path / "sealed.h5").string();
  const auto ok = test::Run(std::string(PG_IMPORT_EXE) + " " + good + " --out " + copy);
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  CHECK(dataset::ReadDataset(copy).episodes.size() == dataset::ReadDataset(kTiny).episodes.size());

  // Damage HDF5 cannot survive: whatever happens in the child, the caller gets one line.
  std::string b = test::ReadBytes(good);
  const size_t heap = GlobalHeap(b);
  for (size_t i = heap + 8; i < heap + 4096 && i < b.size(); i += 3) b[i] = static_cast<char>(0xff ^ b[i]);
  const std::string bad = (dir.path / "damaged.h5").string();
  test::WriteBytes(bad, b);
  const std::string out = (dir.path / "never.h5").string();
  try {
    dataset::ImportForeign(bad, out, 20);
    FAIL("imported a damaged file");
  } catch (const Error& e) {
    const std::string what = e.what();
    CHECK(what.rfind(bad + ": ", 0) == 0);
    CHECK(what.find('\n') == std::string::npos);
  }
  CHECK_FALSE(fs::exists(out));
  ExpectOneLine(std::string(PG_IMPORT_EXE) + " " + bad + " --timeout 20 --out " + out, {"damaged.h5"});
  for (const auto& e : fs::directory_iterator(dir.path)) CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("external links and external storage in a sealed file are refused", "[hardening][hdf5]") {
  test::TempDir dir;
  const int64_t n = dataset::DatasetReader(kTiny).NumSamples("demo_0");
  // Another file holding a plausible "dones": HDF5 would follow the link and read it silently.
  const std::string other = (dir.path / "other.h5").string();
  {
    const hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<uint8_t> dones(static_cast<size_t>(n), 0);
    dones.back() = 1;
    const hsize_t dims[1] = {static_cast<hsize_t>(n)};
    const hid_t sp = H5Screate_simple(1, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "dones", H5T_STD_U8LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, dones.data());
    H5Dclose(d);
    H5Sclose(sp);
    H5Fclose(f);
  }
  SECTION("an external link") {
    const std::string p = CopyTiny(dir, "elink.h5");
    test::EditH5(p, [&](hid_t f) {
      REQUIRE(H5Ldelete(f, "/data/demo_0/dones", H5P_DEFAULT) >= 0);
      REQUIRE(H5Lcreate_external(other.c_str(), "/dones", f, "/data/demo_0/dones", H5P_DEFAULT, H5P_DEFAULT) >= 0);
    });
    const std::string what = ReaderError(p);
    CHECK(what.find("/data/demo_0/dones") != std::string::npos);
    CHECK(what.find("external link") != std::string::npos);
    ExpectOneLine(std::string(PG_COVERAGE_EXE) + " " + p + " --out " + (dir.path / "cov").string(), {"external link"});
  }
  SECTION("a soft link") {
    const std::string p = CopyTiny(dir, "soft.h5");
    test::EditH5(p, [&](hid_t f) {
      REQUIRE(H5Ldelete(f, "/data/demo_0/dones", H5P_DEFAULT) >= 0);
      REQUIRE(H5Lcreate_soft("/data/demo_1/dones", f, "/data/demo_0/dones", H5P_DEFAULT, H5P_DEFAULT) >= 0);
    });
    CHECK(ReaderError(p).find("soft") != std::string::npos);
  }
  SECTION("external raw storage") {
    const std::string raw = (dir.path / "rewards.bin").string();
    test::WriteBytes(raw, std::string(static_cast<size_t>(n) * 8, '\0'));
    const std::string p = CopyTiny(dir, "external.h5");
    test::EditH5(p, [&](hid_t f) {
      REQUIRE(H5Ldelete(f, "/data/demo_0/rewards", H5P_DEFAULT) >= 0);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      REQUIRE(H5Pset_external(dcpl, raw.c_str(), 0, static_cast<hsize_t>(n) * 8) >= 0);
      const hsize_t dims[1] = {static_cast<hsize_t>(n)};
      const hid_t sp = H5Screate_simple(1, dims, nullptr);
      const hid_t d = H5Dcreate2(f, "/data/demo_0/rewards", H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      REQUIRE(d >= 0);
      H5Dclose(d);
      H5Sclose(sp);
      H5Pclose(dcpl);
    });
    const std::string what = ReaderError(p);
    CHECK(what.find("/data/demo_0/rewards") != std::string::npos);
    CHECK(what.find("external files") != std::string::npos);
  }
}

TEST_CASE("every app accepts or refuses a file alike (one validating reader)", "[hardening][hdf5]") {
  test::TempDir dir;
  const std::string p = CopyTiny(dir, "nan_action.h5");
  const int64_t n = dataset::DatasetReader(kTiny).NumSamples("demo_0");
  test::EditH5(p, [&](hid_t f) {
    std::vector<double> a(static_cast<size_t>(n) * dataset::kActionCols, 0.0);
    a[5] = NAN;
    test::ReplaceH5(f, "/data/demo_0/actions", {static_cast<hsize_t>(n), dataset::kActionCols}, H5T_IEEE_F64LE, a.data());
  });
  const std::string what = ReaderError(p);
  REQUIRE(what.find("/data/demo_0/actions") != std::string::npos);
  // Coverage reads only observations, but the episode is validated as a whole.
  ExpectOneLine(std::string(PG_COVERAGE_EXE) + " " + p + " --out " + (dir.path / "cov").string(), {"/data/demo_0/actions"});
  ExpectOneLine(std::string(PG_SIM_EXE) + " --replay " + p + " --episode demo_0", {"/data/demo_0/actions"});
  // And pg-render, on a recorded file (it re-simulates) with the same damage.
  const std::string q = (dir.path / "nan_rec.h5").string();
  fs::copy_file(Recorded(), q);
  const int64_t m = dataset::DatasetReader(q).NumSamples("demo_0");
  test::EditH5(q, [&](hid_t f) {
    std::vector<double> a(static_cast<size_t>(m) * dataset::kActionCols, 0.0);
    a[5] = NAN;
    test::ReplaceH5(f, "/data/demo_0/actions", {static_cast<hsize_t>(m), dataset::kActionCols}, H5T_IEEE_F64LE, a.data());
  });
  ExpectOneLine(std::string(PG_RENDER_EXE) + " " + q + " --out " + (dir.path / "r.h5").string(), {"/data/demo_0/actions"});
}

// ---------------------------------------------------------------------------------------------
// Hostile models

TEST_CASE("a URDF whose joints form a loop, or a link its own parent, is refused", "[hardening][model]") {
  ModelCopy m;
  const std::string link = "<link name='%'><inertial><mass value='1'/><inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>";
  auto L = [&](const std::string& n) { return std::regex_replace(link, std::regex("%"), n); };
  auto J = [](const std::string& n, const std::string& p, const std::string& c) {
    return "<joint name='" + n + "' type='revolute'><parent link='" + p + "'/><child link='" + c +
           "'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
  };
  SECTION("a loop back to an ancestor") {
    m.Write("block/loop.urdf", "<robot name='r'>" + L("root") + L("a") + L("b") + J("j1", "root", "a") + J("j2", "a", "b") +
                                   J("j3", "b", "a") + "</robot>");
    const std::string what = LoadError(m.Around("block/loop.urdf"));
    INFO(what);
    CHECK(what.find("loop.urdf") != std::string::npos);
    CHECK(what.find("loop") != std::string::npos);
  }
  SECTION("a link its own parent") {
    m.Write("block/self.urdf", "<robot name='r'>" + L("root") + L("a") + J("j1", "root", "a") + J("j2", "a", "a") + "</robot>");
    const std::string what = LoadError(m.Around("block/self.urdf"));
    INFO(what);
    CHECK(what.find("self.urdf") != std::string::npos);
    CHECK((what.find("own parent") != std::string::npos || what.find("loop") != std::string::npos));
  }
  SECTION("a chain deeper than the limit") {
    std::string t = "<robot name='r'>" + L("l0");
    for (int i = 1; i <= 200; ++i) t += L("l" + std::to_string(i)) + J("j" + std::to_string(i), "l" + std::to_string(i - 1), "l" + std::to_string(i));
    m.Write("block/deep.urdf", t + "</robot>");
    CHECK(LoadError(m.Around("block/deep.urdf")).find("links deep") != std::string::npos);
  }
}

TEST_CASE("deeply nested XML is refused before the XML parser recurses", "[hardening][model]") {
  ModelCopy m;
  std::string t = "<robot name='r'><link name='a'/>";
  for (int i = 0; i < 200000; ++i) t += "<x>";
  m.Write("block/nest.urdf", t);
  const std::string what = LoadError(m.Around("block/nest.urdf"));
  CHECK(what.find("nest.urdf") != std::string::npos);
  CHECK(what.find("nested deeper") != std::string::npos);
}

TEST_CASE("absurd numbers in a model are refused with the element and the range", "[hardening][model]") {
  ModelCopy m;
  SECTION("a joint origin of 1e308") {
    m.Replace("robot/robot.urdf", "<parent link=\"base_link\"/><child link=\"link1\"/>\n    <origin xyz=\"0 0 0\"",
              "<parent link=\"base_link\"/><child link=\"link1\"/>\n    <origin xyz=\"1e308 0 0\"");
    const std::string what = LoadError(m.Scene());
    INFO(what);
    CHECK(what.find("joint 'joint1'") != std::string::npos);
    CHECK(what.find("origin xyz is 1e+308") != std::string::npos);
  }
  SECTION("a mass of 1e200") {
    m.Replace("block/block.urdf", "<mass value=\"0.15\"/>", "<mass value=\"1e200\"/>");
    CHECK(LoadError(m.Scene()).find("mass is 1e+200") != std::string::npos);
  }
  SECTION("a NaN in a collision origin names the collision origin") {
    m.Replace("block/block.urdf", "<collision><origin xyz=\"0 0 0\"", "<collision><origin xyz=\"nan 0 0\"");
    const std::string what = LoadError(m.Scene());
    INFO(what);
    CHECK(what.find("block.urdf:7") != std::string::npos);  // the line of the <collision> origin
    CHECK(what.find("xyz=\"nan 0 0\"") != std::string::npos);
    CHECK(what.find("collision shape") == std::string::npos);  // formerly: "needs a collision shape"
  }
  SECTION("a substep count that overflows int") {
    m.Replace("playground.scene", "physics_hz 120", "physics_hz 3e10");
    m.Replace("playground.scene", "control_hz 30", "control_hz 1");
    CHECK(LoadError(m.Scene()).find("physics_hz") != std::string::npos);
  }
  SECTION("too many substeps per control step") {
    m.Replace("playground.scene", "physics_hz 120", "physics_hz 90000");
    m.Replace("playground.scene", "control_hz 30", "control_hz 1");
    CHECK(LoadError(m.Scene()).find("substeps") != std::string::npos);
  }
  SECTION("a huge motor force") {
    m.Replace("playground.scene", "motor robot:joint1 kp 0.4 kd 1.0 max_force 80", "motor robot:joint1 kp 0.4 kd 1.0 max_force 1e30");
    CHECK(LoadError(m.Scene()).find("max_force is 1e30") != std::string::npos);
  }
}

TEST_CASE("IK without a finite solution is an error, never an empty vector", "[hardening][robot]") {
  const auto model = test::ShippedModel();
  robot::Arm arm(*model);
  Eigen::Isometry3d target = arm.Tcp(arm.home());
  target.translation().x() = NAN;
  try {
    const robot::IkResult r = arm.Solve(target, arm.home());
    CHECK(r.q.size() == arm.dofs());  // fails on the old code: an empty q was returned
    FAIL("a NaN target gave a solution");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("inverse kinematics") != std::string::npos);
  }
}

TEST_CASE("a blown-up simulation stops with an error naming the body", "[hardening][physics]") {
  const auto model = test::ShippedModel();
  robot::Controller c(model);
  physics::World w(model);
  physics::State s = physics::InitialState(*model);
  s.rigid[model->FreeIndex("block")].lin_vel = {0, 0, 1e7};  // 10,000 km/s: gone after one step
  w.SetState(s);
  try {
    c.Step(&w, c.HoldAction(s));
    FAIL("the block left at 1e7 m/s unnoticed");
  } catch (const Error& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("body 'block'") != std::string::npos);
  }
  // A normal step passes the check.
  physics::World ok(model);
  CHECK_NOTHROW(c.Step(&ok, c.HoldAction(physics::InitialState(*model))));
}

// ---------------------------------------------------------------------------------------------
// Options and messages

TEST_CASE("every numeric option is checked: finite, in range, named in the error", "[hardening][options]") {
  test::TempDir dir;
  const std::string cov = std::string(PG_COVERAGE_EXE) + " " + kTiny + " --out " + (dir.path / "c").string();
  ExpectOneLine(cov + " --every 1e-300", {"--every", "1e-300"});  // formerly never ended
  ExpectOneLine(cov + " --every nan", {"--every"});
  ExpectOneLine(cov + " --minutes inf", {"--minutes"});
  const std::string col = std::string(PG_COLLECT_EXE) + " play --out " + (dir.path / "p.h5").string();
  ExpectOneLine(col + " --minutes inf", {"--minutes"});  // formerly "cannot create std::vector"
  ExpectOneLine(col + " --minutes 1e300", {"--minutes"});
  ExpectOneLine(col + " --slot-minutes nan", {"--slot-minutes"});
  ExpectOneLine(col + " --threads 1e9", {"--threads"});
  ExpectOneLine(std::string(PG_SIM_EXE) + " --perturb-ee nan", {"--perturb-ee"});
  ExpectOneLine(std::string(PG_SIM_EXE) + " --size 0", {"--size"});
  ExpectOneLine(std::string(PG_RENDER_EXE) + " " + kTiny + " --size 1e6 --out " + (dir.path / "r.h5").string(), {"--size"});
  // Binary in an option is escaped, not echoed.
  const test::ProcessResult r = test::Run(std::string(PG_SIM_EXE) + " --steps $'\\x1b[31mred'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find('\x1b') == std::string::npos);
}

TEST_CASE("Cite and OneLine: cut to about 60 characters, control bytes escaped", "[hardening][messages]") {
  CHECK(Cite("plain") == "plain");
  CHECK(Cite("a\x1b[31mb\n") == "a\\x1b[31mb\\n");
  CHECK(Cite(std::string("\0\xff", 2)) == "\\x00\\xff");
  const std::string c = Cite(std::string(10 << 20, 'x'));
  CHECK(c.size() < 100);
  CHECK(c.find("(10485760 bytes)") != std::string::npos);
  CHECK(OneLine("caf\xc3\xa9\r\n\x07") == "caf\xc3\xa9\\r\\n\\x07");  // UTF-8 kept, controls escaped
  CHECK(OneLine(std::string(5000, 'y')).size() < 2100);
}

TEST_CASE("long and binary lines in action and scene files give short, clean messages", "[hardening][messages]") {
  test::TempDir dir;
  auto error_of = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string csv = (dir.path / "a.csv").string();
  test::WriteBytes(csv, "0,0,0,0,0,0,0,0\n" + std::string(10 << 20, '7') + "x,0,0,0,0,0,0,0\n");
  std::string what = error_of([&] { apps::ReadActionCsv(csv); });
  CHECK(what.find(csv + ":2: column 1") == 0);
  CHECK(what.size() < 300);
  test::WriteBytes(csv, "0,0,0,\x1b]0;owned\x07,0,0,0,0\n");
  what = error_of([&] { apps::ReadActionCsv(csv); });
  CHECK(what.find(csv + ":1: column 4") == 0);
  CHECK(what.find('\x1b') == std::string::npos);
  CHECK(what.find('\x07') == std::string::npos);
  CHECK(what.find("\\x1b") != std::string::npos);

  ModelCopy m;
  m.Write("long.scene", std::string(10 << 20, 'q') + " 1\n");
  what = error_of([&] { scene::LoadModel((m.root / "long.scene").string()); });
  CHECK(what.find("long.scene:1: unknown directive") != std::string::npos);
  CHECK(what.size() < 300);
  m.Write("bin.scene", std::string("physics_hz \x1b[2J\x01\x02\n"));
  what = error_of([&] { scene::LoadModel((m.root / "bin.scene").string()); });
  CHECK(what.find("bin.scene:1:") != std::string::npos);
  CHECK(what.find('\x1b') == std::string::npos);
  // Through an app: the whole message is one line without raw control bytes.
  const test::ProcessResult r = test::Run(std::string(PG_SIM_EXE) + " --scene " + (m.root / "bin.scene").string());
  CHECK(r.exit_code == 2);
  CHECK(CountLines(r.err) == 1);
  CHECK(r.err.find('\x1b') == std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Renderer and recorded paths

TEST_CASE("the renderer pins llvmpipe: GALLIUM_DRIVER does not change the bytes", "[hardening][render]") {
  const std::string cmd = std::string(PG_RENDER_FRAME_EXE) + " --size 48 --print-hash";
  const test::ProcessResult a = test::Run(cmd), b = test::Run("GALLIUM_DRIVER=softpipe " + cmd);
  INFO(a.err << b.err);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK(a.out == b.out);
}

TEST_CASE("datasets record the scene relative to the models root, with the model hash", "[hardening][paths]") {
  const auto model = test::ShippedModel();
  const std::string env = rollout::EnvArgsJson(*model);
  CHECK(env.find("\"scene\": \"playground.scene\"") != std::string::npos);
  CHECK(env.find("\"model_hash\": \"" + HexDigest(model->content_hash) + "\"") != std::string::npos);
  CHECK(env.find(PG_SOURCE_DIR) == std::string::npos);
  test::TempDir dir;
  const std::string out = (dir.path / "r.h5").string();
  REQUIRE(test::Run(std::string(PG_COLLECT_EXE) + " random --minutes 0.02 --slot-minutes 0.1 --threads 1 --out " + out).exit_code == 0);
  const dataset::DatasetReader r(out);
  CHECK(r.info().env_json.find(PG_SOURCE_DIR) == std::string::npos);
  CHECK(r.info().config_json.find(PG_SOURCE_DIR) == std::string::npos);
  CHECK(r.info().config_json.find("\"scene\": \"playground.scene\"") != std::string::npos);
}
