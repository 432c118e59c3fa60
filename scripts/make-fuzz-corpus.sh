#!/usr/bin/env bash
# Writes the seed inputs of fuzz/corpus/ anew, made by the project's own writers (make_fuzz_corpus)
# and tools (make-hand-model's smallest hand); the inputs of fixed findings (finding-*) stay. Run it
# when a file format changes.
# Environment: BUILD (default build-fuzz; configured as scripts/fuzz.sh does).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build-fuzz}
if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_FUZZ=ON \
    -DHANDPOSE_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" -j"$(nproc)" --target make_fuzz_corpus make-hand-model >/dev/null
mkdir -p fuzz/corpus
find fuzz/corpus -type f ! -name 'finding-*' -delete
"$build/fuzz/make_fuzz_corpus" fuzz/corpus
mkdir -p fuzz/corpus/hand_model_file_fuzzer
"$build/tools/make-hand-model" --out fuzz/corpus/hand_model_file_fuzzer/hand.hand --triangles 500 --voxel-mm 3 >/dev/null
du -sh fuzz/corpus
