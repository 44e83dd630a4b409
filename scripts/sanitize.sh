#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (GCC, -O1 -g) into
# build-asan/ and runs the whole test suite there; prints the wall time. Any sanitizer report
# fails the test that triggered it (halt_on_error; leaks in our code too: Mesa's are suppressed
# in scripts/lsan.supp). Usage: scripts/sanitize.sh [ctest arguments, e.g. -R test_dataset]
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
fi
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# RelWithDebInfo would append -O2 after CMAKE_CXX_FLAGS: -O1 is set in its own variable.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_C_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DPG_BUILD_BENCHMARKS=OFF "${launcher[@]}" > /dev/null
nice ninja -C build-asan -j "${PG_JOBS:-2}" >&2
built=$(date +%s)
export ASAN_OPTIONS=abort_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0
status=0
nice ctest --test-dir build-asan -j "${PG_JOBS:-2}" --output-on-failure --timeout 1800 "$@" || status=$?
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, status $status" >&2
exit $status
