#!/usr/bin/env bash
# Fuzzes every harness of fuzz/ with libFuzzer, two at a time (both cores): each runs until it has
# made RUNS executions or for SECONDS, whichever comes first, from its committed corpus. A crash, a
# sanitizer report, a leak, an input slower than 1 s or an allocation over 512 MB is a finding; its
# input is kept under OUT/artifacts. Prints a line a harness (executions, seconds, findings) and
# writes the same table to OUT/summary.tsv. Exits 1 when anything was found.
#   scripts/fuzz.sh [SECONDS] [RUNS]      defaults: 1200 s, 1000000 executions
# Environment: BUILD (default build-fuzz, configured here with clang and HANDPOSE_FUZZ=ON when
# missing), OUT (default $BUILD/fuzz-run), HARNESSES (default: all), FUZZ_SEED (libFuzzer's seed,
# default 1, so that a run is repeatable).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-1200}
runs=${2:-1000000}
build=${BUILD:-build-fuzz}
out=${OUT:-$build/fuzz-run}
if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_FUZZ=ON \
    -DHANDPOSE_BUILD_BENCHMARKS=OFF >/dev/null
fi
harnesses=${HARNESSES:-$(ls fuzz/corpus)}
# shellcheck disable=SC2086
cmake --build "$build" -j"$(nproc)" --target $harnesses >/dev/null
rm -rf "$out"
mkdir -p "$out/artifacts" "$out/logs"

fuzz_one() {
  local h=$1
  mkdir -p "$out/corpus/$h"
  # The new inputs go to a scratch corpus; the committed one is read, never written.
  local started=$SECONDS
  ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/scripts/lsan-suppressions.txt" "$build/fuzz/$h" -seed="${FUZZ_SEED:-1}" -runs="$runs" -max_total_time="$seconds" -timeout=1 \
    -rss_limit_mb=2048 -malloc_limit_mb=512 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$out/artifacts/$h-" "$out/corpus/$h" "fuzz/corpus/$h" >"$out/logs/$h.log" 2>&1 || true
  local executions findings
  executions=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/logs/$h.log" | grep -o '[0-9]*$' || echo 0)
  findings=$(find "$out/artifacts" -name "$h-*" | wc -l)
  printf '%s\t%s\t%s\t%s\n' "$h" "${executions:-0}" "$((SECONDS - started))" "$findings"
}
export -f fuzz_one
export out build runs seconds
printf 'harness\texecutions\tseconds\tfindings\n' | tee "$out/summary.tsv"
printf '%s\n' $harnesses | xargs -P 2 -I{} bash -c 'fuzz_one {}' | tee -a "$out/summary.tsv"
if [[ -n $(ls -A "$out/artifacts") ]]; then
  echo "findings: $(ls "$out/artifacts" | tr '\n' ' ') (logs in $out/logs)" >&2
  exit 1
fi
