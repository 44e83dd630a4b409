// Model loading: the shipped scene, and one-line errors for bad assets.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "test_util.h"

using namespace pg;
namespace fs = std::filesystem;

namespace {

// A copy of models/ in a scratch directory, with `file` edited by `edit`.
struct ModelCopy {
  test::TempDir dir;
  ModelCopy() { fs::copy(fs::path(PG_SOURCE_DIR) / "models", dir.path / "models", fs::copy_options::recursive); }
  std::string scene() const { return (dir.path / "models" / "playground.scene").string(); }
  std::string path(const std::string& rel) const { return (dir.path / "models" / rel).string(); }
  void Edit(const std::string& rel, const std::string& from, const std::string& to) {
    std::ifstream in(path(rel));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    const size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    s.replace(at, from.size(), to);
    std::ofstream(path(rel)) << s;
  }
};

std::string LoadError(const std::string& scene) {
  try {
    scene::LoadModel(scene);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the shipped scene loads with the expected structure", "[scene]") {
  const auto m = test::ShippedModel();
  CHECK(m->bodies.size() == 5);
  CHECK(m->substeps == 4);
  CHECK(m->dt() == Approx(1.0 / 120));
  CHECK(m->robot.arm.size() == 7);
  CHECK(m->buttons.size() == 3);
  CHECK(m->num_free == 1);
  CHECK(m->num_dofs == 7 + 2 + 1 + 1 + 3);  // arm, fingers, door, drawer, buttons
  const scene::LinkRef door = m->Resolve("desk:door_joint");
  REQUIRE(door.body >= 0);
  CHECK(m->link(door).joint == scene::JointType::kPrismatic);
  // Every moving link carries at most one collision shape (needed for exact restore).
  for (const auto& b : m->bodies)
    for (const auto& l : b.links)
      if (!l.world_fixed) CHECK(l.collisions.size() <= 1);
  // Meshes are loaded and the content hash is stable.
  CHECK(scene::LoadModel(m->scene_file)->content_hash == m->content_hash);
}

TEST_CASE("malformed URDF gives a one-line error naming the file", "[scene][bad-input]") {
  ModelCopy c;
  c.Edit("block/block.urdf", "</robot>", "<link name=\"oops\"");
  const std::string e = LoadError(c.scene());
  INFO(e);
  CHECK(e.find(c.path("block/block.urdf")) != std::string::npos);
  CHECK(e.find("invalid URDF") != std::string::npos);
  CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("a missing mesh is reported with its URDF and link", "[scene][bad-input]") {
  ModelCopy c;
  fs::remove(c.path("bin/meshes/bin.obj"));
  const std::string e = LoadError(c.scene());
  INFO(e);
  CHECK(e.find("bin.urdf") != std::string::npos);
  CHECK(e.find("link 'bin'") != std::string::npos);
  CHECK(e.find("not found") != std::string::npos);
}

TEST_CASE("a mesh path escaping the models root is refused", "[scene][bad-input]") {
  ModelCopy c;
  std::ofstream(c.dir.path / "outside.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n";
  c.Edit("bin/bin.urdf", "meshes/bin.obj", "../../outside.obj");
  const std::string e = LoadError(c.scene());
  INFO(e);
  CHECK(e.find("outside the models root") != std::string::npos);
  c.Edit("bin/bin.urdf", "../../outside.obj", "package://x/bin.obj");
  CHECK(LoadError(c.scene()).find("not supported") != std::string::npos);
}

TEST_CASE("scene file errors name the line", "[scene][bad-input]") {
  ModelCopy c;
  c.Edit("playground.scene", "solver_iterations 12", "solver_iterations thirty");
  const std::string e = LoadError(c.scene());
  INFO(e);
  CHECK(std::regex_search(e, std::regex("playground\\.scene:[0-9]+: expected a number for solver_iterations")));
  ModelCopy d;
  d.Edit("playground.scene", "motor robot:joint3", "motor robot:joint33");
  CHECK(LoadError(d.scene()).find("no joint or link 'robot:joint33'") != std::string::npos);
  ModelCopy f;
  f.Edit("playground.scene", "physics_hz 120", "physics_hz 125");
  CHECK(LoadError(f.scene()).find("whole multiple") != std::string::npos);
}

TEST_CASE("a moving link with two collision shapes is refused", "[scene][bad-input]") {
  ModelCopy c;
  c.Edit("block/block.urdf", "</link>", "<collision><geometry><sphere radius=\"0.01\"/></geometry></collision></link>");
  CHECK(LoadError(c.scene()).find("at most one") != std::string::npos);
}
