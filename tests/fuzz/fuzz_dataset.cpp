// libFuzzer harness: the dataset reader (dataset/dataset.h) as every app uses it: open, then read
// and validate every episode. Inputs are whole files.
#include "dataset/dataset.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = pg::fuzz::Scratch() / "fuzz.h5";
  pg::fuzz::WriteBytes(file, data, size);
  pg::fuzz::Expect([&] {
    pg::dataset::DatasetReader r(file.string());
    for (const auto& n : r.episode_names()) (void)r.Read(n);
  });
  return 0;
}
