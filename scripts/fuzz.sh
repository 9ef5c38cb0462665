#!/usr/bin/env bash
# Fuzzes every target in tests/fuzz/ with libFuzzer (clang, ASan + UBSan) for SECONDS each
# (default 60) and prints execs, edges and crashes per target. Seeds: tests/fuzz/seeds/ and the
# shared data; the growing corpus stays in $FUZZ_DIR/corpus/<target>/ between runs. A crash is
# saved to tests/fuzz/regressions/<target>/, where ctest replays it from then on: fix the bug, keep
# the file.   Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: pddl state_json vlm_reply
# image proto simulator)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(pddl state_json vlm_reply image proto simulator)
dir="${FUZZ_DIR:-$root/build-fuzz}"
data="$(cd "$root/.." && pwd)/shared/data"
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1"
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DSYMBOLIZER_FUZZ=ON -DSYMBOLIZER_WERROR=OFF >/dev/null
cmake --build "$dir" -j"${JOBS:-2}" --target "${targets[@]/#/fuzz_}"

declare -A seeds=(
  [pddl]="$data/pddlgym $data/prodg $data/viplan $data/vilain_gpt4_outputs"
  [state_json]="$root/tests/fuzz/seeds/state_json"
  [vlm_reply]="$root/tests/fuzz/seeds/vlm_reply"
  [image]="$data/prodg/blocksworld $data/viplan/blocksworld/rendering"
  [proto]="$root/tests/fuzz/seeds/proto"
  [simulator]="$root/tests/fuzz/seeds/simulator"
)
status=0
printf '%-11s %10s %8s %8s\n' target execs edges crashes
for t in "${targets[@]}"; do
  corpus="$dir/corpus/$t"
  crashes="$root/tests/fuzz/regressions/$t"
  mkdir -p "$corpus" "$crashes"
  log="$dir/fuzz_$t.log"
  # shellcheck disable=SC2086
  "$dir/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
    -timeout=10 -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" "$crashes" \
    ${seeds[$t]} >"$log" 2>&1 || status=1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  edges=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  found=$(grep -c 'Test unit written to' "$log" || true)
  printf '%-11s %10s %8s %8s\n' "$t" "$execs" "$edges" "$found"
done
[ $status -eq 0 ] || echo "fuzz.sh: a target failed; see $dir/fuzz_*.log and tests/fuzz/regressions/" >&2
exit $status
