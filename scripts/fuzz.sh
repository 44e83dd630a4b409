#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) into build-fuzz/ and runs each for SECONDS
# (default 60), one after another, starting from the seed corpus tests/fuzz/corpus/<name>/ and
# growing a working corpus in build-fuzz/corpus/<name>/. A crash stops the script (exit 1) and
# leaves the input in build-fuzz/crashes/<name>/; copy it into tests/fuzz/regressions/<name>/
# (the test suite runs every file there through the same code: tests/fuzz/regressions_test.cpp).
# Usage: scripts/fuzz.sh [SECONDS] [fuzzer ...]   (SECONDS 0: build only)
#   (fuzzers: action_csv scene urdf state dataset json records)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(action_csv scene urdf state dataset json records)
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
fi
san="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if [ -z "${PG_FUZZ_NO_BUILD:-}" ]; then  # PG_FUZZ_NO_BUILD=1: run what is built (parallel runs)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DPG_FUZZ=ON -DPG_BUILD_TESTS=OFF -DPG_BUILD_BENCHMARKS=OFF "${launcher[@]}" > /dev/null
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done
nice ninja -C build-fuzz -j "${PG_JOBS:-2}" "${targets[@]}" >&2
fi
[ "$seconds" -gt 0 ] || exit 0  # 0: build only
# Mesa is not linked by the harnesses; HDF5 keeps a few global allocations until exit.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for n in "${names[@]}"; do
  corpus=build-fuzz/corpus/$n crashes=build-fuzz/crashes/$n
  mkdir -p "$corpus" "$crashes"
  echo "fuzz: $n for ${seconds}s" >&2
  log=build-fuzz/fuzz_$n.log
  if ! nice -n 19 build-fuzz/fuzz/fuzz_$n "$corpus" tests/fuzz/corpus/$n -max_total_time="$seconds" \
      -max_len=$([ "$n" = dataset ] && echo 131072 || echo 65536) -timeout=60 -rss_limit_mb=2048 -artifact_prefix="$crashes/" -print_final_stats=1 \
      > "$log" 2>&1; then
    tail -30 "$log" >&2
    echo "fuzz: $n FAILED (inputs in $crashes)" >&2
    exit 1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  files=$(ls "$corpus" | wc -l)
  echo "fuzz: $n ok: ${seconds}s, $execs executions, $rate exec/s, corpus $files files ($(du -sh "$corpus" | cut -f1))" >&2
done
