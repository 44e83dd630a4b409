// Links against pg_core alone: Fail, HexDigest, Rng, JsonString, WriteFileAtomic, GitHash.
#include <cstdio>
#include <string>

#include "core/build_info.h"
#include "core/error.h"
#include "core/files.h"
#include "core/hash.h"
#include "core/json.h"
#include "core/rng.h"

int main() {
  pg::Rng rng(1);
  const std::string hex = pg::HexDigest(rng.NextU64());
  if (hex.size() != 16 || pg::JsonString("a\"b") != "\"a\\\"b\"" || pg::GitHash().empty()) return 1;
  try {
    pg::Fail("where", "what");
  } catch (const pg::Error& e) {
    if (std::string(e.what()) != "where: what") return 1;
    std::printf("pg_core links on its own\n");
    return 0;
  }
  return 1;
}
