// libFuzzer harness: the scene file (scene/load_model.cpp), loaded against a copy of the models.
#include "scene/model.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = pg::fuzz::Scratch() / "models" / "fuzz.scene";
  pg::fuzz::WriteBytes(file, data, size);
  pg::fuzz::Expect([&] { (void)pg::scene::LoadModel(file.string()); });
  return 0;
}
