// libFuzzer harness: State deserialisation (physics/state.h Deserialize) against the real model.
#include "physics/state.h"
#include "scene/model.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto model = pg::scene::LoadModel(PG_MODELS_DIR "/playground.scene");
  const std::vector<uint8_t> bytes(data, data + size);
  pg::fuzz::Expect([&] {
    const pg::physics::State s = pg::physics::Deserialize(bytes, *model, "fuzz");
    // What deserialises must serialise back to the same bytes.
    if (pg::physics::Serialize(s) != bytes) std::abort();
  });
  return 0;
}
