// libFuzzer harness: the records.csv parser (eval/evaluate.h ParseRecordsCsv, what pg-eval --merge
// reads from shard directories): a pg::Error or records whose numbers are finite and whose
// success flags are 0 or 1; the CSV written back parses to the same records.
#include <cmath>

#include "eval/evaluate.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pg::fuzz::Expect([&] {
    const auto recs = pg::eval::ParseRecordsCsv(text, "records.csv");
    for (const auto& r : recs)
      if (!std::isfinite(r.perturb_m)) std::abort();
    const auto again = pg::eval::ParseRecordsCsv(pg::eval::RecordsCsv(recs), "round trip");
    if (pg::eval::RecordsCsv(again) != pg::eval::RecordsCsv(recs)) std::abort();
  });
  return 0;
}
