#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc) in its own
# build folder, then every ctest test. Any report fails the test that triggered it.
#   Usage: scripts/sanitize.sh [ctest args...]     (BUILD_DIR, JOBS override the defaults)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${BUILD_DIR:-$root/build-asan}"
jobs="${JOBS:-$(nproc)}"
# GCC 12 at -O1 with the sanitizers' instrumentation reports std::optional<State> members as
# "maybe uninitialized" where they are not (core/execution/replay.cc); -Werror would stop there.
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
flags="$flags -Wno-maybe-uninitialized"
start=$(date +%s)
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$dir" -j"$jobs"
built=$(date +%s)
# Leak checking stays on; gRPC's and Abseil's process-lifetime singletons are not leaks.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/scripts/lsan-suppressions.txt}"
cd "$dir"
set +e
ctest --output-on-failure -j "$jobs" --timeout 1800 "$@"
result=$?
set -e
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, tests $((end - built)) s, exit $result"
exit $result
