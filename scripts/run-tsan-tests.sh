#!/usr/bin/env bash
# The suites of the parallel code under ThreadSanitizer: ParallelFor and ParallelReduce (core), the
# batch objectives (optim), forest and ConvNet training and inference (forest, convnet), the
# renderer's drawing threads (render, fit) and the tracker (track). A documented check, not part of
# the README's test command (a second full build, and the suites run 5-20 times slower). Mesa's own
# threads are suppressed: scripts/tsan-suppressions.txt says why.
#   scripts/run-tsan-tests.sh            (after scripts/install-deps.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-tsan
jobs=$(nproc)
# OpenCV's own parallel loops run on Debian's uninstrumented TBB, as ParallelFor's would (this build
# runs those on std::threads, parallel_for.cc): OpenCV runs single-threaded here.
export OPENCV_FOR_THREADS_NUM=1
# Set before the build too: CTest lists each suite's tests by running it.
export TSAN_OPTIONS="suppressions=$PWD/scripts/tsan-suppressions.txt:halt_on_error=1:second_deadlock_stack=1"
began=$SECONDS
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_WERROR=ON -DHANDPOSE_TSAN=ON \
  -DHANDPOSE_BUILD_BENCHMARKS=OFF >/dev/null
suites=(core_tests optim_tests forest_tests convnet_tests render_tests fit_tests track_tests)
cmake --build "$build" -j"$jobs" --target "${suites[@]}"
echo "run-tsan-tests: built in $((SECONDS - began)) s"
slow=$(grep -v '^#' scripts/sanitizer-slow-tests.txt | sed -e '/^$/d' -e 's/\./\\./g' -e 's/^/^/' -e 's/$/$/' | paste -sd'|')
began=$SECONDS
ctest --test-dir "$build" --output-on-failure -j"$jobs" -L "core|optim|forest|convnet|render|fit|track" \
  -LE "consumer|docs|tools" -E "$slow"
echo "run-tsan-tests: tests ran in $((SECONDS - began)) s"
