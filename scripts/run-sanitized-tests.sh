#!/usr/bin/env bash
# The test suite built with clang, AddressSanitizer and UndefinedBehaviorSanitizer (HANDPOSE_FUZZ=ON,
# which also builds fuzz/ as libFuzzer harnesses), then every harness fuzzed for FUZZ_SECONDS on its
# committed corpus (scripts/fuzz.sh). Part of the README's test command (scripts/run-tests.sh runs it
# after the ordinary suite, which installs the packages). Left out, to keep CI within its hour:
#   - the consumer and docs tests: they check the install and the text, which sanitizers do not change;
#   - the tools suites: each runs whole tools, 10-80 s under ASan, whose parsers are fuzzed here and
#     whose libraries the other suites test directly;
#   - the tests in scripts/sanitizer-slow-tests.txt (over 20 s each under ASan; the file says why).
# Suppressions: scripts/lsan-suppressions.txt.
#   scripts/run-sanitized-tests.sh [FUZZ_SECONDS]      default 30
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${1:-30}
build=build-sanitize
jobs=$(nproc)
began=$SECONDS
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_WERROR=ON -DHANDPOSE_FUZZ=ON \
  -DHANDPOSE_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j"$jobs"
echo "run-sanitized-tests: built in $((SECONDS - began)) s"
slow=$(grep -v '^#' scripts/sanitizer-slow-tests.txt | sed -e '/^$/d' -e 's/\./\\./g' -e 's/^/^/' -e 's/$/$/' | paste -sd'|')
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan-suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Mesa's EGL driver loses a few allocations at exit from a module it has unloaded, which no suppression
# can name: the suites that render run with leak detection off, the rest with it on.
rendering="render|synth|fit|track|calib"
began=$SECONDS
ctest --test-dir "$build" --output-on-failure -j"$jobs" -LE "consumer|docs|tools|$rendering" -E "$slow"
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --test-dir "$build" --output-on-failure -j"$jobs" -L "$rendering" \
  -LE "consumer|docs|tools" -E "$slow"
echo "run-sanitized-tests: tests ran in $((SECONDS - began)) s"
began=$SECONDS
BUILD=$build bash scripts/fuzz.sh "$fuzz_seconds"
echo "run-sanitized-tests: fuzzed in $((SECONDS - began)) s"
