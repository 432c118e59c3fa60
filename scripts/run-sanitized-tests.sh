#!/usr/bin/env bash
# The test suite built with clang, AddressSanitizer and UndefinedBehaviorSanitizer (HANDPOSE_FUZZ=ON,
# which also builds fuzz/ as libFuzzer harnesses), then every harness fuzzed for FUZZ_SECONDS on its
# committed corpus (scripts/fuzz.sh). Part of the README's test command; run after scripts/run-tests.sh,
# which installs the packages. The consumer and docs tests are left out: they check the install and
# the text, which the sanitizers do not change. Suppressions: scripts/lsan-suppressions.txt.
#   scripts/run-sanitized-tests.sh [FUZZ_SECONDS]      default 30
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${1:-30}
build=build-sanitize
jobs=$(nproc)
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_WERROR=ON -DHANDPOSE_FUZZ=ON \
  -DHANDPOSE_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j"$jobs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan-suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Mesa's EGL driver loses a few allocations at exit from a module it has unloaded, which no suppression
# can name: the suites that render run with leak detection off, the rest with it on.
rendering="render|synth|fit|track|calib|tools"
ctest --test-dir "$build" --output-on-failure -j"$jobs" -LE "consumer|docs|$rendering"
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --test-dir "$build" --output-on-failure -j"$jobs" -L "$rendering"
BUILD=$build bash scripts/fuzz.sh "$fuzz_seconds"
