// libFuzzer harness: the JSON reader (core/json_file.h ParseJsonText and the sealed-object check
// every run directory goes through): a pg::Error or a parsed value, never a crash, a stack
// overflow or another exception.
#include "core/json_file.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pg::fuzz::Expect([&] {
    const auto j = pg::ParseJsonText(text, "fuzz.json");
    (void)j.dump();  // the dump recurses as deep as the value: the depth check must have held
  });
  return 0;
}
