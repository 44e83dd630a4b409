// libFuzzer harness: the action CSV parser (apps/common.h ReadActionCsv).
#include "apps/common.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = pg::fuzz::Scratch() / "actions.csv";
  pg::fuzz::WriteBytes(file, data, size);
  pg::fuzz::Expect([&] {
    const auto actions = pg::apps::ReadActionCsv(file.string());
    for (const auto& a : actions)
      for (double v : a)
        if (!std::isfinite(v)) std::abort();  // the parser promises finite numbers only
  });
  return 0;
}
