// Action CSV round trip and atomic writes.
#include <catch2/catch.hpp>

#include <fstream>

#include "apps/common.h"
#include "test_util.h"

using namespace pg;

TEST_CASE("action CSV round-trips exactly", "[apps][csv]") {
  test::TempDir dir;
  Rng rng(3);
  std::vector<robot::Action> a(50);
  for (auto& row : a)
    for (auto& v : row) v = rng.Uniform(-3, 3);
  const std::string p = (dir.path / "a.csv").string();
  apps::WriteActionCsv(p, a);
  CHECK(apps::ReadActionCsv(p) == a);
  // Atomic: no temporary file is left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
  CHECK(files == 1);
}
