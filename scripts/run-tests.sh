#!/usr/bin/env bash
# Builds handpose and runs every test suite. Does all the set-up on a fresh Debian 12 machine (as root):
# installs the missing packages, configures a Release build with warnings as errors, builds on every
# core and runs CTest; then the suites built with AddressSanitizer and UndefinedBehaviorSanitizer, and
# every fuzz harness for 30 s (scripts/run-sanitized-tests.sh). Reference data is read from
# ../shared/data when present (tests that need it skip with a message otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
bash scripts/run-sanitized-tests.sh 30
